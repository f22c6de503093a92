"""`sinscli report`: every figure and table from tiny artefacts written by the real writers;
damaged and missing artefacts are reported by name while the rest is still built."""

from __future__ import annotations

import math
import re
import shutil

import numpy as np
import pandas as pd
import pytest
from click.testing import CliRunner

from sinscli.cli.main import cli
from sinscli.drift.sweep import SWEEP_UNITS, FitConfig, fit_models
from sinscli.io import write_table, write_yaml_artefact

FIGURES = ("fig4_yaw_error", "fig4b_yaw_error_rate_held", "fig5_delta_vs_mu", "fig6_ratio", "phase_delta_vs_epsilon",
           "fig7_drift_vs_frequency", "law_fourth_vs_simulation")
TABLES = ("all_methods_fits", "law_validity", "table1_calibration_accelerometers",
          "table2_calibration_gyros", "law_fourth_amplitude_range")


# --- tiny artefacts -------------------------------------------------------------------

def _rows(method, equation, a, eps, omega, h, delta, law=math.nan, law2=None):
    """One sweep row; ``law`` the two-term law (delta_law), ``law2`` its second-order part
    (delta_law2, the same as ``law`` unless given)."""
    drift = delta * a * a * omega
    return {"method": method, "equation": equation, "amplitude": a, "epsilon": eps,
            "omega": omega, "frequency_hz": omega / (2 * math.pi), "h": h, "mu": omega * h,
            "drift": drift, "drift_deg_h": math.degrees(drift) * 3600,
            "drift_stderr": abs(drift) * 1e-6 + 1e-30, "delta": delta, "delta_law": law,
            "delta_law2": law if law2 is None else law2, "orthonormality": 1e-15, "updates": 100}


def _write_sweep(folder, rows, fit: FitConfig, config: dict):
    folder.mkdir(parents=True, exist_ok=True)
    df = pd.DataFrame(rows)
    write_table(folder / "sweep.parquet", df, "coning_sweep", SWEEP_UNITS,
                {"command": "sweep-coning", "config": config, "frame": "enu-rfu"})
    write_yaml_artefact(folder / "sweep.fits.yaml", "coning_fits", {"fits": fit_models(df, fit)},
                        meta={"config": config, "source": str(folder / "sweep.parquet")})


def _write_fig4(run):
    folder = run / "fig4"
    folder.mkdir(parents=True)
    h = 0.05
    t = np.arange(0, 201) * h
    imu = pd.DataFrame({"t": t, "gyro_x": 0.1 * np.cos(t), "gyro_y": 0.1 * np.sin(t),
                        "gyro_z": 0.005 * np.ones_like(t)})
    cfg = {"motion": {"kind": "coning", "theta_m": 0.1, "phi_m": 0.1, "omega": 1.0,
                      "epsilon": math.pi / 2}, "sample_interval": h, "duration": 10.0}
    write_table(folder / "imu.parquet", imu, "imu", {c: ("s" if c == "t" else "rad/s") for c in imu},
                {"gyro_kind": "rate", "accel_kind": "specific_force", "sample_interval_s": h,
                 "command": "simulate motion", "config": cfg})
    ta = t[::2]
    cols = {"t": ta, "q0": np.ones_like(ta), "q1": 0 * ta, "q2": 0 * ta, "q3": 0 * ta,
            "yaw": 1e-9 * ta, "pitch": 0.1 * np.cos(ta), "roll": 0.1 * np.sin(ta)}
    for i in range(3):
        for j in range(3):
            cols[f"c{i}{j}"] = np.full_like(ta, float(i == j))
    cols.update({"err_yaw": 1e-9 * ta + 1e-11 * np.sin(ta), "err_pitch": 1e-12 * np.sin(ta),
                 "err_roll": 1e-12 * np.cos(ta)})
    units = {k: "-" for k in cols}
    units.update({"t": "s", "yaw": "rad", "pitch": "rad", "roll": "rad", "err_yaw": "rad",
                  "err_pitch": "rad", "err_roll": "rad"})
    for name, method in (("attitude.parquet", "poisson-rk4"),
                         ("attitude_hold.parquet", "poisson-rk4-hold")):
        write_table(folder / name, pd.DataFrame(cols), "attitude", units,
                    {"method": method, "update_interval_s": 0.1, "command": "integrate",
                     "source": str(folder / "imu.parquet")})


