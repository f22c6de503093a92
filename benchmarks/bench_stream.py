"""`sinscli integrate` end to end on a 1-hour 2 kHz record (streamed), beside its own
kernel and pyins.

Every figure is measured in this run, by child processes (wall time and the child's own
peak RSS from ``wait4``), medians of repeats:

- `sinscli integrate` Parquet in → attitude Parquet out with the default columns
  (SAKS3h4, ``--initial truth``: time, quaternion, angles, errors against truth) on
  7.2 M gyro increments made by `sinscli simulate motion`, a fresh process each time:
  samples/s, against
  - the kernel alone on the same increments, in memory, in a warm process (the
    ``poisson_picard_into`` call the pipeline makes; target: end to end ≥ 0.4× its rate),
  - pyins 1.0.1 on the same record (target ≥ 25×; pyins installed by
    ``peers/pyins_peer.py`` into its own venv, skipped with the reason when it cannot be);
- peak RSS on that record (target ≤ 400 MB) and on a record twice as long (growth < 10 %);
- where a fresh process's time goes: start-up (imports) against the run, and the CPU
  seconds of each stage (reading, integrating, output columns, encoding and writing),
  which overlap on two cores;
- a whole-history stage, ``--coning-compensation`` (a pass of the gyros for the coning
  estimates, one for the cone axis, then the one that writes), on a tenth of the record:
  its time against the plain run's on that record, and its peak RSS there and on a record
  twice as long;
- the kernels with the package folder and ~/.cache read-only (a bind mount in a private
  mount namespace, where the machine allows one).

Records live in ``build/bench/stream/`` (made once; delete the folder to remake them).
``SINSCLI_BENCH_HOURS=0.1`` runs on a shorter record.
"""

from __future__ import annotations

import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
REPO = HERE.parent
SINSCLI = Path(sys.executable).with_name("sinscli")
DIR = REPO / "build" / "bench" / "stream"
RATE_HZ = 2000


def _child(cmd, env=None) -> tuple[float, float]:
    sys.path.insert(0, str(HERE))
    from timing import child

    return child(cmd, env)


def record(hours: float) -> Path:
    """The thesis coning (fig4.yaml's motion) as 2 kHz increments with truth."""
    DIR.mkdir(parents=True, exist_ok=True)
    path = DIR / f"coning_{hours:g}h_{RATE_HZ}hz.parquet"
    if not path.exists():
        print(f"making {path.name} with sinscli simulate motion ...", flush=True)
        _child([str(SINSCLI), "simulate", "motion", "-c", str(REPO / "configs/thesis/fig4.yaml"),
                "--set", f"duration={hours * 3600:g}", "--set", f"sample_interval={1 / RATE_HZ}",
                "--set", "gyro_kind=increment", "-o", str(path), "-q"])
    return path


def integrate_cmd(src: Path, out: Path) -> list[str]:
    return [str(SINSCLI), "integrate", str(src), "-m", "SAKS3h4", "--initial", "truth", "-o",
            str(out), "--force", "-q"]


def end_to_end(src: Path, repeats: int = 3, extra=()) -> tuple[float, float]:
    """(median wall s, peak RSS MB) of fresh runs writing a new output each time (the last
    run's file is removed before, untimed: replacing it would add the file system's
    freeing of its blocks, ~0.12 s for 230 MB, to the figure)."""
    out = DIR / "attitude.parquet"
    runs = []
    for _ in range(repeats):
        out.unlink(missing_ok=True)
        runs.append(_child([*integrate_cmd(src, out), *extra]))
    return statistics.median(w for w, _ in runs), max(m for _, m in runs)


_WARM = """
import sys, time
from sinscli.cli.main import cli
argv = sys.argv[1:]
times = []
for _ in range(3):
    t0 = time.perf_counter()
    try:
        cli.main(argv, standalone_mode=False)
    except SystemExit:
        pass
    times.append(time.perf_counter() - t0)
print(' '.join(f'{x:.6f}' for x in times))
"""


def first_call(src: Path, env=None) -> tuple[float, float]:
    """(first call in a fresh process, the median of the next two in that process), s —
    interpreter start-up and imports included in the first."""
    out = Path(tempfile.mkdtemp()) / "a.parquet"
    t0 = time.perf_counter()
    res = subprocess.run([sys.executable, "-c", _WARM, *integrate_cmd(src, out)[1:]],
                         capture_output=True, text=True, env=env, check=True)
    total = time.perf_counter() - t0
    inner = [float(x) for x in res.stdout.split()]
    # the fresh call: the whole child's time less what its later two calls took
    fresh = total - inner[1] - inner[2]
    return fresh, statistics.median(inner[1:])


def read_only_cache(src: Path) -> str:
    """The fresh-process figure with the package folder (where numba keeps its cache) and
    the user cache folder mounted read-only: the kernels must still work."""
    pkg = REPO / "sinscli"
    user = Path.home() / ".cache"
    script = (f"mount --bind {pkg} {pkg} && mount -o remount,bind,ro {pkg} && "
              + (f"mount --bind {user} {user} && mount -o remount,bind,ro {user} && "
                 if user.is_dir() else "")
              + f"{sys.executable} -c \"{_WARM}\" " + " ".join(integrate_cmd(src, DIR / "ro.parquet")[1:]))
    lines = []
    for attempt in ("first fresh process", "second fresh process"):
        t0 = time.perf_counter()
        res = subprocess.run(["unshare", "-m", "sh", "-c", script], capture_output=True, text=True)
        total = time.perf_counter() - t0
        if res.returncode != 0:
            return f"read-only cache: not measured ({(res.stderr.strip().splitlines() or ['?'])[-1]})"
        inner = [float(x) for x in res.stdout.split()]
        lines.append(f"{attempt}: {total - inner[1] - inner[2]:.3f} s, warm "
                      f"{statistics.median(inner[1:]):.3f} s")
    return "read-only cache (package and ~/.cache read-only): " + "; ".join(lines)


