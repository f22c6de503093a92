"""`sinscli integrate`."""

from __future__ import annotations

import click

from sinscli.cli.options import force_option, input_argument, output_option, quiet_option


@click.command(name="integrate")
@input_argument("record")
@output_option(help="Attitude Parquet.")
@click.option("-m", "--method", default="SAKS3h4", show_default=True,
              help="Integration method (see `sinscli methods`).")
@click.option("--initial", type=click.Choice(["truth", "level"]), default=None,
              help="Initial attitude: the record's truth, or level with zero yaw "
                   "[default: level].")
@click.option("--initial-euler-deg", nargs=3, type=float, default=None,
              metavar="YAW PITCH ROLL", help="Initial Euler–Krylov angles (deg).")
@click.option("--earth-rate/--no-earth-rate", default=False,
              help="Integrate relative to the geographic frame (needs --latitude-deg).")
@click.option("--latitude-deg", type=click.FloatRange(-90, 90), default=None,
              help="Latitude for the Earth-rate term (deg).")
@force_option
@quiet_option
def integrate(record, output, method, initial, initial_euler_deg, earth_rate, latitude_deg,
              force, quiet):
    """Attitude from a record's gyro outputs by a chosen kinematic equation and method.

    The initial attitude used (and where it came from) is said on stderr and recorded in
    the attitude's metadata under 'initial_attitude'.

    \b
    Example:
      sinscli integrate runs/fig4_imu.parquet -m poisson-rk4 --initial truth \\
          -o runs/fig4_attitude.parquet
    """
    import numpy as np

    from sinscli.attitude import dcm_from_euler, euler_from_dcm, quat_from_dcm
    from sinscli.cli.options import steps, summary
    from sinscli.cli.outputs import prepare_outputs
    from sinscli.integrators import get_method
    from sinscli.integrators.record import initial_from_truth, integrate_record
    from sinscli.io import read_table, write_table
    from sinscli.memory import integration_bytes, require_memory

    from sinscli.errors import SinsError

    try:
        get_method(method)  # an unknown method fails before any reading
    except SinsError as exc:
        raise SinsError(f"-m/--method: {exc}") from None
    if initial is not None and initial_euler_deg is not None:
        raise click.UsageError("give --initial or --initial-euler-deg, not both")
    if initial_euler_deg is not None and not np.all(np.isfinite(initial_euler_deg)):
        raise click.BadParameter("angles must be finite", param_hint="'--initial-euler-deg'")
    if earth_rate and latitude_deg is None:
        raise click.BadParameter("--earth-rate needs --latitude-deg", param_hint="'--latitude-deg'")
    if latitude_deg is not None and not earth_rate:
        raise click.BadParameter("used only with --earth-rate", param_hint="'--latitude-deg'")
    if latitude_deg is not None and not np.isfinite(latitude_deg):
        raise click.BadParameter("must be finite", param_hint="'--latitude-deg'")
    prepare_outputs([output], [record], force)
    with steps(quiet, "integrate", 3) as advance:
        table = read_table(record, "imu")
        advance("read")
        require_memory(integration_bytes(len(table.data)),
                       f"{record}: {len(table.data):.3g} gyro samples",
                       "integrate a shorter record")
        conv = table.meta.get("frame", "enu-rfu")
        if initial_euler_deg is not None:
            c0 = dcm_from_euler(np.radians(initial_euler_deg), conv)
            source = "--initial-euler-deg"
        elif initial == "truth":
            c0 = _about(record, initial_from_truth, table)
            source = "truth (metadata 'truth_initial_q' of the record)"
        else:
            c0 = np.eye(3)
            source = "level, zero yaw (--initial level)" if initial == "level" else \
                "level, zero yaw (the default; --initial truth or --initial-euler-deg to change)"
        euler_deg = [float(v) + 0.0 for v in np.degrees(euler_from_dcm(c0, conv))]
        frame_rate = None
        if earth_rate:
            from sinscli.earth import earth_rate_reference
            frame_rate = earth_rate_reference(np.radians(latitude_deg), conv)
        df, units, meta = _about(record, integrate_record, table, method, c0, frame_rate)
        advance("integrated")
        meta.update({"command": "integrate", "source": str(record), "earth_rate": earth_rate,
                     "latitude_deg": latitude_deg,
                     "initial_attitude": {"source": source, "frame": conv,
                                          "euler_deg": euler_deg,
                                          "q": [float(v) for v in quat_from_dcm(c0)]}})
        write_table(output, df, "attitude", units, meta, force=force)
        advance("written")
    summary(quiet, f"initial attitude: {source}: yaw {euler_deg[0]:.6g}, pitch "
                   f"{euler_deg[1]:.6g}, roll {euler_deg[2]:.6g} deg ({conv})", err=True)
    summary(quiet, f"wrote {output} ({len(df)} attitudes, method {meta['method']})", err=True)


def _about(record, func, *args):
    """``func(*args)``; a domain error that does not name the record is prefixed with it."""
    from sinscli.errors import ArtefactError, ResourceError, SinsError

    try:
        return func(*args)
    except (ArtefactError, ResourceError):
        raise
    except SinsError as exc:
        if str(exc).startswith(str(record)):
            raise
        raise SinsError(f"{record}: {exc}") from None
