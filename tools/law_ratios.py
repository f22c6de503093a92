"""Measured drift over the closed-form law, δ / δ_law, per method, from a coning sweep.

A sweep carries two laws (``sinscli.drift.laws``): ``delta_law2``, second order in the
coning amplitude (exact as θ_m, φ_m → 0), and ``delta_law``, second + fourth order. Where
the second-order term is small (Picard n = 2, 3 with s ≥ 2 updates, SAKS4h4) the fourth
order takes over at a = 0.1 rad. This prints both ratios at a few μ, per amplitude and
phase, so the docs can quote them (REPRODUCING.md, configs/thesis/README.md):

    .venv/bin/python tools/law_ratios.py runs/thesis/all/sweep.parquet
    .venv/bin/python tools/law_ratios.py runs/thesis/all/sweep.parquet --method SAKS4h4 \
        --mu 0.01 0.1 1 --law second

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


def ratios(path, methods, mus, law="two-term"):
    import numpy as np
    import pandas as pd

    column = {"two-term": "delta_law", "second": "delta_law2"}[law]
    data = pd.read_parquet(path, columns=["method", "amplitude", "epsilon", "mu", "delta",
                                          column])
    grid = np.sort(data["mu"].unique())
    picked = [float(grid[np.abs(np.log(grid / m)).argmin()]) for m in mus]
    rows = []
    for method in methods:
        sub = data[data["method"] == ALIASES.get(method, method)]
        if sub.empty:
            raise SystemExit(f"{path}: no rows for method {method!r}")
        for (amp, eps), group in sub.groupby(["amplitude", "epsilon"]):
            by_mu = group.set_index("mu")
            rows.append((ALIASES.get(method, method), amp, float(np.degrees(eps)),
                         [by_mu.loc[m, "delta"] / by_mu.loc[m, column] for m in picked]))
    return picked, rows


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("sweep", help="a coning_sweep Parquet (sinscli sweep-coning)")
    parser.add_argument("--method", action="append", help="method (repeatable)")
    parser.add_argument("--mu", type=float, nargs="+", default=[0.01, 0.0316, 0.1, 0.316, 1.0],
                        help="μ values (the nearest grid point is used)")
    parser.add_argument("--law", choices=["two-term", "second"], default="two-term",
                        help="δ over the two-term law (delta_law) or the second-order one "
                             "(delta_law2)")
    args = parser.parse_args(argv)
    picked, rows = ratios(args.sweep, args.method or DEFAULT_METHODS, args.mu, args.law)
    print("| method | amplitude [rad] | ε [deg] | "
          + " | ".join(f"μ = {m:.3g}" for m in picked) + " |")
    print("|---|---|---|" + "---|" * len(picked))
    for method, amp, eps, values in rows:
        label = f"{method} ({NAMES[method]})" if method in NAMES else method
        print(f"| {label} | {amp:g} | {eps:g} | " + " | ".join(f"{v:.4g}" for v in values)
              + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
