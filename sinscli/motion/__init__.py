"""Reference motions with exact truth: attitude, body rate and gyro increments.

Every motion gives, at any times, the exact DCM body -> reference (default convention
``enu-rfu``), the exact body angular rate (rad/s) and the exact gyro angle increments
(rad) over any intervals.
"""

from sinscli.motion.base import Motion, gyro_samples
from sinscli.motion.models import ClassicalCone, ConstantRotation, FixedBase, ThesisConing
from sinscli.motion.multi import MultiConing

__all__ = ["Motion", "gyro_samples", "ThesisConing", "ClassicalCone", "ConstantRotation",
           "FixedBase", "MultiConing"]
