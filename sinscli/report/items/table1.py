"""Thesis Table 1: accuracy of accelerometer calibration (test rotations vs spatial)."""

from sinscli.report import thesis
from sinscli.report.calibration import calibration_table, is_study_of
from sinscli.report.registry import Output, Sources, table, yaml_artefact


@table("table1_calibration_accelerometers", order=70,
       title="Thesis Table 1 — accuracy of accelerometer calibration (test rotations vs spatial)",
       claim=thesis.TABLE1_CLAIM,
       study=yaml_artefact("calibration/**/*.yaml", "calibration_study",
                           accept=is_study_of("accel")))
def table1(src: Sources) -> Output:
    return calibration_table(src, "accel")
