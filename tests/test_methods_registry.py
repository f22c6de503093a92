"""The method registry: one file adds a method everywhere; duplicates refused; the
published optimal four-sample coning set."""

import textwrap
from fractions import Fraction as F

import numpy as np
import pytest
from click.testing import CliRunner

from sinscli.cli.main import cli
from sinscli.drift import coning_drift
from sinscli.drift.laws import small_amplitude_delta
from sinscli.integrators import REGISTRY, Method, get_method, load_methods, methods
from sinscli.integrators import polynomial as poly
from sinscli.integrators import registry as reg

TOY = "toy-expm2"

TOY_FILE = '''
"""A toy family: A = I + V + V²/2 per increment (exp truncated after the square)."""
import numpy as np
from sinscli.attitude import skew
from sinscli.integrators.method import Method, SecondOrderForm
from sinscli.integrators.registry import register


def _transition(v, h):
    w = skew(v[:, 0])
    return np.eye(3) + w + 0.5 * w @ w


register(Method(name="toy-expm2", equation="poisson", input="increment", span=1, nodes=(0,),
                order=2, order_means="approximations", output="dcm",
                description="Toy: exp([Δθ×]) to second order.", transition=_transition,
                law=SecondOrderForm(tau=(0.5,), alpha=(1.0,), gamma=[[0.5]], data="increment",
                                    symmetric_defect=True)))
'''


@pytest.fixture
def toy_method(tmp_path):
    """The toy family as one new file in a folder the methods package scans."""
    (tmp_path / "toy_family.py").write_text(textwrap.dedent(TOY_FILE))
    methods.__path__.append(str(tmp_path))
    try:
        load_methods()
        yield get_method(TOY)
    finally:
        methods.__path__.remove(str(tmp_path))
        REGISTRY.pop(TOY, None)
        reg._LOADED.discard("sinscli.integrators.methods.toy_family")
        import sys
        sys.modules.pop("sinscli.integrators.methods.toy_family", None)


def test_a_method_from_one_file_is_listed_has_a_law_and_sweeps(toy_method):
    out = CliRunner().invoke(cli, ["methods", "--equation", "poisson"])
    assert out.exit_code == 0, out.output
    assert any(line.startswith(TOY + " ") for line in out.output.splitlines())
    # its law, checked against a simulation of the exact coning motion (small amplitude)
    a, mu = 1e-4, 0.3
    r = coning_drift(toy_method, a, a, 1.0, np.pi / 2, mu, periods=40)
    law = small_amplitude_delta(toy_method, mu, np.pi / 2, a, a)
    assert abs(r.delta - law) <= 0.01 * abs(law) + 0.15 * a * a
    from sinscli.drift.sweep import SweepConfig, run_sweep
    from sinscli.config import build

    cfg = build(SweepConfig, {"methods": [TOY], "amplitude": [1e-3],
                              "mu": {"min": 0.1, "max": 0.2, "points": 2}, "periods": 4})
    df = run_sweep(cfg)
    assert list(df["method"]) == [TOY, TOY]
    assert np.all(np.isfinite(df["delta_law"]))


def _method(name, aliases=()):
    m = get_method("poisson-rect")
    return Method(name=name, equation="poisson", input="rate", span=1, nodes=(0,), order=1,
                  order_means="rule order", output="dcm", description="x",
                  transition=m.transition, aliases=aliases)


@pytest.mark.parametrize("name,aliases", [("poisson-rect", ()), ("fresh-name", ("saks3H4",)),
                                          ("SAKS3h4", ()), ("fresh-name", ("Poisson-Rect",))])
def test_register_refuses_a_taken_name_or_alias(name, aliases):
    before = dict(REGISTRY)
    with pytest.raises(ValueError, match="already registered"):
        reg.register(_method(name, aliases))
    assert REGISTRY == before


def test_method_is_keyword_only():
    with pytest.raises(TypeError):
        Method("x", "poisson", "rate", 1, (0,), 1, "rule order", "dcm", "d", None)


def test_equation_choices_are_the_registrys():
    from sinscli.integrators import equations

    assert set(equations()) == {m.equation for m in REGISTRY.values()}
    out = CliRunner().invoke(cli, ["methods", "--equation", "nonsense"])
    assert out.exit_code == 2
    assert "'poisson', 'bortz', 'quaternion'" in out.output


def _coefficients(name):
    """k_ij of a coning algorithm from its registered second-order form (γ = 2k)."""
    g = get_method(name).law.gamma
    return {(i, j): F(g[i, j] / 2).limit_denominator(2000)
            for i in range(len(g)) for j in range(i + 1, len(g)) if g[i, j]}


def test_published_optimal_four_sample_set():
    # Lee et al. (1990), Ignagni (1990): typed from the publications, indices from 0
    published = {(0, 1): F(232, 315), (2, 3): F(232, 315), (0, 2): F(46, 105),
                 (1, 3): F(46, 105), (0, 3): F(18, 35), (1, 2): F(178, 315)}
    assert _coefficients("bortz-opt-s4") == published
    # its separation sums are the ones derived here by Taylor matching under classical
    # coning (an independent derivation), and the even split shares them
    for name in ("bortz-opt-s4", "bortz-opt-s4-even"):
        k = _coefficients(name)
        sums = tuple(sum(v for (i, j), v in k.items() if j - i == d) for d in (1, 2, 3))
        assert sums == poly.optimized_separation_sums(4)
    assert _coefficients("bortz-opt-s4-even")[(1, 2)] == F(214, 315)


def test_published_and_even_sets_share_the_law_but_not_the_large_amplitude_drift():
    mus = np.array([0.3, 0.6, 1.0])
    law = [small_amplitude_delta(get_method(n), mus, np.pi / 2)
           for n in ("bortz-opt-s4", "bortz-opt-s4-even")]
    np.testing.assert_allclose(law[0], law[1], rtol=1e-9)
    # at 1° and 2 Hz sampled at 100 Hz, fourth-order amplitude terms set them apart by
    # about a third (the figure measured when the published set was asked for)
    a, w = np.radians(1.0), 2 * np.pi * 2.0
    d = [coning_drift(n, a, a, w, np.pi / 2, 0.01, periods=20).delta
         for n in ("bortz-opt-s4", "bortz-opt-s4-even")]
    assert d[1] / d[0] == pytest.approx(0.65, abs=0.05)