def _write_calibration(run):
    """One study per triad, in the layout of `sinscli calibrate --study` (two files of one
    kind: each table must pick its own)."""
    (run / "calibration").mkdir()
    for triad, units, methods, rms in (
            ("accel", "m/s^2", ("test_rotations", "six_position", "spatial"), 1.5e-5),
            ("gyro", "rad/s", ("single_axis", "spatial"), 1.5e-7)):
        ms = {}
        for i, m in enumerate(methods):
            cases = {c: {"mean": 0.0, "std": rms * (i + 1) * j, "rms": rms * (i + 1) * j}
                     for j, c in enumerate(("bias_instability", "scale_factor_instability",
                                            "noise", "positioning", "all"), start=1)}
            ms[m] = {"method": m, "positions": 8, "cases": cases,
                     "totals_rms": {"thesis_factors": rms * (i + 1) * math.sqrt(14)}}
        body = {"study": f"{triad}_study", "triad": triad, "runs": 20,
                "units": {"error": units}, "cases": list(cases), "methods": ms}
        write_yaml_artefact(run / "calibration" / f"{triad}_runs.summary.yaml",
                            "calibration_study", body,
                            meta={"command": "calibrate --study", "seed": 1,
                                  "config_file": "configs/none.yaml"})


def _write_law_amplitude(run):
    """The law_amplitude sweep: two methods at three amplitudes, the simulated δ off the
    two-term law by a sixth-order term c·a⁴, the second-order law off by a further
    fourth-order one."""
    rows = []
    for m, eq, k, c in (("bortz-2sample", "bortz", -0.0165, 0.5), ("SAKS3h4", "poisson", 0.0123, 500.0)):
        for a in (0.01, 0.1, 0.3):
            for mu in np.geomspace(0.01, 0.5, 7):
                law2 = k * mu ** 4
                law = law2 * (1 - 0.4 * a * a)
                rows.append(_rows(m, eq, a, math.pi / 2, 1.0, mu, law * (1 + c * a ** 4), law, law2))
    _write_sweep(run / "law_amplitude", rows, FitConfig(mu_min=0.01, mu_max=0.1, floor=1e-13),
                 {"methods": ["bortz-2sample", "SAKS3h4"], "fit": {"floor": 1e-13}})


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    run = tmp_path_factory.mktemp("run")
    _write_fig4(run)
    a, eps = 0.1, math.pi / 2
    mus = np.geomspace(1e-3, 1.0, 13)
    rows = []
    for m, eq, k in (("bortz-2sample", "bortz", -0.0165), ("poisson-picard-s3n4", "poisson", 0.0123)):
        rows += [_rows(m, eq, a, eps, 1.0, mu, k * mu ** 4 - 0.005 * mu ** 6, k * mu ** 4) for mu in mus]
    fit = FitConfig(mu_min=0.01, mu_max=0.1, floor=1e-13)
    sweep_cfg = {"methods": ["bortz-2sample", "SAKS3h4"], "amplitude": [a], "fit":
                 {"mu_min": 0.01, "mu_max": 0.1, "floor": 1e-13}}
    _write_sweep(run / "fig5", rows, fit, sweep_cfg)
    _write_sweep(run / "all", rows, fit, {**sweep_cfg, "methods": ["all"]})
    rows = []
    for n in (1, 2, 3, 4):
        for e in np.radians(np.arange(0, 181, 30)):
            shape = (1 + np.cos(2 * e)) if n % 2 else (1 - np.cos(2 * e))
            rows.append(_rows(f"poisson-picard-s3n{n}", "poisson", a, e, 1.0, 0.1,
                              10.0 ** (-2 * n) * (shape + 1e-3)))
    _write_sweep(run / "phase", rows, FitConfig(mu_min=0, mu_max=1), {"methods": "phase"})
    amp, h = math.radians(1.0), 0.005
    rows = [_rows("poisson-picard-s3n4", "poisson", amp, eps, 2 * math.pi * f, h,
                  0.0123 * (2 * math.pi * f * h) ** 4 - 0.005 * (2 * math.pi * f * h) ** 6,
                  0.0125 * (2 * math.pi * f * h) ** 4 - 0.0051 * (2 * math.pi * f * h) ** 6)
            for f in np.linspace(0.5, 60, 60)]
    _write_sweep(run / "fig7", rows, FitConfig(mu_min=0, mu_max=0.1), {"methods": ["SAKS3h4"]})
    _write_law_amplitude(run)
    _write_calibration(run)
    from test_alignment_study import write_study_artefact
    from test_chapter5 import write_ch5_artefacts
    from test_real_recordings import write_real_artefacts

    write_study_artefact(run)
    write_ch5_artefacts(run, sample_rate_hz=100.0)          # the chapter-5 attitude items
    write_real_artefacts(run)                                # the real-recording items
    from test_compensation_report import write_compensation_artefacts

    write_compensation_artefacts(run)                        # Fig. 9, reduction factor
    from test_noise_report import write_noise_artefacts

    write_noise_artefacts(run)                               # Allan deviation figures
    return run


