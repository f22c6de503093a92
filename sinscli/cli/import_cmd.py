"""`sinscli import`: a recording (CSV, .npz or a ROS bag) into the IMU Parquet schema."""

from __future__ import annotations

import contextlib
from pathlib import Path

import click

from sinscli.cli.checks import no_check_option
from sinscli.cli.options import say
from sinscli.cli.options import PARQUET
from sinscli.cli.options import force_option, output_option, quiet_option

#: what replaces ``.parquet`` in the name of segment K's output (``--split-gaps``)
SEGMENT_SUFFIX = ".seg{k}.parquet"


@click.command(name="import")
# a folder: a ROS 2 bag (metadata.yaml beside its storage files)
@click.argument("recording", required=False, type=click.Path(path_type=Path))
# required unless --guess or the recording is a ROS bag (checked in the body)
@click.option("--map", "mapping", required=False,
              type=click.Path(dir_okay=False, path_type=Path),
              help="YAML mapping: columns or arrays, units, sample rate or time column, CSV "
                   "dialect, reference attitude, sensor ranges, sections, schedule; or, "
                   "with files:, one file per sensor (then no RECORDING); every key: "
                   "docs/mapping.md. Required, except with --guess and for a ROS bag (then "
                   "optional: topic, sections, schedule, ranges, time_base).")
@click.option("--guess", "guess", is_flag=True,
              help="Print a proposed mapping for RECORDING (YAML on stdout, each inference "
                   "explained in a comment, placeholders FILL_IN where the file cannot tell) "
                   "and write nothing; no --map or -o.")
@click.option("--topic", metavar="NAME",
              help="The sensor_msgs/Imu topic of a ROS bag (default: its only one; mapping "
                   "key topic).")
@output_option(required=False, suffixes=PARQUET, what="an IMU Parquet",
               help="IMU Parquet to write (required unless --guess; with --split-gaps: "
                    "NAME.seg1.parquet, NAME.seg2.parquet ... instead, one per segment; with "
                    "--force, segment files of an earlier import beyond the new count are "
                    "removed).")
@click.option("--sort", is_flag=True,
              help="Sort rows by time instead of refusing rows out of order (mapping key "
                   "sort: true).")
@click.option("--split-gaps", is_flag=True,
              help="Write one IMU Parquet per segment between gaps in the time stamps "
                   "instead of refusing them (mapping key time_base.gaps: split).")
@click.option("--fill-gaps", type=click.IntRange(0, 1000), default=None, metavar="K",
              help="Fill each gap of at most K missing samples by linear interpolation "
                   "(rows flagged 1 in column 'filled', counted in the metadata); longer "
                   "gaps are still refused or split (mapping key time_base.fill_gaps).")
@no_check_option()
@force_option
@quiet_option
def import_cmd(recording, mapping, guess, topic, output, sort, split_gaps, fill_gaps,
               no_check, force, quiet):
    """Turn a recording into an IMU Parquet through a YAML mapping: a CSV in any dialect
    (delimiter, header rows, comments; sniffed when not given) or a NumPy .npz; gyro and
    accelerometer units, rates or increments; a sample rate, the archive's rate key or a
    time column (its unit and first stamp kept; the sample interval fitted by least
    squares, jitter within the tolerance accepted and reported, gaps refused or split);
    a reference attitude (quaternion or Euler angles) converted to the record's frames;
    sensor ranges (samples at the rail refused or flagged); section labels and the
    calibration schedule. A ROS 1 bag (.bag) or a ROS 2 bag (its folder, or a .db3 or .mcap
    file) needs no mapping: its sensor_msgs/Imu topic (--topic) is read in REP 145's units
    (rad/s, m/s^2) with its header stamps as the time column (needs the optional extra:
    pip install 'sinscli[ros]'). Before anything is written the declared units must fit the
    data (sample rate, gravity at rest, the schedule's turns and their directions);
    --no-check NAME overrides one check. A mapping with files: names one file per sensor
    (each with its own time column) and takes no RECORDING (sinscli import --map MAP.yaml
    -o OUT.parquet): the base sensor's stamps become the record's, the other sensor is
    interpolated onto them, and the skew between the two is measured and reported.
    RECORDING '-' reads standard input (a CSV, gzip or .npz piped in).
    --guess prints a proposed mapping for RECORDING instead (columns, units and time unit
    inferred from the header and the data, each inference in a comment, FILL_IN where
    the file cannot tell) and writes nothing; every key: docs/mapping.md.

    \b
    Examples:
      sinscli import configs/real/example_ferraris_session.csv \\
          --map configs/real/ferraris_mapping.yaml -o runs/ferraris_session.parquet
      sinscli import configs/real/vqf_imu_data.npz \\
          --map configs/real/vqf_mapping.yaml -o runs/vqf.parquet
      sinscli import configs/ros/example_imu.bag -o runs/ros_imu.parquet
      sinscli import configs/real/example_ferraris_session.csv --guess
    """
    if guess:
        with _from_stdin(recording, None) as path:
            return _guess(path, mapping, output, piped=path != recording)
    if output is None:
        raise click.UsageError("Missing option '-o' / '--output'.")
    if recording is not None and str(recording) == "-":
        from sinscli.cli.outputs import prepare_outputs

        prepare_outputs([output], [mapping], force)
    with _from_stdin(recording, output) as path:
        _import(path, mapping, topic, output, sort, split_gaps, fill_gaps, no_check, force,
                quiet, piped=path != recording)


