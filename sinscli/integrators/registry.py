"""The one registry of attitude integration methods, read by the CLI, sweeps, drift laws
and report.

Each family of methods is one module of :mod:`sinscli.integrators.methods` that calls
:func:`register` at import; the registry imports every module of that package the first
time it is asked for a method, so a new method (or family) is one new file there.
"""

from __future__ import annotations

import importlib
import pkgutil

from sinscli.errors import SinsError
from sinscli.integrators.method import Method

REGISTRY: dict[str, Method] = {}
_ALIASES: dict[str, str] = {}
_LOADED: set[str] = set()


def register(method: Method) -> Method:
    """Add ``method``; a name or alias already taken (aliases case-insensitively) is refused."""
    taken = {n.lower() for n in REGISTRY} | set(_ALIASES)
    for key in (method.name, *method.aliases):
        if key.lower() in taken:
            raise ValueError(f"integration method name or alias {key!r} is already registered")
        taken.add(key.lower())
    REGISTRY[method.name] = method
    for a in method.aliases:
        _ALIASES[a.lower()] = method.name
    return method


def load_methods() -> dict[str, Method]:
    """Import every module of :mod:`sinscli.integrators.methods` not imported yet (each
    registers its methods), and return the registry. The families of
    ``methods.FIRST`` load first, in that order, then the rest in name order."""
    from sinscli.integrators import methods as package

    names = sorted(info.name for info in pkgutil.iter_modules(package.__path__))
    names = [n for n in package.FIRST if n in names] + [n for n in names if n not in package.FIRST]
    for name in names:
        full = f"{package.__name__}.{name}"
        if full not in _LOADED:
            _LOADED.add(full)
            importlib.import_module(full)
    return REGISTRY


def get_method(name: str) -> Method:
    """Look a method up by name or alias (case-insensitive for aliases)."""
    load_methods()
    if name in REGISTRY:
        return REGISTRY[name]
    if name.lower() in _ALIASES:
        return REGISTRY[_ALIASES[name.lower()]]
    raise SinsError(f"unknown method {name!r}{did_you_mean(name)}; `sinscli methods` "
                    "lists them")


def did_you_mean(name: str) -> str:
    """`` (did you mean 'a' or 'b'?)`` for the registered names and aliases nearest
    ``name`` (difflib's ratio ≥ 0.6), or ``""``."""
    import difflib

    names = list(load_methods()) + sorted({a for m in REGISTRY.values() for a in m.aliases})
    near = difflib.get_close_matches(str(name), names, n=3, cutoff=0.6)
    if not near:
        lower = {n.lower(): n for n in names}
        near = [lower[n] for n in difflib.get_close_matches(str(name).lower(), list(lower),
                                                            n=3, cutoff=0.6)]
    return f" (did you mean {' or '.join(map(repr, near))}?)" if near else ""


def method_names() -> list[str]:
    return list(load_methods())


def equations() -> list[str]:
    """The kinematic equations that registered methods integrate, in registry order."""
    return list(dict.fromkeys(m.equation for m in load_methods().values()))