def _build(run, out, **kw):
    from sinscli.report.build import build_report

    return build_report(run, out, **kw)


# --- tests ----------------------------------------------------------------------------

def test_every_figure_and_table_is_built(run_dir, tmp_path):
    out = tmp_path / "report"
    summary = _build(run_dir, out)
    status = {r.item.name: (r.status, r.reason) for r in summary.results}
    assert all(s == "built" for s, _ in status.values()), [v for v in status.items() if v[1][0] != "built"]
    for name in FIGURES:
        for ext in ("png", "svg"):
            assert (out / f"{name}.{ext}").stat().st_size > 1000, name
    for name in TABLES:
        for ext in ("csv", "md"):
            assert (out / f"{name}.{ext}").stat().st_size > 100, name
    html = (out / "index.html").read_text(encoding="utf-8")
    for name in FIGURES:
        assert f'<img src="{name}.png"' in html
    assert "Thesis claims" in html and "Measured here" in html
    assert "-5.1994e-03" in html                      # thesis g shown next to ours
    assert "g implied by the two-term law" in html    # and the g the law implies
    amp_tab = pd.read_csv(out / "law_fourth_amplitude_range.csv").set_index("method")
    # δ = law (1 + c a⁴): c = 0.5 holds to 1 % at every amplitude (0.4 % at 0.3 rad), c = 500
    # up to 0.01 rad (5 % at 0.1); the second-order law, off by a further −0.4 a², fails at
    # 0.3 rad (−3.6 %) for c = 0.5
    assert amp_tab.loc["bortz-2sample", "two-term law holds up to a [rad]"] == pytest.approx(0.3)
    assert amp_tab.loc["bortz-2sample", "second-order law holds up to a [rad]"] == pytest.approx(0.1)
    assert amp_tab.loc["SAKS3h4", "two-term law holds up to a [rad]"] == pytest.approx(0.01)
    assert amp_tab.loc["SAKS3h4", "fails from a [rad]"] == pytest.approx(0.1)
    assert "theta_m" in html                      # fig4 config followed to the IMU source
    links = re.findall(r'(?:href|src)="([^"#]*)"', html)
    assert links and not [u for u in links if u.startswith(("/", "file:", "http"))]
    # the ratio of the synthetic sweep: -0.0165 / 0.0123 at small μ
    assert "-1.341" in html
    tab = pd.read_csv(out / "all_methods_fits.csv")
    assert set(tab["method"]) == {"bortz-2sample", "poisson-picard-s3n4"}
    assert np.allclose(tab["N"], 4, atol=0.05)
    cal = pd.read_csv(out / "table2_calibration_gyros.csv").set_index(["method", "factor"])
    row = cal.loc[("single-axis", "bias instability")]
    assert row["thesis RMS [deg/s]"] == pytest.approx(1.6098e-4)
    assert row["ours RMS [deg/s]"] == pytest.approx(math.degrees(1.5e-7))
    tot = cal.loc[("spatial", "total (geometric sum of the three)")]
    assert tot["ours RMS [deg/s]"] == pytest.approx(math.degrees(3e-7 * math.sqrt(14)))
    assert tot["thesis RMS [deg/s]"] == pytest.approx(math.sqrt(1.0628e-4**2 + 1.4812e-5**2
                                                                + 1.9322e-4**2))
    acc = pd.read_csv(out / "table1_calibration_accelerometers.csv")
    assert set(acc["method"]) == {"test rotations", "spatial", "six_position"}
    assert "positioning" not in set(acc["factor"])


