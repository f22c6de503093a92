"""Thesis Fig. 4, second reading: RK4 with the gyro rate held through each step."""

from sinscli.report import thesis
from sinscli.report.registry import Output, Sources, figure, parquet
from sinscli.report.yaw_error import yaw_error_figure


@figure("fig4b_yaw_error_rate_held", order=11,
        title="Thesis Fig. 4, second reading — RK4 with the rate held through each 0.1 s step",
        claim=thesis.FIG4B_CLAIM,
        attitude=parquet("fig4/attitude_hold.parquet", "attitude",
                         method="poisson-rk4-hold"))
def fig4b_yaw_error_rate_held(src: Sources) -> Output:
    return yaw_error_figure(src, "Thesis Fig. 4")
