"""The compiled kernels: built ahead of time at install, numba's JIT only as a fallback.

Every kernel is written once, in Python, for numba, and decorated with :func:`kernel`.
``python -m sinscli.compiled.build`` (run by ``make venv``) compiles the kernels that
Python calls (those given an argument ``spec``) into two extension modules,
``sinscli/compiled/_kernels0`` and ``_kernels1``, with numba's ahead-of-time compiler and
the same options
as the JIT, for this machine's CPU, beside a stamp (``_kernels.json``) naming the sources'
SHA-256, the CPU's feature flags and the Python it was built for. A process that finds
a valid build imports it alone: numba is never imported (0.3 s) and nothing is compiled
or loaded from numba's cache (0.55 s of first-call set-up), so a command starts in the
time of numpy and pyarrow.

A kernel falls back to numba's JIT (compiled on first use and cached, as before:
:mod:`sinscli.numba_cache`), bit for bit the same code, when

- there is no build, it was made for other sources, another CPU or another Python, or
  ``SINSCLI_KERNELS=jit`` is set (the build itself, tests that compare the two);
- a call's arguments are not those the kernel was built for (dtype, dimensions,
  contiguity: numba's AOT entry points do not check them, so :mod:`.guard` does, before
  every call).

``SINSCLI_KERNELS=aot`` refuses the fallback instead (RuntimeError naming the reason):
the tests use it to prove that a command runs on the build alone.
"""

from __future__ import annotations

import hashlib
import importlib
import json
import os
import sys
import sysconfig
from pathlib import Path

HERE = Path(__file__).resolve().parent
STAMP = HERE / "_kernels.json"

#: every decorated function, in decoration order: (module, name, py function, spec, options)
REGISTRY: list[tuple[str, str, object, tuple | None, dict]] = []
#: the public object (AOT guard, plain function or dispatcher) -> its registry index
_PUBLIC: dict[int, int] = {}
_state: dict = {}


def mode() -> str:
    """``auto`` (default), ``jit`` or ``aot``, from ``SINSCLI_KERNELS``."""
    raw = os.environ.get("SINSCLI_KERNELS", "auto")
    value = raw.strip().lower() or "auto"
    if value not in ("auto", "jit", "aot"):
        from sinscli.errors import ConfigError

        raise ConfigError(f"SINSCLI_KERNELS={raw!r}: use auto, jit or aot (or leave it unset)")
    return value


def cpu_signature() -> str:
    """What the built code depends on in the CPU: the feature flags (x86 ``flags``, Arm
    ``Features``) of /proc/cpuinfo's first processor, else the platform's names."""
    try:
        with open("/proc/cpuinfo", encoding="ascii", errors="replace") as fh:
            for line in fh:
                key = line.split(":", 1)[0].strip().lower()
                if key in ("flags", "features"):
                    flags = " ".join(sorted(line.split(":", 1)[1].split()))
                    return hashlib.sha256(flags.encode()).hexdigest()[:16]
    except OSError:
        pass
    import platform

    return f"{platform.machine()}-{platform.processor()}"


def source_digest(path: str | os.PathLike) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def _build_tag() -> str:
    return f"{sys.implementation.cache_tag}-{sysconfig.get_config_var('EXT_SUFFIX')}"


def _stamp() -> dict | None:
    """The build's stamp, or None with the reason kept in ``_state['why']``."""
    if "stamp" not in _state:
        stamp, why = None, None
        try:
            stamp = json.loads(STAMP.read_text())
        except (OSError, ValueError):
            why = "no ahead-of-time build (python -m sinscli.compiled.build)"
        if stamp is not None:
            if stamp.get("build_tag") != _build_tag():
                why, stamp = f"the build is for {stamp.get('build_tag')}, not this Python", None
            elif stamp.get("cpu") != cpu_signature():
                why, stamp = "the build is for another CPU", None
        _state["stamp"], _state["why"] = stamp, why
    return _state["stamp"]


def extension_name(group: int) -> str:
    """The extension module that holds the kernels of build group ``group``."""
    return f"sinscli.compiled._kernels{group}"


