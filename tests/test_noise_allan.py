"""The Allan variance of sinscli.noise against independent truths: a direct formula,
allantools (test dependency only), the exact variance of simulated processes; the
decimated estimate against the full one; bounded memory; the EDF formulas."""

import tracemalloc

import numpy as np
import pytest

from sinscli.noise.allan import OverlappingAllan, decimation, m_grid, overlapping_avar
from sinscli.noise.edf import avar_interval, edf
from sinscli.noise.synth import NoiseModel, record

H = 0.01


def _direct(y, h, m):
    """Overlapping Allan variance straight from the definition (cluster means of rate)."""
    n = len(y)
    means = np.array([y[k:k + m].mean() for k in range(n - m + 1)])
    d = means[m:] - means[:-m]
    return np.mean(d ** 2) / 2


def test_small_record_against_the_definition():
    y = np.random.default_rng(3).standard_normal(300) + 2.0
    ms = np.array([1, 2, 3, 7, 20, 149])
    avar, counts = overlapping_avar(y * H, H, ms, resolution=None)
    for m, a, c in zip(ms, avar, counts):
        assert a == pytest.approx(_direct(y, H, m), rel=1e-12)
        assert c == 300 + 1 - 2 * m


@pytest.mark.parametrize("data_type", ["freq", "phase"])
def test_curve_agrees_with_allantools_to_rounding(data_type):
    allantools = pytest.importorskip("allantools")
    rng = np.random.default_rng(11)
    n = 50_000
    rate = 1e-3 * rng.standard_normal(n) + 7e-5 + np.cumsum(rng.standard_normal(n)) * 1e-6
    ms = m_grid(n, 4, resolution=None)
    inc = rate * H
    ours, _ = overlapping_avar(inc, H, ms, chunk=4097, resolution=None)
    if data_type == "freq":
        taus, dev, _, _ = allantools.oadev(rate, rate=1 / H, data_type="freq", taus=ms * H)
    else:
        phase = np.concatenate([[0.0], np.cumsum(inc)])
        taus, dev, _, _ = allantools.oadev(phase, rate=1 / H, data_type="phase", taus=ms * H)
    got = dict(zip(np.round(ms * H, 9), np.sqrt(ours)))
    rel = [abs(got[round(t, 9)] / d - 1) for t, d in zip(taus, dev)]
    assert len(rel) == len(ms)
    assert max(rel) < 1e-10


def test_chunk_size_changes_nothing_but_rounding():
    x = np.random.default_rng(5).standard_normal(100_003) * 1e-3 + 0.5
    ms = m_grid(len(x), 2)
    a1, c1 = overlapping_avar(x, H, ms, chunk=1 << 20)
    a2, c2 = overlapping_avar(x, H, ms, chunk=977)
    assert np.array_equal(c1, c2)
    assert np.allclose(a1, a2, rtol=1e-11, atol=0)


def test_grid_is_octave_or_finer_and_decimation_divides():
    ms = m_grid(10 ** 8, 4)
    ratio = ms[1:] / ms[:-1]
    assert ratio.max() <= 2.0 and ms[0] == 1 and ms[-1] <= (10 ** 8 - 1) // 2
    assert all(m % decimation(int(m)) == 0 for m in ms)
    assert np.all(m_grid(1000, 1) == 2 ** np.arange(9))


def test_decimated_estimate_is_unbiased_and_nearly_as_precise():
    """Decimation (stride D with m/D in [64, 128)) against the full overlapping estimate,
    over many white-noise and random-walk records: the mean ratio is 1, the scatter grows
    by a few per cent at most."""
    rng = np.random.default_rng(2)
    n = 2 ** 14
    ms = m_grid(n, 1)[7:11]                      # 128 ... 1024: strides 2 ... 16
    for model in (NoiseModel(white=1e-3), NoiseModel(rrw=1e-4)):
        full, dec = [], []
        for _ in range(300):
            x = record(model, H, n, rng)
            full.append(overlapping_avar(x, H, ms, resolution=None)[0])
            dec.append(overlapping_avar(x, H, ms)[0])
        full, dec = np.array(full), np.array(dec)
        se = dec.std(0) / np.sqrt(len(dec))
        assert np.all(np.abs(dec.mean(0) - full.mean(0)) < 3 * se)
        assert np.all(dec.std(0) / full.std(0) < 1.08)


