"""`sinscli integrate`."""

from __future__ import annotations

from pathlib import Path

import click

from sinscli.cli.options import (force_option, input_argument, output_option, progress,
                                 quiet_option, steps, time_span)

_FILE = click.Path(dir_okay=False, path_type=Path)


@click.command(name="integrate")
@input_argument("record")
@output_option(help="Attitude Parquet.")
@click.option("-m", "--method", default="SAKS3h4", show_default=True,
              help="Integration method (see `sinscli methods`).")
@click.option("--initial", type=click.Choice(["truth", "level", "reference"]), default=None,
              help="Initial attitude: the record's truth, level with zero yaw, or the "
                   "reference attitude (ref_q columns) at its first fix [default: level].")
@click.option("--initial-euler-deg", nargs=3, type=float, default=None,
              metavar="YAW PITCH ROLL", help="Initial Euler–Krylov angles of the body (deg).")
@click.option("--initial-quaternion", nargs=4, type=float, default=None,
              metavar="Q0 Q1 Q2 Q3", help="Initial attitude of the body, scalar first.")
@click.option("--initial-dcm", nargs=9, type=float, default=None, metavar="C00 … C22",
              help="Initial DCM body -> reference, row by row.")
@click.option("--alignment", type=_FILE, default=None,
              help="Initial attitude of the IMU from `sinscli align` (the integration must "
                   "start on its window).")
@click.option("--alignment-bias", is_flag=True,
              help="Remove the alignment's gyro_bias_rad_s from the gyros.")
@click.option("--bias-window", callback=time_span, metavar="T0:T1", default=None,
              help="Remove the mean gyro rate of this static window (s) as a bias.")
@click.option("--calibration", type=_FILE, default=None,
              help="Apply a `sinscli calibrate` YAML (biases, scale factors, cross-couplings).")
@click.option("--mounting-euler-deg", nargs=3, type=float, default=None,
              metavar="YAW PITCH ROLL",
              help="Fixed mounting: the body's attitude relative to the IMU (deg).")
@click.option("--estimate-mounting", callback=time_span, metavar="T0:T1", default=None,
              help="Estimate the mounting against the reference attitude over this window "
                   "(s) by least squares.")
@click.option("--earth-rate/--no-earth-rate", default=False,
              help="Integrate relative to the geographic frame (needs --latitude-deg or "
                   "--alignment).")
@click.option("--latitude-deg", type=click.FloatRange(-90, 90), default=None,
              help="Latitude for the Earth-rate term (deg).")
@click.option("--rate-to-increment", type=click.Choice(["cubic", "trapezoid"]), default=None,
              help="Turn rate samples into increments over the actual intervals for an "
                   "increment method (error: cubic h^5 w''''·11/720, trapezoid h^3 w''/12).")
@click.option("--section", default=None, help="Integrate only this section of the record.")
@click.option("--window", callback=time_span, metavar="T0:T1", default=None,
              help="Integrate only the samples stamped in this window (s; an increment "
                   "covers the interval before its stamp).")
@click.option("--columns", default=None, metavar="LIST",
              help="Columns to write, comma-separated: groups time, quaternion, euler, dcm "
                   "(raw c00..c22), errors, ref_errors, or single column names [default: "
                   "time,quaternion,euler, and errors / ref_errors where the record has "
                   "truth / a reference]. The time is always written.")
@click.option("--every", type=click.IntRange(min=1), default=1, show_default=True,
              metavar="K", help="Write every K-th update (update 0, the initial attitude, "
                                "and each K-th after it).")
@click.option("--batch-rows", type=click.IntRange(min=1024), default=None, metavar="N",
              help="Rows read per batch (memory is bounded by it) [default: 65536].")
@click.option("--coning-compensation", "coning_compensation", is_flag=False,
              flag_value="law", default=None, metavar="[MODEL.yaml]",
              help="Estimate coning from the gyros (sliding windows) and subtract the "
                   "method's predicted coning drift about the estimated cone axis; by the "
                   "closed-form law, or by model (13) of a `sweep-coning` fits YAML.")
@click.option("--coning-window", type=float, default=1.0, show_default=True, metavar="S",
              help="Sliding window of the coning estimate (s; hop half of it).")
