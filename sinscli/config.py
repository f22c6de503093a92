"""YAML configs -> frozen dataclasses, validated in one place.

A config class is a frozen dataclass whose fields are declared with :func:`spec`. Rules:

- unknown keys are rejected by name (with the dotted path to them);
- values are SI; a field whose unit is ``rad`` may instead be given as ``<name>_deg``
  (degrees, also ``_arcmin``, ``_arcsec``), a ``rad/s`` field as ``<name>_deg_s`` or
  ``<name>_deg_h``, and an angular frequency (``unit="rad/s", cyclic=True``) as
  ``<name>_hz`` — never both spellings; sensor specs add ``-`` as ``_ppm``, ``m/s^2`` as
  ``_mg``/``_ug`` (of standard gravity 9.80665), gyro white noise ``rad/s/sqrt(Hz)`` as
  ``_deg_rth`` (deg/sqrt(h)) or ``_deg_s_rthz``, accelerometer white noise
  ``m/s^2/sqrt(Hz)`` as ``_ug_rthz`` or ``_m_s_rth`` (m/s/sqrt(h)), gyro g-sensitivity
  ``rad/s/(m/s^2)`` as ``_deg_s_per_g`` or ``_deg_h_per_g`` (per standard gravity);
- bounds (``gt``, ``ge``, ``lt``, ``le``) and ``choices`` are checked with a message that
  names the file and the key.
"""

from __future__ import annotations

import dataclasses
import math
import types
import typing
from pathlib import Path
from typing import Any

from sinscli.units import STANDARD_GRAVITY_M_S2
from sinscli.errors import ConfigError

_DEG = math.pi / 180.0
#: unit -> {key suffix: factor to SI}
_SUFFIXES = {
    "rad": {"_deg": _DEG, "_arcmin": _DEG / 60.0, "_arcsec": _DEG / 3600.0},
    "rad/s": {"_deg_s": _DEG, "_deg_h": _DEG / 3600.0},
    # sensor-spec units (calibration): ratios, accelerations, white-noise densities
    "-": {"_ppm": 1e-6},
    "m/s^2": {"_mg": 1e-3 * STANDARD_GRAVITY_M_S2, "_ug": 1e-6 * STANDARD_GRAVITY_M_S2},
    "rad/s/sqrt(Hz)": {"_deg_rth": _DEG / 60.0, "_deg_s_rthz": _DEG},
    "m/s^2/sqrt(Hz)": {"_ug_rthz": 1e-6 * STANDARD_GRAVITY_M_S2, "_m_s_rth": 1.0 / 60.0},
    # gyro g-sensitivity: rate error per unit specific force
    "rad/s/(m/s^2)": {"_deg_s_per_g": _DEG / STANDARD_GRAVITY_M_S2,
                      "_deg_h_per_g": _DEG / 3600.0 / STANDARD_GRAVITY_M_S2},
}


def _got(value) -> str:
    """A value as a message shows it: an empty YAML value (``key:`` or ``--set key=``) is
    said so, not shown as Python's None."""
    return "an empty value" if value is None else repr(value)


def spec(default: Any = dataclasses.MISSING, *, unit: str | None = None, cyclic: bool = False,
         gt=None, ge=None, lt=None, le=None, choices=None, doc: str = "", factory=None):
    """A dataclass field with validation metadata (see the module docstring)."""
    meta = {"unit": unit, "cyclic": cyclic, "gt": gt, "ge": ge, "lt": lt, "le": le,
            "choices": tuple(choices) if choices is not None else None, "doc": doc}
    if factory is not None:
        return dataclasses.field(default_factory=factory, metadata=meta)
    return dataclasses.field(default=default, metadata=meta)


def _suffixes(f: dataclasses.Field) -> dict[str, float]:
    unit = f.metadata.get("unit")
    out = dict(_SUFFIXES.get(unit, {}))
    if unit == "rad/s" and f.metadata.get("cyclic"):
        out["_hz"] = 2.0 * math.pi
    return out


def _convert(value, tp, key: str, where: str, factor: float = 1.0):
    origin = typing.get_origin(tp)
    args = typing.get_args(tp)
    if origin in (typing.Union, types.UnionType):
        if value is None and type(None) in args:
            return None
        inner = [a for a in args if a is not type(None)]
        return _convert(value, inner[0], key, where, factor)
    if origin in (list, tuple):
        if not isinstance(value, (list, tuple)):
            value = [value]  # a scalar where a list is allowed means a one-item list
        item_tp = args[0] if args else Any
        return tuple(_convert(v, item_tp, f"{key}[{i}]", where, factor)
                     for i, v in enumerate(value))
    if dataclasses.is_dataclass(tp):
        if not isinstance(value, dict):
            raise ConfigError(f"{where}: key {key!r} must be a mapping")
        return build(tp, value, where, prefix=key + ".")
    if tp is float:
        if isinstance(value, str):
            # YAML 1.1 reads "1e-2" (no dot) as a string; a number is meant
            try:
                value = float(value)
            except ValueError:
                pass
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ConfigError(f"{where}: key {key!r} must be a number (got {_got(value)})")
        out = float(value) * factor
        if not math.isfinite(out):
            raise ConfigError(f"{where}: key {key!r} must be finite (got {value!r})")
        return out
    if tp is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ConfigError(f"{where}: key {key!r} must be an integer (got {_got(value)})")
        return value
    if tp is bool:
        if not isinstance(value, bool):
            raise ConfigError(f"{where}: key {key!r} must be true or false (got {_got(value)})")
        return value
    if tp is str:
        if not isinstance(value, str):
            raise ConfigError(f"{where}: key {key!r} must be a string (got {_got(value)})")
        return value
    if tp is dict or typing.get_origin(tp) is dict:
        if not isinstance(value, dict):
            raise ConfigError(f"{where}: key {key!r} must be a mapping")
        return dict(value)
    return value


