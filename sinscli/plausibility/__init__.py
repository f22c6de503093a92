"""Plausibility of a recording: do the declared units fit the data?

``sinscli import`` (on the CSV, through its mapping) and ``sinscli calibrate`` (on the
session) run these checks before anything is written. Each check measures one figure,
compares it with what any IMU on the Earth's surface must show, and on failure raises one
line naming the figure, the key that declared the unit and the accepted unit that would
fit. The checks, in the order they run:

``sample-rate``
    the sample rate must lie in :data:`RATE_BAND_HZ` (1 Hz ... 100 kHz): slower is no IMU
    output, faster is beyond any IMU's output rate. A time unit off by one step (ms read
    as s) moves the rate by 10^3, out of the band unless the rate was within 10^3 of an
    end (a 2 kHz record's ms stamps read as s give 2 Hz; a 10 Hz record's s stamps read as
    ms, 10 kHz): those are left to ``gravity-turns``.
``accel-units``
    the median |f| over the static holds (over all samples when no hold is labelled: at
    rest or moving, |f| stays near g most of the time) must lie within
    :data:`ACCEL_BAND` (0.8 ... 1.25) times the local gravity. Accelerometer units differ
    by 9.81 (g vs m/s^2) or 1000 (mg vs g), so the band tells them apart with room for any
    scale-factor error.
``gyro-units``
    with turns or rotations in the schedule: the median over those sections of
    |integrated gyro| / |commanded rotation| must lie within :data:`TURN_BAND`
    (0.5 ... 2; deg/s vs rad/s is a factor 57.3). With static holds only: the median of the
    holds' |mean rate| must stay below :data:`GYRO_BIAS_CEILING_RAD_S` (20 deg/s, above the
    largest zero-rate offset specified for consumer MEMS gyros). With no schedule: the
    99.9th percentile of |rate| must stay below :data:`GYRO_RANGE_CEILING_RAD_S`
    (4000 deg/s, the widest full-scale range of MEMS gyros).
``rotation-direction``
    every moving section must turn the way the schedule commands: the integrated gyro
    must not point against the commanded rotation vector, and no gyro axis may turn
    against its commanded component in most of the sections where that component is
    significant (a reversed axis sign).

``hold-durations``
    with a schedule: its labelled sections must last 1/3 ... 3 times their scheduled
    durations (median): a rate off by 10 or a time unit off by 1000 with no motion recorded.
``gravity-turns``
    between consecutive static holds tilted by at least 30° the gyro, its rest rate
    removed and integrated with the declared sample interval, must turn gravity as the
    accelerometers saw it turn (median miss at most half the tilt): a wrong time unit
    that still lands inside the rate band (ms stamps of 2 kHz read as s: 2 Hz), rad/s
    read as deg/s, increments read as rates, swapped gyro axes
    (:mod:`~sinscli.plausibility.kinematics`).
``earth-rate``
    over a schedule's static holds in different attitudes the mean gyro rate, bias
    removed, must change as the Earth's rate projected on the IMU axes does (scale 0.5 ...
    2), when the holds' noise resolves it (standard error at most 0.1).

A check that cannot apply (no accelerometer, raw units, no moving section) says
``not applicable`` with the reason. Every check records its measured figures; an explicit
override (``--no-check NAME``) lets a failed check through and is recorded as
``overridden`` with the refusal it would have given (:func:`base.enforce`).

Modules: :mod:`~sinscli.plausibility.base` (bands, declared units, findings, overrides),
:mod:`~sinscli.plausibility.checks` (the first four checks on SI arrays),
:mod:`~sinscli.plausibility.kinematics` (the turns between holds, the Earth's rate),
:mod:`~sinscli.plausibility.recording` (all of them on one recording and its schedule).
"""
