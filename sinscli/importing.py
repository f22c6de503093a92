"""Recordings -> the IMU Parquet schema: the names other modules use, kept here.

The importer lives in :mod:`sinscli.recordings` (mapping keys, CSV dialects, ``.npz``,
time base, reference attitude, saturation); this module re-exports what callers of the
former CSV-only importer import.
"""

from __future__ import annotations

from sinscli.recordings.importer import Imported, import_csv, import_recording
from sinscli.recordings.mapping import (CSV_ACCEL_UNITS, CSV_GYRO_UNITS, TIME_UNITS, Mapping,
                                        load_mapping)
from sinscli.recordings.sections import read_sections_json

__all__ = ["CSV_ACCEL_UNITS", "CSV_GYRO_UNITS", "TIME_UNITS", "Imported", "Mapping",
           "import_csv", "import_recording", "load_mapping", "read_sections_json"]