_KERNEL = """
import sys, time, statistics
import numpy as np, pyarrow.parquet as pq
from sinscli.integrators.picard_kernel import poisson_picard_into
from sinscli.integrators import polynomial as poly
t = pq.read_table(sys.argv[1], columns=["gyro_x", "gyro_y", "gyro_z"])
g = np.stack([t.column(c).to_numpy() for c in ("gyro_x", "gyro_y", "gyro_z")], axis=1)
s = 3                                       # SAKS3h4: three increments per update
M = len(g) // s
v = np.ascontiguousarray(g[:M * s].reshape(M, s, 3))
L = np.ascontiguousarray(poly.as_array(poly.increment_fit(3)), dtype=np.float64)
out = np.empty((M + 1, 3, 3))
eye = np.eye(3)
times = []
for _ in range(5):
    t0 = time.perf_counter()
    poisson_picard_into(v, L, 4, eye, eye, True, out)
    times.append(time.perf_counter() - t0)
print(statistics.median(times), M * s)
"""


def kernel_only(src: Path) -> tuple[float, int]:
    """(median s, samples) of the SAKS3h4 kernel alone on the record's increments."""
    res = subprocess.run([sys.executable, "-c", _KERNEL, str(src)], capture_output=True,
                         text=True, check=True)
    sec, n = res.stdout.split()
    return float(sec), int(n)


def stages(src: Path) -> str:
    """Start-up and the CPU seconds of each stage of one fresh run (thread CPU time)."""
    res = subprocess.run([sys.executable, str(HERE / "stream_stages.py"), str(src),
                          str(DIR / "stages.parquet")], capture_output=True, text=True)
    return res.stdout.strip() if res.returncode == 0 else f"not measured: {res.stderr[-300:]}"


def main() -> None:
    hours = float(os.environ.get("SINSCLI_BENCH_HOURS", "1"))
    src = record(hours)
    samples = int(round(hours * 3600 * RATE_HZ))
    _child(integrate_cmd(src, DIR / "attitude.parquet"))       # warm the page cache once
    wall, peak = end_to_end(src)
    rate = samples / wall
    k_sec, k_n = kernel_only(src)
    k_rate = k_n / k_sec
    print(f"sinscli integrate, {hours:g} h at {RATE_HZ} Hz ({samples:.3g} increments), SAKS3h4, "
          f"default columns, fresh process: median {wall:.3f} s = {rate:.3g} samples/s, "
          f"peak RSS {peak:.0f} MB (target ≤ 400 MB: {'met' if peak <= 400 else 'NOT met'})")
    print(f"  the kernel alone on the same increments (in memory, warm): {k_sec:.3f} s = "
          f"{k_rate:.3g} samples/s; end to end / kernel = {rate / k_rate:.2f} (target ≥ 0.4: "
          f"{'met' if rate >= 0.4 * k_rate else 'NOT met'})")
    _, warm = first_call(src)
    print(f"  the same in a warm process (imports done; three calls, the median of the "
          f"last two): {warm:.3f} s = {samples / warm:.3g} samples/s")
    print("  " + stages(src).replace("\n", "\n  "))
    src2 = record(2 * hours)
    wall2, peak2 = end_to_end(src2, repeats=1)
    growth = peak2 / peak - 1
    print(f"twice as long ({2 * hours:g} h): {wall2:.3f} s, peak RSS {peak2:.0f} MB, growth "
          f"{100 * growth:+.1f} % (target < 10 %: {'met' if growth < 0.10 else 'NOT met'})")
    # the sliding-window coning estimates cost ~10 ms a window (a bounded scalar search of
    # least-squares fits): a tenth of the record is enough to see time and memory
    comp = ("--coning-compensation",)
    short, short2 = record(hours / 10), record(hours / 5)
    wall_s, _ = end_to_end(short, repeats=1)
    wall_c, peak_c = end_to_end(short, repeats=1, extra=comp)
    _, peak_c2 = end_to_end(short2, repeats=1, extra=comp)
    print(f"with --coning-compensation (three streamed passes), on {hours / 10:g} h: "
          f"{wall_c:.3f} s = {wall_c / wall_s:.2f}x the plain run's {wall_s:.3f} s, peak RSS "
          f"{peak_c:.0f} MB, twice as long {peak_c2:.0f} MB ({100 * (peak_c2 / peak_c - 1):+.1f} %)")
    sys.path.insert(0, str(HERE))
    from peers.pyins_peer import measure_pyins

    got = measure_pyins(src, DIR / "pyins.parquet")
    if isinstance(got, str):
        print(f"pyins: skipped ({got})")
    else:
        own = got["seconds"] - got["phases"].get("prepare_s", 0.0)
        print(f"pyins {got['version']} on the same record: {got['seconds']:.2f} s wall "
              f"({own:.2f} s without the Earth-rate preparation the benchmark adds), peak RSS "
              f"{got['peak_rss_mb']:.0f} MB, attitude check {got['attitude_check']}")
        print(f"ratio sinscli/pyins: {own / wall:.1f}x faster (target 25x: "
              f"{'met' if own / wall >= 25 else 'NOT met'}), {got['peak_rss_mb'] / peak:.1f}x "
              "less memory")
    print(read_only_cache(record(0.01)))


if __name__ == "__main__":
    main()
