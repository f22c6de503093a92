"""A calibration as an object: the ``calibration`` YAML that ``sinscli calibrate`` writes
(:func:`sinscli.calibration.calibrate.calibrate_table`), its triads typed.

The model per triad is ``U = B + K x`` (``U`` the output, ``x`` the true input along the
IMU axes); :meth:`Calibration.apply` gives ``x = K⁻¹ (U − B)`` through the same functions
``sinscli integrate --calibration`` uses (:mod:`sinscli.pipeline.calibration`), with the
same refusal of other units or another sensor layout.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from sinscli.errors import SinsError

KIND = "calibration"
TRIADS = ("gyro", "accel")
#: keys a calibration file holds beside the body (written by write_yaml_artefact)
_FILE_KEYS = ("kind", "version", "sinscli_version", "ends_with", "end", "command", "session")


@dataclass(frozen=True)
class TriadCalibration:
    """One triad's coefficients.

    Attributes
    ----------
    bias : (3,) B, in ``unit`` (rad/s or m/s² for SI outputs, counts for raw ones; per
        second also for increment records).
    matrix : (3, 3) K, scale factors on the diagonal, cross-couplings off it (-).
    unit : the bias's unit. bias_se, matrix_se : standard errors, or None.
    residual_rms : RMS of the residuals per position, in ``unit``.
    """

    bias: np.ndarray
    matrix: np.ndarray
    unit: str | None
    bias_se: np.ndarray | None = None
    matrix_se: np.ndarray | None = None
    residual_rms: float | None = None

    @property
    def scale_factors(self) -> np.ndarray:
        """(3,) the diagonal of K."""
        return np.diag(self.matrix).copy()

    def correct(self, values, intervals=None) -> np.ndarray:
        """(n, 3) ``K⁻¹ (U − B)`` of outputs (n, 3); for increments give ``intervals`` (n,) s
        and the bias is integrated over each."""
        from sinscli.pipeline.calibration import apply_calibration

        return apply_calibration(values, intervals, self.bias, self.matrix)


def _triad(body: dict) -> TriadCalibration:
    se = body.get("bias_se")
    mse = body.get("matrix_se")
    return TriadCalibration(
        bias=np.asarray(body["bias"], dtype=float), matrix=np.asarray(body["matrix"], dtype=float),
        unit=(body.get("units") or {}).get("bias"),
        bias_se=None if se is None else np.asarray(se, dtype=float),
        matrix_se=None if mse is None else np.asarray(mse, dtype=float),
        residual_rms=body.get("residual_rms"))


@dataclass(frozen=True)
class Calibration:
    """The coefficients of a calibration and what they were estimated from.

    Attributes
    ----------
    gyro, accel : :class:`TriadCalibration` or None (a triad not calibrated).
    method : the estimator. session : the session file it was estimated on, if known.
    body : the artefact's document (every key ``sinscli calibrate`` writes: standard
        errors, residuals per position, plausibility, cross-check, truth comparison).
    path : the file it was loaded from or saved to, or None.
    layout : the sensor layout of its session when calibrated in memory
        (:func:`sinscli.pipeline.calibration.layout`), else None (read from the session
        file named by ``session`` when applied).
    """

    body: dict
    gyro: TriadCalibration | None
    accel: TriadCalibration | None
    method: str | None = None
    session: str | None = None
    path: Path | None = field(default=None, compare=False)
    layout: dict | None = field(default=None, compare=False)

    @classmethod
    def from_body(cls, body: dict, session: str | None = None, path=None,
                  layout: dict | None = None) -> "Calibration":
        """A Calibration from an artefact's document (no kind/version keys needed)."""
        present = {t: _triad(body[t]) if isinstance(body.get(t), dict) else None for t in TRIADS}
        if present["gyro"] is None and present["accel"] is None:
            raise SinsError("no 'gyro' or 'accel' coefficients", key="gyro",
                            file=None if path is None else str(path))
        session = session if session is not None else body.get("session")
        return cls(body=body, gyro=present["gyro"], accel=present["accel"],
                   method=body.get("method"), session=session,
                   path=None if path is None else Path(path), layout=layout)

    @classmethod
    def load(cls, path: Path | str) -> "Calibration":
        """Read and check a calibration YAML (a 3-vector bias and an invertible 3 × 3 matrix
        per triad; ArtefactError naming the file and key)."""
        from sinscli.pipeline.calibration import load_calibration

        try:
            doc = load_calibration(path)
        except SinsError as exc:
            raise exc.located(path)
        return cls.from_body(doc, path=path)

    def save(self, path: Path | str, force: bool = False, meta: dict | None = None) -> Path:
        """Write the calibration YAML (atomic; refused if it exists unless ``force``).
        ``meta`` defaults to the session it was estimated on."""
        from sinscli.io import write_yaml_artefact

        body = {k: v for k, v in self.body.items()
                if k not in _FILE_KEYS}
        if self.layout is not None and "layout" not in body:
            # the record layout it belongs to (columns, axes), checked wherever it is applied
            body["layout"] = self.layout
        if meta is None:
            meta = {"command": "calibrate"} if self.session is None else \
                {"command": "calibrate", "session": str(self.session)}
        out = write_yaml_artefact(path, KIND, body, force=force, meta=meta)
        object.__setattr__(self, "path", Path(out))
        return Path(out)

    def triads(self) -> dict[str, TriadCalibration]:
        return {t: c for t, c in (("gyro", self.gyro), ("accel", self.accel)) if c is not None}

    def apply(self, record, where: str | None = None):
        """The record with its outputs calibrated.

        Parameters
        ----------
        record : :class:`~sinscli.artefacts.Record` (or a path to an IMU Parquet).
        where : the record's name in messages [default: its file, else ``record``].

        Returns
        -------
        Record
            Gyro rates rad/s (or increments rad) and specific force m/s² (or m/s) along
            the IMU axes: ``K⁻¹ (U − B)`` per triad (raw counts become rates and specific
            force); metadata ``calibrated: true`` and ``calibration`` (the compatibility
            check's figures).

        Raises
        ------
        SinsError
            The calibration was made for other units or another sensor layout (naming
            both sides), with ``file`` the calibration.
        """
        from sinscli.artefacts.record import Record
        from sinscli.io.schemas import ACCEL, ACCEL_KIND_UNITS, GYRO, GYRO_KIND_UNITS
        from sinscli.pipeline.calibration import calibrate_triads, check_compatible

        rec = Record.of(record)
        where = where or (str(rec.path) if rec.path is not None else "record")
        doc = self.body
        if self.layout is not None and not isinstance(doc.get("layout"), dict):
            doc = {**doc, "layout": self.layout}
        name = self.path if self.path is not None else Path("calibration")
        info = check_compatible(doc, name, rec.meta, where)
        h = rec.sample_interval_s
        step = np.concatenate([[h], np.diff(rec.t)])
        data = rec.data.copy()
        meta = {**rec.meta, "units": dict(rec.units)}
        triads = {"gyro": (GYRO, "gyro_kind", GYRO_KIND_UNITS),
                  "accel": (ACCEL, "accel_kind", ACCEL_KIND_UNITS)}
        given = {t: (data[list(cols)].to_numpy(float), meta[key])
                 for t, (cols, key, _) in triads.items()
                 if getattr(self, t) is not None and all(c in data.columns for c in cols)}
        try:
            done = calibrate_triads(doc, given, step)
        except SinsError as exc:
            raise exc.located(where)
        for triad, (values, kind) in done.items():
            cols, key, units = triads[triad]
            data[list(cols)] = values
            meta[key] = kind
            meta["units"].update({c: units[kind] for c in cols})
        meta.update({"calibrated": True, "calibration": info})
        return Record(data, meta)

    def __repr__(self) -> str:
        parts = [f"{t} bias {np.array2string(c.bias, precision=4)} [{c.unit}]"
                 for t, c in self.triads().items()]
        return f"Calibration({self.method}: {'; '.join(parts)})"
