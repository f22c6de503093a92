"""sinscli — strapdown inertial attitude systems: calibration, alignment, attitude, drift.

Calibration, initial alignment, attitude integration and coning-drift studies.

The library (everything outside :mod:`sinscli.cli`) never imports click; the command line
is a thin layer over it. The Python API (:mod:`sinscli.api`, ``docs/api.md``) is reached
from here: ``sinscli.integrate(...)``, ``sinscli.calibrate(...)``, ``sinscli.Record`` …
"""

__version__ = "0.1.0"

#: the module the public API lives in, loaded on first use of one of its names (so that
#: ``import sinscli`` — and ``sinscli --help`` — import no numpy, pandas or pyarrow)
API_MODULE = "sinscli.api"
#: the names ``sinscli.<name>`` gives from :mod:`sinscli.api` (its ``noise`` is
#: ``noise_terms`` here: ``sinscli.noise`` is a subpackage)
API_NAMES = ("Alignment", "Attitude", "Calibration", "CalibrationSession", "Record", "align",
             "calibrate", "import_recording", "integrate", "noise_terms", "simulate_calibration",
             "simulate_motion", "simulate_stand", "sweep_coning")
__all__ = ["__version__", *API_NAMES]


def __getattr__(name: str):
    if name in API_NAMES:
        import importlib

        return getattr(importlib.import_module(API_MODULE), name)
    raise AttributeError(f"module 'sinscli' has no attribute {name!r}")


def __dir__():
    return sorted([*globals(), *API_NAMES])
