"""`make bench`: run every benchmarks/bench_*.py module's main(), each in a fresh process.

Benchmarks print figures and ratios against a baseline measured in the same process;
they never assert timings (that would be flaky on a shared machine). Each module runs in
a process of its own: Linux keeps a process's peak memory across exec, so a child started
by a benchmark that an earlier one had grown (pyins, the numpy Allan baseline: GBs) would
report that peak as its own. ``python benchmarks/run.py stream startup`` runs only those.
"""

from __future__ import annotations

import importlib.util
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent


def _run_one(path: Path) -> None:
    spec = importlib.util.spec_from_file_location(path.stem, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    module.main()


def main() -> int:
    if sys.argv[1:2] == ["--one"]:
        _run_one(Path(sys.argv[2]))
        return 0
    only = sys.argv[1:]
    failed = []
    for path in sorted(HERE.glob("bench_*.py")):
        if only and path.stem not in only and path.stem[6:] not in only:
            continue
        print(f"\n=== {path.stem} ===", flush=True)
        if subprocess.run([sys.executable, __file__, "--one", str(path)]).returncode != 0:
            failed.append(path.stem)
    if failed:
        print(f"\nfailed: {', '.join(failed)}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
