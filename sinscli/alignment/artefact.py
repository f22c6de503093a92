"""The alignment artefact: YAML kind ``alignment``, version 1, and its dataclass.

Keys (SI unless the key says ``_deg``)::

    dcm: 3 x 3 rows, body -> reference (v_ref = C v_body), frame convention ``frame``
    quaternion: [q0, q1, q2, q3], scalar first, the same rotation
    euler_deg: {yaw, pitch, roll}     Euler–Krylov angles of ``frame``
    heading_deg: compass heading (clockwise from north), null when unknown
    frame: e.g. enu-rfu
    latitude_deg, height_m
    window: {t_start_s, t_end_s, samples, duration_s, found: given | detected}
    gyro_bias_rad_s: [3]   mean gyro rate minus the Earth rate projected with the attitude
    gyro_bias_note: how the Earth rate was removed (and what is left in)
    gyro_mean_rad_s: [3], accel_mean_m_s2: [3]
    heading: gyrocompass | given | unknown;  heading_reason: why (one line)
    expected_accuracy_deg: {roll, pitch, heading}   1σ; heading null unless gyrocompassed
    expected_accuracy_terms_deg: {accel_bias | accel_noise | gyro_bias | gyro_noise: {…}}
    sensor_errors: config | record | measured (noise measured on the window only)
    detector: {thresholds (SI keys), figures (measured), found}
    gyrocompass: {checks: {latitude | snr | bias_seen | expected_heading: {value, limit, ok}}}
    source: the record
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from sinscli.errors import ArtefactError

KIND = "alignment"
VERSION = 1
HEADINGS = ("gyrocompass", "given", "unknown")
_ANGLES = ("yaw", "pitch", "roll")
#: ``Alignment.calibration`` of an artefact that does not say (older than the key)
_UNRECORDED = {"file": None, "digest": None, "recorded": False}


@dataclass(frozen=True)
class Window:
    """The samples an alignment used (time stamps of the first and last, s)."""

    t_start_s: float
    t_end_s: float
    samples: int
    duration_s: float
    found: str = "given"             # "given" or "detected"


@dataclass(frozen=True)
class Alignment:
    """An initial attitude found on a static window (angles in rad, SI throughout).

    ``dcm`` (3, 3) body -> reference; ``quaternion`` (4,) scalar first; ``euler`` (3,)
    ``[yaw, pitch, roll]`` of ``frame``; ``expected_accuracy`` ``{roll, pitch, heading}``
    1σ in rad, heading None unless gyrocompassed.
    """

    dcm: np.ndarray
    quaternion: np.ndarray
    euler: np.ndarray
    frame: str
    latitude: float
    height_m: float
    window: Window
    gyro_bias: np.ndarray
    gyro_mean: np.ndarray
    accel_mean: np.ndarray
    heading: str
    heading_reason: str
    expected_accuracy: dict
    expected_accuracy_terms: dict = field(default_factory=dict)
    sensor_errors: str = "measured"
    gyro_bias_note: str = ""
    detector: dict = field(default_factory=dict)
    gyrocompass: dict = field(default_factory=dict)
    source: str | None = None
    #: the error sources the expected accuracy counts: {noise | accel | gyro | accel_bias |
    #: gyro_bias: what}
    accuracy_counts: dict = field(default_factory=dict)
    #: the calibration the aligned outputs were corrected by, ``{file, digest}``
    #: (:func:`sinscli.pipeline.calibration.calibration_digest`), or None for outputs as
    #: recorded; `integrate` refuses to apply another (or none) to the same attitude
    calibration: dict | None = None
    #: the file it was loaded from or saved to (not part of the artefact)
    path: Path | None = field(default=None, compare=False, repr=False)

    @classmethod
    def load(cls, path: Path | str) -> "Alignment":
        """Read and check an alignment YAML (:func:`read_alignment`)."""
        return read_alignment(path)

    def save(self, path: Path | str, force: bool = False, meta: dict | None = None) -> Path:
        """Write the alignment YAML (atomic; refused if it exists unless ``force``)."""
        out = write_alignment(path, self, force=force, meta=meta)
        object.__setattr__(self, "path", Path(out))
        return Path(out)

    @property
    def euler_deg(self) -> np.ndarray:
        """(3,) ``[yaw, pitch, roll]``, degrees."""
        return np.degrees(self.euler)

    @property
    def heading_known(self) -> bool:
        return self.heading != "unknown"

    @property
    def heading_angle(self) -> float | None:
        """Compass heading (rad, [0, 2π)) or None when unknown."""
        from sinscli.alignment.leveling import heading_from_yaw

        return heading_from_yaw(float(self.euler[0]), self.frame) if self.heading_known else None

    def to_dict(self) -> dict:
        """The artefact's body (without kind/version)."""
        deg = np.degrees
        h = self.heading_angle
        acc = {k: (None if v is None else float(deg(v))) for k, v in self.expected_accuracy.items()}
        terms = {t: {k: (None if v is None else float(deg(v))) for k, v in d.items()}
                 for t, d in self.expected_accuracy_terms.items()}
        return {
            "dcm": np.asarray(self.dcm, float).tolist(),
            "quaternion": np.asarray(self.quaternion, float).tolist(),
            "euler_deg": dict(zip(_ANGLES, map(float, deg(self.euler)))),
            "heading_deg": None if h is None else float(deg(h)),
            "frame": self.frame,
            "latitude_deg": float(deg(self.latitude)),
            "height_m": float(self.height_m),
            "window": {"t_start_s": self.window.t_start_s, "t_end_s": self.window.t_end_s,
                       "samples": int(self.window.samples),
                       "duration_s": self.window.duration_s, "found": self.window.found},
            "gyro_bias_rad_s": np.asarray(self.gyro_bias, float).tolist(),
            "gyro_bias_note": self.gyro_bias_note,
            "gyro_mean_rad_s": np.asarray(self.gyro_mean, float).tolist(),
            "accel_mean_m_s2": np.asarray(self.accel_mean, float).tolist(),
            "heading": self.heading,
            "heading_reason": self.heading_reason,
            "expected_accuracy_deg": acc,
            "expected_accuracy_terms_deg": terms,
            "sensor_errors": self.sensor_errors,
            "expected_accuracy_counts": self.accuracy_counts,
            "detector": self.detector,
            "gyrocompass": self.gyrocompass,
            "source": self.source,
            "calibration": self.calibration,
        }


