"""Tabulate every registered method's drift-law coefficient functions
(:mod:`sinscli.drift.law_table`) into sinscli/drift/data/law_coefficients.npz.

    python tools/make_law_table.py [--jobs N]

Run it after changing a method's words (the table is keyed by their fingerprint; a stale
entry is recomputed at run time instead, ~10 s a method). Checks that the harmonics the
table leaves out (> 2r − 1 for the order 2r: checks the bound) vanish.
"""

from __future__ import annotations

import argparse
import sys
from concurrent.futures import ProcessPoolExecutor

import numpy as np


def _one(name):
    from sinscli.drift import law_table as T
    from sinscli.integrators import get_method

    m = get_method(name)
    c = T.coefficients(m, T.mu_grid())
    for i, o in enumerate(T.ORDERS):
        dropped = c[i, 2 * T.HARMONICS[o] + 1:]
        # relative to the order's largest coefficient at μ ≥ 0.01 (below, rounding)
        big = T.mu_grid() >= 0.01
        scale = np.abs(c[i][:, big]).max() + 1e-300
        worst = (np.abs(dropped[:, big]) / scale).max() if dropped.size else 0.0
        if worst > 1e-8:
            raise SystemExit(f"{name}: order {o} has harmonics above {T.HARMONICS[o]} "
                             f"({worst:.3g} relative)")
    return f"{name}|{T.fingerprint(m)}", T._pack(c)


def main(argv=None):
    from sinscli.drift import law_table as T
    from sinscli.drift.laws import has_law
    from sinscli.integrators import REGISTRY

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--jobs", type=int, default=1)
    args = ap.parse_args(argv)
    names = [n for n, m in REGISTRY.items() if has_law(m)]
    with ProcessPoolExecutor(args.jobs) as pool:
        table = dict(pool.map(_one, names))
    T.TABLE_FILE.parent.mkdir(exist_ok=True)
    np.savez_compressed(T.TABLE_FILE, **table)
    print(f"{len(table)} methods -> {T.TABLE_FILE}", file=sys.stderr)


if __name__ == "__main__":
    main()
