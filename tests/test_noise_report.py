"""The report's Allan deviation figures (sinscli/report/items/noise_allan.py), built from
artefacts written by the real commands as mk/noise.mk runs them.

:func:`write_noise_artefacts` is also what the whole-report fixture of tests/test_report.py
needs to build these items (``write_noise_artefacts(run)``)."""

from pathlib import Path

import pytest
from click.testing import CliRunner

from sinscli.cli.main import cli

REPO = Path(__file__).resolve().parents[1]
REAL = REPO / "configs" / "real"
ITEMS = ("noise_static_mems", "noise_vqf_rest", "noise_ferraris_holds")


def _cli(*args):
    res = CliRunner().invoke(cli, [str(a) for a in args], catch_exceptions=False)
    assert res.exit_code == 0, res.output


def write_noise_artefacts(run: Path, sample_rate_hz: float = 20.0) -> None:
    """``run/noise/``: the three `sinscli noise` results of mk/noise.mk (the simulated hold
    at ``sample_rate_hz``; the real records imported here)."""
    folder = run / "noise"
    folder.mkdir(parents=True, exist_ok=True)
    static = folder / "static_mems.parquet"
    _cli("simulate", "calibration", "-c", REPO / "configs" / "noise" / "static_mems.yaml",
         "--seed", 1, "--set", f"sample_rate_hz={sample_rate_hz}", "-o", static, "-q", "--force")
    _cli("noise", static, "-o", folder / "static_mems_noise.yaml", "-q", "--force")
    vqf = folder / "vqf_record.parquet"
    _cli("import", REAL / "vqf_imu_data.npz", "--map", REAL / "vqf_mapping.yaml", "-o", vqf,
         "-q", "--force")
    _cli("noise", vqf, "--detect", "-o", folder / "vqf_noise.yaml", "-q", "--force")
    fer = folder / "ferraris_session.parquet"
    _cli("import", REAL / "example_ferraris_session.csv", "--map", REAL / "ferraris_mapping.yaml",
         "-o", fer, "-q", "--force")
    _cli("noise", fer, "-c", REPO / "configs" / "noise" / "ferraris_holds.yaml", "-o",
         folder / "ferraris_noise.yaml", "-q", "--force")


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    from sinscli.report.build import build_report

    run = tmp_path_factory.mktemp("run")
    write_noise_artefacts(run)
    out = run.parent / (run.name + "_report")
    summary = build_report(run, out, items=list(ITEMS))
    return out, {r.item.name: r for r in summary.results}


def test_the_three_figures_are_built(built):
    out, status = built
    for name in ITEMS:
        assert status[name].status == "built", (name, status[name].reason)
        assert (out / f"{name}.png").stat().st_size > 10_000
        assert (out / f"{name}.svg").stat().st_size > 10_000


def test_slopes_are_labelled_and_the_range_stated(built):
    out, _ = built
    html = (out / "index.html").read_text(encoding="utf-8")
    svg = (out / "noise_ferraris_holds.svg").read_text(encoding="utf-8")
    assert "slope" in svg                                  # the labels are text in the SVG
    assert "terms fitted up to" in html and "upper limit" in html
    assert "angle random walk" in html and "velocity random walk" in html


def test_simulated_hold_compares_what_went_in(built):
    out, _ = built
    html = (out / "index.html").read_text(encoding="utf-8")
    assert "gyro white density simulated" in html
    assert "accel white density simulated" in html
    assert "standard uncertainties" in html
