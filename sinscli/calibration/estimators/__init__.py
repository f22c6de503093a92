"""The calibration estimators, one registry: name -> (function, triads, description).

The names are :data:`sinscli.calibration.names.METHOD_NAMES` (which the command line reads
without importing numpy); the registry holds exactly those, in that order.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

from sinscli.calibration.estimators.base import (
    CalibrationError,
    Design,
    Estimate,
    Observations,
    TriadEstimate,
)
from sinscli.calibration.estimators.closed_form import six_position, test_rotations
from sinscli.calibration.estimators.ferraris import ferraris
from sinscli.calibration.estimators.least_squares import single_axis, spatial
from sinscli.calibration.names import METHOD_NAMES, THESIS_LABELS


@dataclass(frozen=True)
class Method:
    name: str
    estimate: Callable[[Observations, Design], Estimate]
    triads: tuple[str, ...]
    description: str

    @property
    def thesis_label(self) -> str | None:
        """The thesis's name of the method (Tables 1–2), None where it has none."""
        return THESIS_LABELS.get(self.name)


# ordered by METHOD_NAMES; a name missing there fails here, at import (ValueError)
METHODS: dict[str, Method] = {m.name: m for m in sorted((
    Method("test_rotations", test_rotations, ("accel",),
           "8 static positions (two 4-position tumbles), closed form"),
    Method("six_position", six_position, ("accel", "gyro"),
           "6 static positions (each axis up and down), closed form; gyro bias only"),
    Method("single_axis", single_axis, ("gyro",),
           "each IMU axis on a rate table at several rates, least squares (3)"),
    Method("spatial", spatial, ("accel", "gyro"),
           "n stand states rotating about three axes at once, least squares (4), (5)"),
    Method("ferraris", ferraris, ("accel", "gyro"),
           "6 static holds + one rotation by a known angle about each axis"),
), key=lambda m: METHOD_NAMES.index(m.name))}


def get_method(name: str, where: str = "") -> Method:
    try:
        return METHODS[name]
    except KeyError:
        prefix = f"{where}: " if where else ""
        raise CalibrationError(f"{prefix}unknown calibration method {name!r}; known: "
                               f"{', '.join(METHODS)}") from None


def estimate(obs: Observations, design: Design) -> Estimate:
    """Run the estimator named by ``design.method``."""
    return get_method(design.method, design.where).estimate(obs, design)


__all__ = ["CalibrationError", "Design", "Estimate", "Observations", "TriadEstimate", "METHODS",
           "Method", "get_method", "estimate"]
