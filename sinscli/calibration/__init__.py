"""IMU calibration: the stand, schedules, estimators, sessions and the accuracy study.

IMU calibration (thesis chapter 2): stand model, schedules, estimators, sessions and the
Monte Carlo accuracy study.

Kept light on purpose (the CLI imports :mod:`sinscli.calibration.names` for ``--help``);
the table schemas are registered by :mod:`sinscli.calibration.tables`, which the session and
study modules import.
"""
