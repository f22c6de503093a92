"""`sinscli noise` on the real recordings shipped in configs/real: the VQF record's rest at
the start (found by the detector) and the Ferraris session's six hand-made holds (pooled).
Such short records allow the white terms and little else; the test holds the output to
saying so: every resolved term rests on τ inside the fitted range, the slow terms are
upper limits, and the curve is the one allantools computes on the same samples.

The identified values are printed (``-s``) for the final report."""

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from sinscli.io import read_table, read_yaml_artefact, write_table

REPO = Path(__file__).resolve().parents[1]
REAL = REPO / "configs" / "real"


@pytest.fixture(scope="module")
def vqf(tmp_path_factory):
    """The VQF archive written as an IMU record here, with numpy (not `sinscli import`)."""
    data = np.load(REAL / "vqf_imu_data.npz")
    h = 1.0 / float(data["sampling_rate"])
    n = len(data["gyr"])
    df = pd.DataFrame({"t": h * np.arange(n)})
    units = {"t": "s"}
    for i, ax in enumerate("xyz"):
        df[f"gyro_{ax}"] = data["gyr"][:, i].astype(float)
        df[f"accel_{ax}"] = data["acc"][:, i].astype(float)
        units[f"gyro_{ax}"], units[f"accel_{ax}"] = "rad/s", "m/s^2"
    path = tmp_path_factory.mktemp("vqf") / "vqf.parquet"
    write_table(path, df, "imu", units, {"gyro_kind": "rate", "accel_kind": "specific_force",
                                          "sample_interval_s": h, "frame": "enu-rfu"})
    return path, data, h


def _print_terms(title, doc):
    print(f"\n{title}: {doc['window']['samples']} samples, stretches "
          f"{doc['window']['stretches_s']}, τ {doc['tau_grid']['tau_min_s']}–"
          f"{doc['tau_grid']['tau_max_s']} s, fitted up to {doc['tau_grid']['fit_max_tau_s']} s")
    for sensor in ("gyro", "accel"):
        for axis, terms in doc[sensor].items():
            line = []
            for name, t in terms.items():
                if name in ("curve_minimum", "fit"):
                    continue
                if t["resolved"]:
                    line.append(f"{name} {t['value']:.4g} ± {t['std']:.2g} {t['unit']} "
                                f"(τ {t['tau_range_s'][0]:g}–{t['tau_range_s'][1]:g} s)")
                else:
                    line.append(f"{name} < {t['upper_limit']:.3g} {t['unit']}")
            cm = terms["curve_minimum"]
            print(f"  {sensor}_{axis}: " + "; ".join(line) + f"; minimum {cm['allan_deviation']:.4g}"
                  f" {cm['unit']} at {cm['tau_s']:g} s; fit p = {terms['fit']['p_value']}")


def _honest(doc):
    """Every resolved term rests on fitted τ; the slow terms are not claimed."""
    top = doc["tau_grid"]["fit_max_tau_s"]
    for sensor in ("gyro", "accel"):
        for axis, terms in doc[sensor].items():
            for name, t in terms.items():
                if name in ("curve_minimum", "fit"):
                    continue
                assert t["tau_range_s"][1] <= top * 1.0001, (sensor, axis, name)
                if not t["resolved"]:
                    assert t["interval"][0] == 0 and t["upper_limit"] > 0 or \
                        t["upper_limit"] == 0, (sensor, axis, name, t)


def test_vqf_rest_detected_and_its_white_terms(run, vqf, tmp_path):
    path, data, h = vqf
    out = tmp_path / "vqf_noise.yaml"
    assert run("noise", path, "--detect", "-o", out, "-q").exit_code == 0
    doc = read_yaml_artefact(out, "noise_terms")
    _print_terms("VQF rest (detected)", doc)
    t0, t1 = doc["window"]["stretches_s"][0]
    assert t0 < 0.5 and 6.5 < t1 < 8.3                        # the rest of "about 8 s"
    # independent check: inside the window no gyro sample exceeds 0.015 rad/s (the hand
    # motion that follows reaches 1.4 rad/s within a second)
    rows = slice(*doc["window"]["rows"][0])
    assert np.abs(data["gyr"][rows]).max() < 0.015
    assert np.abs(data["gyr"][rows.stop:rows.stop + int(2 / h)]).max() > 1.0
    assert doc["tau_grid"]["tau_max_s"] <= (t1 - t0) / 2 + h
    for axis in "xyz":
        arw = doc["gyro"][axis]["angle_random_walk"]
        vrw = doc["accel"][axis]["velocity_random_walk"]
        assert arw["resolved"] and 0.05 < arw["value"] < 2.0       # deg/sqrt(h), MEMS class
        assert vrw["resolved"] and 0.02 < vrw["value"] < 1.0       # m/s/sqrt(h)
        assert not doc["gyro"][axis]["rate_random_walk"]["resolved"]
        assert doc["gyro"][axis]["fit"]["p_value"] > 1e-3
    _honest(doc)


def test_vqf_curve_matches_allantools(vqf):
    allantools = pytest.importorskip("allantools")
    from sinscli.noise.allan import m_grid, overlapping_avar

    _, data, h = vqf
    y = data["gyr"][:2145, 2].astype(float)
    ms = m_grid(len(y), 4, resolution=None)
    ours, _ = overlapping_avar(y * h, h, ms, resolution=None)
    taus, dev, _, _ = allantools.oadev(y, rate=1 / h, data_type="freq", taus=ms * h)
    assert len(taus) == len(ms)
    assert np.max(np.abs(np.sqrt(ours) / dev - 1)) < 1e-10


def test_ferraris_holds_pooled(run, tmp_path):
    session = tmp_path / "ferraris.parquet"
    assert run("import", REAL / "example_ferraris_session.csv", "--map",
               REAL / "ferraris_mapping.yaml", "-o", session, "-q").exit_code == 0
    out = tmp_path / "ferraris_noise.yaml"
    res = run("noise", session, "-c", REPO / "configs" / "noise" / "ferraris_holds.yaml",
              "-o", out)
    assert res.exit_code == 0, res.output
    doc = read_yaml_artefact(out, "noise_terms")
    _print_terms("Ferraris holds (pooled)", doc)
    import json

    sections = json.loads((REAL / "example_ferraris_session_list.json").read_text())
    holds = [sections[k] for k in ("x_p", "x_a", "y_p", "y_a", "z_p", "z_a")]
    assert doc["window"]["rows"] == [[s["start"], s["end"]] for s in holds]
    longest = max(s["end"] - s["start"] for s in holds) / 102.4
    assert doc["tau_grid"]["tau_max_s"] <= longest / 2
    for axis in "xyz":
        assert doc["gyro"][axis]["angle_random_walk"]["resolved"]
        assert doc["accel"][axis]["velocity_random_walk"]["resolved"]
    _honest(doc)
    curve = read_table(tmp_path / "ferraris_noise.curve.parquet")
    assert curve.meta["stretches_s"] == doc["window"]["stretches_s"]
