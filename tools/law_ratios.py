"""Measured drift over the closed-form law, δ / δ_law, per method, from a coning sweep.

The laws shipped in ``sinscli.drift.laws`` are second order in the coning amplitude (they
are exact as θ_m, φ_m → 0). At a finite amplitude the terms of the next orders in amplitude
add to δ; where the second-order law is small (Picard n = 2, 3 with s ≥ 2 updates, and
SAKS4h4, whose law starts at μ⁶) they can dominate. This prints the ratio at a few μ so the
docs can quote it (REPRODUCING.md, configs/thesis/README.md):

    .venv/bin/python tools/law_ratios.py runs/thesis/all/sweep.parquet
    .venv/bin/python tools/law_ratios.py runs/thesis/all/sweep.parquet --method SAKS4h4 \
        --mu 0.01 0.1 1

Needs pandas (the project's venv).
"""

from __future__ import annotations

import argparse
import sys

DEFAULT_METHODS = ["poisson-picard-s1n2", "poisson-picard-s2n2", "poisson-picard-s3n2",
                   "poisson-picard-s4n2", "poisson-picard-s1n3", "poisson-picard-s2n3",
                   "poisson-picard-s3n3", "poisson-picard-s4n3", "poisson-picard-s3n4",
                   "poisson-picard-s4n4", "bortz-2sample"]
ALIASES = {"SAKS3h4": "poisson-picard-s3n4", "SAKS4h4": "poisson-picard-s4n4"}
NAMES = {v: k for k, v in ALIASES.items()}


def ratios(path, methods, mus):
    import numpy as np
    import pandas as pd

    data = pd.read_parquet(path, columns=["method", "amplitude", "mu", "delta", "delta_law"])
    grid = np.sort(data["mu"].unique())
    picked = [float(grid[np.abs(np.log(grid / m)).argmin()]) for m in mus]
    rows = []
    for method in methods:
        sub = data[data["method"] == ALIASES.get(method, method)]
        if sub.empty:
            raise SystemExit(f"{path}: no rows for method {method!r}")
        for amp, group in sub.groupby("amplitude"):
            by_mu = group.set_index("mu")
            rows.append((ALIASES.get(method, method), amp,
                         [by_mu.loc[m, "delta"] / by_mu.loc[m, "delta_law"] for m in picked]))
    return picked, rows


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("sweep", help="a coning_sweep Parquet (sinscli sweep-coning)")
    parser.add_argument("--method", action="append", help="method (repeatable)")
    parser.add_argument("--mu", type=float, nargs="+", default=[0.01, 0.0316, 0.1, 0.316, 1.0],
                        help="μ values (the nearest grid point is used)")
    args = parser.parse_args(argv)
    picked, rows = ratios(args.sweep, args.method or DEFAULT_METHODS, args.mu)
    print("| method | amplitude [rad] | " + " | ".join(f"μ = {m:.3g}" for m in picked) + " |")
    print("|---|---|" + "---|" * len(picked))
    for method, amp, values in rows:
        label = f"{method} ({NAMES[method]})" if method in NAMES else method
        print(f"| {label} | {amp:g} | " + " | ".join(f"{v:.4g}" for v in values) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
