"""The registry of calibration estimators: each estimator module decorates its function
with :func:`estimator`; :mod:`sinscli.calibration.estimators` imports every module of the
package and checks that the registry holds exactly
:data:`sinscli.calibration.names.METHOD_NAMES`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

from sinscli.calibration.names import THESIS_LABELS


@dataclass(frozen=True)
class Method:
    name: str
    estimate: Callable
    triads: tuple[str, ...]
    description: str

    @property
    def thesis_label(self) -> str | None:
        """The thesis's name of the method (Tables 1–2), None where it has none."""
        return THESIS_LABELS.get(self.name)


#: name -> Method, in the order of METHOD_NAMES once the package has loaded
METHODS: dict[str, Method] = {}


def estimator(name: str, *, triads: tuple[str, ...], description: str):
    """Register the decorated ``f(Observations, Design) -> Estimate`` as method ``name``
    (a name of :data:`~sinscli.calibration.names.METHOD_NAMES`); a name taken twice is
    refused."""
    def decorate(func):
        if name in METHODS:
            raise ValueError(f"calibration method {name!r} is registered twice")
        METHODS[name] = Method(name, func, tuple(triads), description)
        return func
    return decorate
