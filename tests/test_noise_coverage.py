"""Noise terms recovered from simulated records within their stated uncertainty.

Records with known terms — white rate noise, flicker bias instability (Kasdin's filter:
the flat part of IEEE Std 952 exactly), rate random walk and pulse quantization of the
integral (the physical counter, not an added white angle noise) — are simulated with many
seeds; each is identified as ``sinscli noise`` does (4 points per octave, decimated
overlapping sums, EDF, fit up to a quarter of the record) and the share of seeds whose
interval holds the true value is the coverage, for the 68.3 % and the 95 % intervals.

The default run (``SINSCLI_NOISE_SEEDS``: 120 seeds of ``SINSCLI_NOISE_SAMPLES`` = 2^18
samples, 44 minutes at 100 Hz) checks the coverage against binomial limits; more seeds:

    SINSCLI_NOISE_SEEDS=1000 .venv/bin/python -m pytest -q -s tests/test_noise_coverage.py

which prints the table.
"""

import os

import numpy as np
import pytest

from sinscli.noise.allan import m_grid, overlapping_avar
from sinscli.noise.edf import ALPHAS, edf
from sinscli.noise.synth import NoiseModel, record
from sinscli.noise.terms import identify

H = 0.01
SEEDS = int(os.environ.get("SINSCLI_NOISE_SEEDS", "120"))
N = int(os.environ.get("SINSCLI_NOISE_SAMPLES", str(2 ** 18)))
WHITE, FLICKER = 1e-3, 2e-4                      # rad/s/sqrt(Hz), rad/s
RRW = 2e-5                                        # rad/s/sqrt(s): rises over the last octaves
Q_PULSE = WHITE * np.sqrt(H)                      # rad per pulse: about one per sample
MODEL = NoiseModel(white=WHITE, flicker=FLICKER, rrw=RRW, quantization=Q_PULSE, bias=3e-4)
TRUTH = {"quantization": Q_PULSE / np.sqrt(12), "white": WHITE, "bias_instability": FLICKER,
         "rate_random_walk": RRW}


def _identify_all(seed):
    x = record(MODEL, H, N, np.random.default_rng(seed))
    ms = m_grid(N, 4)
    avar, _ = overlapping_avar(x, H, ms)
    edfs = {a: edf(N + 1, ms, a) for a in ALPHAS}
    out = {}
    for conf in (0.683, 0.95):
        ident = identify(ms * H, avar, edfs, ms, H, n_terms=N + 1 - 2 * ms, terms=tuple(TRUTH),
                         confidence=conf, fit_max_tau=0.25 * N * H)
        out[conf] = ident
    return out


@pytest.fixture(scope="module")
def runs():
    return [_identify_all(seed) for seed in range(SEEDS)]


def _table(runs):
    rows = {}
    for name, truth in TRUTH.items():
        for conf in (0.683, 0.95):
            terms = [r[conf].terms[name] for r in runs]
            hit = np.mean([t.interval[0] <= truth <= t.interval[1] for t in terms])
            rows[name, conf] = {"coverage": hit, "resolved": np.mean([t.resolved for t in terms]),
                                "mean": np.mean([t.value for t in terms]), "truth": truth,
                                "sd": np.std([t.value for t in terms]),
                                "stated": np.nanmean([t.std for t in terms])}
    return rows


def test_every_term_is_covered_at_its_nominal_rate(runs):
    rows = _table(runs)
    print(f"\ncoverage over {SEEDS} seeds of {N} samples (h = {H} s):")
    print(f"{'term':18s} {'nominal':>7s} {'coverage':>8s} {'resolved':>8s} {'mean/truth':>10s} "
          f"{'sd/stated':>9s}")
    for (name, conf), r in rows.items():
        print(f"{name:18s} {conf:7.3f} {r['coverage']:8.3f} {r['resolved']:8.2f} "
              f"{r['mean'] / r['truth']:10.3f} {r['sd'] / r['stated']:9.2f}")
    for (name, conf), r in rows.items():
        se = np.sqrt(conf * (1 - conf) / SEEDS)
        # 3.5 binomial standard errors below (a stated uncertainty may not be too small),
        # 4 above (nor much too large)
        assert conf - 3.5 * se <= r["coverage"] <= min(conf + 4 * se, 1.0), (name, conf, r)


def test_strong_terms_are_resolved_and_unbiased(runs):
    for name in ("quantization", "white", "bias_instability"):
        vals = np.array([r[0.683].terms[name].value for r in runs])
        assert np.mean([r[0.683].terms[name].resolved for r in runs]) > 0.9
        assert abs(vals.mean() / TRUTH[name] - 1) < 4 * vals.std() / np.sqrt(len(vals)) + 0.02


def test_goodness_of_fit_rarely_warns_on_a_good_model(runs):
    """The fit's χ² against the covariance of the points: ``sinscli noise`` warns below
    p = 0.001, which a record of the model itself should almost never trigger. (The χ² runs
    below its nominal distribution — median p about 0.9 — so the warning is conservative:
    the covariance of neighbouring points is somewhat overstated in the directions no term
    follows, which the term intervals, measured above, do not feel.)"""
    p = np.array([r[0.683].p_value for r in runs])
    print(f"\ngoodness of fit: median p {np.median(p):.2f}, p < 0.01 in {np.mean(p < 0.01):.1%}")
    assert np.mean(p < 1e-3) <= 0.02
    assert np.median(p) > 0.2


def test_uncorrelated_fit_would_understate_the_uncertainty(runs):
    """Why the covariance matters: treating the τ points as independent gives intervals
    several times too narrow for the white-noise coefficient."""
    seed_runs = runs[:20]
    ms = m_grid(N, 4)
    edfs = {a: edf(N + 1, ms, a) for a in ALPHAS}
    ratio = []
    for seed, r in enumerate(seed_runs):
        x = record(MODEL, H, N, np.random.default_rng(seed))
        avar, _ = overlapping_avar(x, H, ms)
        naive = identify(ms * H, avar, edfs, ms, H, terms=tuple(TRUTH), correlated=False,
                         fit_max_tau=0.25 * N * H)
        ratio.append(r[0.683].terms["white"].std / naive.terms["white"].std)
    assert np.median(ratio) > 1.5