def _check_bounds(value, f: dataclasses.Field, key: str, where: str, factor: float = 1.0) -> None:
    """Bounds are SI; the message shows them in the units of the key as given."""
    m = f.metadata
    items = value if isinstance(value, tuple) else (value,)
    for v in items:
        if v is None or isinstance(v, (dict,)) or dataclasses.is_dataclass(v):
            continue
        if m.get("choices") is not None and v not in m["choices"]:
            raise ConfigError(f"{where}: key {key!r} is {v!r}; choose one of "
                              f"{', '.join(map(str, m['choices']))}")
        for name, ok, word in (("gt", lambda a, b: a > b, ">"), ("ge", lambda a, b: a >= b, ">="),
                               ("lt", lambda a, b: a < b, "<"), ("le", lambda a, b: a <= b, "<=")):
            bound = m.get(name)
            if bound is not None and not ok(v, bound):
                shown, got = (bound, v) if factor == 1.0 else (round(bound / factor, 10),
                                                               round(v / factor, 10))
                raise ConfigError(f"{where}: key {key!r} must be {word} {shown:g} (got {got:g})")


def build(cls, raw: dict, where: str = "config", prefix: str = ""):
    """Build the frozen dataclass ``cls`` from the mapping ``raw``, validating every key."""
    hints = typing.get_type_hints(cls)
    fields = {f.name: f for f in dataclasses.fields(cls)}
    accepted: dict[str, tuple[str, float]] = {}
    for name, f in fields.items():
        accepted[name] = (name, 1.0)
        for suffix, factor in _suffixes(f).items():
            accepted[name + suffix] = (name, factor)
    values: dict[str, Any] = {}
    given: dict[str, str] = {}
    for key, value in raw.items():
        if key not in accepted:
            near = [k for k in accepted if k.split("_")[0] == str(key).split("_")[0]]
            hint = f" (did you mean {', '.join(near)}?)" if near else ""
            raise ConfigError(f"{where}: unknown key {prefix + str(key)!r}{hint}")
        name, factor = accepted[key]
        if name in given:
            raise ConfigError(f"{where}: keys {prefix + given[name]!r} and {prefix + key!r} "
                              "give the same value twice")
        given[name] = key
        values[name] = _convert(value, hints[name], prefix + key, where, factor)
        _check_bounds(values[name], fields[name], prefix + key, where, factor)
    for name, f in fields.items():
        if name not in values and f.default is dataclasses.MISSING and \
                f.default_factory is dataclasses.MISSING:
            raise ConfigError(f"{where}: missing key {prefix + name!r}")
    try:
        return cls(**values)
    except (ValueError, ConfigError) as exc:  # __post_init__ cross-checks
        raise ConfigError(f"{where}: {exc}") from None


def merge(base: dict, overrides: dict) -> dict:
    """Nested dict update: ``overrides`` wins key by key."""
    out = dict(base)
    for key, value in overrides.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = merge(out[key], value)
        else:
            out[key] = value
    return out


def _stem(key: str) -> str:
    """A key without its unit suffix (``amplitude_deg`` -> ``amplitude``)."""
    suffixes = sorted({sfx for table in _SUFFIXES.values() for sfx in table} | {"_hz"},
                      key=len, reverse=True)
    for sfx in suffixes:
        if isinstance(key, str) and key.endswith(sfx):
            return key[: -len(sfx)]
    return key


def merge_overrides(base: dict, overrides: dict) -> dict:
    """Like :func:`merge`, but an override given in one unit spelling replaces the base
    value given in another (``--set amplitude_deg=…`` over ``amplitude: …``)."""
    out = dict(base)
    for key, value in overrides.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = merge_overrides(out[key], value)
            continue
        for other in [k for k in out if k != key and _stem(k) == _stem(key)]:
            del out[other]
        out[key] = value
    return out


def load_config(path: Path | str | None, cls, overrides: dict | None = None):
    """Read YAML ``path`` (or nothing), apply ``overrides``, build ``cls``."""
    from sinscli.io.yaml_io import read_yaml

    doc = read_yaml(path) if path is not None else {}
    raw = merge_overrides(doc, overrides or {})
    where = str(path) if path is not None else "options"
    try:
        return build(cls, raw, where)
    except ConfigError:
        from sinscli.io.yaml_kinds import CLASS_KINDS, refuse_wrong_kind

        if path is not None and cls.__name__ in CLASS_KINDS:
            refuse_wrong_kind(path, doc, CLASS_KINDS[cls.__name__])   # another kind of file
        raise


def to_dict(obj) -> dict:
    """The resolved config (SI values) as plain data, for artefact metadata."""
    return dataclasses.asdict(obj)
