"""The Fig. 9 and reduction-factor report items on small artefacts."""

from __future__ import annotations

from pathlib import Path

from click.testing import CliRunner

from sinscli.cli.main import cli

REPO = Path(__file__).resolve().parents[1]


def _ok(*args):
    res = CliRunner().invoke(cli, [str(a) for a in args], catch_exceptions=False)
    assert res.exit_code == 0, res.output
    return res


def write_compensation_artefacts(run):
    """Small Fig. 9 attitudes and reduction grids in the run folder's layout."""
    (run / "fig9").mkdir(parents=True, exist_ok=True)
    for name in ("grid", "grid_noise"):
        (run / "compensation" / name).mkdir(parents=True, exist_ok=True)
    _ok("simulate", "motion", "-c", REPO / "configs/thesis/fig9.yaml", "--set", "duration=4",
        "-o", run / "fig9/imu.parquet", "-q")
    _ok("integrate", run / "fig9/imu.parquet", "--initial", "truth", "-o",
        run / "fig9/attitude.parquet", "-q")
    _ok("integrate", run / "fig9/imu.parquet", "--initial", "truth", "--coning-compensation",
        "-o", run / "fig9/attitude_compensated.parquet", "-q")
    _ok("sweep-coning", "-c", REPO / "configs/thesis/fig7.yaml", "--set", "frequency.points=40",
        "-o", run / "fig9/fig7_sweep.parquet", "-q")
    _ok("integrate", run / "fig9/imu.parquet", "--initial", "truth", "--coning-compensation",
        run / "fig9/fig7_sweep.fits.yaml", "-o", run / "fig9/attitude_compensated_model13.parquet",
        "-q")
    for name in ("grid", "grid_noise"):
        _ok("sweep-coning", "-c", REPO / f"configs/thesis/compensation_{name}.yaml",
            "--set", "frequency.points=4", "--set", "amplitude_deg=[1.0]",
            "-o", run / f"compensation/{name}/sweep.parquet", "-q")


def test_fig9_and_reduction_items(tmp_path):
    run = tmp_path / "run"
    write_compensation_artefacts(run)
    _ok("report", run, "-o", tmp_path / "rep", "--item", "fig9_compensation",
        "--item", "compensation_reduction", "-q")
    page = (tmp_path / "rep" / "index.html").read_text()
    assert "reduction" in page and "reproduced" in page and "not reproduced" not in page
    assert "with model (13)" in page
    assert (tmp_path / "rep" / "compensation_reduction.png").exists()
    assert (tmp_path / "rep" / "fig9_compensation.png").exists()