def _module(module: str):
    """The built extension holding kernel module ``module``'s kernels, or None (the
    reason in ``_state['why']``). Each extension is imported when first needed."""
    if mode() == "jit":
        _state["why"] = "SINSCLI_KERNELS=jit"
        return None
    stamp = _stamp()
    if stamp is None:
        return None
    name = stamp.get("extensions", {}).get(module)
    if name is None:
        _state["why"] = f"the build has no kernels of {module}"
        return None
    key = ("module", name)
    if key not in _state:
        try:
            _state[key] = importlib.import_module(name)
        except ImportError as exc:
            _state["why"], _state[key] = f"the build does not load ({exc})", None
    return _state[key]


def _module_current(module: str, file: str) -> bool:
    """Whether the build was made from this source file as it is now."""
    key = ("current", module)
    if key not in _state:
        stamp = _stamp() or {}
        built = stamp.get("sources", {}).get(module)
        ok = built is not None and built == source_digest(file)
        if not ok and built is not None:
            _state["why"] = f"{module} changed since the build"
        _state[key] = ok
    return _state[key]


def export_name(module: str, name: str) -> str:
    """The extension's symbol for kernel ``module.name``."""
    return f"{module.rsplit('.', 1)[-1]}__{name.lstrip('_')}"


def kernel(spec: tuple[str, ...] | None = None, **options):
    """Decorate a numba kernel written in Python.

    Parameters
    ----------
    spec : tuple of str, optional
        The argument types of a kernel Python calls, one per argument: ``f8``, ``i8``,
        ``b1``, ``UniTuple(f8,9)``, or a C-contiguous array ``f8[::1]``, ``i8[::1]``,
        ``f8[:,::1]`` … (the return type is numba's inference). Without ``spec`` the
        function is a helper that only kernels call: it is compiled into them.
    **options
        numba.njit's options (``nogil``, ``fastmath``, ``cache`` …), used by the JIT and
        by the build alike.

    Returns
    -------
    The built kernel behind its argument guard, when the build serves this module; else
    numba's dispatcher (JIT). A helper of a built module is returned as the plain Python
    function, turned into a dispatcher only if a fallback needs it.
    """
    def decorate(fn):
        module = fn.__module__
        file = sys.modules[module].__file__
        REGISTRY.append((module, fn.__name__, fn, spec, options))
        index = len(REGISTRY) - 1
        built = _module(module)
        if built is not None and _module_current(module, file):
            if spec is None:
                public = fn
            else:
                from sinscli.compiled.guard import guarded

                public = guarded(getattr(built, export_name(module, fn.__name__)), spec,
                                 lambda: _fallback(index))
        else:
            if mode() == "aot":
                raise RuntimeError(f"SINSCLI_KERNELS=aot but {module}.{fn.__name__} has no "
                                   f"usable build: {_state.get('why')}")
            public = _jit(index)
        _PUBLIC[id(public)] = index
        return public
    return decorate


def _jit(index: int):
    """numba's dispatcher of registry entry ``index`` (made once)."""
    key = ("jit", index)
    if key not in _state:
        import numba as nb

        _, _, fn, _, options = REGISTRY[index]
        _state[key] = nb.njit(**options)(fn)
    return _state[key]


def _fallback(index: int):
    """The JIT form of a built kernel whose call the build cannot take: every registered
    function becomes a dispatcher and every kernel module's reference to one is pointed
    at it, so that numba finds dispatchers wherever a kernel calls another."""
    module, name, _, _, _ = REGISTRY[index]
    if mode() == "aot":
        raise RuntimeError(f"SINSCLI_KERNELS=aot but {module}.{name} was called with "
                           "arguments its build does not take")
    # every kernel module imported so far (a module imported after a fallback is pointed
    # at dispatchers by the next one); a module may hold another's kernels by name
    done = _state.setdefault("jitted", set())
    modules = {entry[0] for entry in REGISTRY}
    if modules - done:
        dispatchers = {i: _jit(i) for i in range(len(REGISTRY))}
        for mod_name in modules:
            space = vars(sys.modules[mod_name])
            for attr, value in list(space.items()):
                i = _PUBLIC.get(id(value))
                if i is not None:
                    space[attr] = dispatchers[i]
        done.update(modules)
    return _jit(index)


def status() -> dict:
    """How the kernels run in this process: ``{'mode', 'built', 'why'}`` — built: a
    current build serves (for ``-v`` and the tests)."""
    if mode() == "jit":
        _state["why"] = "SINSCLI_KERNELS=jit"
    built = mode() != "jit" and _stamp() is not None and not any(
        key[0] == "current" and not ok for key, ok in _state.items() if isinstance(key, tuple))
    return {"mode": mode(), "built": built, "why": _state.get("why")}