@pytest.mark.parametrize("name,model", [
    ("white", NoiseModel(white=1e-3)),
    ("flicker", NoiseModel(flicker=1e-4)),
    ("gauss_markov", NoiseModel(gm_sigma=1e-3, gm_tau=2.0)),
    ("rate_random_walk", NoiseModel(rrw=1e-5)),
    ("rate_ramp", NoiseModel(ramp=1e-6)),
    ("quantization", NoiseModel(white=1e-3, quantization=1e-3 * np.sqrt(H))),
])
def test_simulated_records_have_their_exact_allan_variance(name, model):
    """The synthetic records (the truths of the coverage tests) against the closed forms
    of their Allan variance: mean over seeds within 4 standard errors at every τ."""
    rng = np.random.default_rng(7)
    n = 2 ** 14
    ms = m_grid(n, 1, m_max=n // 8)
    runs = np.array([overlapping_avar(record(model, H, n, rng), H, ms)[0] for _ in range(200)])
    truth = model.avar(ms * H, H)
    se = runs.std(0) / np.sqrt(len(runs))
    if name == "rate_ramp":
        assert np.allclose(runs.mean(0), truth, rtol=1e-9)
    else:
        assert np.all(np.abs(runs.mean(0) - truth) < 4 * se + 1e-12 * truth)


def test_edf_matches_the_tabulated_formulas():
    allantools = pytest.importorskip("allantools")
    for alpha in (2, 0, -1, -2):
        for n, m in ((1001, 5), (100_001, 100), (100_001, 20_000)):
            assert edf(n, m, alpha) == pytest.approx(allantools.edf_simple(n, m, alpha), rel=1e-12)
    # flicker FM at m = 1: the formula needs (N - 2)^2 to grow with N (allantools: N - 2)
    assert edf(1001, 1, -1) == pytest.approx(2 * 999 ** 2 / (2.3 * 1001 - 4.9))
    assert edf(5, 3, 0) == 0


def test_interval_covers_the_truth_at_its_confidence():
    """White-noise records: the chi-squared interval from the EDF covers the exact Allan
    variance at its nominal rate (per τ, over 400 records)."""
    rng = np.random.default_rng(9)
    n = 4096
    ms = np.array([1, 16, 256])
    truth = NoiseModel(white=1.0).avar(ms * H)
    nu = edf(n + 1, ms, 0)
    hits = np.zeros(len(ms))
    for _ in range(400):
        a, _ = overlapping_avar(record(NoiseModel(white=1.0), H, n, rng), H, ms)
        lo, hi = avar_interval(a, nu, 0.683)
        hits += (lo <= truth) & (truth <= hi)
    assert np.all(np.abs(hits / 400 - 0.683) < 3 * np.sqrt(0.683 * 0.317 / 400))


def test_state_is_bounded_whatever_the_length():
    """After 4 million samples the accumulator holds a few kilobytes (tails of at most
    2 m/D values per stride), and an update allocates only about its chunk's size."""
    n, chunk = 1 << 22, 1 << 16
    ms = m_grid(n, 4)
    acc = OverlappingAllan(ms)
    x = np.random.default_rng(0).standard_normal(chunk)
    tracemalloc.start()
    for _ in range(n // chunk):
        acc.update(x)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    tails = sum(lev.tail.size for lev in acc._levels)
    assert tails <= 4 * 64 * len(acc._levels)
    assert peak < 8 * chunk * 8               # a few chunk-sized temporaries
    assert acc.n == n and np.all(acc.counts > 0)
