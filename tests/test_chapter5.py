"""The thesis's chapter-5 tests reproduced from simulated stand sessions
(configs/thesis/ch5_*.yaml, seed 1), as `make reproduce` runs them (mk/ch5.mk): simulate →
align on the first 60 s → integrate by SAKS3h4 from the alignment. Each check is against an
independent truth: the simulation's exact attitude, the Earth-rate projections in closed
form, the closed-form coning-drift law."""

from __future__ import annotations

import math

import numpy as np
import pytest
import yaml
from click.testing import CliRunner

from sinscli.attitude import dcm_from_quat, rotvec_from_dcm
from sinscli.cli.main import cli
from sinscli.earth import EARTH_RATE_RAD_S, earth_rate_reference
from sinscli.io import read_table
from sinscli.io.schemas import TRUTH_Q
from sinscli.report.attitude_figures import dcms, relative_angle, sinusoid, static_change

LAT = math.radians(50.45)
ARCSEC = math.radians(1 / 3600)
CASES = ("fixed_base", "rotation_x", "rotation_y", "rotation_z", "coning")


def _ok(*args):
    res = CliRunner().invoke(cli, [str(a) for a in args], catch_exceptions=False)
    assert res.exit_code == 0, res.output
    return res


def write_ch5_artefacts(run, sample_rate_hz: float | None = None):
    """The chapter-5 artefacts of mk/ch5.mk under ``run/ch5`` (also used, at a lower sample
    rate, by tests/test_report.py's whole report); returns that folder."""
    d = run / "ch5"
    d.mkdir(parents=True, exist_ok=True)
    rate = ("--set", f"sample_rate_hz={sample_rate_hz}") if sample_rate_hz else ()
    for case in CASES:
        imu, al = d / f"{case}.parquet", d / f"{case}.alignment.yaml"
        _ok("simulate", "stand", "-c", f"configs/thesis/ch5_{case}.yaml", "--seed", 1, *rate,
            "-o", imu, "-q", "--force")
        _ok("align", imu, "--window", "0:60", "-o", al, "-q", "--force")
        _ok("integrate", imu, "-m", "SAKS3h4", "--alignment", al, "--earth-rate", "-o",
            d / f"{case}.attitude.parquet", "-q", "--force")
    _ok("integrate", d / "fixed_base.parquet", "-m", "SAKS3h4", "--alignment",
        d / "fixed_base.alignment.yaml", "-o", d / "fixed_base.attitude_inertial.parquet", "-q",
        "--force")
    return d


@pytest.fixture(scope="module")
def ch5(tmp_path_factory):
    return write_ch5_artefacts(tmp_path_factory.mktemp("run"))


def _truth_at(imu, t):
    """The exact attitude of the record at the instants t (its rows, or the start)."""
    data = imu.data
    ti = data["t"].to_numpy()
    idx = np.searchsorted(ti, t - 1e-9)
    c = np.empty((len(t), 3, 3))
    at_row = (idx < len(ti)) & (np.abs(ti[np.minimum(idx, len(ti) - 1)] - t) < 1e-9)
    c[at_row] = dcm_from_quat(data[list(TRUTH_Q)].to_numpy()[idx[at_row]])
    c[~at_row] = dcm_from_quat(np.asarray(imu.meta["truth_initial_q"]))
    return c


