"""Apply a calibration (the YAML ``sinscli calibrate`` writes) to a record's outputs.

The calibration's model is ``U = B + K x`` per triad (``U`` the output, ``x`` the true
input along the IMU axes, ``B`` the bias, ``K`` the 3 × 3 matrix of scale factors on its
diagonal and cross-couplings off it), so the calibrated input is

    x = K⁻¹ (U − B)

(thesis models (1)–(2); :data:`sinscli.calibration.calibrate.MODEL`). The calibration is
estimated on rates and specific forces (a session recorded as increments is divided by its
sample interval first, :func:`sinscli.calibration.session.signals`), so ``B`` is per second
whatever the session's column unit says; an increment record is calibrated as
``Δx_k = K⁻¹ (ΔU_k − B h_k)`` with ``h_k`` the row's actual interval, which is the same
model integrated over the interval.

What must match, or the calibration is refused naming both sides:

- **units**: a calibration made on raw counts applies to raw outputs only (and turns them
  into rad/s and m/s²), one made on SI outputs to SI outputs only (rates or increments);
- **sensor layout**: which source columns feed which axis, and the body-axis convention
  (``frame``). The calibration names its session; the session's metadata gives its layout
  (``mapping_config.columns`` of an imported record, else the native layout of a simulated
  one). When that session file cannot be found the layout is not checked, and the
  attitude's metadata says so.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from sinscli.errors import ArtefactError, SinsError

#: unit family of a calibration's triad unit (the session column's unit) and of a record kind
_FAMILY = {"rad/s": "SI", "rad": "SI", "m/s^2": "SI", "m/s": "SI", "raw": "raw"}
_TRIADS = {"gyro": ("gyro_kind", ("gyro_x", "gyro_y", "gyro_z")),
           "accel": ("accel_kind", ("accel_x", "accel_y", "accel_z"))}


def layout(meta: dict) -> dict:
    """The sensor layout of an IMU record: body-axis convention and, per triad, the source
    columns (in axis order) of an imported record or ``native`` for a simulated one."""
    cols = (meta.get("mapping_config") or {}).get("columns") or {}
    out = {"frame": meta.get("frame") or "enu-rfu"}
    for triad in _TRIADS:
        src = cols.get(triad)
        out[f"{triad}_columns"] = list(src) if src else "native"
    return out


def _session_layout(doc: dict, path: Path) -> tuple[dict | None, str]:
    """The layout of the calibration's session, and where it was found (or why not)."""
    from sinscli.io import read_table

    if isinstance(doc.get("layout"), dict):
        return doc["layout"], f"{path}: key 'layout'"
    session = doc.get("session")
    if not session:
        return None, f"{path} names no session"
    s = Path(str(session))
    for cand in (s, path.parent / s, path.parent / s.name):
        if cand.is_file():
            try:
                return layout(read_table(cand).meta), str(cand)
            except ArtefactError:
                continue
    return None, f"session {session} (named by {path}) not found"


def session_rate_warning(doc: dict, path, h: float) -> str | None:
    """A warning when the calibration's session (found as :func:`_session_layout` finds
    it) was sampled at another rate than the record: a calibration applies to other
    records of the same sensor, but at another output rate its biases may differ (the
    sensor's filters), and another rate may mean another sensor. None when the rates agree
    or the session is not found."""
    from sinscli.io import read_table

    session = doc.get("session")
    if not session or not isinstance(path, Path):
        return None
    s = Path(str(session))
    for cand in (s, path.parent / s, path.parent / s.name):
        if cand.is_file():
            try:
                hs = float(read_table(cand).meta["sample_interval_s"])
            except (ArtefactError, KeyError, TypeError, ValueError):
                return None
            if abs(hs / h - 1.0) > 1e-3:
                return (f"warning: {path} was made from session {cand} sampled at "
                        f"{1 / hs:.6g} Hz, applied to a record at {1 / h:.6g} Hz: the same "
                        "sensor at another output rate may have other biases, and another "
                        "rate may be another sensor")
            return None
    return None


#: what a calibration given as a document, not a file, is called in messages and metadata
IN_MEMORY = "calibration (in memory)"


def resolve_calibration(value) -> tuple[dict, Path | str]:
    """(document, name) of a calibration given as a file (read and checked by
    :func:`load_calibration`) or as its document (a dict of the keys ``sinscli calibrate``
    writes, checked the same way; its name is :data:`IN_MEMORY`)."""
    if isinstance(value, dict):
        return check_document(value, IN_MEMORY), IN_MEMORY
    return load_calibration(value), Path(value)


