"""The Monte Carlo accuracy study: adequacy, structure, and properties the method error must
have whatever the numbers (bounds from the linear algebra, not from our own earlier output)."""

import math
from pathlib import Path

import numpy as np
import pytest

from sinscli.calibration.study import (ALL_FACTORS, format_table, load_study, run_study)

THESIS = Path(__file__).resolve().parents[1] / "configs" / "thesis"
ACCEL = THESIS / "calibration_accel_aks05.yaml"
GYRO = THESIS / "calibration_gyro_rl28.yaml"


@pytest.fixture(scope="module")
def studies():
    out = {}
    for name, path in (("accel", ACCEL), ("gyro", GYRO)):
        cfg = load_study(path, {"runs": 60})
        out[name] = (cfg, *run_study(cfg, path, np.random.default_rng(5)))
    return out


def test_structure(studies):
    for triad, (cfg, runs, summary) in studies.items():
        assert summary["triad"] == triad and summary["runs"] == 60
        assert summary["cases"] == ["none", *ALL_FACTORS, "all"]
        n_methods = len(cfg.methods)
        assert len(runs) == 60 * n_methods * len(summary["cases"])
        for label, ms in summary["methods"].items():
            assert ms["procedure_time_s"] > 0
            assert set(ms["totals_rms"]) >= {"thesis_factors", "sensor", "stand", "all_factors"}


def test_adequacy_zero_errors_machine_precision(studies):
    for triad, (cfg, runs, summary) in studies.items():
        scale = 9.81 if triad == "accel" else math.radians(100.0)
        for label, ms in summary["methods"].items():
            assert ms["cases"]["none"]["rms"] < 1e-14 * scale, (triad, label)
            assert ms["cases"]["none"]["check_rms"] < 1e-14 * scale, (triad, label)


def test_method_error_cannot_exceed_an_additive_per_position_error(studies):
    """Bias instability alone is an additive error e_p ~ N(0, s^2) per position; the method
    error of a least-squares method is the residual, a projection of e, so its RMS is
    sigma * sqrt((n - 4) / n) — below sigma whatever the schedule."""
    for triad, path in (("accel", ACCEL), ("gyro", GYRO)):
        cfg, runs, summary = studies[triad]
        sigma = getattr(cfg, triad).bias_instability
        for label, ms in summary["methods"].items():
            rms = ms["cases"]["bias_instability"]["rms"]
            assert rms < sigma, (triad, label)
        sp = summary["methods"]["spatial"]
        n = sp["positions"]
        assert sp["cases"]["bias_instability"]["rms"] == pytest.approx(
            sigma * math.sqrt((n - 4) / n), rel=0.15)


def test_rotation_averages_out_positioning_errors_for_accelerometers(studies):
    """Spinning about the (tilted) vertical, the gravity component along the spin axis is
    cos(delta) g: positioning errors enter to second order only."""
    cfg, _, summary = studies["accel"]
    m = summary["methods"]
    g_delta = 9.8 * cfg.stand.positioning_error
    assert m["test_rotations"]["cases"]["positioning"]["rms"] > 0.3 * g_delta
    assert m["spatial"]["cases"]["positioning"]["rms"] < 1e-3 * g_delta


def test_common_rate_error_is_invisible_to_the_method_error_but_not_to_the_coefficients(studies):
    """A stand rate scale error common to a session is absorbed by the scale factors: the
    thesis's metric (calibrated minus modelled, on the calibration positions) cannot see
    it, the scale factors are wrong by it."""
    cfg, _, summary = studies["gyro"]
    sp = summary["methods"]["spatial"]["cases"]["rate_error"]
    assert sp["rms"] < 1e-3 * cfg.stand.rate_error * math.radians(30)
    assert sp["scale_err_rms"] == pytest.approx(cfg.stand.rate_error, rel=0.3)


def test_all_together_close_to_geometric_sum(studies):
    for triad, (cfg, _, summary) in studies.items():
        for label, ms in summary["methods"].items():
            total, sim = ms["totals_rms"]["all_factors"], ms["totals_rms"]["simulated_all"]
            assert sim == pytest.approx(total, rel=0.25), (triad, label)


def test_table_text(studies):
    text = format_table(studies["gyro"][2])
    assert "RMS method error [deg/s]" in text and "thesis" in text and "single_axis" in text
    assert "procedure time [s]" in text
    assert "RMS check error" in format_table(studies["accel"][2], "check_rms")


def test_seed_reproducible():
    cfg = load_study(ACCEL, {"runs": 5, "factors": ["noise"]})
    a = run_study(cfg, ACCEL, np.random.default_rng(9))[0]
    b = run_study(cfg, ACCEL, np.random.default_rng(9))[0]
    assert a.equals(b)


def test_study_returns_the_units_of_its_table(tmp_path):
    """The per-run table comes with its units: the triad's error unit on the error
    columns, dimensionless coefficient errors; a table the study writes reads back."""
    from sinscli.io import read_table, write_table

    for path, unit in ((ACCEL, "m/s^2"), (GYRO, "rad/s")):
        cfg = load_study(path, {"runs": 2, "factors": ["noise"]})
        result = run_study(cfg, path, np.random.default_rng(1))
        runs, _ = result
        assert set(result.units) == set(runs.columns)
        assert {c for c, u in result.units.items() if u == unit} == {
            "err_mean", "err_std", "err_rms", "err_max", "bias_err_x", "bias_err_y",
            "bias_err_z", "check_rms"}
        assert {c for c, u in result.units.items() if u != unit} == {
            "triad", "method", "factor", "run", "scale_err_x", "scale_err_y", "scale_err_z",
            "cross_err_rms"}
        out = write_table(tmp_path / f"{cfg.triad}.parquet", runs, "calibration_study_runs",
                          result.units)
        assert read_table(out).units == result.units
