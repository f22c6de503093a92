"""Initial alignment on a fixed base: leveling, gyrocompassing and its expected accuracy.

Initial alignment on a fixed base (thesis stage 2): leveling from the accelerometers,
gyrocompassing from the gyros sensing the Earth's rate, a static-window detector, the
expected accuracy from the sensor errors, and the ``alignment`` artefact.

    from sinscli.alignment import align, read_alignment
    a = align(gyro_rad_s, accel_m_s2, t, dt, latitude_rad, window=(0.0, 60.0))
    a.dcm, a.quaternion, a.euler, a.heading, a.expected_accuracy, a.gyro_bias
    a = read_alignment("alignment.yaml")         # what `sinscli align` wrote
"""

from sinscli.alignment.align import align, align_table
from sinscli.alignment.artefact import Alignment, Window, read_alignment, write_alignment
from sinscli.alignment.config import AlignmentConfig, DetectorConfig, GyrocompassConfig
from sinscli.alignment.detector import AlignmentError, detect_static

__all__ = ["align", "align_table", "Alignment", "Window", "read_alignment", "write_alignment",
           "AlignmentConfig", "DetectorConfig", "GyrocompassConfig", "AlignmentError",
           "detect_static"]
