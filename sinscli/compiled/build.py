"""``python -m sinscli.compiled.build``: compile every kernel Python calls, ahead of time.

Builds ``sinscli/compiled/_kernels`` (an extension module that needs numpy only) with
numba's AOT compiler (:mod:`numba.pycc`) for this machine's CPU, and its stamp
``_kernels.json`` (see :mod:`sinscli.compiled`). Each exported entry is a thin wrapper
around the kernel's own numba dispatcher, so the kernel is compiled with its own JIT
options (``fastmath`` …) and gives the JIT's results bit for bit; the entry releases the
GIL, as the JIT's ``nogil`` kernels do, so that the stream's reading and writing threads
run beside it. ``make venv`` runs it; ``--check`` only says whether the build is current.
"""

from __future__ import annotations

import argparse
import importlib
import json
import os
import sys
import tempfile
import time
import warnings
from pathlib import Path

#: the modules that define kernels (imported by name: they sit in higher layers)
KERNEL_MODULES = (
    "sinscli.stream.prepare_kernels",
    "sinscli.integrators.picard_kernel",
    "sinscli.integrators.kernels",
    "sinscli.stream.fused_kernel",
    "sinscli.noise.allan_kernel",
    "sinscli.drift.jets_kernel",
    "sinscli.motion.coning_parts",
)


def _numba_type(token: str):
    from numba import types

    from sinscli.compiled.guard import parse

    what = parse(token)
    base = {"f8": types.float64, "i8": types.int64, "b1": types.boolean}
    if what[0] == "array":
        return types.Array(base[what[1]], what[2], "C")
    if what[0] == "tuple":
        return types.UniTuple(base[what[1]], what[2])
    return base[what[1]]


def _thin(target, n: int):
    """def entry(a0, …): return target(a0, …) — compiled by pycc around the dispatcher."""
    names = ", ".join(f"a{i}" for i in range(n))
    space = {"target": target}
    exec(f"def entry({names}):\n    return target({names})\n", space)
    return space["entry"]


def _release_gil_flags():
    """numba's pycc compiles its entries with default Flags, which keep the GIL: patch
    its Flags class for this build so that the entries release it (the kernels are all
    ``nogil``, checked before)."""
    import numba.pycc.compiler as pycc_compiler
    from numba.core.compiler import Flags

    class ReleaseGil(Flags):
        def __init__(self, *args, **kwargs):
            super().__init__(*args, **kwargs)
            self.release_gil = True

    pycc_compiler.Flags = ReleaseGil


def sources() -> dict[str, str]:
    """{kernel module: SHA-256 of its source}."""
    from sinscli.compiled import source_digest

    return {m: source_digest(sys.modules[m].__file__) for m in KERNEL_MODULES}


def build(verbose: bool = True) -> Path:
    """Compile the extension beside this file; returns its path."""
    os.environ["SINSCLI_KERNELS"] = "jit"
    import sinscli.compiled as compiled

    compiled._state.clear()
    for name in KERNEL_MODULES:
        importlib.import_module(name)
    t0 = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")         # pycc's pending deprecation
        from numba.pycc import CC
    _release_gil_flags()
    out_dir = compiled.HERE
    cc = CC(compiled.MODULE.rsplit(".", 1)[-1])
    cc.output_dir = str(out_dir)
    cc.target_cpu = "host"
    cc.verbose = False
    exported = []
    for index, (module, name, _, spec, options) in enumerate(compiled.REGISTRY):
        if spec is None:
            continue
        if not options.get("nogil"):
            raise RuntimeError(f"{module}.{name} is not nogil: its entry would release the GIL")
        disp = compiled._jit(index)
        args = tuple(_numba_type(t) for t in spec)
        disp.compile(args)
        ret = disp.overloads[args].signature.return_type
        cc.export(compiled.export_name(module, name), ret(*args))(_thin(disp, len(args)))
        exported.append(f"{module}.{name}")
    # compile into a private folder, then move into place: a half-written build is never seen
    with tempfile.TemporaryDirectory(dir=out_dir) as tmp:
        cc.output_dir = tmp
        cc.compile()
        built = next(Path(tmp).glob(cc.name + ".*"))
        target = out_dir / built.name
        os.replace(built, target)
    stamp = {"build_tag": compiled._build_tag(), "cpu": compiled.cpu_signature(),
             "sources": sources(), "numba": sys.modules["numba"].__version__,
             "exported": exported, "seconds": round(time.perf_counter() - t0, 1)}
    tmp_stamp = compiled.STAMP.with_suffix(".json.tmp")
    tmp_stamp.write_text(json.dumps(stamp, indent=1) + "\n")
    os.replace(tmp_stamp, compiled.STAMP)
    if verbose:
        print(f"sinscli.compiled: {len(exported)} kernels built ahead of time in "
              f"{stamp['seconds']} s -> {target.name}")
    return target


def check() -> str | None:
    """None when the build is current, else why not."""
    import sinscli.compiled as compiled

    stamp = compiled._stamp()
    if stamp is None:
        return compiled._state.get("why")
    for module in KERNEL_MODULES:
        spec = importlib.util.find_spec(module)
        if stamp["sources"].get(module) != compiled.source_digest(spec.origin):
            return f"{module} changed since the build"
    return None


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m sinscli.compiled.build",
                                     description=__doc__.split("\n\n")[0])
    parser.add_argument("--check", action="store_true",
                        help="only say whether the build is current (exit 1 if not)")
    parser.add_argument("--if-stale", action="store_true",
                        help="build only when the build is missing or not current")
    opts = parser.parse_args(argv)
    if opts.check or opts.if_stale:
        why = check()
        if why is None:
            print("sinscli.compiled: the ahead-of-time build is current")
            return 0
        if opts.check:
            print(f"sinscli.compiled: {why}")
            return 1
    build()
    return 0


if __name__ == "__main__":
    sys.exit(main())
