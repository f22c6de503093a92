"""Real recordings -> the IMU Parquet schema, through a small YAML mapping.

``sinscli import RECORDING --map MAPPING.yaml -o OUT.parquet`` reads a CSV (any common
dialect) or a NumPy ``.npz`` archive (or, with ``files``, one file per sensor: below); a ROS
bag's ``sensor_msgs/Imu`` topic needs no mapping (:mod:`.rosbag`). The mapping says where each quantity is, in which
unit, and how time is given. Paths in a mapping are relative to the mapping file.
Examples: ``configs/real/ferraris_mapping.yaml`` (CSV, rate given),
``configs/real/vqf_mapping.yaml`` (``.npz``, rate stored in the archive)::

    columns: {gyro: gyr, accel: acc}      # .npz: one (N, 3) array each
    gyro_unit: rad/s
    accel_unit: m/s^2
    sample_rate_key: sampling_rate

Keys
----
``columns``
    ``gyro``, ``accel``: three column names (CSV), or three 1-D arrays or one (N, 3)
    array (``.npz``); ``time``: the time column; ``section``: a column of section labels.
``gyro_unit``
    ``rad/s``, ``deg/s`` (rates), ``rad``, ``deg`` (increments per sample) or ``raw``.
``accel_unit``
    ``m/s^2``, ``g``, ``mg`` (of standard gravity 9.80665) (specific force), ``m/s``
    (velocity increments) or ``raw``. Everything is stored in SI.
time: exactly one of
    ``sample_rate_hz``; ``sample_rate_key`` (the archive's scalar array holding the rate
    in Hz); ``columns.time`` with ``time_unit`` (``s``, ``ms``, ``us``, ``ns``, or
    ``datetime``: ISO 8601 text, UTC without a zone; datetime64 in an archive). Stamps get
    the fitted time base of :mod:`.time_base` (``time_base.jitter_tolerance``, default a
    quarter interval; ``time_base.gaps: refuse | split``; ``time_base.fill_gaps: K``
    fills gaps of at most K missing samples by interpolation, :mod:`.gap_fill`). ``t`` starts at 0; the first
    stamp is kept as ``t0_s``.
``sort``
    ``true``: sort rows by time (stable) instead of refusing rows out of order (also
    ``--sort``). Repeated stamps are refused either way.
``format``
    ``auto`` (``.npz`` by the file name, a ROS bag by its name or folder, else CSV),
    ``csv``, ``npz`` or ``rosbag``.
``topic``
    a ROS bag's ``sensor_msgs/Imu`` topic (also ``--topic``; default: the bag's only one).
    A bag's mapping gives only ``topic``, sections, schedule, ranges, saturation,
    ``time_base``, ``sort`` and ``frame``: the message fixes the rest (:mod:`.rosbag`).
``csv``
    the dialect: ``delimiter`` (``,``, ``;``, ``tab``, ``|``, ``whitespace``),
    ``header_rows``, ``name_row``, ``comment``, ``skip_rows``, ``decimal``; sniffed when
    left out (:mod:`.csv_dialect`); ``encoding`` (default ``utf-8``; ``latin-1`` or
    ``cp1252`` for a logger that writes 'µs' or '°' that way: a file that is not in its
    encoding is refused naming the line, the byte and this key). A gzip, bzip2 or xz
    file (told by its first bytes, whatever its name) is read decompressed; zstd needs
    the ``zstandard`` module. A last line cut short while written (no newline after it,
    fields missing) is dropped, said on stderr and kept in the metadata
    (``csv_dialect.dropped_partial_last_line``).
``frame``
    the record's frame convention (``enu-rfu`` default, ``ned-frd``).
``reference``
    another system's attitude in the same rows, stored as ``ref_q0..ref_q3``
    (:mod:`.reference`): ``columns``, ``kind`` (``quaternion``, ``euler``), ``order``,
    ``sequence``, ``angle_unit``, ``direction``, ``convention``.
``gyro_range_deg_s`` (or ``gyro_range``, rad/s), ``accel_range_g``, ``saturation``, ``saturation_fraction``
    full-scale ranges: samples at the rail refused or flagged (:mod:`.saturation`).
``raw``
    for ``gyro_unit`` / ``accel_unit`` ``raw`` (ADC counts): ``encoding`` (``signed``
    default, ``twos_complement`` for unsigned words, ``offset_binary``), ``bits`` (16),
    and optional nominal sensitivities ``gyro_sensitivity`` (counts per
    ``gyro_sensitivity_unit``, ``deg/s`` or ``rad/s``) and ``accel_sensitivity`` (counts
    per ``accel_sensitivity_unit``, ``g``, ``mg`` or ``m/s^2``). The words are decoded to
    signed counts at import; the rails are the words' ends; the sensitivities are not
    applied (a calibration estimates the matrix) but let the plausibility and scale-factor
    checks judge the counts (:mod:`sinscli.sensors.counts`). Example:
    ``configs/real/ferraris_counts_mapping.yaml``.
``sections_json``, ``schedule``, ``schedule_overrides``, ``static_factor``
    section labels from a JSON ``{label: {start, end}}`` of row ranges (0-based, end
    exclusive, rows of the file as written), and the calibration schedule followed.
``description``, ``source``
    free text.

Multi-file recordings
---------------------
A phone or lab logger that writes each sensor to its own file, each stamped by its own
interrupt (accelerometer 100 Hz, gyro 104 Hz, say), gives ``files`` instead of
``columns``; ``sinscli import --map MAPPING.yaml -o OUT.parquet`` (no RECORDING)::

    files:
      gyro:  {source: gyro.csv,  columns: {time: t, gyro: [gx, gy, gz]}}
      accel: {source: accel.csv, columns: {time: t, accel: [ax, ay, az]},
              csv: {delimiter: ';'}, time_base: {jitter_tolerance: 0.4}}
    gyro_unit: rad/s
    accel_unit: m/s^2
    time_unit: ms
    time_base: {sensor: gyro}     # whose stamps are the record's (default gyro)
    interpolation: linear         # or nearest
    skew: report                  # or apply

``files.gyro``, ``files.accel``
    ``source`` (the file, relative to the mapping) and ``columns`` (``time``, required,
    and that sensor's columns; ``section`` in the base file only), and any per-file key
    over the top-level one: ``format``, ``csv``, ``time_unit``, ``time_base``
    (``jitter_tolerance``, ``gaps``), ``sort``, the units, ranges and ``saturation``
    keys. ``reference``, ``sections_json``, ``schedule``, ``frame`` are top-level only
    and belong to the base file's rows.
``time_base.sensor``
    ``gyro`` (default) or ``accel``: its stamps, checked as a single file's are (order,
    fitted interval, jitter, gaps: refused or split), become the record's rows. The other
    file's time base is checked too (its gaps are always refused), its stamps are taken
    on the same clock (offset: the difference of the first stamps, exact for integer
    stamps), and it must be a rate or specific force (increments are refused).
``interpolation``
    ``linear`` (default) or ``nearest``: how the other sensor is brought onto the base
    stamps (:mod:`.skew`). Linear interpolation with step ``h`` errs by at most
    ``A (2 pi f)² h² / 8`` on a sinusoid of amplitude ``A``, frequency ``f``, and acts as
    a triangle filter: gain ``sinc²(f h)``, 0.41 at the other sensor's Nyquist frequency,
    plus images folded back: a band near that Nyquist frequency is damped and aliased.
``skew``
    ``report`` (default): the lag of the accelerometer's stamps behind the gyro's is
    measured (cross-correlation of ``|gyro|`` and ``|d(accel)/dt|``, resolution one base
    interval) and reported; ``apply``: it is also removed from the other sensor's stamps
    before interpolating.

The record keeps the base rows inside the other file's span (trimmed to the overlap, said
in the metadata and the command's line); no overlap, or an overlap under 50 % of either
file's span, is refused naming the file. Metadata: ``files`` (per sensor: rate, interval,
jitter rms and max, span, first stamp), ``interpolation``, ``overlap`` (times from the base
file's first stamp, fractions, rows dropped) and ``skew`` (``first_stamp_offset_s``,
``rate_ratio``, ``lag``: ``lag_s``, ``resolution_s``, ``peak``, ``weak``; ``applied``).
On a hand-held record the lag is that of the motion features, not only of the clocks
(the hand's own jerk is not the gyro's): a weak peak (below 0.3) says so.

Checks
------
Before anything is written: every named column or array exists (the message lists what
the file has and how it was read), values are numbers (missing or non-numeric values are
refused by row and column; a reference may be NaN where it had no fix), all arrays have
the same rows, rows are in time order, the time base has no gap and no jitter beyond the
tolerance, no sample is at the rail, and the declared units fit the data
(:mod:`sinscli.plausibility`: sample rate, gravity at rest, the schedule's turns; every
check's figures go into the metadata under ``plausibility``).

Metadata
--------
``sample_interval_s`` (fitted, s), ``t0_s`` (s) and ``t0`` (the first stamp as written),
``time_base`` (:func:`.time_base.record`), ``csv_dialect``, ``reference``,
``saturation``, ``segment`` (split recordings: index, count, rows), ``plausibility``,
``calibration_session``, ``mapping_config``.

Guessing a mapping
------------------
``sinscli import RECORDING --guess`` prints a proposed mapping (and writes nothing): the
dialect as the sniffer reads it, the columns' roles from their names or, when the names
are opaque, from the data, and the units from the names or the data (gravity at rest for
the accelerometer, noise at rest and peaks for the gyro, the steps and a Unix-epoch
magnitude for a time column), each explained in a comment, every threshold in
:mod:`.guess_units`; what cannot be inferred is a ``FILL_IN`` the import refuses naming
the key. The key reference with worked examples: ``docs/mapping.md``.

Modules: :mod:`.mapping`, :mod:`.csv_dialect`, :mod:`.sources`, :mod:`.time_base`,
:mod:`.reference`, :mod:`.saturation`, :mod:`.sections`, :mod:`.reader`, :mod:`.importer`,
:mod:`.rosbag`; multi-file: :mod:`.multifile_mapping`, :mod:`.multifile`, :mod:`.skew`; the
guess: :mod:`.guess`, :mod:`.guess_read`, :mod:`.guess_names`, :mod:`.guess_units`,
:mod:`.guess_proposal`.
"""