def test_damaged_and_missing_artefacts_are_named_and_the_rest_is_built(run_dir, tmp_path):
    run = tmp_path / "run"
    shutil.copytree(run_dir, run)
    sweep = run / "fig5" / "sweep.parquet"
    sweep.write_bytes(sweep.read_bytes()[:200])         # truncated
    shutil.rmtree(run / "phase")
    (run / "calibration" / "accel_runs.summary.yaml").unlink()
    out = tmp_path / "report"
    summary = _build(run, out, items=["fig4_yaw_error", "fig5_delta_vs_mu", "fig6_ratio",
                                      "phase_delta_vs_epsilon", "table1_calibration_accelerometers",
                                      "table2_calibration_gyros"])
    status = {r.item.name: r for r in summary.results}
    for name in ("fig5_delta_vs_mu", "fig6_ratio"):
        assert status[name].status == "damaged"
        assert str(sweep) in status[name].reason and "not a readable Parquet file" in status[name].reason
        assert "\n" not in status[name].reason
        assert not (out / f"{name}.png").exists()
    assert status["phase_delta_vs_epsilon"].status == "missing"
    assert str(run / "phase" / "sweep.parquet") in status["phase_delta_vs_epsilon"].reason
    assert status["table1_calibration_accelerometers"].status == "missing"
    assert "no suitable calibration_study" in status["table1_calibration_accelerometers"].reason
    assert status["table2_calibration_gyros"].status == "built"     # the other study
    # fig4's optional cross-check input is the damaged sweep: there but unreadable, it is
    # not passed over silently — fig4 is damaged too, naming it
    assert status["fig4_yaw_error"].status == "damaged"
    assert "optional input sweep is damaged" in status["fig4_yaw_error"].reason
    assert str(sweep) in status["fig4_yaw_error"].reason
    assert not (out / "fig4_yaw_error.png").exists()
    html = (out / "index.html").read_text(encoding="utf-8")
    assert "Not built:" in html
    assert "damaged" in html and "missing" in html
    assert str(sweep) in html
    assert "phase/sweep.parquet" in html
    assert summary.line().startswith("report: 1 built, 2 missing, 3 damaged")


