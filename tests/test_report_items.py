"""Report items: one new file is one new item; several amplitudes are faceted or refused,
never averaged; verdicts, captions and calibration names come from the data."""

from __future__ import annotations

import math
import sys
import textwrap

import numpy as np
import pandas as pd
import pytest
from test_report import _rows, _write_calibration, _write_fig4, _write_sweep

from sinscli.drift.measure import drift_slope
from sinscli.drift.sweep import FitConfig
from sinscli.errors import ArtefactError
from sinscli.io import read_table, write_yaml_artefact


def _build(run, out, **kw):
    from sinscli.report.build import build_report

    return build_report(run, out, **kw)


def _mus():
    return np.geomspace(1e-3, 1.0, 13)


def _two_amplitude_rows():
    rows = []
    for a in (0.1, 0.05):
        for m, k in (("bortz-2sample", -0.0165), ("poisson-picard-s3n4", 0.0123)):
            rows += [_rows(m, "x", a, math.pi / 2, 1.0, mu, k * mu ** 4 * (1 + a), k * mu ** 4)
                     for mu in _mus()]
    return rows


# --- adding an item is adding one file ---------------------------------------------------

TOY = '''
"""A toy item, dropped in as one file."""
from sinscli.report.registry import Output, table, yaml_artefact


@table("zz_toy_item", order=999, title="Toy item from one file", claim="toy claim",
       doc=yaml_artefact("toy/doc.yaml", "toy_doc"))
def toy(src):
    import pandas as pd

    return Output(table=pd.DataFrame({"answer": [src.yaml("doc")["answer"]]}),
                  measured=["toy measured line"])
'''


def test_a_new_item_is_one_file_found_by_discovery(tmp_path, monkeypatch):
    import sinscli.report.items as items
    from sinscli.report.registry import REGISTRY

    plugin = tmp_path / "extra_items"
    plugin.mkdir()
    (plugin / "zz_toy.py").write_text(textwrap.dedent(TOY), encoding="utf-8")
    # discovery scans the package's __path__: one more folder on it is one more place
    # where a single file is a single item, exactly as in sinscli/report/items/
    monkeypatch.setattr(items, "__path__", [*items.__path__, str(plugin)])
    run = tmp_path / "run"
    (run / "toy").mkdir(parents=True)
    write_yaml_artefact(run / "toy" / "doc.yaml", "toy_doc", {"answer": 42})
    try:
        summary = _build(run, tmp_path / "rep")
    finally:
        REGISTRY.pop("zz_toy_item", None)
        sys.modules.pop("sinscli.report.items.zz_toy", None)
    status = {r.item.name: r.status for r in summary.results}
    assert status["zz_toy_item"] == "built"
    html = (tmp_path / "rep" / "index.html").read_text(encoding="utf-8")
    assert 'id="zz_toy_item"' in html and "Toy item from one file" in html
    assert "toy measured line" in html and "toy claim" in html
    assert pd.read_csv(tmp_path / "rep" / "zz_toy_item.csv")["answer"].tolist() == [42]
    # every other item is missing its artefacts in this run, and says so
    assert all(s == "missing" for n, s in status.items() if n != "zz_toy_item")


def test_every_builtin_item_module_registers_and_nothing_else_is_needed():
    import pkgutil

    import sinscli.report.items as items
    from sinscli.report.registry import discover_items

    registry = discover_items()
    modules = {i.name for i in pkgutil.iter_modules(items.__path__)}
    defined_in = {it.func.__module__.rpartition(".")[2] for it in registry.values()
                  if it.func.__module__.startswith("sinscli.report.items.")}
    assert modules == defined_in


def test_nothing_below_the_report_imports_it():
    sys.path.insert(0, str(__import__("pathlib").Path(__file__).resolve().parents[1] / "tools"))
    import import_graph as ig

    graph = ig.build_graph()
    bad = [f"{m.rel}:{e.line} -> {e.target}" for m in graph.values() for e in m.edges
           if e.target.startswith("sinscli.report")
           and not m.name.startswith(("sinscli.report", "sinscli.cli"))]
    assert not bad, bad


# --- several amplitudes: facets or a clear refusal ----------------------------------------

