"""`sinscli plot`: each artefact kind's figure shows its values in the units its axes say
(read back from the figure's lines) and is written in the format the extension names."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from sinscli.cli.main import cli
from sinscli.io import read_table
from sinscli.plot import figure_of

C = "configs"
REPO = Path(__file__).resolve().parents[1]


def _run(*argv):
    r = CliRunner().invoke(cli, [str(a) for a in argv] + ["-q"])
    assert r.exit_code == 0, r.output


@pytest.fixture(scope="module")
def made(tmp_path_factory):
    d = tmp_path_factory.mktemp("plot")
    _run("simulate", "motion", "--set", "duration=2", "-o", d / "m.parquet")
    _run("integrate", d / "m.parquet", "-o", d / "att.parquet")
    _run("simulate", "calibration", "-c", f"{C}/calibration/six_position.yaml", "--set",
         "sample_rate_hz=20", "--seed", 1, "-o", d / "sess.parquet")
    _run("simulate", "calibration", "-c", f"{C}/noise/static_mems.yaml", "--set",
         "positions=[{name: hold, up: '+z', north: '+y', duration_s: 120}]", "--seed", 1,
         "-o", d / "static.parquet")
    _run("noise", d / "static.parquet", "-o", d / "n.yaml")
    _run("sweep-coning", "-c", f"{C}/thesis/fig5.yaml", "--method", "SAKS3h4", "--set",
         "mu.points=4", "-o", d / "sw.parquet")
    return d


def _line(ax, label):
    (line,) = [ln for ln in ax.get_lines() if ln.get_label() == label]
    return line.get_xdata(), line.get_ydata()


def test_attitude_angles_in_degrees_and_errors_below(made):
    fig = figure_of(made / "att.parquet")
    d = read_table(made / "att.parquet").data
    top, errs = fig.axes[0], fig.axes[1]
    for c in ("yaw", "pitch", "roll"):
        x, y = _line(top, c)
        assert np.array_equal(x, d["t"]) and np.allclose(y, np.degrees(d[c]), rtol=1e-15)
    unit = errs.get_ylabel().rsplit(", ", 1)[1]
    k = np.degrees(1.0) * (3600 if unit == "arcsec" else 1)
    assert np.allclose(_line(errs, "err_angle")[1], d["err_angle"] * k, rtol=1e-15)


def test_record_rates_in_deg_s_and_every_hold_found_static(made):
    fig = figure_of(made / "sess.parquet")
    table = read_table(made / "sess.parquet")
    d, dt = table.data, table.meta["sample_interval_s"]
    y = _line(fig.axes[0], "gyro_x")[1]
    want = np.degrees(d["gyro_x"] / dt) if table.units["gyro_x"] == "rad" else \
        np.degrees(d["gyro_x"])
    assert np.allclose(y, want, rtol=1e-14)
    edges = [(p.get_x(), p.get_x() + p.get_width()) for p in fig.axes[0].patches]
    sec = d["section"].astype(str)
    for name in sorted(set(sec) - {"", "turn", "move"}):
        t = d["t"][sec == name]
        mid = float(t.iloc[len(t) // 2])
        assert any(a <= mid <= b for a, b in edges), f"hold {name} at {mid} s not shaded"


def test_allan_curve_and_sweep(made):
    fig = figure_of(made / "n.curve.parquet")
    d = read_table(made / "n.curve.parquet").data
    assert np.array_equal(_line(fig.axes[0], "gyro_x")[1], d["adev_gyro_x"])
    fig = figure_of(made / "sw.parquet")
    s = read_table(made / "sw.parquet").data.sort_values("mu")
    x, y = _line(fig.axes[0], "poisson-picard-s3n4")
    assert np.array_equal(x, s["mu"]) and np.array_equal(y, np.abs(s["drift_deg_h"]))


@pytest.mark.parametrize("name,magic", [("a.png", b"\x89PNG"), ("a.svg", b"<?xml"),
                                        ("a.pdf", b"%PDF")])
def test_written_as_the_extension_says(made, tmp_path, name, magic):
    r = CliRunner().invoke(cli, ["plot", str(made / "att.parquet"), "-o", str(tmp_path / name)])
    assert r.exit_code == 0, r.output
    assert (tmp_path / name).read_bytes()[:len(magic)] == magic


def test_refusals_name_the_problem_and_write_nothing(made, tmp_path):
    r = CliRunner().invoke(cli, ["plot", str(made / "att.parquet"), "-o", str(tmp_path / "a.jpg")])
    assert r.exit_code == 2 and ".png, .svg, .pdf" in r.output
    (tmp_path / "in").mkdir()
    bad = tmp_path / "in" / "att.parquet"
    bad.write_bytes(b"not a parquet")
    r = CliRunner().invoke(cli, ["plot", str(bad), "-o", str(tmp_path / "a.png")])
    assert r.exit_code == 1 and "not a readable Parquet file" in r.output
    assert not (tmp_path / "a.png").exists()


def test_calibration_residuals_per_position(made, tmp_path):
    import yaml

    _run("calibrate", made / "sess.parquet", "-o", tmp_path / "cal.yaml")
    doc = yaml.safe_load((tmp_path / "cal.yaml").read_text())
    fig = figure_of(tmp_path / "cal.yaml")
    names = list(doc["positions"])
    top = fig.axes[0]
    heights = [p.get_height() for p in top.patches]
    want = [doc["positions"][n]["accel"]["norm_error_m_s2"] * 1e3 for n in names
            if "norm_error_m_s2" in doc["positions"][n].get("accel", {})]
    assert np.allclose(heights, want, rtol=1e-15) and "mm/s²" in top.get_ylabel()
    assert [t.get_text() for t in fig.axes[-1].get_xticklabels()] == names
    gyro = next(ax for ax in fig.axes if ax.get_ylabel().startswith("gyro"))
    before = _line(gyro, "gyro: before")[1]
    assert np.allclose(before, [np.degrees(doc["positions"][n]["gyro"]["mean_error_before"])
                                for n in names], rtol=1e-15)
    res = CliRunner().invoke(cli, ["plot", str(tmp_path / "cal.yaml"), "-o",
                                   str(tmp_path / "cal.svg")])
    assert res.exit_code == 0 and (tmp_path / "cal.svg").read_text().startswith("<?xml")


def test_noise_yaml_draws_its_curve_and_other_yaml_kinds_are_refused(made, tmp_path):
    fig = figure_of(made / "n.yaml")
    curve = read_table(made / "n.curve.parquet").data
    x, y = _line(fig.axes[0], "gyro_x")
    assert np.array_equal(x, curve["tau"]) and np.array_equal(y, curve["adev_gyro_x"])
    (tmp_path / "m.yaml").write_text("columns: {gyro: [a, b, c]}\n")
    res = CliRunner().invoke(cli, ["plot", str(tmp_path / "m.yaml"), "-o",
                                   str(tmp_path / "m.png")])
    assert res.exit_code == 1 and "has no figure" in res.output
    assert not (tmp_path / "m.png").exists()


def test_fits_yaml_draws_its_sweep_with_model_13(made):
    import yaml

    doc = yaml.safe_load((made / "sw.fits.yaml").read_text())
    fig = figure_of(made / "sw.fits.yaml")
    ax = fig.axes[0]
    sweep_rows = read_table(made / "sw.parquet").data
    drawn = 0
    for entries in doc["fits"].values():
        for e in entries:
            if not e.get("model13"):
                continue
            m = e["model13"]
            (line,) = [ln for ln in ax.get_lines() if ln.get_label().startswith(
                f"{e['method']} model (13)")]
            mu, y = line.get_xdata(), line.get_ydata()
            want = np.abs(m["k"] * mu ** m["N"] + m["g"] * mu ** (m["N"] + 2)) \
                * e["amplitude"] ** 2 * sweep_rows["omega"].iloc[0] * np.degrees(1.0) * 3600
            assert np.allclose(y, want, rtol=1e-12)
            drawn += 1
    assert drawn >= 1


def test_yaml_links_relative_to_where_the_command_ran(tmp_path, monkeypatch):
    """`noise -o runs/n.yaml` stores curve_file 'runs/n.curve.parquet' (as given): plot
    finds it from the folder it ran in, and from inside runs/."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "runs").mkdir()
    _run("simulate", "calibration", "-c", f"{REPO}/configs/noise/static_mems.yaml", "--set",
         "positions=[{name: hold, up: '+z', north: '+y', duration_s: 60}]", "--seed", 1,
         "-o", "runs/s.parquet")
    _run("noise", "runs/s.parquet", "-o", "runs/n.yaml")
    assert figure_of("runs/n.yaml") is not None
    monkeypatch.chdir(tmp_path / "runs")
    assert figure_of("n.yaml") is not None


def test_a_record_that_turns_throughout_has_no_static_window(tmp_path):
    """The ROS example turns at 0.5 rad/s (28.6 °/s) about the vertical the whole second:
    the detector, judging against the record's own (turning) rest, would call it static;
    the figure must not."""
    r = CliRunner().invoke(cli, ["import", f"{REPO}/configs/ros/example_imu.bag", "-o",
                                 str(tmp_path / "ros.parquet"), "-q"])
    assert r.exit_code == 0, r.output
    fig = figure_of(tmp_path / "ros.parquet")
    assert np.degrees(read_table(tmp_path / "ros.parquet").data["gyro_z"]).mean() > 20
    assert not [p for ax in fig.axes for p in ax.patches]