@contextlib.contextmanager
def _from_stdin(recording, output):
    """``recording`` as given, or for ``-`` the standard input spooled to a temporary file
    beside ``output`` (the system's temporary folder without one), removed afterwards;
    errors then name "standard input"."""
    if recording is None or str(recording) != "-":
        yield recording
        return
    import sys
    import tempfile

    from sinscli.errors import SinsError
    from sinscli.io.temporaries import unlink
    from sinscli.recordings.stdin_spool import renamed, spool

    if sys.stdin.isatty():
        raise click.UsageError("RECORDING '-' reads standard input, which is a terminal here: "
                               "pipe a recording into it (cat rec.csv | sinscli import - ...)")
    folder = Path(output).parent if output is not None else Path(tempfile.gettempdir())
    tmp = spool(sys.stdin.buffer, folder)
    try:
        yield tmp
    except SinsError as exc:
        raise renamed(exc, tmp) from None
    finally:
        unlink(tmp)


def _import(recording, mapping, topic, output, sort, split_gaps, fill_gaps, no_check, force,
            quiet, piped=False):
    from sinscli.cli.checks import warn_overrides
    from sinscli.cli.outputs import prepare_outputs, sibling
    from sinscli.io import atomic_set, write_table
    from sinscli.api import import_recording
    from sinscli.plausibility.base import summary
    from sinscli.recordings.importer import memory_needed, recording_files
    from sinscli.recordings.mapping import is_bag

    if mapping is None and recording is not None and Path(recording).is_dir() \
            and not is_bag(recording):              # no mapping: a bag's folder was meant
        from sinscli.errors import ArtefactError

        raise ArtefactError(f"{recording}: is a folder without metadata.yaml, not a ROS 2 bag "
                            "folder (a recording is a CSV, .npz, .bag, .db3 or .mcap file, "
                            "or a ROS 2 bag's folder)")
    if mapping is None and not is_bag(recording):
        raise click.UsageError("Missing option '--map' (give a mapping, or --guess to have "
                               "one proposed for RECORDING; only a ROS bag needs none).")
    inputs = recording_files(recording, mapping)
    prepare_outputs([output], [*inputs, *([mapping] if mapping else [])], force)
    files = [p for p in inputs if p.is_file() or is_bag(p)]
    if files:
        from sinscli.memory import require_memory

        needs = [memory_needed(p) for p in files]
        require_memory(sum(n for n, _ in needs),
                       "; ".join(f"{p}: {w}" for p, (_, w) in zip(files, needs)),
                       "split the recording")
    tables = import_recording(recording, mapping, no_check=no_check, sort=sort,
                              split_gaps=split_gaps, fill_gaps=fill_gaps, topic=topic)
    tables = tables if isinstance(tables, list) else [tables]
    if piped:
        from sinscli.recordings.stdin_spool import STDIN_NAME

        for table in tables:                 # not the spool's name, gone after the run
            table.meta["source"] = STDIN_NAME
    split = split_gaps or tables[0].meta["mapping_config"]["time_base"]["gaps"] == "split"
    paths = ([sibling(output, SEGMENT_SUFFIX.format(k=k + 1)) for k in range(len(tables))]
             if split else [output])
    stale = _stale_segments(output, len(paths)) if split else []
    prepare_outputs(paths + stale, [*inputs, *([mapping] if mapping else [])], force)
    with atomic_set(force) as files:
        for path in stale:                 # segments of an earlier import: gone with it
            files.remove(path)
        for path, table in zip(paths, tables):
            meta = {k: v for k, v in table.meta.items() if k != "units"}
            write_table(path, table.data, "imu", table.units, {**meta, "command": "import"},
                        force=force)
    warn_overrides(tables[0].meta["plausibility"])
    if quiet:
        return
    for path, table in zip(paths, tables):
        say(f"{path}: {_line(table)}")
    meta = tables[0].meta
    if "files" in meta:
        say(f"  {_files_line(meta)}")
    if "rosbag" in meta:
        say(f"  {_bag_line(meta['rosbag'])}")
    if summary(meta["plausibility"]):
        say(f"  {summary(meta['plausibility'])}")
    filled = [t.meta["time_base"].get("filled") for t in tables]
    if any(filled):
        gaps = sum(len(f["gaps"]) for f in filled if f)
        rows = sum(f["rows"] for f in filled if f)
        k = next(f["max_samples"] for f in filled if f)
        say(f"  note: filled {gaps} gap(s) of up to {k} sample(s) by interpolation: {rows} "
            "row(s), flagged in column 'filled'")
    cut = meta.get("csv_dialect", {}).get("dropped_partial_last_line")
    if cut:
        where = f"line {cut['line']}" if cut.get("line") else "the last line"
        click.echo(f"  note: dropped {where}, cut short while written (no newline after "
                   f"it, {cut['fields']} of {cut['of']} fields); recorded in the metadata",
                   err=True)
    for key in (k for k in ("gyro", "accel") if k in meta.get("saturation", {})):
        s = meta["saturation"][key]
        if s["samples"]:
            click.echo(f"  warning: {s['samples']} {key} sample(s) at the rail "
                       f"({', '.join(s['columns'])}), flagged in the metadata", err=True)


