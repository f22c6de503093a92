"""`sinscli simulate motion` streamed, against the whole record in memory, on the 1-hour
2 kHz thesis coning record (fig4.yaml's motion as increments, 7.2 M samples).

Both are measured in this run by child processes (wall time and the child's own peak RSS
from ``wait4``), medians of repeats:

- streamed: the command itself (``sinscli simulate motion ... -o X.parquet -q``), which
  computes and writes the record part by part (target ≤ 500 MB peak RSS, ≥ 4× the
  whole record's speed);
- whole record (the baseline: what the command did before it streamed): the library's
  in-memory :func:`sinscli.api.simulate_motion`, then one ``Record.save`` (``write_table``)
  of the same metadata;

and whether the two files are the same bytes (sha256). CPU time (user + system, from
``wait4``) is printed beside the wall time: on a machine shared with other work the wall
time of both moves with the load, the CPU time much less. Outputs go to
``build/bench/simulate/`` and are removed between runs (so no run pays for unlinking the
last one's file). ``SINSCLI_BENCH_HOURS=0.1`` runs on a shorter record;
``SINSCLI_BENCH_REPEATS`` sets the repeats (default 3).
"""

from __future__ import annotations

import hashlib
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
REPO = HERE.parent
DIR = REPO / "build" / "bench" / "simulate"
CONFIG = REPO / "configs" / "thesis" / "fig4.yaml"
RATE_HZ = 2000

_WHOLE = """
import sys
import sinscli
from sinscli.api_simulate import load_settings
from sinscli.motion.config import SimulationConfig
cfg = load_settings(SimulationConfig, sys.argv[1], {"duration": float(sys.argv[2]),
                    "sample_interval": float(sys.argv[3]), "gyro_kind": "increment"})
rec = sinscli.simulate_motion(cfg)
rec.meta["command"] = "simulate motion"
rec.save(sys.argv[4])
"""


def _env() -> dict:
    # this checkout's sinscli, whatever the environment has installed
    return {**os.environ, "PYTHONPATH": str(REPO)}


def _child(cmd) -> tuple[float, float, float]:
    """(wall s, peak RSS MB, CPU s: user + system) of ``cmd`` run as a child; raises if it
    fails."""
    t0 = time.perf_counter()
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=_env())
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - t0
    if os.waitstatus_to_exitcode(status) != 0:
        raise RuntimeError(f"{' '.join(map(str, cmd))} failed: "
                           f"{proc.stderr.read().decode()[-500:]}")
    return wall, usage.ru_maxrss / 1024, usage.ru_utime + usage.ru_stime


def _sha(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 24), b""):
            h.update(block)
    return h.hexdigest()


def streamed_cmd(duration: float, out: Path) -> list[str]:
    return [sys.executable, "-m", "sinscli", "simulate", "motion", "-c", str(CONFIG),
            "--set", f"duration={duration:g}", "--set", f"sample_interval={1 / RATE_HZ}",
            "--set", "gyro_kind=increment", "-o", str(out), "-q"]


def whole_cmd(duration: float, out: Path) -> list[str]:
    return [sys.executable, "-c", _WHOLE, str(CONFIG), f"{duration:g}", f"{1 / RATE_HZ}",
            str(out)]


def measure(make_cmd, duration: float, name: str, repeats: int):
    """(median wall s, max peak RSS MB, sha256 of the last file, median CPU s)."""
    out = DIR / f"{name}.parquet"
    runs = []
    for _ in range(repeats):
        out.unlink(missing_ok=True)
        runs.append(_child(make_cmd(duration, out)))
    sha = _sha(out)
    out.unlink()
    return (statistics.median(r[0] for r in runs), max(r[1] for r in runs), sha,
            statistics.median(r[2] for r in runs))


def main() -> None:
    hours = float(os.environ.get("SINSCLI_BENCH_HOURS", "1"))
    repeats = int(os.environ.get("SINSCLI_BENCH_REPEATS", "3"))
    duration = hours * 3600
    samples = int(round(duration * RATE_HZ))
    DIR.mkdir(parents=True, exist_ok=True)
    # compile and cache the kernel once, as any run after the first finds it
    measure(streamed_cmd, 1.0, "warm", 1)
    # alternate the two so that a change in the machine's load falls on both
    whole, streamed = [], []
    for _ in range(repeats):
        whole.append(measure(whole_cmd, duration, "whole", 1))
        streamed.append(measure(streamed_cmd, duration, "streamed", 1))
    w_wall = statistics.median(r[0] for r in whole)
    s_wall = statistics.median(r[0] for r in streamed)
    w_peak = max(r[1] for r in whole)
    s_peak = max(r[1] for r in streamed)
    w_cpu = statistics.median(r[3] for r in whole)
    s_cpu = statistics.median(r[3] for r in streamed)
    same = {r[2] for r in whole} | {r[2] for r in streamed}
    print(f"simulate motion, {hours:g} h at {RATE_HZ} Hz ({samples:.3g} increments, thesis "
          f"coning), medians of {repeats}:")
    print(f"  whole record (sinscli.api.simulate_motion + Record.save): {w_wall:.2f} s, "
          f"CPU {w_cpu:.2f} s, peak RSS {w_peak:.0f} MB")
    print(f"  streamed (sinscli simulate motion): {s_wall:.2f} s = {samples / s_wall:.3g} "
          f"samples/s, CPU {s_cpu:.2f} s, peak RSS {s_peak:.0f} MB (target 500 MB: "
          f"{'met' if s_peak <= 500 else 'NOT met'})")
    speed = w_wall / s_wall
    print(f"  speed-up {speed:.2f}x in wall time (target 4x: "
          f"{'met' if speed >= 4 else 'NOT met'}), {w_cpu / s_cpu:.2f}x in CPU time (the "
          f"figure a busy machine changes least), memory "
          f"{w_peak / s_peak:.1f}x less; sha256 of the outputs "
          f"{'equal' if len(same) == 1 else 'DIFFER'} ({sorted(same)[0][:16]}…"
          f"{'' if len(same) == 1 else f', {len(same)} distinct'})")


if __name__ == "__main__":
    main()
