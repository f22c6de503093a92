"""Our value against the thesis's, worded from the numbers: "reproduced" or "not reproduced".

Every verdict in the report comes from here, so one rule (and one tolerance) decides
them all and no caption states a verdict the numbers do not show.
"""

from __future__ import annotations

import math

from sinscli.report.format import fmt, fmt_factor, fmt_range, fmt_short, percent

REPRODUCED = "reproduced"
NOT_REPRODUCED = "not reproduced"
#: relative difference up to which a single printed thesis number counts as reproduced
REL_TOL = 0.10


def verdict(ok: bool | None) -> str:
    """``reproduced`` / ``not reproduced``; empty when there is nothing to compare."""
    if ok is None:
        return ""
    return REPRODUCED if ok else NOT_REPRODUCED


def _finite(*xs) -> bool:
    try:
        return all(math.isfinite(float(x)) for x in xs)
    except (TypeError, ValueError):
        return False


def agrees(ours, thesis, rel_tol: float = REL_TOL, abs_tol: float | None = None) -> bool | None:
    """|ours − thesis| ≤ abs_tol if given, else ≤ rel_tol·|thesis|; None if either is
    missing or not finite."""
    if not _finite(ours, thesis) or (abs_tol is None and float(thesis) == 0):
        return None
    tol = abs_tol if abs_tol is not None else rel_tol * abs(float(thesis))
    return abs(float(ours) - float(thesis)) <= tol


def rel_diff_text(ours: float, thesis: float) -> str:
    """``+12.3 %``: (ours − thesis) / |thesis|."""
    return f"{100 * (ours / thesis - 1):+.1f} %" if _finite(ours, thesis) and thesis else "n/a"


def versus(what: str, ours: float, thesis: float, unit: str = "", digits: int = 4,
           rel_tol: float = REL_TOL, abs_tol: float | None = None) -> str:
    """``what: ours X unit vs thesis Y unit (+1.1 %): reproduced (within 10 %)``; with
    ``abs_tol`` the difference is shown and judged absolutely (``within ±0.1``)."""
    u = f" {unit}" if unit else ""
    ok = agrees(ours, thesis, rel_tol, abs_tol)
    if abs_tol is None:
        diff, tol = rel_diff_text(ours, thesis), percent(rel_tol)
    else:
        diff = f"{float(ours) - float(thesis):+.{digits - 1}g}" if _finite(ours, thesis) else "n/a"
        tol = f"±{abs_tol:g}"
    return (f"{what}: ours {fmt(ours, digits)}{u} vs thesis {fmt(thesis, digits)}{u} "
            f"({diff}): {verdict(ok) or 'nothing to compare'} (criterion: within {tol})")


def magnitude_vs_range(what: str, ours: float, lo: float, hi: float, unit: str = "") -> str:
    """|ours| against a range the thesis gives (``lo…hi``): within it is reproduced; else
    how many times smaller or larger, and not reproduced."""
    thesis = f"thesis ~{fmt_range(lo, hi, 3, unit)}"
    if not _finite(ours):
        return f"{what}: ours n/a, {thesis}: nothing to compare"
    a = abs(float(ours))
    ours_text = f"ours {fmt_short(a, 3)} {unit} (magnitude)".replace("  ", " ")
    if lo <= a <= hi:
        return f"{what}: {ours_text}, {thesis}: within the thesis's range: {REPRODUCED}"
    if a == 0 or a < lo:
        how = ("ours is exactly zero" if a == 0 else
               f"ours is {_times(lo / a, hi / a)} times smaller")
    else:
        how = f"ours is {_times(a / hi, a / lo)} times larger"
    return f"{what}: {ours_text}, {thesis}: {how}: {NOT_REPRODUCED}"


def _times(a: float, b: float) -> str:
    lo, hi = sorted((a, b))
    x, y = fmt_factor(lo), fmt_factor(hi)
    return x if x == y else f"{x}…{y}"


def count_verdict(what: str, ok: int, total: int) -> str:
    """``what: 3 of 5 — not reproduced`` (reproduced only when every case holds)."""
    return f"{what}: holds for {ok} of {total}: {verdict(total > 0 and ok == total)}"
