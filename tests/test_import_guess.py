"""`sinscli import --guess`: the proposed mapping of the real recordings imports to the
same arrays as their hand-written mappings, and synthetic files in the exact layouts of
public loggers (each cited where it is written) import to the motion they were made from.

The synthetic data are generated here from known motion (a static hold, then a constant
rate about one axis), so the right units are known; no logger's data is copied.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml
from click.testing import CliRunner

from sinscli.api import import_recording
from sinscli.cli.main import cli
from sinscli.errors import ArtefactError
from sinscli.recordings import guess_units as gu
from sinscli.recordings.guess import FILL_IN_HZ, guess_mapping

REPO = Path(__file__).resolve().parents[1]
REAL = REPO / "configs" / "real"
G = 9.80665
COLS = ["gyro_x", "gyro_y", "gyro_z", "accel_x", "accel_y", "accel_z"]


def run(*args):
    return CliRunner().invoke(cli, [str(a) for a in args])


def guessed(recording: Path, tmp_path: Path, fill: dict | None = None) -> Path:
    """The proposal for ``recording`` written as a mapping file (``fill``: keys set by
    the test, each said where it is used)."""
    res = run("import", recording, "--guess")
    assert res.exit_code == 0, res.output
    raw = yaml.safe_load(res.output)
    assert raw == yaml.safe_load(guess_mapping(recording).text())
    raw.update(fill or {})
    path = tmp_path / f"{recording.stem}.guess.yaml"
    path.write_text(yaml.safe_dump(raw))
    return path


def arrays(record) -> np.ndarray:
    return record.data[[c for c in COLS if c in record.data]].to_numpy()


# -- the real recordings -------------------------------------------------------------------

@pytest.mark.parametrize("name, hand", [
    ("example_ferraris_session.csv", "ferraris_mapping.yaml"),
    ("example_ferraris_session_counts.csv", "ferraris_counts_mapping.yaml"),
    ("vqf_imu_data.npz", "vqf_mapping.yaml")])
def test_guess_of_a_real_recording_imports_as_its_hand_written_mapping(tmp_path, name, hand):
    recording = REAL / name
    proposal = guess_mapping(recording)
    fill = {}
    if name.endswith(".csv"):
        # the Ferraris CSV has no time column: the guess cannot know its 102.4 Hz and says
        # so with a placeholder; this test fills that one key, and only that one
        assert proposal.unknown == ["sample_rate_hz"]
        assert proposal.mapping["sample_rate_hz"] == FILL_IN_HZ
        assert "UNKNOWN" in proposal.notes["sample_rate_hz"]
        fill = {"sample_rate_hz": 102.4}
    else:
        assert proposal.unknown == []
    mine = import_recording(recording, guessed(recording, tmp_path, fill), no_check="all")
    theirs = import_recording(recording, REAL / hand, no_check="all")
    np.testing.assert_allclose(arrays(mine), arrays(theirs), rtol=1e-12, atol=0)
    assert mine.meta["sample_interval_s"] == pytest.approx(theirs.meta["sample_interval_s"])
    hand_raw = yaml.safe_load((REAL / hand).read_text())
    for key in ("gyro_unit", "accel_unit"):
        assert proposal.mapping[key] == hand_raw[key]


def test_placeholder_rate_is_refused_naming_the_key(tmp_path):
    recording = REAL / "example_ferraris_session.csv"
    res = run("import", recording, "--map", guessed(recording, tmp_path), "-o",
              tmp_path / "x.parquet")
    assert res.exit_code == 1
    assert "sample_rate_hz" in res.output and "FILL_IN_HZ" in res.output
    assert not (tmp_path / "x.parquet").exists()


# -- the command line ----------------------------------------------------------------------

def test_guess_writes_nothing_and_map_is_required_without_it(tmp_path):
    before = sorted(tmp_path.iterdir())
    res = run("import", REAL / "vqf_imu_data.npz", "--guess")
    assert res.exit_code == 0 and "sample_rate_key: sampling_rate" in res.output
    assert sorted(tmp_path.iterdir()) == before
    res = run("import", REAL / "vqf_imu_data.npz", "-o", tmp_path / "x.parquet")
    assert res.exit_code == 2 and "or --guess to have one proposed" in res.output
    res = run("import", REAL / "vqf_imu_data.npz", "--guess", "-o", tmp_path / "x.parquet")
    assert res.exit_code == 2 and "writes nothing" in res.output


def test_guess_of_a_ros_bag_says_it_needs_no_mapping():
    bag = REPO / "configs" / "ros" / "example_imu.bag"
    res = run("import", bag, "--guess")
    assert res.exit_code == 2 and "is a ROS bag, which needs no mapping" in res.output


def test_not_a_recording_is_one_line_exit_1(tmp_path):
    text = tmp_path / "notes.csv"
    text.write_text("just,some,words\nand,more,words\n")
    res = run("import", text, "--guess")
    assert res.exit_code == 1 and res.output.count("\n") == 1
    assert "not a recording" in res.output and str(text) in res.output
    res = run("import", tmp_path / "none.csv", "--guess")
    assert res.exit_code == 1 and "none.csv: no such file" in res.output
    two = tmp_path / "two.csv"
    two.write_text("a,b\n1,2\n3,4\n")
    with pytest.raises(ArtefactError, match="fewer than three numeric columns"):
        guess_mapping(two)


# -- synthetic files in public loggers' layouts --------------------------------------------

def motion(n: int, rate_hz: float, seed: int = 0):
    """(t s, gyro rad/s (n, 3), accel m/s² (n, 3)): level and at rest for the first
    third, then 1 rad/s about z (gravity stays on z), with white noise."""
    rng = np.random.default_rng(seed)
    t = np.arange(n) / rate_hz
    gyro = rng.normal(0.0, 0.002, (n, 3))
    gyro[n // 3:, 2] += 1.0
    accel = rng.normal(0.0, 0.02, (n, 3))
    accel[:, 2] += G
    return t, gyro, accel


def test_sensor_logger_gyroscope_csv(tmp_path):
    # Sensor Logger (Android/iOS app by Kelvin Choi) writes one file per sensor, each
    # `time,seconds_elapsed,z,y,x`: `time` Unix epoch in ns, rad/s. Layout as read by
    # AdrianEddy/telemetry-parser, src/phone_apps/sensor_logger.rs (MIT OR Apache-2.0).
    t, gyro, _ = motion(600, 100.0)
    ns = 1_700_000_000_000_000_000 + np.arange(600, dtype=np.int64) * 10_000_000
    path = tmp_path / "Gyroscope.csv"
    rows = [f"{ns[i]},{t[i]:.6f},{gyro[i, 2]:.6f},{gyro[i, 1]:.6f},{gyro[i, 0]:.6f}"
            for i in range(600)]
    path.write_text("time,seconds_elapsed,z,y,x\n" + "\n".join(rows) + "\n")
    p = guess_mapping(path)
    assert p.mapping["columns"] == {"gyro": ["x", "y", "z"], "time": "time"}
    assert (p.mapping["gyro_unit"], p.mapping["time_unit"]) == ("rad/s", "ns")
    assert "Unix epoch" in p.notes["time_unit"]
    rec = import_recording(path, guessed(path, tmp_path), no_check="all")
    np.testing.assert_allclose(rec.data[["gyro_x", "gyro_y", "gyro_z"]], gyro, atol=1e-6)
    assert 1.0 / rec.meta["sample_interval_s"] == pytest.approx(100.0, rel=1e-12)


def test_arduino_adafruit_mpu6050_si_no_header(tmp_path):
    # amir-kedis/embedded-systems-labs, assignment-1-imu/IMU/IMU.ino (MIT): no header;
    # `t,ax,ay,az,gx,gy,gz` each printed by Serial.print (2 decimals): t = millis()/1000.0
    # in s, the Adafruit_MPU6050 events in m/s² and rad/s; one line per ~50 ms.
    t, gyro, accel = motion(300, 20.0, seed=1)
    path = tmp_path / "imu.csv"
    path.write_text("".join(f"{t[i]:.2f}," + ",".join(f"{v:.2f}" for v in (*accel[i], *gyro[i]))
                            + "\n" for i in range(300)))
    p = guess_mapping(path)
    assert p.mapping["csv"]["header_rows"] == 0
    assert p.mapping["columns"] == {"gyro": ["col5", "col6", "col7"],
                                    "accel": ["col2", "col3", "col4"], "time": "col1"}
    assert (p.mapping["gyro_unit"], p.mapping["accel_unit"], p.mapping["time_unit"]) == \
        ("rad/s", "m/s^2", "s")
    rec = import_recording(path, guessed(path, tmp_path), no_check="all")
    np.testing.assert_allclose(rec.data[["gyro_x", "gyro_y", "gyro_z"]], gyro, atol=0.0051)
    np.testing.assert_allclose(rec.data[["accel_x", "accel_y", "accel_z"]], accel, atol=0.0051)


def test_arduino_mpu6050_raw_counts_millis(tmp_path):
    # Lumiwarum/AML-term-project, src/main.cpp (no licence file in the repository; only
    # the layout is used): no header; `millis(), ax, ay, az, gx, gy, gz` separated by
    # ", ", the MPU6050 library's raw int16 words (±2 g: 16384 counts per g, ±250 deg/s:
    # 131 counts per deg/s at its defaults); one line per ~52 ms at 9600 baud.
    _, gyro, accel = motion(200, 1000 / 52, seed=2)
    ms = 1234 + 52 * np.arange(200)
    a = np.round(accel / G * 16384).astype(int)
    g = np.round(np.degrees(gyro) * 131).astype(int)
    path = tmp_path / "serial.csv"
    path.write_text("".join(", ".join(map(str, (ms[i], *a[i], *g[i]))) + "\n"
                            for i in range(200)))
    p = guess_mapping(path)
    assert (p.mapping["gyro_unit"], p.mapping["accel_unit"], p.mapping["time_unit"]) == \
        ("raw", "raw", "ms")
    assert "16384 = 1 g at ±2 g" in p.notes["accel_unit"]
    rec = import_recording(path, guessed(path, tmp_path), no_check="all")
    np.testing.assert_array_equal(rec.data[COLS].to_numpy(), np.hstack([g, a]))
    assert rec.meta["sample_interval_s"] == pytest.approx(0.052, rel=1e-12)


EUROC_HEADER = ("#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],"
                "a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]")


def test_euroc_imu0_data_csv_keeps_nanoseconds_exact(tmp_path):
    # EuRoC MAV / TUM-VI `mav0/imu0/data.csv`: the header above as a '#' line, stamps in
    # ns (Unix epoch, 19 digits), gyro rad/s then accel m/s², 200 Hz. Header as written
    # by kennyzzk/Robot-Localization-on-NCLT-dataset-using-ORB-SLAM-III-and-Graph-Based-
    # Sensor-Fusion, Utility/processing_imu.m (no licence file; only the layout is used).
    _, gyro, accel = motion(400, 200.0, seed=3)
    t0 = 1_403_636_579_758_555_392
    ns = t0 + 5_000_000 * np.arange(400, dtype=np.int64)
    path = tmp_path / "data.csv"
    path.write_text(EUROC_HEADER + "\n" + "".join(
        f"{ns[i]}," + ",".join(f"{v:.17g}" for v in (*gyro[i], *accel[i])) + "\n"
        for i in range(400)))
    p = guess_mapping(path)
    assert p.mapping["columns"] == {"gyro": ["col2", "col3", "col4"],
                                    "accel": ["col5", "col6", "col7"], "time": "col1"}
    assert p.mapping["time_unit"] == "ns" and "name" in p.notes["time_unit"]
    assert (p.mapping["gyro_unit"], p.mapping["accel_unit"]) == ("rad/s", "m/s^2")
    assert "w_RS_S_x [rad s^-1]" in p.notes["csv.header_rows"]
    rec = import_recording(path, guessed(path, tmp_path), no_check="all")
    np.testing.assert_array_equal(rec.data[COLS].to_numpy(), np.hstack([gyro, accel]))
    # the 1.4e18 ns stamps are subtracted as integers: every step is 5e6 ns exactly
    steps_ns = np.diff(rec.data["t"].to_numpy()) * 1e9
    assert np.array_equal(np.round(steps_ns), np.full(399, 5e6))
    assert np.abs(steps_ns - 5e6).max() < 1e-6
    assert rec.meta["sample_interval_s"] == pytest.approx(0.005, rel=1e-12)
    assert rec.meta["t0"]["value"] == t0               # the first stamp as written, exact
    assert float(rec.data["t"].iloc[-1]) == 399 * 0.005


# -- the thresholds ------------------------------------------------------------------------

@pytest.mark.parametrize("scale, unit", [(1 / G, "g"), (1.0, "m/s^2"), (1000 / G, "mg")])
def test_accel_unit_from_gravity_at_rest(scale, unit):
    _, _, accel = motion(300, 100.0)
    assert gu.accel_unit(accel * scale, gu.quietest(accel, 20))[0] == unit
    assert gu.accel_unit(accel * 3.0, gu.quietest(accel, 20))[0] is None


@pytest.mark.parametrize("first, step, unit", [
    (0.0, 0.005, "s"), (1000, 10, "ms"), (0, 2500, "us"), (1.4e18, 5e6, "ns"),
    (1.7e12, 1, "ms"), (1.7e9, 0.01, "s")])
def test_time_unit_from_steps_and_epoch(first, step, unit):
    assert gu.time_unit(first, np.full(10, float(step)), None)[0] == unit


def test_time_unit_ambiguous_is_assumed_and_said():
    unit, why = gu.time_unit(0.0, np.full(10, 1.0), None)
    assert unit == "ms" and "assumed" in why and "s: 1 Hz" in why


def test_gyro_unit_thresholds():
    rng = np.random.default_rng(4)
    quiet = slice(0, 100)
    rest = rng.normal(0, 0.003, (300, 3))
    turn = rest.copy()
    turn[100:, 2] += 3.0
    assert gu.gyro_unit(turn, quiet, False)[0] == "rad/s"
    assert gu.gyro_unit(np.degrees(turn), quiet, False)[0] == "deg/s"
    mid = rng.normal(0, 0.05, (300, 3))                 # either unit: assumed, and said
    unit, why = gu.gyro_unit(mid, quiet, False)
    assert unit == "rad/s" and "assumed" in why


@pytest.mark.parametrize("letter", ["a", "b", "c", "e"])
def test_guess_of_each_doc_example_imports_as_the_doc_mapping(tmp_path, letter):
    # the single-file worked examples of docs/mapping.md (the two-file one, d, takes a
    # files: mapping, which --guess does not write)
    from tests.test_mapping_docs import examples

    blocks = examples()[letter]
    for _, name, text in blocks:
        (tmp_path / name).write_text(text, encoding="utf-8")
    recording = tmp_path / next(name for lang, name, _ in blocks if lang == "csv")
    assert guess_mapping(recording).unknown == []
    mine = import_recording(recording, guessed(recording, tmp_path))
    theirs = import_recording(recording, tmp_path / blocks[0][1])
    np.testing.assert_allclose(arrays(mine), arrays(theirs), rtol=1e-12)
    np.testing.assert_allclose(mine.data["t"], theirs.data["t"], rtol=1e-12)


def test_guess_reads_the_first_rows_of_a_long_csv(tmp_path, monkeypatch):
    import sinscli.recordings.guess_read as guess_read

    monkeypatch.setattr(guess_read, "GUESS_ROWS", 100)
    t, gyro, accel = motion(300, 100.0, seed=5)
    path = tmp_path / "long.csv"
    path.write_text("t,gx,gy,gz,ax,ay,az\n" + "".join(
        ",".join(f"{v:.6f}" for v in (t[i], *gyro[i], *accel[i])) + "\n" for i in range(300)))
    p = guess_mapping(path)
    assert "the data inferences use the first 100 rows" in p.text()
    assert (p.mapping["gyro_unit"], p.mapping["accel_unit"], p.mapping["time_unit"]) == \
        ("rad/s", "m/s^2", "s")


def test_datetime_time_column_and_a_lone_accelerometer(tmp_path):
    # an accelerometer-only phone export with date-time stamps: the iOS Physics Toolbox
    # `sensor.csv` layout `time,gFx,gFy,gFz,gFTotal` (g-force in g, stamps like
    # `2018-10-03 17:23:55.4640`), as shown in a public notebook the search index gave
    # without its repository; not one of the cited formats above
    _, _, accel = motion(100, 100.0, seed=6)
    stamps = np.datetime64("2024-05-01T12:00:00") + np.arange(100) * np.timedelta64(10, "ms")
    path = tmp_path / "sensor.csv"
    path.write_text("time,gFx,gFy,gFz,gFTotal\n" + "".join(
        f"{str(stamps[i]).replace('T', ' ')}0," + ",".join(f"{v / G:.5f}" for v in accel[i]) +
        f",{np.linalg.norm(accel[i]) / G:.5f}\n" for i in range(100)))
    p = guess_mapping(path)
    assert p.mapping["columns"]["accel"] == ["gFx", "gFy", "gFz"]
    assert (p.mapping["accel_unit"], p.mapping["time_unit"]) == ("g", "datetime")
    assert p.unknown == ["columns.gyro", "gyro_unit"]
    assert "files: mapping" in p.notes["columns.gyro"]
    assert path.read_text().splitlines()[1].startswith("2024-05-01 12:00:00.0000,")


def test_npz_of_one_array_per_axis_and_a_time_array(tmp_path):
    t, gyro, accel = motion(300, 200.0, seed=7)
    path = tmp_path / "log.npz"
    np.savez(path, timestamp_us=(10_000_000 + 5000 * np.arange(300)).astype(np.int64),
             **{f"gyro_{a}": np.degrees(gyro[:, j]) for j, a in enumerate("xyz")},
             **{f"acc_{a}": accel[:, j] / G for j, a in enumerate("xyz")},
             temperature=np.full(300, 25.0))
    p = guess_mapping(path)
    assert p.mapping["columns"] == {"gyro": ["gyro_x", "gyro_y", "gyro_z"],
                                    "accel": ["acc_x", "acc_y", "acc_z"],
                                    "time": "timestamp_us"}
    assert (p.mapping["gyro_unit"], p.mapping["accel_unit"], p.mapping["time_unit"]) == \
        ("deg/s", "g", "us")
    rec = import_recording(path, guessed(path, tmp_path), no_check="all")
    np.testing.assert_allclose(rec.data[COLS].to_numpy(), np.hstack([gyro, accel]), rtol=1e-12)


def test_counts_of_a_still_gyro_are_counts_when_the_accelerometer_is(tmp_path):
    # a still record in raw words: the gyro's counts stay below 100 (its bias and noise),
    # which alone would not say counts; the accelerometer's 16384 per g does
    rng = np.random.default_rng(8)
    a = np.round(rng.normal(0, 20, (200, 3)) + [0, 0, 16384]).astype(int)
    g = np.round(rng.normal(0, 3, (200, 3)) + [-12, 5, 3]).astype(int)
    path = tmp_path / "still.csv"
    path.write_text("".join(",".join(map(str, (10 * i, *a[i], *g[i]))) + "\n"
                            for i in range(200)))
    p = guess_mapping(path)
    assert (p.mapping["gyro_unit"], p.mapping["accel_unit"]) == ("raw", "raw")
    assert p.mapping["raw"] == {"encoding": "signed", "bits": 16}


def test_missing_values_and_an_unsorted_time_column_are_said(tmp_path):
    t, gyro, accel = motion(60, 100.0, seed=9)
    rows = [[f"{v:.6f}" for v in (t[i], *gyro[i], *accel[i])] for i in range(60)]
    rows[7][2] = ""                                   # a missing gyro_y
    rows[20][0], rows[21][0] = rows[21][0], rows[20][0]    # two stamps swapped
    path = tmp_path / "gappy.csv"
    path.write_text("time,gx,gy,gz,ax,ay,az\n" + "".join(",".join(r) + "\n" for r in rows))
    p = guess_mapping(path)
    text = p.text()
    assert "1 gyro row(s) with a missing or non-numeric value" in text
    assert "column 'time' is named as a time but does not increase" in text
    assert "time" not in p.mapping["columns"] and p.mapping["sample_rate_hz"] == FILL_IN_HZ
    assert (p.mapping["gyro_unit"], p.mapping["accel_unit"]) == ("rad/s", "m/s^2")


def test_too_few_rows_is_not_a_recording(tmp_path):
    path = tmp_path / "short.csv"
    path.write_text("t,gx,gy,gz\n0,0,0,0\n1,0,0,0\n")
    with pytest.raises(ArtefactError, match="2 data row"):
        guess_mapping(path)