def test_fig5_and_fig6_facet_two_amplitudes_and_fig7_refuses_them(tmp_path):
    run = tmp_path / "run"
    fit = FitConfig(mu_min=0.01, mu_max=0.1, floor=1e-13)
    cfg = {"fit": {"mu_min": 0.01, "mu_max": 0.1, "floor": 1e-13}}
    _write_sweep(run / "fig5", _two_amplitude_rows(), fit, cfg)
    rows = [_rows("poisson-picard-s3n4", "x", a, math.pi / 2, 2 * math.pi * f, 0.005,
                  0.0123 * (2 * math.pi * f * 0.005) ** 4) for a in (0.01, 0.02)
            for f in np.linspace(1, 60, 20)]
    _write_sweep(run / "fig7", rows, FitConfig(mu_min=0, mu_max=0.1), cfg)
    summary = _build(run, tmp_path / "rep", items=["fig5_delta_vs_mu", "fig6_ratio",
                                                   "fig7_drift_vs_frequency"])
    res = {r.item.name: r for r in summary.results}
    assert res["fig5_delta_vs_mu"].status == "built"
    m5 = res["fig5_delta_vs_mu"].output.measured
    for a in ("0.1", "0.05"):
        assert any(m.startswith(f"θ_m = φ_m = {a} rad, ε = 90°: SAKS3h4") for m in m5), m5
    # two panels side by side: the figure is wider than the one-panel 7.8 in
    png = (tmp_path / "rep" / "fig5_delta_vs_mu.png").read_bytes()
    assert int.from_bytes(png[16:20], "big") > 7.8 * 150
    m6 = res["fig6_ratio"].output.measured
    # one ratio per amplitude: k(1 + a) / k(1 + a) is the same k ratio at both
    for a in ("0.1", "0.05"):
        assert f"θ_m = φ_m = {a} rad, ε = 90°: at μ = 0.1: ratio = -1.3415" in m6, m6
    assert res["fig7_drift_vs_frequency"].status == "damaged"
    assert "column 'amplitude' holds 2 values" in res["fig7_drift_vs_frequency"].reason


def test_fig6_caption_follows_the_sign_of_the_ratio(tmp_path):
    run = tmp_path / "run"
    rows = []
    for m, k in (("bortz-2sample", 0.0165), ("poisson-picard-s3n4", 0.0123)):
        rows += [_rows(m, "x", 0.1, math.pi / 2, 1.0, mu, k * mu ** 4) for mu in _mus()]
    _write_sweep(run / "fig5", rows, FitConfig(mu_min=0.01, mu_max=0.1, floor=1e-13), {})
    out = _build(run, tmp_path / "rep", items=["fig6_ratio"]).results[0].output
    assert "positive at every resolved μ" in out.caption
    assert "negative" not in out.caption.replace("Open markers = negative ratio", "")
    assert any(m.startswith("|median ratio|, middle") and m.endswith(": reproduced (criterion: "
                                                                     "within 10 %)")
               for m in out.measured), out.measured


# --- verdicts from the numbers --------------------------------------------------------

def test_verdict_wording_follows_the_numbers():
    from sinscli.report.compare import magnitude_vs_range, versus

    small = magnitude_vs_range("error", 9.64e-8, 1e-4, 1e-3, "rad")
    assert "ours is 1,040…10,400 times smaller" in small and small.endswith(": not reproduced")
    assert "thesis ~1e-4…1e-3 rad" in small
    large = magnitude_vs_range("error", -3.2e-3, 1e-4, 1e-3, "rad")
    assert "ours is 3.2…32 times larger" in large and large.endswith("not reproduced")
    inside = magnitude_vs_range("error", -3.35e-4, 1e-4, 1e-3, "rad")
    assert inside.endswith("within the thesis's range: reproduced")
    assert versus("g", -0.0051422, -5.1994e-3).endswith("reproduced (criterion: within 10 %)")
    assert "not reproduced" in versus("N", 3.28, 4, abs_tol=0.1)