def _vector(doc: dict, key: str, shape: tuple) -> np.ndarray:
    try:
        v = np.asarray(doc[key], dtype=float)
    except (TypeError, ValueError):
        raise ArtefactError(f"key {key!r} does not hold numbers") from None
    want = "a finite number" if shape == () else \
        f"{'x'.join(map(str, shape))} finite numbers"
    if v.shape != shape:
        raise ArtefactError(f"key {key!r} must be {want} (got shape {v.shape})")
    if not np.all(np.isfinite(v)):
        raise ArtefactError(f"key {key!r} must be {want} (it has NaN or infinite values)")
    return v


def from_dict(doc: dict) -> Alignment:
    """An :class:`Alignment` from an artefact's document, checked: the DCM orthonormal,
    the quaternion the same rotation, the Euler angles the same attitude, known frame and
    heading status (each failure one line naming the key; :func:`read_alignment` adds the
    file)."""
    from sinscli.attitude import (CONVENTIONS, dcm_from_euler, dcm_from_quat,
                                  orthonormality_error)

    c = _vector(doc, "dcm", (3, 3))
    q = _vector(doc, "quaternion", (4,))
    err = float(orthonormality_error(c))
    if err > 1e-9:
        raise ArtefactError(f"key 'dcm' is not orthonormal (|C^T C - I| = {err:.3g})")
    if abs(np.linalg.norm(q) - 1.0) > 1e-9:
        raise ArtefactError(f"key 'quaternion' is not a unit quaternion "
                            f"(|q| = {np.linalg.norm(q):.12g})")
    if np.abs(dcm_from_quat(q) - c).max() > 1e-9:
        raise ArtefactError(f"keys 'dcm' and 'quaternion' disagree "
                            f"(by {np.abs(dcm_from_quat(q) - c).max():.3g})")
    frame = doc.get("frame")
    if frame not in CONVENTIONS:
        raise ArtefactError(f"key 'frame' is {frame!r}; known: {', '.join(CONVENTIONS)}")
    e = doc.get("euler_deg")
    if not isinstance(e, dict) or any(k not in e for k in _ANGLES):
        raise ArtefactError("key 'euler_deg' must hold yaw, pitch and roll")
    euler = np.radians([float(_vector(e, k, ())) for k in _ANGLES])
    if np.abs(dcm_from_euler(euler, frame) - c).max() > 1e-8:
        raise ArtefactError("keys 'euler_deg' and 'dcm' disagree")
    heading = doc.get("heading")
    if heading not in HEADINGS:
        raise ArtefactError(f"key 'heading' is {heading!r}; expected one of "
                            f"{', '.join(HEADINGS)}")
    w = doc.get("window")
    if not isinstance(w, dict) or any(k not in w for k in ("t_start_s", "t_end_s", "samples")):
        raise ArtefactError("key 'window' must hold t_start_s, t_end_s, samples")
    acc = doc.get("expected_accuracy_deg") or {}
    latitude = float(_vector(doc, "latitude_deg", ()))
    if not -90.0 <= latitude <= 90.0:
        raise ArtefactError(f"key 'latitude_deg' is {latitude:g}: not a latitude (-90 to 90)")
    return Alignment(
        dcm=c, quaternion=q, euler=euler, frame=frame,
        latitude=float(np.radians(latitude)),
        height_m=float(doc.get("height_m") or 0.0),
        window=Window(float(w["t_start_s"]), float(w["t_end_s"]), int(w["samples"]),
                      float(w.get("duration_s", w["t_end_s"] - w["t_start_s"])),
                      str(w.get("found", "given"))),
        gyro_bias=_vector(doc, "gyro_bias_rad_s", (3,)),
        gyro_mean=_vector(doc, "gyro_mean_rad_s", (3,)) if "gyro_mean_rad_s" in doc
        else np.full(3, np.nan),
        accel_mean=_vector(doc, "accel_mean_m_s2", (3,)),
        heading=heading, heading_reason=str(doc.get("heading_reason", "")),
        expected_accuracy={k: (None if v is None else float(np.radians(v)))
                           for k, v in acc.items()},
        expected_accuracy_terms={t: {k: (None if v is None else float(np.radians(v)))
                                     for k, v in d.items()}
                                 for t, d in (doc.get("expected_accuracy_terms_deg") or {}).items()},
        sensor_errors=str(doc.get("sensor_errors", "measured")),
        gyro_bias_note=str(doc.get("gyro_bias_note", "")),
        detector=doc.get("detector") or {}, gyrocompass=doc.get("gyrocompass") or {},
        source=doc.get("source"),
        accuracy_counts=doc.get("expected_accuracy_counts") or {},
        # absent from alignments written before it was recorded: "unknown", not "none"
        calibration=doc.get("calibration", _UNRECORDED))


def read_alignment(path: Path | str) -> Alignment:
    """Read and check an alignment artefact (``sinscli align``'s output).

    Raises
    ------
    ArtefactError
        Missing or unreadable file, another kind, a newer version, a missing key, or
        values that do not agree (see :func:`from_dict`); the message names the file.
    """
    import dataclasses

    from sinscli.io import read_yaml_artefact

    try:
        doc = read_yaml_artefact(path, KIND)
        return dataclasses.replace(from_dict(doc), path=Path(path))
    except ArtefactError as exc:
        raise exc.located(path)


def write_alignment(path: Path | str, alignment: Alignment, force: bool = False,
                    meta: dict | None = None) -> Path:
    """Write ``alignment`` as a YAML artefact (atomic); ``meta`` (command, config…) first."""
    from sinscli.io import write_yaml_artefact

    return write_yaml_artefact(path, KIND, alignment.to_dict(), version=VERSION, force=force,
                               meta=meta)