def test_fixed_base_without_the_earth_rate_drifts_at_its_projections(ch5):
    """Relative to inertial space the computed attitude is the truth turned with the Earth:
    C T⁻¹ ≈ exp(t [W×]) E₀ with W = Ω (0, cos L, sin L) in ENU, so its rotation vector
    grows at W (9.58 °/h north, 11.60 °/h up at 50.45° N)."""
    att = read_table(ch5 / "fixed_base.attitude_inertial.parquet").data
    imu = read_table(ch5 / "fixed_base.parquet")
    t = att["t"].to_numpy()
    rv = rotvec_from_dcm(dcms(att) @ np.swapaxes(_truth_at(imu, t), -1, -2))
    slope = np.polyfit(t, rv, 1)[0]
    w = earth_rate_reference(LAT)
    assert w == pytest.approx(EARTH_RATE_RAD_S * np.array([0, math.cos(LAT), math.sin(LAT)]))
    # the residual sensor errors move the slope by their ARW (0.003 °/√h: ~1e-7 rad/s over
    # 160 s) and bias (0.005 °/h = 2.4e-8 rad/s): 0.3 % of the projections
    assert np.abs(slope - w).max() < 3e-7
    assert slope[1] / w[1] == pytest.approx(1.0, abs=0.005)
    assert slope[2] / w[2] == pytest.approx(1.0, abs=0.005)


def test_fixed_base_with_the_earth_rate_stays_within_the_sensor_errors(ch5):
    """Thesis: 13.3″ over 100 s. Ours: the attitude's largest excursion over the 100 s after
    the alignment window, against what the residual sensor errors allow (3σ of the angle
    random walk and bias over 100 s on three axes, plus one pulse of 2″ per axis)."""
    att = read_table(ch5 / "fixed_base.attitude.parquet").data
    change = static_change(att, 60.0, 160.0)
    cfg = yaml.safe_load(open("configs/thesis/ch5_fixed_base.yaml"))["gyro"]
    arw = math.radians(cfg["noise_density_deg_rth"]) / 60.0          # rad/√s
    bias = math.radians(cfg["bias_instability_deg_h"]) / 3600.0       # rad/s
    q = cfg["quantization_increment_arcsec"] * ARCSEC
    allowed = math.sqrt(3) * (3 * arw * math.sqrt(100.0) + 3 * bias * 100.0 + q)
    assert change["max_angle"] < allowed
    assert change["max_angle"] < 13.3 * ARCSEC
    # and the attitude stays at the truth to the alignment's error (its 1σ from the record)
    al = yaml.safe_load(open(ch5 / "fixed_base.alignment.yaml"))
    sigma = math.radians(max(al["expected_accuracy_deg"].values()))
    assert att["err_angle"].max() < 3 * sigma


@pytest.mark.parametrize("axis", "xyz")
def test_one_second_rotation_ends_within_a_thousandth_of_a_degree(ch5, axis):
    """Thesis: the stand turned 89.967° in 1 s, the system showed 89.966°. Ours: the angle
    turned between the update instants at 60 s and the first at or after 61 s (at rest),
    against the truth's at the same instants, and the whole relative rotation's error."""
    att = read_table(ch5 / f"rotation_{axis}.attitude.parquet").data
    imu = read_table(ch5 / f"rotation_{axis}.parquet")
    t = att["t"].to_numpy()
    i0, i1 = np.searchsorted(t, 60.0 - 1e-9), np.searchsorted(t, 61.0 - 1e-9)
    c, tr = dcms(att), _truth_at(imu, t[[i0, i1]])
    turned, true = relative_angle(c[i0], c[i1]), relative_angle(tr[0], tr[1])
    assert math.degrees(true) == pytest.approx(89.967, abs=1e-9)
    assert abs(math.degrees(turned - true)) < 1e-3
    assert math.degrees(relative_angle(c[i0].T @ c[i1], tr[0].T @ tr[1])) < 1e-3


