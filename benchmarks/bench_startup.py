"""Start-up: fresh processes of the commands a user types first, beside the imports every
one of them needs.

Baseline in the same run: ``python -c "import numpy, pyarrow.parquet"`` (what reading a
record needs at the least). Targets (issue 21): a fresh ``sinscli integrate`` of a
1,000-sample record within 2× the baseline; ``info`` (on that record), ``methods`` and
``--help`` within 1.5×. Every figure is the median of ``REPEATS`` fresh processes, run in
turn (baseline, then each command) so that a busy spell falls on all of them alike; peak
RSS from ``wait4``. The kernels run from the ahead-of-time build (``SINSCLI_KERNELS=aot``
refuses a JIT fallback, so a figure is never a compile); the JIT's first call, with
numba's cache warm and with it empty, is printed beside for comparison.
"""

from __future__ import annotations

import os
import shutil
import statistics
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
REPO = HERE.parent
SINSCLI = Path(sys.executable).with_name("sinscli")
REPEATS = 7


def _child(cmd, env=None) -> tuple[float, float]:
    sys.path.insert(0, str(HERE))
    from timing import child

    return child(cmd, env)


def main() -> None:
    import sinscli.compiled as compiled

    work = Path(tempfile.mkdtemp(prefix="sinscli-bench-start-"))
    rec = work / "rec.parquet"
    _child([str(SINSCLI), "simulate", "motion", "-c", str(REPO / "configs/thesis/fig4.yaml"),
            "--set", "duration=0.5", "--set", "sample_interval=0.0005", "--set",
            "gyro_kind=increment", "-o", str(rec), "-q"])
    aot = {**os.environ, "SINSCLI_KERNELS": "aot"}
    runs = {
        "baseline": [sys.executable, "-c", "import numpy, pyarrow.parquet"],
        "python -c pass": [sys.executable, "-c", "pass"],
        "sinscli --help": [str(SINSCLI), "--help"],
        "sinscli methods": [str(SINSCLI), "methods"],
        "sinscli info": [str(SINSCLI), "info", str(rec)],
        "sinscli integrate": [str(SINSCLI), "integrate", str(rec), "-m", "SAKS3h4",
                              "--initial", "truth", "-o", str(work / "a.parquet"), "--force",
                              "-q"],
    }
    built = compiled.status()
    print(f"kernels: {'built ahead of time' if built['built'] else 'JIT: ' + str(built['why'])}")
    times = {k: [] for k in runs}
    peaks = {k: 0.0 for k in runs}
    for _ in range(REPEATS):
        for name, cmd in runs.items():
            wall, peak = _child(cmd, env=aot if built["built"] else None)
            times[name].append(wall)
            peaks[name] = max(peaks[name], peak)
    base = statistics.median(times["baseline"])
    targets = {"sinscli integrate": 2.0, "sinscli info": 1.5, "sinscli methods": 1.5,
               "sinscli --help": 1.5}
    print(f"{'fresh process (1,000-sample record)':<38} {'median':>9} {'ratio':>7}  peak RSS")
    for name in runs:
        med = statistics.median(times[name])
        target = targets.get(name)
        verdict = (f"  (target ≤ {target:g}x: {'met' if med <= target * base else 'NOT met'})"
                   if target else "  (baseline)" if name == "baseline" else "")
        label = 'python -c "import numpy, pyarrow.parquet"' if name == "baseline" else name
        print(f"{label:<38} {med * 1e3:7.0f} ms {med / base:6.2f}x  {peaks[name]:5.0f} MB"
              f"{verdict}")
    # the JIT for comparison: numba's cache warm (a second call), then empty (a compile)
    jit = {**os.environ, "SINSCLI_KERNELS": "jit"}
    cache = work / "numba-cache"
    cold = {**jit, "NUMBA_CACHE_DIR": str(cache)}
    first, _ = _child(runs["sinscli integrate"], env=cold)
    warm = statistics.median(_child(runs["sinscli integrate"], env=cold)[0] for _ in range(3))
    print(f"the same integrate on numba's JIT instead: {warm * 1e3:.0f} ms with its cache "
          f"warm ({warm / base:.2f}x), {first:.1f} s with it empty (a first call's compile, "
          "which the build does once at install)")
    shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
