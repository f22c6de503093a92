"""Typed artefacts: the objects the Python API (:mod:`sinscli.api`) takes and returns, each
with ``load`` / ``save`` over the Parquet and YAML files the command line reads and writes.

- :class:`Record` — an IMU table (schema ``imu``) and its metadata;
- :class:`Calibration` — the ``calibration`` YAML (per triad a bias and a 3 × 3 matrix),
  with :meth:`Calibration.apply` to a record;
- :class:`~sinscli.alignment.artefact.Alignment` — the ``alignment`` YAML (an initial
  attitude on a static window);
- :class:`Attitude` — the ``attitude`` table an integration writes.
"""

from sinscli.alignment.artefact import Alignment
from sinscli.artefacts.attitude import Attitude
from sinscli.artefacts.calibration import Calibration, TriadCalibration
from sinscli.artefacts.record import Record

__all__ = ["Alignment", "Attitude", "Calibration", "Record", "TriadCalibration"]
