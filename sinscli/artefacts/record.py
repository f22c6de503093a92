"""An IMU record as an object: the ``imu`` table (:mod:`sinscli.io.schemas`) and its
metadata, read and written by :func:`sinscli.io.read_table` / :func:`sinscli.io.write_table`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from sinscli.errors import SinsError
from sinscli.io.schemas import ACCEL, ACCEL_KIND_UNITS, GYRO, GYRO_KIND_UNITS, SECTION, T


@dataclass
class Record:
    """An IMU record: time stamps, gyro and accelerometer outputs, metadata.

    Attributes
    ----------
    data : pandas.DataFrame
        Columns of the ``imu`` schema: ``t`` (s), ``gyro_x..z`` (rad/s for rates, rad for
        increments, ``raw`` counts), optionally ``accel_x..z`` (m/s² or m/s), ``section``,
        truth (``truth_q0..3``) and a reference attitude (``ref_q0..3``).
    meta : dict
        The sinscli metadata: ``units`` (column -> unit), ``gyro_kind``, ``accel_kind``,
        ``sample_interval_s``, ``frame`` and what produced the record.
    path : pathlib.Path or None
        The file it was loaded from or last saved to.
    """

    data: object
    meta: dict
    path: Path | None = field(default=None, compare=False)

    # -- files ---------------------------------------------------------------------------
    @classmethod
    def load(cls, path: Path | str) -> "Record":
        """Read and validate an IMU Parquet (ArtefactError naming the file and column)."""
        from sinscli.artefacts.table import read

        table = read(path, "imu")
        return cls(table.data, table.meta, Path(path))

    def save(self, path: Path | str, force: bool = False) -> Path:
        """Write the record as an IMU Parquet (atomic); refused if ``path`` exists unless
        ``force``. Returns the path."""
        from sinscli.artefacts.table import file_meta
        from sinscli.io import write_table

        out = write_table(path, self.data, "imu", self.units, file_meta(self.meta), force=force)
        self.path = Path(out)
        return self.path

    @property
    def table(self):
        """The record as the :class:`sinscli.io.Table` the library functions take."""
        from sinscli.io import Table

        return Table(self.data, self.meta)

    @classmethod
    def of(cls, record) -> "Record":
        """``record`` itself, a Record from a :class:`sinscli.io.Table`, or one loaded from a
        path."""
        if isinstance(record, Record):
            return record
        if isinstance(record, (str, Path)):
            return cls.load(record)
        if hasattr(record, "data") and hasattr(record, "meta"):
            return cls(record.data, record.meta)
        raise SinsError(f"expected a Record, a Table or the path of an IMU Parquet, got "
                        f"{type(record).__name__}", option="record")

    @classmethod
    def from_arrays(cls, t, gyro, accel=None, *, gyro_kind: str = "rate",
                    accel_kind: str = "specific_force", sample_interval_s: float | None = None,
                    frame: str = "enu-rfu", section=None, **meta) -> "Record":
        """A record from arrays.

        Parameters
        ----------
        t : (n,) s, strictly increasing time stamps.
        gyro : (n, 3) gyro outputs: rad/s (``gyro_kind="rate"``), rad (``"increment"``,
            each over the interval before its stamp) or counts (``"raw"``).
        accel : (n, 3) or None, m/s² (``accel_kind="specific_force"``), m/s
            (``"increment"``) or counts (``"raw"``).
        sample_interval_s : s; default the median step of ``t``.
        frame : frame convention (``enu-rfu`` or ``ned-frd``).
        section : (n,) labels or None. meta : further metadata (``latitude_rad`` …).
        """
        import pandas as pd

        t = np.asarray(t, dtype=float)
        g = np.asarray(gyro, dtype=float)
        if t.ndim != 1 or g.shape != (len(t), 3):
            raise SinsError(f"gyro must be ({len(t)}, 3) beside t ({t.shape}), got {g.shape}",
                            option="gyro")
        for key, kind, table in (("gyro_kind", gyro_kind, GYRO_KIND_UNITS),
                                 ("accel_kind", accel_kind, ACCEL_KIND_UNITS)):
            if kind not in table:
                raise SinsError(f"{kind!r} is not one of {', '.join(table)}", option=key,
                                value=kind)
        if sample_interval_s is None:
            if len(t) < 2:
                raise SinsError("one sample: give the sample interval", option="sample_interval_s")
            sample_interval_s = float(np.median(np.diff(t)))
        cols = {T: t, **{c: g[:, i] for i, c in enumerate(GYRO)}}
        units = {T: "s", **{c: GYRO_KIND_UNITS[gyro_kind] for c in GYRO}}
        if accel is not None:
            a = np.asarray(accel, dtype=float)
            if a.shape != (len(t), 3):
                raise SinsError(f"accel must be ({len(t)}, 3), got {a.shape}", option="accel")
            cols.update({c: a[:, i] for i, c in enumerate(ACCEL)})
            units.update({c: ACCEL_KIND_UNITS[accel_kind] for c in ACCEL})
        if section is not None:
            cols[SECTION] = np.asarray(section, dtype=str)
            units[SECTION] = "-"
        full = {"gyro_kind": gyro_kind, "accel_kind": accel_kind,
                "sample_interval_s": float(sample_interval_s), "frame": frame, **meta,
                "units": units}
        from sinscli.io.parquet import validate
        from sinscli.io.schemas import get_schema

        data = pd.DataFrame(cols)
        schema = get_schema("imu")
        validate(data, {"schema": schema.name, "schema_version": schema.version, **full}, schema,
                 "arrays")
        return cls(data, full)

    # -- what is in it -------------------------------------------------------------------
    @property
    def units(self) -> dict:
        return self.meta.get("units", {})

    @property
    def t(self) -> np.ndarray:
        """(n,) time stamps, s."""
        return self.data[T].to_numpy(dtype=float)

    @property
    def gyro(self) -> np.ndarray:
        """(n, 3) gyro outputs in the unit of :attr:`gyro_kind` (rad/s or rad)."""
        return self.data[list(GYRO)].to_numpy(dtype=float)

    @property
    def accel(self) -> np.ndarray | None:
        """(n, 3) accelerometer outputs (m/s² or m/s), or None without accelerometers."""
        if not all(c in self.data.columns for c in ACCEL):
            return None
        return self.data[list(ACCEL)].to_numpy(dtype=float)

    @property
    def rate(self) -> np.ndarray:
        """(n, 3) gyro rates, rad/s (increments divided by the sample interval)."""
        g = self.gyro
        return g / self.sample_interval_s if self.gyro_kind == "increment" else g

    @property
    def specific_force(self) -> np.ndarray | None:
        """(n, 3) specific force, m/s² (increments divided by the sample interval)."""
        a = self.accel
        if a is not None and self.accel_kind == "increment":
            a = a / self.sample_interval_s
        return a

    @property
    def sample_interval_s(self) -> float:
        return float(self.meta["sample_interval_s"])

    @property
    def gyro_kind(self) -> str:
        return self.meta["gyro_kind"]

    @property
    def accel_kind(self) -> str | None:
        return self.meta.get("accel_kind")

    @property
    def frame(self) -> str:
        return self.meta.get("frame") or "enu-rfu"

    @property
    def sections(self) -> dict[str, tuple[int, int]]:
        """Section label -> (first row, one past the last row), in order of appearance."""
        if SECTION not in self.data.columns:
            return {}
        labels = self.data[SECTION].astype(str).to_numpy()
        out: dict[str, tuple[int, int]] = {}
        for i, name in enumerate(labels):
            if name:
                a, _ = out.get(name, (i, i))
                out[name] = (a, i + 1)
        return out

    def __len__(self) -> int:
        return len(self.data)

    def __repr__(self) -> str:
        where = f", {self.path}" if self.path is not None else ""
        return (f"Record({len(self)} samples at {1.0 / self.sample_interval_s:g} Hz, gyro "
                f"{self.gyro_kind}, frame {self.frame}{where})")