def calibration_digest(doc: dict) -> str:
    """A digest (16 hex digits) of the coefficients of a calibration document: what a
    calibration does to the outputs, not its file name or its report."""
    import hashlib
    import json

    coeffs = {t: {k: np.asarray(doc[t][k], dtype=float).tolist()
                  for k in ("bias", "matrix", "g_sensitivity") if doc[t].get(k) is not None}
              for t in _TRIADS if isinstance(doc.get(t), dict)}
    text = json.dumps(coeffs, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def load_calibration(path: Path | str) -> dict:
    """The calibration artefact (kind ``calibration``), its triads checked: a 3-vector
    bias and an invertible 3 × 3 matrix each (ArtefactError naming the file and key)."""
    from sinscli.io import read_yaml_artefact

    path = Path(path)
    return check_document(read_yaml_artefact(path, "calibration"), path)


def check_document(doc: dict, path) -> dict:
    """``doc`` with its triads checked (ArtefactError naming ``path`` and the key)."""
    found = [t for t in _TRIADS if isinstance(doc.get(t), dict)]
    if not found:
        raise ArtefactError(f"{path}: no 'gyro' or 'accel' coefficients")
    for triad in found:
        _coefficients(doc[triad], triad, "bias", (3,), path)
        k = _coefficients(doc[triad], triad, "matrix", (3, 3), path)
        cond = float(np.linalg.cond(k))
        if not cond < 1e8:
            raise ArtefactError(f"{path}: key '{triad}.matrix' is singular (condition number "
                                f"{cond:.3g})")
    return doc


def _coefficients(block: dict, triad: str, key: str, shape: tuple, path) -> np.ndarray:
    """``block[key]`` as an array of ``shape`` finite numbers (ArtefactError naming the key
    ``triad.key`` and what is wrong with it)."""
    name = f"{triad}.{key}"
    want = "3 numbers" if shape == (3,) else "3 rows of 3 numbers"
    if key not in block:
        raise ArtefactError(f"{path}: missing key '{name}' ({want})")
    try:
        a = np.asarray(block[key], dtype=float)
    except (TypeError, ValueError):
        raise ArtefactError(f"{path}: key '{name}' must be {want} (got "
                            f"{block[key]!r:.40})") from None
    if a.shape != shape:
        raise ArtefactError(f"{path}: key '{name}' must be {want} (got shape "
                            f"{'x'.join(map(str, a.shape)) or 'a scalar'})")
    if not np.all(np.isfinite(a)):
        raise ArtefactError(f"{path}: key '{name}' has {int(np.sum(~np.isfinite(a)))} NaN or "
                            "infinite value(s)")
    return a


def check_compatible(doc: dict, path: Path | str, meta: dict, where: str) -> dict:
    """Refuse a calibration made for other units or another sensor layout than the record's.

    Returns the check's figures (for the attitude's metadata): per triad the calibration's
    and the record's unit, and the two layouts (or why the calibration's is unknown).
    """
    path = Path(path)
    if meta.get("calibrated") is True:
        done = (meta.get("calibration") or {}).get("file", "a calibration")
        raise SinsError(f"{where} is already calibrated (by {done}): apply {path} to the raw "
                        "record it was made from", file=str(path))
    units = meta.get("units", {})
    out = {"file": str(path), "digest": calibration_digest(doc)}
    for triad, (kind_key, cols) in _TRIADS.items():
        if not isinstance(doc.get(triad), dict):
            continue
        cal_unit = (doc.get("units") or {}).get(triad) or (doc[triad].get("units") or {}).get("bias")
        rec_unit = units.get(cols[0])
        if rec_unit is None:
            continue                     # no such columns in the record (accel absent)
        if _FAMILY.get(cal_unit) != _FAMILY.get(rec_unit):
            raise SinsError(f"{path}: the calibration was made for {triad} outputs in "
                            f"{cal_unit!r}, but {where} has {triad} outputs in {rec_unit!r} "
                            f"({kind_key} {meta.get(kind_key)!r}): other units")
        out[triad] = {"calibration_unit": cal_unit, "record_unit": rec_unit}
    mine = layout(meta)
    theirs, found = _session_layout(doc, path)
    out["record_layout"] = mine
    out["calibration_layout"] = theirs
    out["layout_from"] = found
    if theirs is None:
        out["layout_checked"] = False
        return out
    for key in mine:
        if key in theirs and theirs[key] != mine[key]:
            raise SinsError(f"{path}: the calibration was made for another sensor layout: "
                            f"{key} {theirs[key]} (its session, {found}) but {mine[key]} in "
                            f"{where}")
    out["layout_checked"] = True
    return out


def apply_calibration(values: np.ndarray, intervals: np.ndarray | None, bias, matrix) -> np.ndarray:
    """Calibrated triad outputs ``K⁻¹ (U − B)`` (rates) or ``K⁻¹ (ΔU − B h)`` (increments).

    Parameters
    ----------
    values : (N, 3) outputs U, in the calibration's units (raw, rad/s, m/s², or the
        increments rad, m/s).
    intervals : None for rates; (N,) s, each row's integration interval for increments.
    bias : (3,) B, per second for increments. matrix : (3, 3) K.

    Returns
    -------
    (N, 3) calibrated values (rad/s or m/s², or rad or m/s for increments).
    """
    u = np.asarray(values, dtype=float)
    b = np.asarray(bias, dtype=float)
    if intervals is not None:
        u = u - np.asarray(intervals, dtype=float)[:, None] * b
    else:
        u = u - b
    return np.linalg.solve(np.asarray(matrix, dtype=float), u.T).T


def needs_accel(doc: dict | None) -> bool:
    """Whether the calibration's gyro model has a g-sensitivity (the gyros are then
    corrected with the record's calibrated specific force)."""
    return bool(doc) and isinstance(doc.get("gyro"), dict) \
        and doc["gyro"].get("g_sensitivity") is not None


def calibrate_outputs(doc: dict, triad: str, values: np.ndarray, kind: str,
                      intervals: np.ndarray, accel: np.ndarray | None = None
                      ) -> tuple[np.ndarray, str]:
    """Apply ``doc``'s coefficients of ``triad`` to outputs of ``kind`` (``rate``,
    ``increment``, ``specific_force`` or ``raw``); returns the values and their new kind
    (raw outputs become rates / specific force, as the calibration's nominal inputs are).

    A gyro model with a g-sensitivity ``G`` (output per m/s², key ``gyro.g_sensitivity``)
    is ``U = B + K ω + G f``: ``accel`` must then be the same rows' calibrated specific
    force (m/s², or velocity increments m/s for increment outputs), and
    ``ω = K⁻¹ (U − B − G f)``."""
    t = doc[triad]
    inc = kind == "increment"
    g_sens = t.get("g_sensitivity") if triad == "gyro" else None
    if g_sens is not None:
        if accel is None:
            raise SinsError("the calibration's gyro model has a g-sensitivity, which needs "
                            "the record's accelerometer columns (accel_x..z): none here",
                            key="gyro.g_sensitivity")
        values = np.asarray(values, dtype=float) - np.asarray(accel, dtype=float) @ \
            np.asarray(g_sens, dtype=float).T
    out = apply_calibration(values, intervals if inc else None, t["bias"], t["matrix"])
    if kind == "raw":
        kind = "rate" if triad == "gyro" else "specific_force"
    return out, kind


def calibrate_triads(doc: dict, outputs: dict, intervals: np.ndarray) -> dict:
    """Apply ``doc`` to the outputs of each triad it calibrates, the accelerometers first
    (a gyro g-sensitivity needs their calibrated specific force).

    Parameters
    ----------
    outputs : ``{"gyro" | "accel": (values (N, 3), kind)}``; a triad absent, with values
        None, or not in ``doc`` comes back as given.
    intervals : (N,) s, each row's sample interval.

    Returns
    -------
    dict of the same form, calibrated (:func:`calibrate_outputs`).
    """
    out = dict(outputs)
    f = None
    for triad in ("accel", "gyro"):
        values, kind = out.get(triad, (None, None))
        if values is None or not isinstance(doc.get(triad), dict):
            continue
        out[triad] = calibrate_outputs(doc, triad, values, kind, intervals,
                                       f if triad == "gyro" else None)
        if triad == "accel":
            f = out[triad][0]
    return out


def applied_line(path, info: dict) -> str:
    """The summary line of a calibration applied (``info`` of :func:`check_compatible`)."""
    triads = ", ".join(t for t in ("gyro", "accel") if t in info)
    layout = "checked" if info["layout_checked"] else f"not checked: {info['layout_from']}"
    return f"calibration {path} applied ({triads}; layout {layout})"


def refuse_raw(kind: str) -> None:
    """Raw gyro outputs cannot be integrated: SinsError saying what to do."""
    if kind == "raw":
        raise SinsError("gyro outputs are raw (uncalibrated): calibrate the record first "
                        "(<<calibration>> FILE)")