@force_option
@quiet_option
def integrate(record, output, method, initial, initial_euler_deg, initial_quaternion,
              initial_dcm, alignment, alignment_bias, bias_window, calibration,
              mounting_euler_deg, estimate_mounting, earth_rate, latitude_deg,
              rate_to_increment, section, window, columns, every, batch_rows,
              coning_compensation, coning_window, force, quiet):
    """Attitude from a record's gyro outputs by a chosen kinematic equation and method:
    calibration applied, gyro bias removed, rates turned into increments for an increment
    method, from an initial attitude (truth, level, given, an alignment or a reference),
    relative to inertial space or the geographic frame, through a mounting rotation given
    or estimated; errors against the truth or a reference attitude where the record has one.

    The initial attitude used (and where it came from) is said on stderr and recorded in
    the attitude's metadata under 'initial_attitude'; given angles, quaternion or DCM are
    the body's, truth, alignment and reference the IMU's.

    The record is read, integrated and written in batches (memory bounded by --batch-rows,
    the results bit for bit those of one pass), except with --estimate-mounting,
    --initial reference, --coning-compensation or --bias-window with --earth-rate, which
    need the whole record in memory.

    \b
    Example:
      sinscli integrate runs/fig4_imu.parquet -m poisson-rk4 --initial truth \\
          -o runs/fig4_attitude.parquet
      sinscli integrate runs/ch5_fixed_base.parquet --alignment runs/ch5_alignment.yaml \\
          --earth-rate -o runs/ch5_fixed_base_attitude.parquet
      sinscli integrate runs/ch5_rotation_z_rate.parquet --rate-to-increment cubic \\
          --initial truth --bias-window 0:50 -o runs/ch5_rotation_z_rate_attitude.parquet
    """
    import numpy as np

    from sinscli.cli.options import summary
    from sinscli.cli.outputs import prepare_outputs
    from sinscli.errors import SinsError
    from sinscli.integrators import get_method
    from sinscli.pipeline.run import PipelineSpec

    try:
        get_method(method)  # an unknown method fails before any reading
    except SinsError as exc:
        raise SinsError(f"-m/--method: {exc}") from None
    given = [n for n, v in (("--initial", initial), ("--initial-euler-deg", initial_euler_deg),
                            ("--initial-quaternion", initial_quaternion),
                            ("--initial-dcm", initial_dcm), ("--alignment", alignment))
             if v is not None]
    if len(given) > 1:
        raise click.UsageError(f"give {given[0]} or {given[1]}, not both")
    if initial_euler_deg is not None and not np.all(np.isfinite(initial_euler_deg)):
        raise click.BadParameter("angles must be finite", param_hint="'--initial-euler-deg'")
    if alignment_bias and alignment is None:
        raise click.UsageError("--alignment-bias needs --alignment")
    if alignment_bias and bias_window is not None:
        raise click.UsageError("give --alignment-bias or --bias-window, not both")
    if mounting_euler_deg is not None and estimate_mounting is not None:
        raise click.UsageError("give --mounting-euler-deg or --estimate-mounting, not both")
    if section is not None and window is not None:
        raise click.UsageError("give --section or --window, not both")
    if earth_rate and latitude_deg is None and alignment is None:
        raise click.BadParameter("--earth-rate needs --latitude-deg", param_hint="'--latitude-deg'")
    if latitude_deg is not None and not earth_rate:
        raise click.BadParameter("used only with --earth-rate", param_hint="'--latitude-deg'")
    if latitude_deg is not None and not np.isfinite(latitude_deg):
        raise click.BadParameter("must be finite", param_hint="'--latitude-deg'")
    if initial == "reference" and earth_rate and bias_window is not None:
        raise click.UsageError("--bias-window with --earth-rate needs the attitude on the "
                               "window before integrating: not with --initial reference")
    if not (np.isfinite(coning_window) and coning_window > 0):
        raise click.BadParameter("must be a positive number of seconds",
                                 param_hint="'--coning-window'")
    if coning_compensation not in (None, "law") and not Path(coning_compensation).is_file():
        raise click.BadParameter(f"{coning_compensation}: no such file",
                                 param_hint="'--coning-compensation'")
    want = _columns(columns)
    spec = PipelineSpec(method=method, initial=initial, initial_euler_deg=initial_euler_deg,
                        initial_quaternion=initial_quaternion, initial_dcm=initial_dcm,
                        alignment=alignment, alignment_bias=alignment_bias,
                        calibration=calibration, bias_window=bias_window,
                        mounting_euler_deg=mounting_euler_deg,
                        estimate_mounting=estimate_mounting, earth_rate=earth_rate,
                        latitude_deg=latitude_deg, rate_to_increment=rate_to_increment,
                        section=section, window=window,
                        dcm=want is not None and any(c.startswith("c") for c in want),
                        coning_compensation=coning_compensation,
                        coning_window_s=coning_window)
    prepare_outputs([output], [record, alignment, calibration], force)
    from sinscli.pipeline.streamed import whole_record_reason

    if whole_record_reason(spec) is None:
        lines, written, meta = _streamed(record, spec, output, want, every, batch_rows, force,
                                         quiet, earth_rate)
    else:
        lines, written, meta = _whole(record, spec, output, want, every, force, quiet,
                                      earth_rate)
    for line in lines:
        summary(quiet, line, err=True)
    summary(quiet, f"wrote {output} ({written} attitudes, method {meta['method']})", err=True)


