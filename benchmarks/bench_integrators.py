"""Integrator throughput and the full Fig. 5 sweep.

Prints, for each registered method, gyro samples per second on one long coning record
(median of repeats, JIT compilation excluded by a warm-up), next to a plain
one-sample-per-step Python loop of the simplest method (rectangles on the Poisson
equation with numpy 3×3 products) measured in the same run; then the wall time of the
Fig. 5 sweep over every method (61 μ points). Targets: SAKS3h4 ≥ 5e6 samples/s on one
core (the kernel alone is benchmarked against 3e7 in bench_kernel); the full
sweep < 5 s.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))  # benchmarks/ is no package
from timing import median_seconds  # noqa: E402

N_SAMPLES = 1_200_000




def python_loop_baseline(inc: np.ndarray) -> np.ndarray:
    """One sample per step, Python loop: C ← C (I + [Δθ×])."""
    c = np.eye(3)
    eye = np.eye(3)
    for d in inc:
        c = c @ (eye + np.array([[0.0, -d[2], d[1]], [d[2], 0.0, -d[0]], [-d[1], d[0], 0.0]]))
    return c


def main() -> None:
    from sinscli.config import load_config
    from sinscli.drift.sweep import SweepConfig, run_sweep
    from sinscli.integrators import REGISTRY, integrate
    from sinscli.motion import ThesisConing, gyro_samples

    try:
        from threadpoolctl import threadpool_info
        blas = ", ".join(f"{i['internal_api']} {i.get('num_threads')}t" for i in threadpool_info())
    except ImportError:
        blas = "threadpoolctl not installed"
    print(f"numpy {np.__version__}; BLAS: {blas}")
    motion = ThesisConing(0.1, 0.1, 1.0, np.pi / 2)
    h = 0.01
    inc = gyro_samples(motion, h, N_SAMPLES, "increment")
    rate = gyro_samples(motion, h, N_SAMPLES + 1, "rate")

    n_base = 100_000
    base = median_seconds(lambda: python_loop_baseline(inc[:n_base]), repeats=3)
    base_rate = n_base / base
    print(f"{'python loop (rectangles, 1 sample/step)':<44} {base_rate:12.3e} samples/s  (baseline)")
    results = {}
    for name, m in REGISTRY.items():
        if m.input == "analytic":
            t = (np.arange(N_SAMPLES)[:, None] + np.asarray(m.nodes)[None, :]) * h
            data = motion.rate(t)
        else:
            data = inc if m.input == "increment" else rate
        integrate(data[:1000] if m.input != "analytic" else data[:300], h, m, m.input)  # JIT warm-up
        dt = median_seconds(lambda: integrate(data, h, m, m.input), repeats=3)
        results[name] = N_SAMPLES / dt
        alias = f" ({m.aliases[0]})" if m.aliases else ""
        print(f"{name + alias:<44} {results[name]:12.3e} samples/s  {results[name] / base_rate:8.1f}x")
    saks = results["poisson-picard-s3n4"]
    print(f"SAKS3h4: {saks:.3e} samples/s -> target 5e6: {'met' if saks >= 5e6 else 'NOT met'}")

    cfg = load_config("configs/thesis/all_methods.yaml", SweepConfig)
    run_sweep(load_config("configs/thesis/all_methods.yaml", SweepConfig,
                          {"mu": {"points": 2, "min": 0.5}}))  # warm-up (imports, JIT)
    t0 = time.perf_counter()
    df = run_sweep(cfg)
    wall = time.perf_counter() - t0
    n_methods = df["method"].nunique()
    print(f"Fig. 5 sweep: {cfg.mu.points} mu points x {n_methods} methods = {len(df)} drifts "
          f"in {wall:.1f} s -> target 5 s (20 s before): "
          f"{'met' if wall < 5 else 'NOT met'}")
