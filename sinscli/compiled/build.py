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

#: the modules that define kernels (imported by name: they sit in higher layers), in two
#: groups compiled at once by two processes into one extension each (the compile is
#: single-threaded: on a bare clone of two cores, 45 s in one process)
KERNEL_GROUPS = (
    ("sinscli.stream.prepare_kernels", "sinscli.integrators.picard_kernel",
     "sinscli.noise.allan_kernel"),
    ("sinscli.integrators.kernels", "sinscli.stream.fused_kernel", "sinscli.drift.jets_kernel",
     "sinscli.motion.coning_parts"),
)
KERNEL_MODULES = tuple(m for group in KERNEL_GROUPS for m in group)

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


def _source(module: str) -> Path:
    """The source file of kernel module ``module`` (found without importing it)."""
    import sinscli.compiled as compiled

    return compiled.HERE.parent.parent / (module.replace(".", "/") + ".py")


def _host_features() -> None:
    """numba's AOT codegen takes its ISA from the CPU model's name alone, where the JIT
    asks LLVM for the host's features: a virtual machine may hide some its model has
    (AVX-512 on a "skylake-avx512"), and the built code would then fault there. Patch the
    AOT codegen for this build to the JIT's feature set: the same instructions as the JIT,
    which is also what makes the two bit for bit the same."""
    from numba.core import codegen

    codegen.AOTCPUCodegen._customize_tm_features = codegen.JITCPUCodegen._get_host_cpu_features


def sources() -> dict[str, str]:
    """{kernel module: SHA-256 of its source}."""
    from sinscli.compiled import source_digest

    return {m: source_digest(_source(m)) for m in KERNEL_MODULES}


def build_group(group: int, into: Path) -> dict:
    """Compile the kernels of ``KERNEL_GROUPS[group]`` into extension ``_kernels<group>``
    in folder ``into``; returns {exported: [module.name …], seconds}."""
    os.environ["SINSCLI_KERNELS"] = "jit"
    import sinscli.compiled as compiled

    compiled._state.clear()
    modules = KERNEL_GROUPS[group]
    for name in modules:
        importlib.import_module(name)
    t0 = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")         # pycc's pending deprecation
        from numba.pycc import CC
    _release_gil_flags()
    _host_features()
    cc = CC(compiled.extension_name(group).rsplit(".", 1)[-1])
    cc.output_dir = str(into)
    cc.target_cpu = "host"
    cc.verbose = False
    exported = []
    for index, (module, name, _, spec, options) in enumerate(compiled.REGISTRY):
        if spec is None or module not in modules:
            continue
        if not options.get("nogil"):
            raise RuntimeError(f"{module}.{name} is not nogil: its entry would release the GIL")
        disp = compiled._jit(index)
        args = tuple(_numba_type(t) for t in spec)
        disp.compile(args)
        ret = disp.overloads[args].signature.return_type
        cc.export(compiled.export_name(module, name), ret(*args))(_thin(disp, len(args)))
        exported.append(f"{module}.{name}")
    cc.compile()
    return {"exported": exported, "seconds": round(time.perf_counter() - t0, 1),
            "numba": sys.modules["numba"].__version__}


def build(verbose: bool = True) -> list[Path]:
    """Compile every group, in parallel child processes, into a private folder, then move
    the extensions into place and write the stamp last: a half-made build is never used."""
    import subprocess

    import sinscli.compiled as compiled

    t0 = time.perf_counter()
    out_dir = compiled.HERE
    with tempfile.TemporaryDirectory(dir=out_dir) as tmp:
        procs = [subprocess.Popen([sys.executable, "-m", "sinscli.compiled.build", "--group",
                                   str(g), "--into", tmp], stdout=subprocess.PIPE, text=True)
                 for g in range(len(KERNEL_GROUPS))]
        results = []
        for g, proc in enumerate(procs):
            out, _ = proc.communicate()
            if proc.returncode != 0:
                for other in procs:
                    other.kill()
                raise SystemExit(f"sinscli.compiled: building group {g} failed "
                                 f"(exit {proc.returncode})")
            results.append(json.loads(out.strip().splitlines()[-1]))
        targets = []
        for g in range(len(KERNEL_GROUPS)):
            name = compiled.extension_name(g).rsplit(".", 1)[-1]
            built = next(Path(tmp).glob(name + ".*"))
            targets.append(out_dir / built.name)
            os.replace(built, targets[-1])
    stamp = {"build_tag": compiled._build_tag(), "cpu": compiled.cpu_signature(),
             "sources": sources(),
             "extensions": {m: compiled.extension_name(g) for g, group in
                            enumerate(KERNEL_GROUPS) for m in group},
             "numba": results[0]["numba"],
             "exported": [e for r in results for e in r["exported"]],
             "seconds": round(time.perf_counter() - t0, 1)}
    tmp_stamp = compiled.STAMP.with_suffix(".json.tmp")
    tmp_stamp.write_text(json.dumps(stamp, indent=1) + "\n")
    os.replace(tmp_stamp, compiled.STAMP)
    if verbose:
        print(f"sinscli.compiled: {len(stamp['exported'])} kernels built ahead of time in "
              f"{stamp['seconds']} s ({', '.join(str(r['seconds']) for r in results)} s in "
              f"{len(results)} processes) -> {', '.join(t.name for t in targets)}")
    return targets


def check() -> str | None:
    """None when the build is current, else why not."""
    import sinscli.compiled as compiled

    stamp = compiled._stamp()
    if stamp is None:
        return compiled._state.get("why")
    for module in KERNEL_MODULES:
        if stamp["sources"].get(module) != compiled.source_digest(_source(module)):
            return f"{module} changed since the build"
    return None


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m sinscli.compiled.build",
                                     description=__doc__.split("\n\n")[0])
    parser.add_argument("--check", action="store_true",
                        help="only say whether the build is current (exit 1 if not)")
    parser.add_argument("--if-stale", action="store_true",
                        help="build only when the build is missing or not current")
    parser.add_argument("--group", type=int, help=argparse.SUPPRESS)
    parser.add_argument("--into", type=Path, help=argparse.SUPPRESS)
    opts = parser.parse_args(argv)
    if opts.group is not None:          # a child of build(): one group, its report on stdout
        print(json.dumps(build_group(opts.group, opts.into)))
        return 0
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
