"""Studies on a local Dask pool against this process, whole commands as child processes.

For the Fig. 5 sweep (configs/thesis/fig5.yaml: 61 μ points x 5 methods), the
all-methods sweep (configs/thesis/all_methods.yaml: 61 x 55) and the gyro calibration
study (configs/thesis/calibration_gyro_rl28.yaml, ``runs`` raised to :data:`STUDY_RUNS`):
the wall time (and CPU time: cores used) of the whole command without ``--scheduler``
and with ``--scheduler processes`` (which may decide to run in-process: too small a job,
or no idle cores) and with the pool forced (``SINSCLI_POOL_MIN_S=0``), measured in the
same run, interleaved, medians of :data:`REPEATS`; their ratio against the targets (>= 1.7x for the large jobs, never
slower for the small one); the outputs compared byte for byte; the command's peak
memory (``os.wait4``: the largest of the command and the processes it waited for, the
Dask workers included) and each worker's own peak, as the command reports it.

Then where the serial all-methods sweep's time goes, in a child that times the phases of
the very same command: imports, the integration kernels (``advance``), the gyro records,
the slope fits, the rest of the points (attitude read-out, Python), the drift laws (in a
thread beside the points), the model fits and the writing; target: the kernels take at
least half the wall time. Timings are printed, never asserted (a shared machine).
"""

from __future__ import annotations

import hashlib
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
THESIS = REPO / "configs" / "thesis"
REPEATS = 3
#: runs per method x case of the study (200 in the config: under a second, in-process)
STUDY_RUNS = 5000
JOBS = (
    ("Fig. 5 sweep (fig5.yaml)", ["sweep-coning", "-c", THESIS / "fig5.yaml"],
     ["out.parquet", "out.fits.yaml"], None),
    ("all-methods sweep (all_methods.yaml)", ["sweep-coning", "-c", THESIS / "all_methods.yaml"],
     ["out.parquet", "out.fits.yaml"], 1.7),
    (f"gyro calibration study (runs={STUDY_RUNS})",
     ["calibrate", "--study", "-c", THESIS / "calibration_gyro_rl28.yaml", "--seed", "1",
      "--set", f"runs={STUDY_RUNS}"], ["out.parquet", "out.summary.yaml"], 1.7),
)
_POOL = re.compile(r"pool ready after ([0-9.]+) s .*workers' peak memory ([0-9., ]+) MB")


def _command(argv, folder: Path, extra=(), **env) -> dict:
    """Run ``sinscli argv -o out.parquet`` in ``folder``: wall (s), peak RSS (MB, wait4),
    the pool's start-up and workers' peaks from its report line, the outputs' digests."""
    env = dict(os.environ, PYTHONPATH=str(REPO), **env)
    cmd = [sys.executable, "-m", "sinscli", *map(str, argv), *extra, "-o", "out.parquet",
           "--force"]
    t0 = time.perf_counter()
    proc = subprocess.Popen(cmd, cwd=folder, env=env, stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE)
    err = proc.stderr.read().decode()
    _, status, use = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - t0
    proc.returncode = os.waitstatus_to_exitcode(status)
    if proc.returncode:
        raise RuntimeError(f"{' '.join(map(str, cmd))} failed:\n{err}")
    m = _POOL.search(err)
    line = next((ln for ln in err.splitlines() if ": ran " in ln), "")
    return {"wall": wall, "rss": use.ru_maxrss / 1024, "line": line,
            "cpu": use.ru_utime + use.ru_stime,
            "start": float(m[1]) if m else None,
            "workers": [float(x) for x in m[2].split(",")] if m else []}


def _digests(folder: Path, names) -> dict:
    return {n: hashlib.sha256((folder / n).read_bytes()).hexdigest() for n in names}


def _compare(name, argv, files, target) -> None:
    runs = {"serial": [], "processes": [], "pool forced": []}
    same = True
    pool = ["--scheduler", "processes"]
    with tempfile.TemporaryDirectory() as d:
        a, b, c = Path(d) / "serial", Path(d) / "processes", Path(d) / "forced"
        for x in (a, b, c):
            x.mkdir()
        for _ in range(REPEATS):                      # interleaved: load drifts alike
            runs["serial"].append(_command(argv, a))
            runs["processes"].append(_command(argv, b, pool))
            runs["pool forced"].append(_command(argv, c, pool, SINSCLI_POOL_MIN_S="0"))
            same = same and _digests(a, files) == _digests(b, files) == _digests(c, files)
    t_s = statistics.median(r["wall"] for r in runs["serial"])
    t_p = statistics.median(r["wall"] for r in runs["processes"])
    t_f = statistics.median(r["wall"] for r in runs["pool forced"])
    ratio = t_s / t_p
    verdict = (f"target >= {target}x: {'met' if ratio >= target else 'NOT met'}" if target
               else f"target: not slower ({'met' if ratio >= 0.95 else 'NOT met'}, 5% noise)")
    print(f"{name}: serial {t_s:6.2f} s, processes {t_p:6.2f} s -> {ratio:4.2f}x "
          f"(median of {REPEATS}, whole command) {verdict}; outputs identical: {same}")
    print(f"  the pool forced (SINSCLI_POOL_MIN_S=0, whatever the size and the machine's "
          f"load): {t_f:6.2f} s -> {t_s / t_f:4.2f}x")
    pooled = [r for r in runs["processes"] if r["start"] is not None]
    last = (pooled or runs["processes"])[-1]
    print(f"  processes: the pool ran {len(pooled)} of {REPEATS} times; "
          f"{last['line'].split(': ', 1)[-1]}")
    for key, rs in runs.items():
        cpu = statistics.median(r["cpu"] for r in rs)
        print(f"  {key}: CPU {cpu:.2f} s (the command and its workers, wait4) = "
              f"{cpu / statistics.median(r['wall'] for r in rs):.2f} cores used on average")
    starts = [r["start"] for r in runs["pool forced"] if r["start"] is not None]
    if starts:
        s = statistics.median(starts)
        print(f"  pool start-up (cluster and workers' imports and kernels) {s:.2f} s = "
              f"{s / t_f:.0%} of the forced pool's wall")
    rss_s = statistics.median(r["rss"] for r in runs["serial"])
    rss_p = statistics.median(r["rss"] for r in runs["pool forced"])
    workers = runs["pool forced"][-1]["workers"]
    print(f"  peak RSS (wait4: the largest of the command and its waited-for descendants): "
          f"serial {rss_s:.0f} MB, pool forced {rss_p:.0f} MB; the workers' own peaks "
          f"{', '.join(f'{w:.0f}' for w in workers) or '-'} MB (sum with the command: "
          f"<= {rss_p + sum(workers):.0f} MB)")