def _columns(text):
    """The columns named by --columns (None: the defaults)."""
    if text is None:
        return None
    from sinscli.integrators.record import column_group

    names = []
    for item in (p.strip() for p in text.split(",")):
        try:
            names += [c for c in column_group(item) if c not in names]
        except ValueError as exc:
            raise click.BadParameter(str(exc), param_hint="'--columns'") from None
    return tuple(names) if "t" in names else ("t", *names)


def _streamed(record, spec, output, want, every, batch_rows, force, quiet, earth_rate):
    from sinscli.io.atomic import atomic_path
    from sinscli.pipeline.streamed import run_streamed
    from sinscli.stream.source import BATCH_ROWS, TableStream

    stream = TableStream(record, "imu")
    with progress(range(stream.rows), quiet, "integrate", length=stream.rows) as bar:
        done = [0]

        def tick(rows):
            if hasattr(bar, "update"):
                bar.update(rows - done[0])
            done[0] = rows
        with atomic_path(output, force) as tmp:
            meta, lines, sink, written = _about(
                record, run_streamed, stream, spec, tmp, want, every,
                batch_rows or BATCH_ROWS, str(record), tick)
            meta.update({"command": "integrate", "source": str(record), "earth_rate": earth_rate})
            sink.close(meta)
    return lines, written, meta


def _whole(record, spec, output, want, every, force, quiet, earth_rate):
    from sinscli.errors import SinsError
    from sinscli.io import read_table, write_table
    from sinscli.memory import integration_bytes, require_memory
    from sinscli.pipeline import run_pipeline

    with steps(quiet, "integrate", 3) as advance:
        table = read_table(record, "imu")
        advance("read")
        require_memory(integration_bytes(len(table.data)),
                       f"{record}: {len(table.data):.3g} gyro samples",
                       "integrate a shorter record")
        df, units, meta, lines = _about(record, run_pipeline, table, spec, str(record))
        advance("integrated")
        if want is not None:
            missing = [c for c in want if c not in df.columns]
            if missing:
                raise SinsError(f"--columns {missing[0]}: not available for {record} (it has "
                                f"{', '.join(df.columns)})")
            df = df[list(want)]
        if every > 1:
            df = df.iloc[::every].reset_index(drop=True)
        meta.update({"command": "integrate", "source": str(record), "earth_rate": earth_rate,
                     "columns": list(df.columns), "every": int(every)})
        write_table(output, df, "attitude", units, meta, force=force)
        advance("written")
    return lines, len(df), meta


def _about(record, func, *args):
    """``func(*args)``; a domain error that does not name the record or an option is
    prefixed with the record."""
    from sinscli.errors import ArtefactError, ResourceError, SinsError

    try:
        return func(*args)
    except (ArtefactError, ResourceError):
        raise
    except SinsError as exc:
        text = str(exc)
        if text.startswith((str(record), "-")) or text.split(" ")[0].endswith(":"):
            raise
        raise SinsError(f"{record}: {exc}") from None
