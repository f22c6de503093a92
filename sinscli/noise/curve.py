"""The Allan deviation table (schema ``allan_curve``) written by ``sinscli noise``.

One row per averaging time; per analysed axis (``gyro_x`` … ``accel_z``) the columns
``adev_<axis>`` (the overlapping Allan deviation), ``adev_lo_<axis>`` / ``adev_hi_<axis>``
(its chi-squared interval at the run's ``confidence``, from the EDF of the noise type the
fit says dominates there), ``edf_<axis>`` and ``model_<axis>`` (the fitted model's
deviation, NaN at points left out of the fit). Gyro columns in rad/s, accelerometer
columns in m/s² (SI; the report and the YAML convert). Metadata: ``sample_interval_s``,
the stretches analysed (``stretches_s``), ``confidence``, ``per_octave``, ``resolution``,
``source``.
"""

from __future__ import annotations

from sinscli.io.schemas import ACCEL, GYRO, Column, Schema, register_schema
from sinscli.io.yaml_io import YAML_KINDS

AXES = GYRO + ACCEL
#: column stem -> unit kind ("rate" follows the sensor)
STEMS = ("adev", "adev_lo", "adev_hi", "model", "edf")


def column(stem: str, axis: str) -> str:
    return f"{stem}_{axis}"


def _axis_columns():
    for axis in AXES:
        rate = "rad/s" if axis in GYRO else "m/s^2"
        for stem in STEMS:
            yield Column(column(stem, axis), ("-",) if stem == "edf" else (rate,),
                         required=False)


ALLAN_CURVE = register_schema(Schema(
    name="allan_curve",
    version=1,
    columns=(Column("tau", ("s",)), Column("m", ("-",), kind="int"),
             Column("terms", ("-",), kind="int"), *_axis_columns()),
    nan_ok=tuple(column(s, a) for a in AXES for s in ("adev", "adev_lo", "adev_hi", "model")),
))


#: the terms YAML (``sinscli noise -o``, see :mod:`sinscli.noise.report_body`), declared
#: with the other YAML kinds in :mod:`sinscli.io.yaml_io`
NOISE_TERMS = YAML_KINDS["noise_terms"]


def axes_in(table) -> list[str]:
    """The axes a curve table holds, in schema order."""
    return [a for a in AXES if column("adev", a) in table.data.columns]