#: run in a child: the serial all-methods command with its phases timed
PHASES = r"""
import importlib, sys, threading, time, collections
t_start = time.perf_counter()
T = collections.defaultdict(float)

def wrap(mod, name, key):
    real = getattr(mod, name)
    def timed(*a, **k):
        t0 = time.perf_counter()
        try:
            return real(*a, **k)
        finally:
            T[key, threading.current_thread().name == "MainThread"] += time.perf_counter() - t0
    setattr(mod, name, timed)

import sinscli.cli.main
for m in ("sinscli.drift.sweep", "sinscli.drift.measure", "sinscli.motion", "sinscli.io"):
    importlib.import_module(m)
T["imports", True] = time.perf_counter() - t_start
sw = sys.modules["sinscli.drift.sweep"]
wrap(importlib.import_module("sinscli.integrators.integrate"), "advance", "kernels")
wrap(sys.modules["sinscli.motion"], "gyro_samples", "gyro records")
wrap(sys.modules["sinscli.drift.measure"], "fit_slope", "slope fits")
wrap(sw, "sweep_point", "points")
wrap(sw, "_laws", "laws")
wrap(sw, "fit_models", "model fits")
import sinscli.io as io
wrap(io, "write_table", "writing")
wrap(io, "write_yaml_artefact", "writing")
sys.argv = ["sinscli", *sys.argv[1:]]
try:
    sinscli.cli.main.main()
except SystemExit:
    pass
T["total", True] = time.perf_counter() - t_start
print(repr(dict(T)))
"""


def _phases() -> None:
    env = dict(os.environ, PYTHONPATH=str(REPO))
    with tempfile.TemporaryDirectory() as d:
        t0 = time.perf_counter()
        res = subprocess.run([sys.executable, "-c", PHASES, "sweep-coning", "-c",
                              str(THESIS / "all_methods.yaml"), "-o", "out.parquet", "-q"],
                             cwd=d, env=env, capture_output=True, text=True)
        wall = time.perf_counter() - t0
    if res.returncode:
        raise RuntimeError(res.stderr)
    t = eval(res.stdout.strip().splitlines()[-1])         # our own child's repr
    main = {k: v for (k, here), v in t.items() if here}
    side = {k: v for (k, here), v in t.items() if not here}
    kernels = main.get("kernels", 0.0)
    rest_points = main["points"] - kernels - main.get("gyro records", 0) - main.get("slope fits", 0)
    named = (main["imports"] + main["points"] + main.get("model fits", 0)
             + main.get("writing", 0))
    print(f"serial all-methods sweep, whole command {wall:.2f} s (child's own clock "
          f"{main['total']:.2f} s): kernels {kernels:.2f} s = {kernels / wall:.0%} of the "
          f"wall (target >= 50%: {'met' if kernels >= wall / 2 else 'NOT met'})")
    print(f"  the rest: interpreter + imports {main['imports'] + wall - main['total']:.2f} s, "
          f"gyro records {main.get('gyro records', 0):.2f} s, slope fits "
          f"{main.get('slope fits', 0):.2f} s, the points' other work (attitude read-out, "
          f"windows, Python) {rest_points:.2f} s, model fits {main.get('model fits', 0):.2f} s, "
          f"writing {main.get('writing', 0):.2f} s, the rest (store, law waits, "
          f"assembling) {main['total'] - named:.2f} s")
    print(f"  beside, in a thread: the drift laws {side.get('laws', 0):.2f} s "
          f"(their time in the points' thread's wall shows as GIL contention)")


def main() -> None:
    from sinscli.distributed.scheduler import local_cores

    print(f"{local_cores()} worker process(es) on {os.cpu_count()} core(s); load average "
          f"{os.getloadavg()[0]:.2f} at the start (other work on the machine skews the times)")
    with tempfile.TemporaryDirectory() as d:
        _command(JOBS[0][1], Path(d))                           # warm the kernel cache
    for name, argv, files, target in JOBS:
        _compare(name, argv, files, target)
    _phases()
    print(f"load average {os.getloadavg()[0]:.2f} at the end")


if __name__ == "__main__":
    main()