def test_wrong_content_and_bug_in_one_item_do_not_stop_the_others(run_dir, tmp_path):
    from sinscli.report.registry import REGISTRY, Output, figure, parquet

    @figure("zz_test_broken", title="broken", sweep=parquet("fig7/sweep.parquet", "coning_sweep"))
    def broken(src):
        raise ZeroDivisionError("boom")

    @figure("zz_test_extra", title="extra", sweep=parquet("fig7/sweep.parquet", "coning_sweep"))
    def extra(src):
        from sinscli.report.plotting import new_figure

        fig = new_figure()
        fig.subplots().plot(src.table("sweep").data["mu"])
        return Output(figure=fig, measured=["ok"])

    try:
        summary = _build(run_dir, tmp_path / "r", items=["zz_test_broken", "zz_test_extra"])
    finally:
        REGISTRY.pop("zz_test_broken")
        REGISTRY.pop("zz_test_extra")
    status = {r.item.name: r for r in summary.results}
    assert status["zz_test_broken"].status == "failed"
    assert status["zz_test_broken"].reason == "internal error: ZeroDivisionError: boom"
    assert status["zz_test_extra"].status == "built"
    assert (tmp_path / "r" / "zz_test_extra.svg").exists()


def test_cli_report(run_dir, tmp_path):
    runner = CliRunner()
    out = tmp_path / "rep"
    args = ["report", str(run_dir), "-o", str(out), "--item", "fig6_ratio",
            "--item", "all_methods_fits"]
    res = runner.invoke(cli, args)
    assert res.exit_code == 0, res.output
    assert f"report: 2 built -> {out / 'index.html'}" in res.output
    assert (out / "fig6_ratio.png").exists() and (out / "all_methods_fits.md").exists()
    res = runner.invoke(cli, args)
    assert res.exit_code == 1
    assert f"{out / 'index.html'}: output exists (use --force to overwrite)" in res.output
    assert runner.invoke(cli, args + ["--force"]).exit_code == 0
    other = tmp_path / "busy"
    other.mkdir()
    (other / "fig6_ratio.png").write_bytes(b"someone's file")
    res = runner.invoke(cli, ["report", str(run_dir), "-o", str(other), "--item", "fig6_ratio"])
    assert res.exit_code == 1 and "folder is not empty (use --force" in res.output
    assert (other / "fig6_ratio.png").read_bytes() == b"someone's file"
    res = runner.invoke(cli, ["report", str(tmp_path / "nope"), "-o", str(out)])
    assert res.exit_code == 1
    assert f"{tmp_path / 'nope'}: no such run folder" in res.output
    res = runner.invoke(cli, ["report", str(run_dir), "-o", str(out), "--item", "fig99"])
    assert res.exit_code == 1 and "unknown report item" in res.output


def test_cli_report_help():
    res = CliRunner().invoke(cli, ["report", "--help"])
    assert res.exit_code == 0
    assert "sinscli report runs/thesis -o runs/thesis/report --force" in res.output


def test_cli_report_exits_1_naming_items_not_built(run_dir, tmp_path):
    run = tmp_path / "run"
    shutil.copytree(run_dir, run)
    (run / "fig5" / "sweep.parquet").write_text("not parquet")
    shutil.rmtree(run / "phase")
    out = tmp_path / "rep"
    res = CliRunner().invoke(cli, ["report", str(run), "-o", str(out), "--item", "fig6_ratio",
                                   "--item", "all_methods_fits"])
    assert res.exit_code == 1, res.output
    last = res.output.strip().splitlines()[-1]
    assert last == (f"Error: {out}: 1 report item(s) not built: fig6_ratio (damaged); "
                    f"the rest is in {out / 'index.html'}")
    assert (out / "all_methods_fits.csv").exists() and (out / "index.html").exists()
    # items only missing their artefacts, when not asked for by name: still exit 0
    res = CliRunner().invoke(cli, ["report", str(run), "-o", str(tmp_path / "all"),
                                   "--item", "all_methods_fits"])
    assert res.exit_code == 0, res.output
    res = CliRunner().invoke(cli, ["report", str(run), "-o", str(tmp_path / "ph"),
                                   "--item", "phase_delta_vs_epsilon"])
    assert res.exit_code == 1 and "phase_delta_vs_epsilon (missing)" in res.output
