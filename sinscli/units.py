"""Units of the recordings and sensor specs: standard gravity and each unit's factor to SI.

These tables sit below everything that reads them: the recording importer
(:mod:`sinscli.recordings`) converts a mapping's ``gyro_unit`` / ``accel_unit`` /
``time_unit`` with them, and the calibration's sanity checks (:mod:`sinscli.calibration.sanity`)
read them back to name a likely unit mix-up. The SI unit of each kind of column is in
:mod:`sinscli.io.schemas` (``GYRO_KIND_UNITS``, ``ACCEL_KIND_UNITS``).
"""

from __future__ import annotations

import math

STANDARD_GRAVITY_M_S2 = 9.80665
"""Standard gravity g_n, m/s^2 (CGPM 1901; exact by definition): the conventional "g" of
sensor units such as g, mg and ug, never the local (normal) gravity of a site."""

#: a recording's gyro unit (mapping ``gyro_unit``) -> (gyro kind, factor to the kind's SI
#: unit); the SI unit of each kind is :data:`sinscli.io.schemas.GYRO_KIND_UNITS`
CSV_GYRO_UNITS = {"rad/s": ("rate", 1.0), "deg/s": ("rate", math.pi / 180.0),
                  "rad": ("increment", 1.0), "deg": ("increment", math.pi / 180.0),
                  "raw": ("raw", 1.0)}
#: a recording's accelerometer unit (mapping ``accel_unit``) -> (accelerometer kind, factor
#: to the kind's SI unit, :data:`sinscli.io.schemas.ACCEL_KIND_UNITS`)
CSV_ACCEL_UNITS = {"m/s^2": ("specific_force", 1.0),
                   "g": ("specific_force", STANDARD_GRAVITY_M_S2),
                   "mg": ("specific_force", 1e-3 * STANDARD_GRAVITY_M_S2),
                   "m/s": ("increment", 1.0), "raw": ("raw", 1.0)}
#: a time column's unit (mapping ``time_unit``) -> factor to s
TIME_UNITS = {"s": 1.0, "ms": 1e-3, "us": 1e-6, "ns": 1e-9}
#: a reference's Euler-angle unit (mapping ``reference.angle_unit``) -> factor to rad
ANGLE_UNITS = {"rad": 1.0, "deg": math.pi / 180.0}