def _guess(recording, mapping, output, piped=False):
    """--guess: the proposed mapping on stdout, nothing written."""
    from sinscli.recordings.guess import guess_mapping

    if recording is None:
        raise click.UsageError("--guess needs the RECORDING to look at")
    if mapping is not None or output is not None:
        raise click.UsageError("--guess prints a proposed mapping and writes nothing: give "
                               "it without --map and -o")
    from sinscli.recordings.mapping import is_bag

    if is_bag(recording):
        raise click.UsageError(f"{recording} is a ROS bag, which needs no mapping: sinscli "
                               f"import {recording} -o OUT.parquet")
    from sinscli.cli.main import data_on_stdout

    data_on_stdout()
    text = guess_mapping(recording).text()
    if piped:                                # the proposal cannot name the spool
        text = (text.replace(f'source: "{Path(recording).name}"\n', "")
                .replace(f"source: {Path(recording).name}\n", "")
                .replace(str(recording), "-"))
    click.echo(text, nl=False)


def _stale_segments(output: Path, count: int) -> list[Path]:
    """``NAME.segK.parquet`` beside ``output`` with K above ``count`` (an earlier import
    that had more segments)."""
    import re

    from sinscli.cli.outputs import sibling

    pattern = re.compile(re.escape(sibling(output, ".seg").name) + r"(\d+)\.parquet")
    folder = output.parent
    found = [(int(m.group(1)), p) for p in (folder.iterdir() if folder.is_dir() else ())
             if (m := pattern.fullmatch(p.name))]
    return [p for k, p in sorted(found) if k > count]


def _bag_line(bag: dict) -> str:
    """A bag's topic, its messages and what timed them; the orientation left out."""
    o = bag["orientation"]
    text = (f"{bag['bag']} bag, topic {bag['topic']} ({bag['messages']} messages), time "
            f"from {bag['time']}")
    if o["messages_with"]:
        text += (f"; orientation in {o['messages_with']} message(s) not imported (the "
                 "driver's estimate)")
    return text


def _files_line(meta: dict) -> str:
    """A multi-file record: each file's rate, jitter and span; the interpolation, the
    overlap and the measured skew."""
    parts = [f"{s} {Path(f['source']).name}: {f['sample_rate_hz']:.6g} Hz, jitter rms "
             f"{f['jitter_rms_s'] * 1e6:.3g} us, span {f['span_s']:.6g} s"
             for s, f in meta["files"].items()]
    ip, ov, sk = meta["interpolation"], meta["overlap"], meta["skew"]
    lag = sk["lag"]
    text = "; ".join(parts) + f"; {ip['interpolated']} {ip['method']} onto {ip['onto']}"
    if ov["trimmed"]:
        text += (f"; trimmed to the overlap {ov['t_start_s']:.6g} ... {ov['t_end_s']:.6g} s "
                 f"({ov['rows_dropped_start']} + {ov['rows_dropped_end']} rows dropped)")
    text += (f"; skew: first stamps {sk['first_stamp_offset_s'] * 1e3:.4g} ms apart, rate "
             f"ratio {sk['rate_ratio']:.6g}, ")
    if lag["lag_s"] is None:
        return text + f"lag not measured ({lag.get('reason', '')})"
    return text + (f"lag accel - gyro {lag['lag_s'] * 1e3:.3g} ms +- "
                   f"{lag['resolution_s'] * 1e3:.3g} ms (correlation {lag['peak']:.2f}"
                   f"{', weak' if lag['weak'] else ''}; "
                   f"{'applied' if sk['applied'] else 'not applied'})")


def _line(table) -> str:
    """The summary of one table: samples, rate, jitter, gaps, sections."""
    data, meta = table.data, table.meta
    tb = meta["time_base"]
    n_sec = data["section"].nunique() - int((data["section"] == "").any()) \
        if "section" in data else 0
    text = f"{len(data)} samples at {1.0 / meta['sample_interval_s']:g} Hz"
    if tb["method"] != "sample rate given":
        text += (f" (fitted; median step {tb['median_step_s'] * 1e3:.4g} ms; jitter rms "
                 f"{tb['residual_rms_s'] * 1e6:.3g} us, max {tb['residual_max_s'] * 1e6:.3g} "
                 f"us; t0 {meta['t0_s']:.9g} s)")
    if "segment" in meta:
        seg = meta["segment"]
        text += (f", segment {seg['index']} of {seg['count']} (t {seg['t_start_s']:.6g} ... "
                 f"{seg['t_end_s']:.6g} s)")
    return text + f", {n_sec} section(s)"
