"""Samples at the rail of the sensor range (mapping gyro_range_deg_s / accel_range_g):
refused naming the first (row, column, value, count) or flagged in the metadata. Counts
and rows are recomputed here with numpy from the raw CSV (gyro deg/s, accel m/s^2,
102.4 Hz; peaks about 895 deg/s and 2.13 g)."""

from pathlib import Path

import numpy as np
import pytest
import yaml
from click.testing import CliRunner

from sinscli.calibration.session import import_schedule
from sinscli.cli.main import cli
from sinscli.errors import ArtefactError, ConfigError
from sinscli.io import read_table
from sinscli.recordings import importer


def import_recording(*args, **kwargs):
    """The importer as ``sinscli import`` calls it: with the calibration\'s reader of
    the schedule a mapping names."""
    return importer.import_recording(*args, resolve_schedule=import_schedule, **kwargs)

REPO = Path(__file__).resolve().parents[1]
REAL = REPO / "configs" / "real"
CSV = REAL / "example_ferraris_session.csv"
RAW = np.loadtxt(CSV, delimiter=",", skiprows=1)
G = 9.80665
FS = 102.4


def mapping(tmp_path, name="m.yaml", **keys) -> Path:
    doc = yaml.safe_load((REAL / "ferraris_mapping.yaml").read_text())
    doc["sections_json"] = str(REAL / doc["sections_json"])
    doc["schedule"] = str((REAL / doc["schedule"]).resolve())
    doc.update(keys)
    p = tmp_path / name
    p.write_text(yaml.safe_dump(doc))
    return p


def test_within_range_passes_and_says_so(tmp_path):
    (one,) = import_recording(CSV, mapping(tmp_path, gyro_range_deg_s=2000, accel_range_g=16))
    sat = one.meta["saturation"]
    assert sat["policy"] == "refuse"
    assert sat["gyro"]["samples"] == 0 and sat["gyro"]["range"] == pytest.approx(2000)
    assert sat["gyro"]["unit"] == "deg/s" and sat["gyro"]["rail"] == pytest.approx(1980)
    assert sat["accel"]["samples"] == 0 and sat["accel"]["range"] == pytest.approx(16)


def test_gyro_at_the_rail_refused_naming_the_first_sample(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    hit = np.abs(RAW[:, 1:4]) >= 0.99 * 800
    r, j = np.argwhere(hit)[0]
    res = CliRunner().invoke(cli, ["import", str(CSV), "--map",
                                   str(mapping(tmp_path, gyro_range_deg_s=800)),
                                   "-o", str(out / "o.parquet")])
    assert res.exit_code == 1
    line = res.output.strip()
    assert "\n" not in line
    axes = ", ".join(n for k, n in enumerate(("gyr_x", "gyr_y", "gyr_z")) if hit[:, k].any())
    assert (f"example_ferraris_session.csv: gyro column {('gyr_x', 'gyr_y', 'gyr_z')[j]!r} is "
            f"at the rail at line {r + 2} (t = {r / FS:.6g} s): "
            f"{RAW[r, 1 + j]:.5g} deg/s, |value| >= 0.99 x the range 800 deg/s (gyro_range, "
            f"mapping ") in line, line
    assert f"{int(hit.any(axis=1).sum())} sample(s) saturated in {axes}: import them " \
           "flagged with saturation: flag" in line
    assert list(out.iterdir()) == []


def test_flagged_samples_listed_per_column(tmp_path):
    (one,) = import_recording(CSV, mapping(tmp_path, gyro_range_deg_s=800, accel_range_g=2,
                                           saturation="flag"))
    sat = one.meta["saturation"]
    gyro_hit = np.abs(RAW[:, 1:4]) >= 0.99 * 800
    acc_hit = np.abs(RAW[:, 4:7]) / G >= 0.99 * 2
    assert sat["policy"] == "flag"
    assert sat["gyro"]["samples"] == int(gyro_hit.any(axis=1).sum())
    assert sat["accel"]["samples"] == int(acc_hit.any(axis=1).sum()) > 0
    for k, name in enumerate(("gyr_x", "gyr_y", "gyr_z")):
        if gyro_hit[:, k].any():
            col = sat["gyro"]["columns"][name]
            assert col["count"] == int(gyro_hit[:, k].sum())
            first = int(np.argmax(gyro_hit[:, k]))
            assert col["first_row"] == f"line {first + 2}"
            assert col["runs"][0]["t_s"] == pytest.approx(first / FS)
        else:
            assert name not in sat["gyro"]["columns"]
    # the data themselves are imported unchanged
    assert np.array_equal(one.data["gyro_x"], np.radians(RAW[:, 1]))


def test_a_clipped_16_bit_rail_is_found_below_the_nominal_range(tmp_path):
    """A +-2000 deg/s gyro at 16.4 LSB/(deg/s) tops out at 32767 / 16.4 = 1998 deg/s: the
    samples clipped there are at the rail (>= 0.99 x 2000)."""
    rail = 32767 / 16.4
    lines = CSV.read_text().splitlines()
    rows = []
    for k, line in enumerate(lines[1:]):
        cells = line.split(",")
        cells[1] = repr(float(np.clip(float(cells[1]) * 2.5, -rail, rail)))
        rows.append(",".join(cells))
    csv = tmp_path / "clipped.csv"
    csv.write_text("\n".join([lines[0], *rows]) + "\n")
    want = int((np.abs(RAW[:, 1] * 2.5) >= rail).sum())
    (one,) = import_recording(csv, mapping(tmp_path, gyro_range_deg_s=2000,
                                           saturation="flag"), no_check=("all",))
    assert want > 0 and one.meta["saturation"]["gyro"]["columns"]["gyr_x"]["count"] == want


def test_increments_are_compared_as_rates(tmp_path):
    lines = CSV.read_text().splitlines()
    rows = [",".join([c[0], *(repr(float(v) / FS) for v in c[1:4]), *c[4:]])
            for c in (line.split(",") for line in lines[1:])]
    csv = tmp_path / "inc.csv"
    csv.write_text("\n".join([lines[0], *rows]) + "\n")
    with pytest.raises(ArtefactError, match=r"gyro column .* is at the rail"):
        import_recording(csv, mapping(tmp_path, gyro_unit="deg", gyro_range_deg_s=800))


def test_range_keys_need_units(tmp_path):
    with pytest.raises(ConfigError, match="gyro_range needs a gyro_unit other than raw"):
        import_recording(CSV, mapping(tmp_path, gyro_unit="raw", gyro_range_deg_s=2000))
    with pytest.raises(ConfigError, match="key 'saturation' is 'clip'; choose one of refuse, flag"):
        import_recording(CSV, mapping(tmp_path, saturation="clip"))
    with pytest.raises(ConfigError, match="key 'accel_range_g' must be > 0"):
        import_recording(CSV, mapping(tmp_path, accel_range_g=0))


def test_flagged_record_reads_back(tmp_path):
    out = tmp_path / "o.parquet"
    res = CliRunner().invoke(cli, ["import", str(CSV), "--map",
                                   str(mapping(tmp_path, gyro_range_deg_s=800,
                                               saturation="flag")), "-o", str(out)])
    assert res.exit_code == 0, res.output
    assert "gyro sample(s) at the rail" in res.stderr
    assert read_table(out).meta["saturation"]["gyro"]["samples"] > 0
