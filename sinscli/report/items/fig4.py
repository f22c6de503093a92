"""Thesis Fig. 4: yaw error of RK4 on the Poisson equation under coning (mid-step rate)."""

from sinscli.report import thesis
from sinscli.report.registry import Output, Sources, figure, parquet
from sinscli.report.yaw_error import yaw_error_figure


@figure("fig4_yaw_error", order=10,
        title="Thesis Fig. 4 — yaw error of RK4 on the Poisson equation under coning",
        claim=thesis.FIG4_CLAIM,
        attitude=parquet("fig4/attitude.parquet", "attitude", method="poisson-rk4"),
        sweep=parquet("fig5/sweep.parquet", "coning_sweep", required=False))
def fig4_yaw_error(src: Sources) -> Output:
    return yaw_error_figure(src, "Thesis Fig. 4")
