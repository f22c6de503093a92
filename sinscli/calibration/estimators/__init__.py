"""The calibration estimators, one registry: name -> (function, triads, description).

Every module of this package registers its estimators with
:func:`~sinscli.calibration.estimators.registry.estimator` and is imported here, so a new
method is one new module plus its name in :data:`sinscli.calibration.names.METHOD_NAMES`
(which the command line reads without importing numpy); the registry holds exactly those,
in that order.
"""

from __future__ import annotations

import importlib
import pkgutil

from sinscli.calibration.estimators.base import (
    CalibrationError,
    Design,
    Estimate,
    Observations,
    TriadEstimate,
)
from sinscli.calibration.estimators.registry import METHODS, Method
from sinscli.calibration.names import METHOD_NAMES

for _info in sorted(pkgutil.iter_modules(__path__), key=lambda i: i.name):
    if _info.name not in ("base", "registry"):
        importlib.import_module(f"{__name__}.{_info.name}")
if set(METHODS) != set(METHOD_NAMES):
    raise ValueError(f"calibration estimators {sorted(METHODS)} do not match "
                     f"names.METHOD_NAMES {sorted(METHOD_NAMES)}")
# the command line lists them in the order of METHOD_NAMES
for _name in METHOD_NAMES:
    METHODS[_name] = METHODS.pop(_name)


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