def test_coning_amplitudes_and_no_visible_algorithmic_drift(ch5):
    """Thesis: amplitudes 1.0480° and 1.0382° (its stand), drift 4.2618e-9 rad by model
    (13), invisible. Ours: 1° of coning simulated, so the computed amplitudes equal the
    truth's, ~1°; the drift the closed-form law predicts for SAKS3h4 at this μ is far below
    what the sensor errors leave in the yaw error."""
    from sinscli.drift.laws import small_amplitude_delta
    from sinscli.integrators import get_method

    att = read_table(ch5 / "coning.attitude.parquet").data
    imu = read_table(ch5 / "coning.parquet")
    t = att["t"].to_numpy()
    sel = (t >= 60.0) & (t <= 80.0)
    om = 4 * math.pi
    true_e = {}
    from sinscli.attitude import euler_from_dcm

    te = euler_from_dcm(_truth_at(imu, t[sel]))
    for i, name in enumerate(("yaw", "pitch", "roll")):
        fit = sinusoid(t[sel], att[name].to_numpy()[sel], om)
        true_e[name] = sinusoid(t[sel], te[:, i], om)["amplitude"]
        assert fit["amplitude"] == pytest.approx(true_e[name], abs=math.radians(1e-4))
    assert math.degrees(true_e["pitch"]) == pytest.approx(1.0, abs=1e-3)
    assert math.degrees(true_e["roll"]) == pytest.approx(1.0, abs=1e-3)
    mu = om * 1e-3
    law = small_amplitude_delta(get_method("SAKS3h4"), mu, math.pi / 2) * math.radians(1) ** 2 * om
    trend = sinusoid(t[sel], att["err_yaw"].to_numpy()[sel], om)["trend"]
    cfg = yaml.safe_load(open("configs/thesis/ch5_coning.yaml"))["gyro"]
    arw = math.radians(cfg["noise_density_deg_rth"]) / 60.0
    noise_slope = 3 * arw / math.sqrt(20.0) * math.sqrt(12.0)   # 3σ slope of a 20 s random walk
    assert abs(trend) < noise_slope
    assert abs(law) < 1e-4 * noise_slope


def test_noiseless_stand_coning_drifts_as_the_closed_form_law(tmp_path):
    """The same coning, sensors without errors and 100 Hz (μ = 0.126 rad), so that SAKS3h4's
    algorithmic drift is large enough to measure: the drift about the body's coning axis
    against the law (second order in the 1° amplitudes)."""
    from sinscli.drift.laws import small_amplitude_delta
    from sinscli.drift.measure import drift_slope
    from sinscli.integrators import get_method

    cfg = yaml.safe_load(open("configs/thesis/ch5_coning.yaml"))
    cfg.pop("gyro"), cfg.pop("accel")
    cfg["sample_rate_hz"] = 100.0
    cfg["segments"] = [{"kind": "static", "duration_s": 1.2}, cfg["segments"][1]]
    (tmp_path / "c.yaml").write_text(yaml.safe_dump(cfg))
    imu_p, att_p = tmp_path / "c.parquet", tmp_path / "a.parquet"
    _ok("simulate", "stand", "-c", tmp_path / "c.yaml", "--seed", 1, "-o", imu_p, "-q")
    _ok("integrate", imu_p, "-m", "SAKS3h4", "--initial", "truth", "--earth-rate",
        "--latitude-deg", 50.45, "--window", "1.21:21.2", "-o", att_p, "-q")
    att, imu = read_table(att_p).data, read_table(imu_p)
    t = att["t"].to_numpy()
    err = rotvec_from_dcm(np.swapaxes(_truth_at(imu, t), -1, -2) @ dcms(att))[:, 2]
    om, h = 4 * math.pi, 0.01
    slope, se = drift_slope(t, err, 2 * math.pi / om)
    law = small_amplitude_delta(get_method("SAKS3h4"), om * h, math.pi / 2)
    assert slope / (math.radians(1) ** 2 * om) == pytest.approx(law, rel=0.02)


def test_the_chapter5_report_items_say_reproduced(ch5, tmp_path):
    from sinscli.report.build import build_report

    names = ["ch5_fixed_base_attitude", "ch5_rotation_attitude", "ch5_coning_attitude"]
    summary = build_report(ch5.parent, tmp_path / "report", items=names)
    for r in summary.results:
        assert r.status == "built", r.reason
        text = " ".join(r.output.measured)
        assert "not reproduced" not in text and "reproduced" in text, text
        assert (tmp_path / "report" / f"{r.item.name}.png").stat().st_size > 1000
