"""`import`: CSV + YAML mapping -> IMU Parquet; and the real Ferraris session, calibrated and
cross-checked on data the estimators never saw."""

import json
import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from sinscli.calibration.session import import_schedule
from sinscli.calibration.calibrate import calibrate_table
from sinscli.errors import ArtefactError, ConfigError
from sinscli.recordings import importer
from sinscli.recordings.sections import read_sections_json
from sinscli.io import read_table, write_table


def import_csv(*args, **kwargs):
    """The importer as ``sinscli import`` calls it: with the calibration\'s reader of
    the schedule a mapping names."""
    return importer.import_csv(*args, resolve_schedule=import_schedule, **kwargs)

REPO = Path(__file__).resolve().parents[1]
REAL = REPO / "configs" / "real"
CSV = REAL / "example_ferraris_session.csv"
MAPPING = REPO / "configs" / "real" / "ferraris_mapping.yaml"


def _write(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(text)
    return p


@pytest.fixture
def small(tmp_path):
    rows = ["time_ms,gx,gy,gz,ax,ay,az,pos"]
    for k in range(40):
        label = "a" if 5 <= k < 15 else "b" if 20 <= k < 30 else ""
        rows.append(f"{k * 20},{0.01 * k},0,-1,0,0,{1.0 if label != 'b' else -1.0},{label}")
    csv = _write(tmp_path, "rec.csv", "\n".join(rows) + "\n")
    mapping = _write(tmp_path, "map.yaml", yaml.safe_dump({
        "columns": {"gyro": ["gx", "gy", "gz"], "accel": ["ax", "ay", "az"], "time": "time_ms",
                    "section": "pos"},
        "gyro_unit": "deg", "accel_unit": "g", "time_unit": "ms"}))
    return csv, mapping


def test_time_column_increments_units_and_section_column(small, tmp_path):
    csv, mapping = small
    data, units, meta = import_csv(csv, mapping)
    assert meta["sample_interval_s"] == pytest.approx(0.02) and data["t"].iloc[-1] == pytest.approx(0.78)
    assert meta["gyro_kind"] == "increment" and units["gyro_x"] == "rad"
    assert data["gyro_x"].iloc[10] == pytest.approx(math.radians(0.1))
    assert meta["accel_kind"] == "specific_force" and data["accel_z"].iloc[0] == pytest.approx(9.80665)
    assert list(data["section"].iloc[4:7]) == ["", "a", "a"]
    out = write_table(tmp_path / "s.parquet", data, "imu", units, meta)
    back = read_table(out)
    assert back.meta["gyro_kind"] == "increment" and len(back.data) == 40


def test_mapping_errors(small, tmp_path):
    csv, mapping = small
    doc = yaml.safe_load(mapping.read_text())
    doc["columns"]["gyro"] = ["gx", "gy", "gq"]
    bad = _write(tmp_path, "bad.yaml", yaml.safe_dump(doc))
    with pytest.raises(ArtefactError, match=r"rec.csv: no column 'gq' \(mapping .*bad.yaml "
                       r"columns.gyro\); the CSV has time_ms, gx, gy, gz, ax, ay, az, pos"):
        import_csv(csv, bad)
    doc = yaml.safe_load(mapping.read_text())
    doc["sample_rate_hz"] = 50
    with pytest.raises(ConfigError, match="give exactly one of sample_rate_hz and columns.time"):
        import_csv(csv, _write(tmp_path, "b2.yaml", yaml.safe_dump(doc)))
    doc = yaml.safe_load(mapping.read_text())
    doc["gyro_unit"] = "rpm"
    with pytest.raises(ConfigError, match="key 'gyro_unit' is 'rpm'; choose one of"):
        import_csv(csv, _write(tmp_path, "b3.yaml", yaml.safe_dump(doc)))
    text = csv.read_text().replace("\n200,", "\n200x,", 1)
    bad_csv = _write(tmp_path, "nan.csv", text)
    with pytest.raises(ArtefactError, match=r"nan.csv: column 'time_ms' has 1 missing or "
                       r"non-numeric value\(s\), first at line 12 \('200x'\)"):
        import_csv(bad_csv, mapping)
    with pytest.raises(ArtefactError, match="nope.csv: no such file"):
        import_csv(tmp_path / "nope.csv", mapping)


def test_sections_json_checks(tmp_path):
    p = _write(tmp_path, "s.json", json.dumps({"a": {"start": 0, "end": 10},
                                               "b": {"start": 8, "end": 12}}))
    with pytest.raises(ArtefactError, match=r"s.json: sections 'a' \[0, 10\) and 'b' \[8, 12\) "
                       "overlap"):
        read_sections_json(p, 20)
    p = _write(tmp_path, "t.json", json.dumps({"a": {"start": 0, "end": 30}}))
    with pytest.raises(ArtefactError, match=r"section 'a' \[0, 30\) is not within the "
                       "recording's 20 rows"):
        read_sections_json(p, 20)
    p = _write(tmp_path, "u.json", json.dumps({"a": {"start": 2, "end": 4}, "b": {"start": 4, "end": 6}}))
    assert list(read_sections_json(p, 8)) == ["", "", "a", "a", "b", "b", "", ""]


def test_a_named_schedule_needs_the_callers_resolver():
    """The importer reads no calibration schedule itself: the caller passes the reader."""
    with pytest.raises(ConfigError, match="resolves no calibration schedules"):
        importer.import_csv(CSV, MAPPING)


@pytest.fixture(scope="module")
def real():
    from sinscli.io.parquet import Table

    data, units, meta = import_csv(CSV, MAPPING)
    table = Table(data, {**meta, "units": units})
    body, est = calibrate_table(table, "example_ferraris_session")
    return data, meta, body, est


def test_real_session_imports(real):
    data, meta, body, est = real
    assert len(data) == 10376 and meta["sample_interval_s"] == pytest.approx(1 / 102.4)
    raw = np.loadtxt(CSV, delimiter=",", skiprows=1, max_rows=1)
    assert data["gyro_x"].iloc[0] == pytest.approx(math.radians(raw[1]))
    sec = json.loads((REAL / "example_ferraris_session_list.json").read_text())
    assert (data["section"] == "x_rot").sum() == sec["x_rot"]["end"] - sec["x_rot"]["start"]
    assert meta["calibration_session"]["schedule"]["method"] == "ferraris"


def test_real_session_calibrated(real):
    _, _, body, est = real
    assert body["method"] == "ferraris"
    k = np.array(body["accel"]["matrix"])
    assert np.allclose(np.diag(k), 1.0, atol=0.03)            # nominal sensitivities upstream
    # gyro bias against an estimate made here from the raw CSV: the mean output over the
    # six static holds (°/s; Earth rate, 0.004 °/s, is below this sensor's resolution)
    raw = np.loadtxt(CSV, delimiter=",", skiprows=1)
    sec = json.loads((REAL / "example_ferraris_session_list.json").read_text())
    holds = np.concatenate([raw[sec[n]["start"]:sec[n]["end"], 1:4]
                            for n in ("x_p", "x_a", "y_p", "y_a", "z_p", "z_a")])
    assert np.allclose(np.degrees(body["gyro"]["bias"]), holds.mean(axis=0), atol=0.01)
    s = np.array(body["gyro"]["matrix"])
    assert np.allclose(np.diag(s), 1.0, atol=0.04)
    for name in ("x_p", "x_a", "y_p", "y_a", "z_p", "z_a"):
        q = body["positions"][name]
        assert q["accel"]["rms_after"] < 0.1 * q["accel"]["rms_before"]
        assert q["gyro"]["rms_after"] < 0.2 * q["gyro"]["rms_before"]


def test_real_session_cross_checks(real):
    """Independent of the fit: |f| = g on quiet windows outside all sections; the gravity
    direction carried from hold to hold by the calibrated gyro."""
    _, _, body, _ = real
    norm = body["crosscheck"]["gravity_norm"]
    assert len(norm["windows"]) >= 2
    assert norm["rms_after"] < 0.05 < 0.5 < norm["rms_before"]             # m/s^2
    tilt = body["crosscheck"]["tilt_consistency"]
    assert len(tilt["pairs"]) == 5
    assert tilt["rms_deg_after"] < 0.5 * tilt["rms_deg_before"]


def test_every_csv_unit_maps_to_a_kind_of_the_imu_schema():
    """The two unit tables point the same way: a CSV unit gives a kind, the IMU schema
    gives that kind's unit; deg -> rad and g -> m/s^2 by their definitions."""
    from sinscli.units import CSV_ACCEL_UNITS, CSV_GYRO_UNITS
    from sinscli.io.schemas import ACCEL_KIND_UNITS, GYRO_KIND_UNITS

    assert {kind for kind, _ in CSV_GYRO_UNITS.values()} == set(GYRO_KIND_UNITS)
    assert {kind for kind, _ in CSV_ACCEL_UNITS.values()} <= set(ACCEL_KIND_UNITS)
    assert CSV_GYRO_UNITS["deg/s"] == ("rate", pytest.approx(math.pi / 180))
    assert CSV_GYRO_UNITS["deg"] == ("increment", pytest.approx(math.pi / 180))
    assert CSV_ACCEL_UNITS["mg"] == ("specific_force", pytest.approx(9.80665e-3, rel=1e-15))
