"""Attitude kinematics: conventions, rotation conversions and Euler-Krylov angles.

Conventions (DCM body -> reference, scalar-first Hamilton quaternions, frames and
Euler sequences) are documented in :mod:`sinscli.attitude.conventions`.
"""

from .conventions import CONVENTIONS, Convention, get_convention
from .euler import dcm_from_euler, euler_from_dcm, yaw_from_elements
from .rotations import (
    dcm_from_quat,
    dcm_from_rotvec,
    elementary_dcm,
    orthonormality_error,
    orthonormalize,
    quat_canonical,
    quat_conjugate,
    quat_from_dcm,
    quat_from_rotvec,
    quat_multiply,
    quat_normalize,
    rotvec_from_dcm,
    rotvec_from_quat,
    skew,
    unskew,
)

__all__ = [
    "CONVENTIONS",
    "Convention",
    "get_convention",
    "dcm_from_euler",
    "euler_from_dcm",
    "yaw_from_elements",
    "dcm_from_quat",
    "dcm_from_rotvec",
    "elementary_dcm",
    "orthonormality_error",
    "orthonormalize",
    "quat_canonical",
    "quat_conjugate",
    "quat_from_dcm",
    "quat_from_rotvec",
    "quat_multiply",
    "quat_normalize",
    "rotvec_from_dcm",
    "rotvec_from_quat",
    "skew",
    "unskew",
]
