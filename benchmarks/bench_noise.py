"""Allan deviation of a 14-hour 2 kHz record (10⁸ samples of one axis) in bounded memory.

Three measurements, in one run:

1. the streaming computation of ``sinscli noise`` (:class:`sinscli.noise.allan.
   OverlappingAllan`, 4 points per octave, decimated above 128 samples) fed 10⁸ samples in
   chunks of 2²⁰ as they are generated (white noise, a Gauss–Markov bias and rate random
   walk): samples per second (generation excluded) and the peak of memory allocated while
   it runs (tracemalloc: what numpy and Python allocate) — bounded by the chunk, whatever
   the length;
2. the same at 10⁷ samples, and a plain numpy baseline at 10⁷ on the same grid and data:
   the whole record in memory, ``np.cumsum`` and one vectorised second difference per τ
   with full overlap (the textbook implementation; memory ~ 5 arrays of the record);
   ``SINSCLI_BENCH_NOISE_FULL=1`` runs the baseline at 10⁸ too (about 3 GB, minutes);
3. ``sinscli noise`` end to end on a 6-axis IMU Parquet of 10⁷ rows (about 0.5 GB on disk)
   in a child process: wall time and its peak resident memory (``VmHWM``), which does not
   grow with the rows (the reader holds one row group at a time).

Printed figures only; nothing is asserted.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
import tracemalloc
from pathlib import Path

import numpy as np

H = 1.0 / 2000.0
CHUNK = 1 << 20
REPO = Path(__file__).resolve().parents[1]


def _model():
    from sinscli.noise.synth import NoiseModel

    # a tactical-grade gyro, rad/s units: ARW 0.1 deg/sqrt(h), GM 1 deg/h over 100 s, RRW
    return NoiseModel(white=np.radians(0.1) / 60, gm_sigma=np.radians(1.0) / 3600,
                      gm_tau=100.0, rrw=np.radians(0.5) / 3600 / 60, bias=1e-4)


def _stream(n: int):
    """(seconds in the Allan updates, tracemalloc peak bytes during them, accumulator)."""
    from sinscli.noise.allan import OverlappingAllan, m_grid
    from sinscli.noise.synth import increments

    acc = OverlappingAllan(m_grid(n, 4))
    acc.update(np.zeros(8))                         # compile / load the kernel
    acc = OverlappingAllan(m_grid(n, 4))
    spent = 0.0
    peak = 0
    for chunk in increments(_model(), H, n, np.random.default_rng(1), CHUNK):
        tracemalloc.start()
        t0 = time.perf_counter()
        acc.update(chunk)
        spent += time.perf_counter() - t0
        peak = max(peak, tracemalloc.get_traced_memory()[1])
        tracemalloc.stop()
    return spent, peak, acc


def numpy_baseline(x: np.ndarray, h: float, ms: np.ndarray) -> np.ndarray:
    """Plain overlapping Allan variance: the whole record in memory."""
    theta = np.concatenate([[0.0], np.cumsum(x)])
    out = np.empty(len(ms))
    for i, m in enumerate(ms):
        d = theta[2 * m:] - 2.0 * theta[m:-m] + theta[:-2 * m]
        out[i] = np.mean(d * d) / (2.0 * (m * h) ** 2)
    return out


def _baseline(n: int):
    from sinscli.noise.allan import m_grid
    from sinscli.noise.synth import record

    x = record(_model(), H, n, np.random.default_rng(1))
    ms = m_grid(n, 4, resolution=None)
    tracemalloc.start()
    t0 = time.perf_counter()
    avar = numpy_baseline(x, H, ms)
    spent = time.perf_counter() - t0
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    return spent, peak, avar, ms, x


def _end_to_end(rows: int) -> tuple[float, float, float]:
    import pandas as pd
    import pyarrow as pa
    import pyarrow.parquet as pq

    from sinscli.noise.synth import increments

    folder = Path(tempfile.mkdtemp(prefix="bench_noise_"))
    path = folder / "imu.parquet"
    units = {"t": "s", **{f"gyro_{a}": "rad/s" for a in "xyz"},
             **{f"accel_{a}": "m/s^2" for a in "xyz"}}
    meta = {"schema": "imu", "schema_version": 1, "units": units, "gyro_kind": "rate",
            "accel_kind": "specific_force", "sample_interval_s": H, "frame": "enu-rfu"}
    import json

    rng = np.random.default_rng(2)
    gens = [increments(_model(), H, rows, rng, CHUNK) for _ in range(6)]
    writer = None
    start = 0
    for parts in zip(*gens):
        m = len(parts[0])
        df = pd.DataFrame({"t": H * (start + np.arange(m))})
        for i, a in enumerate("xyz"):
            df[f"gyro_{a}"] = parts[i] / H
            df[f"accel_{a}"] = parts[3 + i] / H + (9.81 if a == "z" else 0.0)
        table = pa.Table.from_pandas(df, preserve_index=False)
        if writer is None:
            schema = table.schema.with_metadata({b"sinscli": json.dumps(meta).encode()})
            writer = pq.ParquetWriter(path, schema)
        writer.write_table(table.cast(writer.schema))
        start += m
    writer.close()
    size = path.stat().st_size
    # the child's own peak: VmHWM (reset at exec), not ru_maxrss (which a forked child
    # inherits from this process, large after the baseline)
    code = ("import resource, sys, time\n"
            "from sinscli.noise.analysis import analyse, load_noise_config\n"
            "t0 = time.perf_counter()\n"
            "analyse(sys.argv[1], load_noise_config())\n"
            "seconds = time.perf_counter() - t0\n"
            "try:\n"
            "    kb = next(int(l.split()[1]) for l in open('/proc/self/status')\n"
            "              if l.startswith('VmHWM'))\n"
            "except OSError:\n"
            "    kb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss\n"
            "print(seconds, kb)\n")
    out = subprocess.run([sys.executable, "-c", code, str(path)], capture_output=True, text=True,
                         cwd=REPO, check=True)
    seconds, rss_kb = out.stdout.split()
    for p in folder.iterdir():
        p.unlink()
    folder.rmdir()
    return float(seconds), float(rss_kb) * 1024, float(size)


def main() -> None:
    big, small = 10 ** 8, 10 ** 7
    t_small, peak_small, acc_small = _stream(small)
    t_base, peak_base, avar_base, ms_full, _ = _baseline(small)
    t_big, peak_big, acc_big = _stream(big)
    mib = 1024 ** 2
    print(f"streaming Allan, 4 points/octave ({len(acc_big.ms)} τ up to "
          f"{acc_big.ms[-1] * H / 3600:.1f} h), chunks of {CHUNK} samples:")
    print(f"  10^8 samples: {t_big:7.2f} s  {big / t_big / 1e6:6.1f} M samples/s  "
          f"peak allocated {peak_big / mib:6.1f} MiB")
    print(f"  10^7 samples: {t_small:7.2f} s  {small / t_small / 1e6:6.1f} M samples/s  "
          f"peak allocated {peak_small / mib:6.1f} MiB   (10^8 / 10^7 time: "
          f"{t_big / t_small:.1f}x for 10x the samples)")
    print(f"plain numpy baseline (whole record, full overlap, {len(ms_full)} τ):")
    print(f"  10^7 samples: {t_base:7.2f} s  {small / t_base / 1e6:6.1f} M samples/s  "
          f"peak allocated {peak_base / mib:6.1f} MiB")
    print(f"  streaming vs baseline at 10^7: {t_base / t_small:.1f}x faster, "
          f"{peak_base / max(peak_small, 1):.0f}x less memory")
    common = np.isin(acc_small.ms, ms_full)
    ratio = acc_small.avar(H)[common] / avar_base[np.isin(ms_full, acc_small.ms)]
    below = acc_small.ms[common] < 128
    print(f"  same τ, ours vs baseline: below 128 samples (both full overlap) max |ratio - 1| = "
          f"{np.max(np.abs(ratio[below] - 1)):.1e}; above (ours decimated) "
          f"{np.max(np.abs(ratio[~below] - 1)):.1e}")
    if os.environ.get("SINSCLI_BENCH_NOISE_FULL"):
        tb, pb, *_ = _baseline(big)
        print(f"  baseline at 10^8: {tb:7.2f} s, peak allocated {pb / mib:7.1f} MiB")
    else:
        print(f"  baseline at 10^8 (not run; SINSCLI_BENCH_NOISE_FULL=1 runs it): linear "
              f"extrapolation {t_base * 10:.0f} s and {peak_base * 10 / mib:.0f} MiB")
    rows = 10 ** 7
    seconds, rss, size = _end_to_end(rows)
    print(f"sinscli noise end to end, 6 axes x 10^7 rows ({size / mib:.0f} MiB Parquet): "
          f"{seconds:.1f} s ({6 * rows / seconds / 1e6:.1f} M axis-samples/s), peak RSS "
          f"{rss / mib:.0f} MiB")


if __name__ == "__main__":
    main()
