"""Argument checks in front of an ahead-of-time built kernel.

numba's AOT entry points convert their arguments without checking them: a strided array
is read as if contiguous, an int64 array as float64 bits (measured). :func:`guarded`
checks every argument against the kernel's spec before the call and hands a call that
does not match to the JIT instead, which specialises on what it is given.

A spec token is ``f8``, ``i8``, ``b1``, ``UniTuple(T,n)`` or a C-contiguous array
``f8[::1]``, ``i8[:,::1]`` … (:func:`parse`).
"""

from __future__ import annotations

import re

import numpy as np

_SCALARS = {
    "f8": (float, np.floating),
    "i8": (int, np.integer),
    "b1": (bool, np.bool_),
}
_DTYPES = {"f8": np.dtype(np.float64), "i8": np.dtype(np.int64), "b1": np.dtype(np.bool_)}
_ARRAY = re.compile(r"^(f8|i8|b1)\[((?::,)*)::1\]$")
_TUPLE = re.compile(r"^UniTuple\((f8|i8|b1),\s*(\d+)\)$")


def parse(token: str) -> tuple:
    """``('array', dtype, ndim)``, ``('scalar', kind)`` or ``('tuple', kind, n)``."""
    token = token.replace(" ", "")
    m = _ARRAY.match(token)
    if m:
        return ("array", m.group(1), m.group(2).count(",") + 1)
    m = _TUPLE.match(token)
    if m:
        return ("tuple", m.group(1), int(m.group(2)))
    if token in _SCALARS:
        return ("scalar", token)
    raise ValueError(f"kernel spec {token!r}: expected f8, i8, b1, UniTuple(T,n) or a "
                     "C-contiguous array such as f8[:,::1]")


def _scalar_ok(kind: str, value) -> bool:
    # a bool is an int to Python, not to numba: it would pick another specialisation
    if kind != "b1" and isinstance(value, (bool, np.bool_)):
        return False
    if kind == "f8" and isinstance(value, (int, np.integer)):
        return False
    return isinstance(value, _SCALARS[kind])


def _checker(token: str):
    what = parse(token)
    if what[0] == "array":
        dtype, ndim = _DTYPES[what[1]], what[2]

        def ok(a):
            return (type(a) is np.ndarray and a.dtype == dtype and a.ndim == ndim
                    and a.flags.c_contiguous and a.flags.aligned)
    elif what[0] == "tuple":
        kind, n = what[1], what[2]

        def ok(a):
            return type(a) is tuple and len(a) == n and all(_scalar_ok(kind, v) for v in a)
    else:
        kind = what[1]

        def ok(a):
            return _scalar_ok(kind, a)
    return ok


def guarded(built, spec: tuple[str, ...], fallback):
    """``built`` behind the checks of ``spec``; a call that fails them goes to
    ``fallback()`` (a function returning the JIT dispatcher)."""
    checks = tuple(_checker(t) for t in spec)
    n = len(checks)

    def call(*args):
        if len(args) == n and all(c(a) for c, a in zip(checks, args)):
            return built(*args)
        return fallback()(*args)

    call.__name__ = getattr(built, "__name__", "kernel")
    call.__doc__ = getattr(built, "__doc__", None)
    call.built = built
    call.spec = spec
    return call
