"""`sinscli integrate`."""

from __future__ import annotations

import click

from sinscli.cli.options import force_option, input_argument, output_option


@click.command(name="integrate")
@input_argument("record")
@output_option(help="Attitude Parquet.")
@click.option("-m", "--method", default="SAKS3h4", show_default=True,
              help="Integration method (see `sinscli methods`).")
@click.option("--initial", type=click.Choice(["truth", "level"]), default=None,
              help="Initial attitude: the record's truth, or level with zero yaw.")
@click.option("--initial-euler-deg", nargs=3, type=float, default=None,
              metavar="YAW PITCH ROLL", help="Initial Euler–Krylov angles (deg).")
@click.option("--earth-rate/--no-earth-rate", default=False,
              help="Integrate relative to the geographic frame (needs --latitude-deg).")
@click.option("--latitude-deg", type=click.FloatRange(-90, 90), default=None,
              help="Latitude for the Earth-rate term (deg).")
@force_option
def integrate(record, output, method, initial, initial_euler_deg, earth_rate, latitude_deg,
              force):
    """Attitude from a record's gyro outputs by a chosen kinematic equation and method.

    \b
    Example:
      sinscli integrate runs/fig4_imu.parquet -m poisson-rk4 --initial truth \\
          -o runs/fig4_attitude.parquet
    """
    import numpy as np

    from sinscli.attitude import dcm_from_euler
    from sinscli.integrators import get_method
    from sinscli.integrators.record import initial_from_truth, integrate_record
    from sinscli.cli.outputs import prepare_outputs
    from sinscli.io import read_table, write_table

    get_method(method)  # an unknown method fails before any reading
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
    table = read_table(record, "imu")
    conv = table.meta.get("frame", "enu-rfu")
    if initial_euler_deg is not None:
        c0 = dcm_from_euler(np.radians(initial_euler_deg), conv)
    elif initial == "truth":
        c0 = initial_from_truth(table)
    else:
        c0 = np.eye(3)
    frame_rate = None
    if earth_rate:
        from sinscli.earth import earth_rate_reference
        frame_rate = earth_rate_reference(np.radians(latitude_deg), conv)
    df, units, meta = integrate_record(table, method, c0, frame_rate)
    meta.update({"command": "integrate", "source": str(record), "earth_rate": earth_rate,
                 "latitude_deg": latitude_deg})
    write_table(output, df, "attitude", units, meta, force=force)
    click.echo(f"wrote {output} ({len(df)} attitudes, method {meta['method']})", err=True)
