"""Labels, numbers and table text of the report: how a method is named, how a value is
written, which colour a method gets. No thesis numbers here (those are in
:mod:`sinscli.report.thesis`) and no matplotlib.
"""

from __future__ import annotations

import math

import numpy as np

from sinscli.report import thesis

#: rad -> arcsec
RAD2ARCSEC = 180 / math.pi * 3600
#: rad/s -> °/h
RADS2DEGH = 180 / math.pi * 3600

#: alias that marks our stand-in for Panov's two-step method (the thesis gives no formula)
PANOV_STANDIN = thesis.PANOV

#: colours of the thesis's own methods, keyed by the alias the registry gives them
_ALIAS_COLOURS = {thesis.PANOV.lower(): "#d62728", thesis.SAKS3.lower(): "#1f77b4",
                  thesis.SAKS4.lower(): "#2ca02c"}
#: every other method, in the order the data list them
_CYCLE = ["#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#17becf", "#bcbd22", "#7f7f7f",
          "#393b79", "#637939", "#843c39", "#7b4173", "#3182bd"]


# --- methods ------------------------------------------------------------------------------

def method(name: str):
    """The registered :class:`sinscli.integrators.Method` of a name or alias, or None for a
    name this sinscli does not know (a record written by another version)."""
    from sinscli.errors import SinsError
    from sinscli.integrators import get_method

    try:
        return get_method(str(name))
    except SinsError:
        return None


def canonical(name: str) -> str:
    """The registry name of a method given by name or alias (unknown names unchanged)."""
    m = method(name)
    return m.name if m is not None else str(name)


def _saks(m) -> str | None:
    saks = [a for a in m.aliases if a.upper().startswith("SAKS")]
    return saks[0] if saks else None


def label(name: str) -> str:
    """``SAKS3h4 (poisson-picard-s3n4)``, ``bortz-2sample (Panov stand-in)``, or the name."""
    m = method(name)
    if m is None:
        return str(name)
    if PANOV_STANDIN in m.aliases:
        return f"{m.name} (Panov stand-in)"
    saks = _saks(m)
    return f"{saks} ({m.name})" if saks else m.name


def short(name: str) -> str:
    """The thesis's name of a method where it has one (``SAKS3h4``), else the registry's."""
    m = method(name)
    if m is None:
        return str(name)
    return _saks(m) or m.name


def alias_text(name: str) -> str:
    """The aliases of a method for a table cell (``Panov stand-in`` for that alias)."""
    m = method(name)
    if m is None:
        return ""
    if PANOV_STANDIN in m.aliases:
        return "Panov stand-in"
    return ", ".join(m.aliases)


def colours(names) -> dict[str, str]:
    """Method name -> colour: fixed for the thesis's methods, a cycle for the rest."""
    out, i = {}, 0
    for n in names:
        m = method(n)
        fixed = [_ALIAS_COLOURS[a.lower()] for a in (m.aliases if m else ())
                 if a.lower() in _ALIAS_COLOURS]
        if fixed:
            out[n] = fixed[0]
        else:
            out[n] = _CYCLE[i % len(_CYCLE)]
            i += 1
    return out


# --- numbers ------------------------------------------------------------------------------

def fmt(x, digits: int = 4) -> str:
    """``x`` to ``digits`` significant digits; ``n/a`` for None, NaN, inf or non-numbers."""
    try:
        x = float(x)
    except (TypeError, ValueError):
        return "n/a" if x is None else str(x)
    return f"{x:.{digits}g}" if np.isfinite(x) else "n/a"


def as_printed(x: float) -> str:
    """A thesis number as the thesis prints it: the shortest form, the exponent without a
    leading zero (4.2618e-9, not 4.2618e-09)."""
    import re

    return re.sub(r"e([+-])0(\d)", r"e\1\2", f"{x:g}")


def fmt_factor(r: float) -> str:
    """A ratio for "… times smaller": 3 significant digits, thousands separated
    (``1,040``, ``10,400``, ``3.15``)."""
    if not np.isfinite(r):
        return "n/a"
    if r >= 100:
        return f"{float(f'{r:.3g}'):,.0f}"
    return f"{r:.3g}"


def fmt_short(x, digits: int = 3) -> str:
    """``x`` to ``digits`` significant digits, powers of ten written short: ``1e-4``,
    ``9.64e-8``, ``1.25e6``, ``0.0231``, ``3.17``."""
    try:
        x = float(x)
    except (TypeError, ValueError):
        return "n/a" if x is None else str(x)
    if not np.isfinite(x):
        return "n/a"
    text = f"{x:.{digits}g}"
    if x == 0 or (abs(x) >= 1e-2 and "e" not in text):
        return text
    mantissa, exponent = f"{x:.{digits - 1}e}".split("e")
    mantissa = mantissa.rstrip("0").rstrip(".")
    return f"{mantissa}e{int(exponent)}"


def percent(fraction: float) -> str:
    """A fraction as a percentage for text: ``0.1`` -> ``10 %``."""
    return f"{100 * fraction:g} %"


def fmt_range(lo: float, hi: float, digits: int = 3, unit: str = "") -> str:
    """``lo…hi`` (one number if they agree to ``digits``), with an optional unit."""
    a, b = fmt_short(lo, digits), fmt_short(hi, digits)
    text = a if a == b else f"{a}…{b}"
    return f"{text} {unit}".rstrip()


def format_value(value, spec: str | None = None) -> str:
    """A table cell as text: numbers by ``spec`` (default 4 significant digits, integers as
    integers), NaN and None blank, anything else ``str``."""
    if value is None:
        return ""
    if isinstance(value, float) and math.isnan(value):
        return ""
    if isinstance(value, bool):
        return str(value)
    if isinstance(value, (int, float)) or hasattr(value, "dtype"):
        try:
            v = float(value)
        except (TypeError, ValueError):
            return str(value)
        if math.isnan(v):
            return ""
        if float(v).is_integer() and abs(v) < 1e6 and spec is None:
            return str(int(v))
        return format(v, spec or ".4g")
    return str(value)


def markdown_table(df, formats: dict[str, str] | None = None) -> str:
    """A DataFrame as a GitHub Markdown table; ``formats`` maps column -> format spec."""
    formats = formats or {}
    cols = list(df.columns)

    def esc(s) -> str:
        return str(s).replace("|", "\\|")

    lines = ["| " + " | ".join(esc(c) for c in cols) + " |",
             "|" + "|".join("---" for _ in cols) + "|"]
    for row in df.itertuples(index=False):
        lines.append("| " + " | ".join(esc(format_value(v, formats.get(c)))
                                       for c, v in zip(cols, row)) + " |")
    return "\n".join(lines) + "\n"


def degrees(rad: float) -> str:
    """An angle in rad as whole degrees (``90°``)."""
    return f"{math.degrees(float(rad)):.0f}°"
