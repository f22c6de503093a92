"""An attitude history as an object: the ``attitude`` table of an integration
(:mod:`sinscli.integrators.attitude_table`), its metadata and units, with accessors."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from sinscli.errors import SinsError


@dataclass
class Attitude:
    """The attitude of the body at each update instant.

    Attributes
    ----------
    data : pandas.DataFrame
        Columns of the ``attitude`` schema: ``t`` (s); ``q0..q3`` (scalar first, body ->
        reference); ``yaw``, ``pitch``, ``roll`` (rad, Euler–Krylov of ``frame``); the raw
        DCM ``c00..c22`` on request; errors against truth (``err_*``) or a reference
        (``ref_err_*``), rad, where the record had one.
    meta : dict
        Method, frame, update interval, span, initial attitude, calibration, bias… and
        ``units`` (column -> unit).
    lines : list of str
        The summary lines of the run (what ``sinscli integrate`` prints).
    """

    data: object
    meta: dict
    lines: list = field(default_factory=list)
    path: Path | None = field(default=None, compare=False)

    @classmethod
    def load(cls, path: Path | str) -> "Attitude":
        """Read an attitude Parquet (``sinscli integrate``'s output)."""
        from sinscli.artefacts.table import read

        table = read(path, "attitude")
        return cls(table.data, table.meta, path=Path(path))

    def save(self, path: Path | str, force: bool = False) -> Path:
        """Write the attitude Parquet (atomic; refused if it exists unless ``force``)."""
        from sinscli.artefacts.table import file_meta
        from sinscli.integrators.attitude_table import ATTITUDE
        from sinscli.io import write_table

        out = write_table(path, self.data, "attitude", {**ATTITUDE.units(), **self.units},
                          file_meta(self.meta), force=force)
        self.path = Path(out)
        return self.path

    def _columns(self, names, what: str) -> np.ndarray:
        missing = [c for c in names if c not in self.data.columns]
        if missing:
            raise SinsError(f"the attitude has no {what} (columns {', '.join(names)}); "
                            f"integrate with columns including it", option="columns",
                            column=missing[0])
        return self.data[list(names)].to_numpy(dtype=float)

    @property
    def units(self) -> dict:
        return self.meta.get("units", {})

    @property
    def frame(self) -> str:
        return self.meta.get("frame") or "enu-rfu"

    @property
    def t(self) -> np.ndarray:
        """(n,) update instants, s."""
        return self.data["t"].to_numpy(dtype=float)

    @property
    def euler(self) -> np.ndarray:
        """(n, 3) ``[yaw, pitch, roll]``, rad (Euler–Krylov angles of :attr:`frame`)."""
        return self._columns(("yaw", "pitch", "roll"), "Euler angles")

    @property
    def euler_deg(self) -> np.ndarray:
        """(n, 3) ``[yaw, pitch, roll]``, degrees."""
        return np.degrees(self.euler)

    @property
    def quaternion(self) -> np.ndarray:
        """(n, 4) unit quaternions body -> reference, scalar first."""
        return self._columns(("q0", "q1", "q2", "q3"), "quaternion")

    @property
    def dcm(self) -> np.ndarray:
        """(n, 3, 3) DCM body -> reference: the raw c00..c22 if written, else from the
        quaternion."""
        from sinscli.integrators.attitude_table import DCM

        if all(c in self.data.columns for c in DCM):
            return self._columns(DCM, "DCM").reshape(-1, 3, 3)
        from sinscli.attitude import dcm_from_quat

        return np.asarray([dcm_from_quat(q) for q in self.quaternion])

    @property
    def errors(self) -> np.ndarray | None:
        """(n, 4) ``[err_yaw, err_pitch, err_roll, err_angle]`` against the truth (rad), or
        the reference's errors, or None when the record had neither."""
        for names in (("err_yaw", "err_pitch", "err_roll", "err_angle"),
                      ("ref_err_yaw", "ref_err_pitch", "ref_err_roll", "ref_err_angle")):
            if all(c in self.data.columns for c in names):
                return self.data[list(names)].to_numpy(dtype=float)
        return None

    def __len__(self) -> int:
        return len(self.data)

    def __repr__(self) -> str:
        return (f"Attitude({len(self)} updates, method {self.meta.get('method')}, frame "
                f"{self.frame})")
