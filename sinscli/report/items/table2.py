"""Thesis Table 2: accuracy of gyro calibration (single-axis vs spatial)."""

from sinscli.report import thesis
from sinscli.report.calibration import calibration_table, is_study_of
from sinscli.report.registry import Output, Sources, table, yaml_artefact


@table("table2_calibration_gyros", order=71,
       title="Thesis Table 2 — accuracy of gyro calibration (single-axis vs spatial)",
       claim=thesis.TABLE2_CLAIM,
       study=yaml_artefact("calibration/**/*.yaml", "calibration_study",
                           accept=is_study_of("gyro")))
def table2(src: Sources) -> Output:
    return calibration_table(src, "gyro")