def test_fig4_drift_is_the_harmonic_robust_slope_and_its_verdict_is_measured(tmp_path):
    run = tmp_path / "run"
    _write_fig4(run)
    res = _build(run, tmp_path / "rep", items=["fig4_yaw_error"]).results[0]
    assert res.status == "built", res.reason
    df = read_table(run / "fig4" / "attitude.parquet").data
    slope, _ = drift_slope(df["t"].to_numpy(), df["err_yaw"].to_numpy(), 2 * math.pi, harmonics=3)
    line = next(m for m in res.output.measured if m.startswith("yaw drift (line + 3 harmonics"))
    assert f"{slope:.4g} ±" in line
    # the record ends at 10 s: the thesis's error at 100 s is not compared, and a note says so
    assert any("not compared" in n for n in res.output.notes)
    assert not any("reproduced" in m for m in res.output.measured)


# --- calibration names by exact keys ---------------------------------------------------

def test_calibration_rows_map_names_by_exact_keys():
    from sinscli.report.calibration import calibration_rows

    doc = {"kind": "calibration_study", "triad": "gyro", "units": {"error": "rad/s"},
           "methods": {
               "spatial_v2": {"method": "spatial",
                              "cases": {"noise": {"mean": 0.0, "rms": 2e-6},
                                        "random_noise": {"mean": 0.0, "rms": 9.0},
                                        "positioning": {"mean": 0.0, "rms": 1.0}},
                              "totals_rms": {"thesis_factors": "n/a"}},
               "ferraris": {"method": "ferraris",
                            "cases": {"all": {"mean": 0.0, "rms": 3e-6}}}}}
    rows = calibration_rows(doc)
    assert {(r["method"], r["factor"], r["rms"]) for r in rows} == {
        ("spatial (spatial_v2)", "random noise", 2e-6),
        ("ferraris", "all factors simulated together", 3e-6)}


def test_a_layout_other_than_the_study_is_refused_by_name():
    from sinscli.report.calibration import calibration_rows

    with pytest.raises(ArtefactError, match="not a calibration_study of one triad"):
        calibration_rows({"kind": "calibration_study", "results": [{"triad": "gyro"}]})
    with pytest.raises(ArtefactError, match=r"^methods.spatial.cases.noise: no number 'rms'$"):
        calibration_rows({"triad": "gyro", "units": {"error": "rad/s"},
                          "methods": {"spatial": {"method": "spatial",
                                                  "cases": {"noise": {"err_rms": 1.0}}}}})


def test_tables_say_reproduced_or_not_beside_both_numbers(tmp_path):
    run = tmp_path / "run"
    run.mkdir()
    _write_calibration(run)
    out = _build(run, tmp_path / "rep", items=["table2_calibration_gyros"]).results[0].output
    df = out.table.set_index(["method", "factor"])
    row = df.loc[("single-axis", "bias instability")]
    assert row["verdict"] == "not reproduced"      # 8.6e-6 °/s vs 1.6098e-4 °/s
    assert df.loc[("single-axis", "total as printed in the thesis"), "verdict"] == ""
    assert any(m.startswith("single-factor RMS within 10 % of the thesis's entry: holds for "
                            "0 of 6: not reproduced") for m in out.measured), out.measured


def test_law_validity_shows_where_the_law_stops_describing_the_simulation(tmp_path):
    run = tmp_path / "run"
    rows = []
    for m, law, rest in (("poisson-picard-s3n4", 0.0123, 0.0), ("poisson-picard-s3n2", 0.0123, 1e-4)):
        # δ = law μ⁴ + (a left-out term of lower order in μ) μ²
        rows += [_rows(m, "x", 0.1, math.pi / 2, 1.0, mu, law * mu ** 4 + rest * mu ** 2,
                       law * mu ** 4) for mu in _mus()]
    _write_sweep(run / "all", rows, FitConfig(mu_min=0.01, mu_max=0.1, floor=1e-13),
                 {"fit": {"mu_min": 0.01, "mu_max": 0.1, "floor": 1e-13}})
    out = _build(run, tmp_path / "rep", items=["law_validity"]).results[0].output
    t = out.table.set_index("method")
    assert t.loc["poisson-picard-s3n4", "median δ/δ_law (fit range)"] == pytest.approx(1.0)
    assert np.isnan(t.loc["poisson-picard-s3n4", "left-out terms > law up to μ"])
    # the μ² term exceeds the law's μ⁴ one for μ² < 1e-4 / 0.0123, i.e. μ < 0.09
    assert t.loc["poisson-picard-s3n2", "left-out terms > law up to μ"] < 0.09
    assert any("take over" in m and "poisson-picard-s3n2" in m for m in out.measured)
