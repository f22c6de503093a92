"""The cost table of `sinscli advise`: ns of one core per gyro sample for every method
that takes gyro data (``integrate()`` on a coning record in memory, median of repeats,
JIT compilation excluded by a warm-up), and of the coning compensation's estimator
(sliding 1 s windows, half-window hop, at 1 kHz). Writes ``runs/bench/costs.yaml``
(``SINSCLI_COSTS_OUT`` to write elsewhere); pass it to ``sinscli advise --costs``.
Then times ``advise`` itself on 54 methods × 10 rates (target: under 1 s).
"""

from __future__ import annotations

import os
import platform
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))  # benchmarks/ is no package
from timing import median_seconds  # noqa: E402

N_SAMPLES = 300_000
ROOT = Path(__file__).resolve().parents[1]


def machine() -> dict:
    cpu = platform.processor() or "?"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    import numba

    return {"cpu": cpu, "logical_cpus": os.cpu_count(), "system": platform.platform(),
            "python": platform.python_version(), "numpy": np.__version__,
            "numba": numba.__version__, "measured": time.strftime("%Y-%m-%d"),
            "how": f"integrate() on {N_SAMPLES} samples of coning in memory, median of 3, "
                   "one thread; benchmarks/bench_costs.py"}


def main() -> None:
    from sinscli.advise.costs import KIND
    from sinscli.drift.coning_estimate import estimate_sliding
    from sinscli.integrators import REGISTRY, integrate
    from sinscli.io.yaml_io import write_yaml_artefact
    from sinscli.motion import ThesisConing, gyro_samples

    motion = ThesisConing(0.1, 0.1, 2 * np.pi * 10, np.pi / 2)
    h = 1e-3
    inc = gyro_samples(motion, h, N_SAMPLES, "increment")
    rate = gyro_samples(motion, h, N_SAMPLES + 1, "rate")
    ns = {}
    for name, m in REGISTRY.items():
        if m.input == "analytic":
            continue
        data = inc if m.input == "increment" else rate
        integrate(data[:1000], h, m, m.input)                      # JIT warm-up
        dt = median_seconds(lambda: integrate(data, h, m, m.input), repeats=3)
        ns[name] = round(dt / N_SAMPLES * 1e9, 2)
        print(f"{name:<28} {ns[name]:10.2f} ns/sample")
    t = np.arange(1, N_SAMPLES + 1) * h
    dt = median_seconds(lambda: estimate_sliding(t, inc / h, 1.0, None, "increment", h),
                        repeats=3)
    comp = round(dt / N_SAMPLES * 1e9, 2)
    print(f"{'coning compensation (1 s windows)':<28} {comp:10.2f} ns/sample")
    out = Path(os.environ.get("SINSCLI_COSTS_OUT", ROOT / "runs" / "bench" / "costs.yaml"))
    out.parent.mkdir(parents=True, exist_ok=True)
    write_yaml_artefact(out, KIND.name, {"machine": machine(), "ns_per_sample": ns,
                                         "compensation_ns_per_sample": comp}, force=True)
    print(f"wrote {out}")
    bench_advise(out)


def bench_advise(costs_path) -> None:
    """``advise`` on 54 methods × 10 rates with 1, 2 and 3 components (median of 3 after a
    warm-up). The 1 s target is met with one component; several need the normal form on
    the torus of their phases per method (sinscli.drift.laws_multi), printed as measured."""
    from sinscli.advise.advice import advise
    from sinscli.advise.costs import load_costs
    from sinscli.advise.environment import environment_from_dict

    comps = [{"theta_deg": 1.0, "phi_deg": 1.0, "frequency_hz": 20.0, "epsilon_deg": 90.0},
             {"theta_deg": 2.0, "phi_deg": 0.5, "frequency_hz": 7.3, "epsilon_deg": 30.0},
             {"theta_deg": 0.5, "phi_deg": 0.5, "frequency_hz": 51.7, "epsilon_deg": 10.0}]
    costs = load_costs(costs_path)
    for k in (1, 2, 3):
        env = environment_from_dict({
            "components": comps[:k], "budget_deg_h": 1e-3,
            "rates_hz": [100, 200, 400, 500, 800, 1000, 1600, 2000, 3200, 4000]})
        advise(env, costs)                                          # warm-up
        dt = median_seconds(lambda: advise(env, costs), repeats=3)
        verdict = (f" -> target 1 s: {'met' if dt < 1 else 'NOT met'}" if k == 1 else
                   " (no target: the torus normal form per method)")
        print(f"advise, 54 methods x 10 rates, {k} component(s): {dt:.2f} s{verdict}")
