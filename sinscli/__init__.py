"""sinscli — strapdown inertial attitude systems: calibration, alignment, attitude, drift.

Calibration, initial alignment, attitude integration and coning-drift studies.

The library (everything outside :mod:`sinscli.cli`) never imports click; the command line
is a thin layer over it.
"""

__version__ = "0.1.0"
