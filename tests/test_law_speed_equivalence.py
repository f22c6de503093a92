"""The sweep's closed-form law, evaluated once per (method, amplitude, ε) over all μ
(:func:`sinscli.drift.sweep.add_laws`, :func:`~sinscli.drift.sweep.law_table`), equals
the law evaluated point by point; the jets' products equal the pair-by-pair Cauchy
product."""

import math

import numpy as np
import pandas as pd
import pytest

from sinscli.drift import jets, sweep
from sinscli.drift.law_table import delta_law_full
from sinscli.drift.laws import small_amplitude_delta
from sinscli.drift.sweep import MuGrid, SweepConfig, add_laws, law_table

METHODS = ("poisson-rect", "poisson-rk4", "poisson-picard-s4n4", "poisson-picard-rate-s3n2",
           "bortz-opt-s4", "bortz-picard-s2n4", "quat-rk4", "quat-picard-s3n4")
MUS = np.geomspace(0.02, 0.8, 7)


def _table(cfg):
    rows = [{"method": m.name, "amplitude": a, "epsilon": e, "mu": float(mu),
             "delta_law": np.nan, "delta_law2": np.nan, "updates": 1}
            for a in cfg.amplitude for e in cfg.epsilon for mu in MUS
            for m in cfg.method_list()]
    return pd.DataFrame(rows)


@pytest.fixture(scope="module")
def cfg():
    return SweepConfig(methods=METHODS, amplitude=(0.1, 0.2), epsilon=(math.pi / 2, 0.3),
                       mu=MuGrid(min=float(MUS[0]), max=float(MUS[-1]), points=len(MUS)))


def test_vectorised_law_equals_the_law_point_by_point(cfg):
    df = _table(cfg)
    add_laws(df, cfg)
    assert list(df.columns) == ["method", "amplitude", "epsilon", "mu", "delta_law",
                                "delta_law2", "updates"]
    methods = {m.name: m for m in cfg.method_list()}
    for row in df.itertuples():
        m = methods[row.method]
        law2 = float(small_amplitude_delta(m, row.mu, row.epsilon))
        law = float(delta_law_full(m, np.array([row.mu]), row.epsilon, row.amplitude)[0])
        # δ₂ as A sin ε + B cos ε (law_table) against the closed form at ε: rounding
        assert row.delta_law2 == pytest.approx(law2, rel=1e-9, abs=1e-18)
        assert row.delta_law == pytest.approx(law, rel=1e-12, abs=0)


def test_law_blocks_do_not_change_the_values(cfg, monkeypatch):
    whole = _table(cfg)
    add_laws(whole, cfg)
    monkeypatch.setattr(sweep, "LAW_BLOCK", 3)
    split = _table(cfg)
    add_laws(split, cfg)
    pd.testing.assert_frame_equal(whole, split, check_exact=True)


def test_the_laws_computed_beforehand_are_those_of_the_rows(cfg):
    direct = _table(cfg)
    add_laws(direct, cfg)
    table = law_table(cfg)
    assert len(table) == len(METHODS) * 4
    ahead = _table(cfg)
    add_laws(ahead, cfg, table)
    pd.testing.assert_frame_equal(direct, ahead, check_exact=True)
    # a table made for other μ is not used
    wrong = {k: (mu * 1.5, law, law2) for k, (mu, law, law2) in table.items()}
    other = _table(cfg)
    add_laws(other, cfg, wrong)
    pd.testing.assert_frame_equal(direct, other, check_exact=True)


def _pairwise(a, b, op, order=None):
    n = len(a) if order is None else order + 1
    out = np.zeros((n, *op(a[0], b[0]).shape))
    for r in range(n):
        for i in range(r + 1):
            if i < len(a) and r - i < len(b):
                out[r] += op(a[i], b[r - i])
    return out


@pytest.mark.parametrize("op", [np.multiply, np.matmul])
def test_jet_products_equal_the_pair_by_pair_product(op):
    rng = np.random.default_rng(3)
    a = rng.standard_normal((5, 2, 1, 3, 3))
    b = rng.standard_normal((5, 4, 3, 3))
    a[0] = 0.0                                   # zero coefficients are skipped
    b[[0, 2]] = 0.0
    np.testing.assert_array_equal(jets.mul(a, b, op), _pairwise(a, b, op))
    np.testing.assert_array_equal(jets.mul(a, b, op, order=2), _pairwise(a, b, op, 2))
    np.testing.assert_array_equal(jets.mul(a, b[:3], op), _pairwise(a, b[:3], op))
    assert not jets.mul(a, np.zeros_like(b), op).any()
