"""Provenance of what ``align`` and ``integrate`` are given beside the record: a latitude
that must agree with the record's metadata, a calibration that must be the one the record
was corrected with (the alignment given to ``integrate`` is checked on the data in
:func:`sinscli.pipeline.steps.alignment_provenance`)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from sinscli.alignment.config import AlignmentConfig
from sinscli.alignment.detector import AlignmentError

#: a latitude given to ``align`` or ``integrate`` may differ from the record's metadata by
#: this much, deg: more is another site (or a sign or unit slip: -50 for 50, 0.88 rad given
#: as deg); less does not matter to the attitude (1° moves the vertical Earth rate by
#: Ω cos L δL ≈ 0.17 °/h at 50°, and normal gravity by under 1e-4 relative)
LATITUDE_TOLERANCE_DEG = 1.0


def record_latitude(meta: dict):
    """The latitude a record's metadata gives: ``(rad, where, placeholder)``, or None.
    ``latitude_rad`` (a simulated stand record), else a calibration session's schedule
    site; ``placeholder`` when that site leaves the Earth's rate out (``earth_rate:
    false``: its latitude is used for nothing, e.g. the real Ferraris session's)."""
    if meta.get("latitude_rad") is not None:
        return float(meta["latitude_rad"]), "its metadata 'latitude_rad'", False
    site = (((meta.get("calibration_session") or {}).get("schedule") or {}).get("site") or {})
    if site.get("latitude") is not None:
        return (float(site["latitude"]), "its calibration session's site (metadata "
                "calibration_session.schedule.site)", site.get("earth_rate") is False)
    return None


def check_latitude(given: float, meta: dict, where: str, option: str = "latitude_deg"):
    """Refuse a given latitude (rad) that contradicts the record's metadata by more than
    :data:`LATITUDE_TOLERANCE_DEG` (a placeholder latitude is not evidence: accepted)."""
    from sinscli.errors import SinsError

    known = record_latitude(meta)
    if known is None or known[2]:
        return
    lat, what, _ = known
    diff = abs(np.degrees(given - lat))
    if diff > LATITUDE_TOLERANCE_DEG:
        raise SinsError(f"{np.degrees(given):.6g}° contradicts {where}: {what} is "
                        f"{np.degrees(lat):.6g}° ({diff:.3g}° apart, at most "
                        f"{LATITUDE_TOLERANCE_DEG:g}° accepted): give the record's latitude, or "
                        "none to use it", option=option, value=f"{np.degrees(given):g}")


def calibration_provenance(cfg: AlignmentConfig, meta: dict, where: str) -> None:
    """A calibration given to :func:`align_table` (``cfg.calibration``) must be the one
    the record was corrected with: its standard errors are counted as the biases left on
    the record, and ``align_table`` does not apply it (``sinscli align`` and
    :func:`sinscli.align` apply it first, so they always hand it a corrected record). Refused: a record that is not calibrated (metadata
    ``calibrated``), and one calibrated by a calibration whose file is readable and whose
    coefficients differ. Accepted: the same coefficients under another path, and a record
    whose calibration file is no longer readable (nothing to compare with)."""
    from sinscli.errors import SinsError
    from sinscli.io import read_yaml_artefact

    given = cfg.calibration
    if given is None:
        return
    if meta.get("calibrated") is not True:
        raise AlignmentError(
            f"{where} is not calibrated (metadata 'calibrated' is not true), but align_table "
            f"counts {given}'s standard errors as the biases the record keeps and does not "
            "apply it: align through sinscli.align (which applies it), or apply it first "
            f"(sinscli calibrate apply {given} {where} -o calibrated.parquet)",
            option="calibration")
    done = (meta.get("calibration") or {}).get("file")
    if not isinstance(done, str) or not Path(done).is_file():
        return
    if Path(done).resolve() == Path(given).resolve():
        return
    try:
        a, b = read_yaml_artefact(done, "calibration"), read_yaml_artefact(given, "calibration")
    except SinsError:
        return
    for triad in ("accel", "gyro"):
        ta, tb = a.get(triad) or {}, b.get(triad) or {}
        for key in ("bias", "matrix"):
            va, vb = ta.get(key), tb.get(key)
            if (va is None) != (vb is None) or (va is not None and not np.allclose(
                    np.asarray(va, float), np.asarray(vb, float), rtol=1e-9, atol=0.0)):
                raise AlignmentError(
                    f"{where} was calibrated by {done}, not by {given} ({triad} {key} "
                    "differ): give the calibration the record was corrected with",
                    option="calibration")
