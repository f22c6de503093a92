"""`sinscli integrate`."""

from __future__ import annotations

from pathlib import Path

import click

from sinscli.cli.options import open_time_span
from sinscli.cli.options import complete_method
from sinscli.cli.options import PARQUET
from sinscli.cli.options import (force_option, input_argument, output_option, progress,
                                 quiet_option, time_span)

_FILE = click.Path(dir_okay=False, path_type=Path)


@click.command(name="integrate")
@input_argument("record")
@output_option(help="Attitude Parquet.", suffixes=PARQUET, what="an attitude Parquet")
@click.option("-m", "--method", default="SAKS3h4", show_default=True,
              shell_complete=complete_method,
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
@click.option("--continue-from", type=_FILE, default=None, metavar="ATT.parquet",
              help="Initial attitude: the last of the previous segment's attitude (a split "
                   "import's NAME.segK.parquet integrated), carried unchanged across the "
                   "gap; checked to be segment K-1 of the same recording, integrated to "
                   "its end.")
@click.option("--alignment-bias", is_flag=True,
              help="Remove the alignment's gyro_bias_rad_s from the gyros.")
@click.option("--bias-window", callback=time_span, metavar="T0:T1", default=None,
              help="Remove the mean gyro rate of this static window (s) as a bias; a window "
                   "that moves is refused by the static detector `align` uses (against the "
                   "noise measured on the whole record, one more pass).")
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
@click.option("--window", callback=open_time_span, metavar="T0:T1", default=None,
              help="Integrate only the samples stamped in this window (s; T0: runs to the "
                   "end; an increment covers the interval before its stamp).")
@click.option("--columns", default=None, metavar="LIST",
              help="Columns to write, comma-separated: groups time, quaternion, euler, dcm "
                   "(raw c00..c22), errors, ref_errors, or single column names [default: "
                   "time,quaternion,euler, and errors / ref_errors where the record has "
                   "truth / a reference]. The time is always written.")
@click.option("--every", type=click.IntRange(min=1), default=1, show_default=True,
              metavar="K", help="Write every K-th update (update 0, the initial attitude, "
                                "and each K-th after it).")
@click.option("--batch-rows", type=click.IntRange(min=1024), default=None, metavar="N",
              help="Rows read per batch (memory is bounded by it) [default: 131072].")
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
              initial_dcm, alignment, continue_from, alignment_bias, bias_window, calibration,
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
    the results bit for bit those of one pass). --estimate-mounting, --initial reference,
    --coning-compensation and --bias-window with --earth-rate each add a pass over the
    record before the one that writes (a window's attitude, the reference's first fix, the
    mounting fit, the coning estimates and the cone axis).

    \b
    Example:
      sinscli integrate runs/fig4_imu.parquet -m poisson-rk4 --initial truth \\
          -o runs/fig4_attitude.parquet
      sinscli integrate runs/ch5_fixed_base.parquet --alignment runs/ch5_alignment.yaml \\
          --earth-rate -o runs/ch5_fixed_base_attitude.parquet
      sinscli integrate runs/ch5_rotation_z_rate.parquet --rate-to-increment cubic \\
          --initial truth --bias-window 0:50 -o runs/ch5_rotation_z_rate_attitude.parquet
    """
    from sinscli.cli.main import flag_of
    from sinscli.cli.options import summary
    from sinscli.cli.outputs import prepare_outputs
    from sinscli.errors import UsageError
    from sinscli.io.atomic import atomic_path
    from sinscli.pipeline.run import PipelineSpec, integrate_file

    want = _columns(columns)
    ctx = click.get_current_context()
    if coning_compensation is None and ctx.get_parameter_source("coning_window") \
            is not click.core.ParameterSource.DEFAULT:
        raise click.UsageError("--coning-window applies with --coning-compensation only (it "
                               "is the window of the coning estimate)")
    spec = PipelineSpec(method=method, initial=initial, initial_euler_deg=initial_euler_deg,
                        initial_quaternion=initial_quaternion, initial_dcm=initial_dcm,
                        alignment=alignment, continue_from=continue_from,
                        alignment_bias=alignment_bias,
                        calibration=calibration, bias_window=bias_window,
                        mounting_euler_deg=mounting_euler_deg,
                        estimate_mounting=estimate_mounting, earth_rate=earth_rate,
                        latitude_deg=latitude_deg, rate_to_increment=rate_to_increment,
                        section=section, window=window, coning_compensation=coning_compensation,
                        coning_window_s=coning_window, columns=want, every=every,
                        batch_rows=batch_rows)
    try:
        spec.validate()           # every rule between options, before any reading
    except UsageError as exc:
        raise click.UsageError(exc.render(flag_of)) from None
    prepare_outputs([output], [record, alignment, calibration, continue_from], force)
    with progress(None, quiet, "integrate", length=1) as bar:
        done = [0]

        def tick(rows, of):
            if hasattr(bar, "update"):
                bar.length = of
                bar.update(rows - done[0])
            done[0] = rows
        with atomic_path(output, force) as tmp:
            meta, lines, written = integrate_file(
                record, spec, tmp, tick, {"command": "integrate", "source": str(record),
                                          "earth_rate": earth_rate})
    for line in lines:
        if line.startswith("warning:"):            # a warning is shown even with --quiet
            click.echo(line, err=True)
        else:
            summary(quiet, line, err=True)
    summary(quiet, f"wrote {output} ({written} attitudes, method {meta['method']})", err=True)


def _columns(text):
    """The columns named by --columns (None: the defaults)."""
    if text is None:
        return None
    from sinscli.errors import UsageError
    from sinscli.integrators.attitude_table import columns_named

    try:
        return columns_named(p.strip() for p in text.split(","))
    except UsageError as exc:
        raise click.BadParameter(exc.message, param_hint="'--columns'") from None
