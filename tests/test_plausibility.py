"""Bad input never passes silently: `import` and `calibrate` refuse recordings whose declared
units do not fit the data, schedules turning the other way, and absurd scale factors — one
line naming the culprit and the measured figure, exit 1, nothing written — unless
`--no-check NAME` overrides, which the artefact records.

The truths are independent of the code under test: the figures are recomputed here from
the raw CSV with numpy (the real Ferraris session: 102.4 Hz, gyro deg/s, accel m/s^2), or
taken from the simulation configs (the spatial scheme spins 3 revolutions = 1080 deg)."""

import json
import math
from pathlib import Path

import numpy as np
import pytest
import yaml
from click.testing import CliRunner

from sinscli.cli.main import cli
from sinscli.io import read_table, write_table

REPO = Path(__file__).resolve().parents[1]
REAL = REPO / "configs" / "real"
CAL = REPO / "configs" / "calibration"
CSV = REAL / "example_ferraris_session.csv"
FS = 102.4
G_N = 9.80665
RAW = np.loadtxt(CSV, delimiter=",", skiprows=1)          # n, gyr xyz (deg/s), acc xyz (m/s^2)
SECTIONS = json.loads((REAL / "example_ferraris_session_list.json").read_text())
HOLDS = ("x_p", "x_a", "y_p", "y_a", "z_p", "z_a")
TURNS = ("x_rot", "y_rot", "z_rot")
STATIC = np.concatenate([np.arange(SECTIONS[n]["start"], SECTIONS[n]["end"]) for n in HOLDS])


def run(*args):
    return CliRunner().invoke(cli, [str(a) for a in args], catch_exceptions=False)


def one_line(res) -> str:
    lines = res.output.strip().splitlines()
    assert len(lines) == 1, res.output
    return lines[0]


def fmt(v: float) -> str:
    return f"{v:.4g}"


def mapping(tmp_path, name="map.yaml", drop=(), **changes) -> Path:
    """A copy of the real mapping with absolute paths, some keys changed or dropped."""
    doc = yaml.safe_load((REAL / "ferraris_mapping.yaml").read_text())
    doc["sections_json"] = str(REAL / doc["sections_json"])
    doc["schedule"] = str((REAL / doc["schedule"]).resolve())
    doc.update(changes)
    for key in drop:
        doc.pop(key)
    p = tmp_path / name
    p.write_text(yaml.safe_dump(doc))
    return p


def timed_csv(tmp_path) -> Path:
    """The real CSV plus a time column in milliseconds."""
    lines = CSV.read_text().splitlines()
    out = [lines[0] + ",t_ms"]
    out += [f"{row},{int(row.split(',')[0]) * 1000.0 / FS!r}" for row in lines[1:]]
    p = tmp_path / "timed.csv"
    p.write_text("\n".join(out) + "\n")
    return p


def refused(res, out_dir: Path, *fragments):
    """Exit 1, one line holding every fragment, and nothing left in the output folder."""
    assert res.exit_code == 1, res.output
    line = one_line(res)
    for f in fragments:
        assert f in line, f"{f!r} not in {line!r}"
    assert list(out_dir.iterdir()) == [], "an output (or a temporary) was left behind"
    return line


@pytest.fixture
def out_dir(tmp_path):
    d = tmp_path / "out"
    d.mkdir()
    return d


# -- the good real session -----------------------------------------------------------------

def test_good_real_session_imports_and_calibrates_with_figures(tmp_path, out_dir):
    session, cal = out_dir / "s.parquet", out_dir / "c.yaml"
    res = run("import", CSV, "--map", REAL / "ferraris_mapping.yaml", "-o", session)
    assert res.exit_code == 0, res.output
    assert "plausibility: 102.4 Hz" in res.output and "warning" not in res.output
    checks = read_table(session).meta["plausibility"]
    assert {k: v["status"] for k, v in checks.items()} == {
        "sample-rate": "passed", "accel-units": "passed", "gyro-units": "passed",
        "rotation-direction": "passed", "hold-durations": "passed", "gravity-turns": "passed",
        "earth-rate": "not applicable"}
    assert checks["sample-rate"]["measured"] == pytest.approx(FS)
    static_f = np.median(np.linalg.norm(RAW[STATIC, 4:7], axis=1))
    assert checks["accel-units"]["measured"] == pytest.approx(static_f)       # 9.697 m/s^2
    assert checks["accel-units"]["gravity"] == 9.81          # the mapping's site gravity
    for name in TURNS:
        a, b = SECTIONS[name]["start"], SECTIONS[name]["end"]
        angle = np.linalg.norm(RAW[a:b, 1:4].sum(axis=0)) / FS               # deg
        assert checks["gyro-units"]["sections"][name]["integrated_deg"] == pytest.approx(angle)
        assert checks["gyro-units"]["sections"][name]["commanded_deg"] == pytest.approx(360)
    assert 0.95 < checks["gyro-units"]["measured"] < 1.05
    assert checks["rotation-direction"]["measured"] > 0.99    # cosines of the three turns

    res = run("calibrate", session, "-o", cal)
    assert res.exit_code == 0, res.output
    body = yaml.safe_load(cal.read_text())["plausibility"]
    assert all(v["status"] == "passed" for k, v in body.items() if k != "earth-rate")
    assert body["earth-rate"]["status"] == "not applicable" and "scale-factor" in body
    diag = body["scale-factor"]["diagonal"]
    assert np.allclose(diag["gyro"], 1.0, atol=0.04) and np.allclose(diag["accel"], 1.0, atol=0.03)
    assert body["scale-factor"]["measured"] == pytest.approx(
        max(abs(np.asarray(diag["gyro"] + diag["accel"]) - 1.0)))


# -- mis-declared units on the real session --------------------------------------------------

def test_accel_declared_g_holding_m_s2(tmp_path, out_dir):
    m = mapping(tmp_path, accel_unit="g")
    out = out_dir / "s.parquet"
    static_f = np.median(np.linalg.norm(RAW[STATIC, 4:7], axis=1))        # m/s^2, as stored
    line = refused(run("import", CSV, "--map", m, "-o", out), out_dir,
                   f"{CSV}: median |f| over the static holds is {fmt(static_f * G_N)} m/s^2 "
                   f"with accel_unit 'g' (mapping {m})",
                   f"accel_unit 'm/s^2' would give {fmt(static_f)} m/s^2 (a factor 9.807)",
                   "(override: --no-check accel-units)")
    assert "95.1 m/s^2" in line
    res = run("import", CSV, "--map", m, "-o", out, "--no-check", "accel-units")
    assert res.exit_code == 0, res.output
    assert "warning: check accel-units overridden (--no-check accel-units)" in res.stderr
    rec = read_table(out).meta["plausibility"]["accel-units"]
    assert rec["status"] == "overridden" and rec["override"] == "--no-check accel-units"
    assert rec["measured"] == pytest.approx(static_f * G_N) and "95.1 m/s^2" in rec["message"]


def test_gyro_declared_rad_s_holding_deg_s(tmp_path, out_dir):
    m = mapping(tmp_path, gyro_unit="rad/s")
    out = out_dir / "s.parquet"
    # the turns' integrated angles if the deg/s numbers were rad/s, in deg; the message
    # names the section at the median
    angles = {n: math.degrees(np.linalg.norm(RAW[SECTIONS[n]["start"]:SECTIONS[n]["end"], 1:4]
                                             .sum(axis=0)) / FS) for n in TURNS}
    mid = sorted(angles, key=angles.get)[1]
    line = refused(run("import", CSV, "--map", m, "-o", out), out_dir,
                   f"the gyro integrates {fmt(angles[mid])} deg over section {mid!r} where the "
                   "schedule turns 360 deg",
                   f"with gyro_unit 'rad/s' (mapping {m})",
                   f"gyro_unit 'deg/s' would give {fmt(math.radians(angles[mid]))} deg "
                   "(a factor 57.3)", "(override: --no-check gyro-units)")
    assert 50 < float(line.split(" times, median")[0].rsplit("(", 1)[1]) < 65
    res = run("import", CSV, "--map", m, "-o", out, "--no-check", "gyro-units")
    assert res.exit_code == 0, res.output
    rec = read_table(out).meta["plausibility"]["gyro-units"]
    assert rec["status"] == "overridden" and rec["measured"] == pytest.approx(
        np.median(list(angles.values())) / 360.0)
    # calibrate carries the import's override, but the scale factor it estimates (57 instead
    # of 1) is refused on its own, naming the unit mix-up
    cal = out_dir / "c.yaml"
    line = refused_file(run("calibrate", out, "-o", cal), cal,
                        f"{out}: gyro scale factor of axis x estimated",
                        "57.3 is the ratio of two units: values in 'deg/s' read as 'rad/s' "
                        "(override: --no-check scale-factor)")
    k = float(line.split("estimated ")[1].split(" ")[0])
    assert 55 < k < 62
    res = run("calibrate", out, "-o", cal, "--no-check", "scale-factor")
    assert res.exit_code == 0, res.output
    body = yaml.safe_load(cal.read_text())["plausibility"]
    assert body["gyro-units"]["status"] == "overridden"
    assert "recorded in the input's metadata" in body["gyro-units"]["override"]
    assert body["scale-factor"]["status"] == "overridden"
    assert body["scale-factor"]["diagonal"]["gyro"][0] == pytest.approx(k, rel=1e-3)


def refused_file(res, path: Path, *fragments):
    assert res.exit_code == 1, res.output
    line = one_line(res)
    for f in fragments:
        assert f in line, f"{f!r} not in {line!r}"
    assert not path.exists() and list(path.parent.glob(f".{path.name}*")) == []
    return line


def test_time_in_ms_declared_s(tmp_path, out_dir):
    csv = timed_csv(tmp_path)
    m = mapping(tmp_path, drop=("sample_rate_hz",), time_unit="s",
                columns={"gyro": ["gyr_x", "gyr_y", "gyr_z"], "accel": ["acc_x", "acc_y", "acc_z"],
                         "time": "t_ms"})
    out = out_dir / "s.parquet"
    t_ms = np.arange(len(RAW)) * 1000.0 / FS
    rate = 1.0 / np.median(np.diff(t_ms))                                 # 0.1024 "Hz"
    refused(run("import", csv, "--map", m, "-o", out), out_dir,
            f"{csv}: the time column 't_ms' gives a sample rate of {fmt(rate)} Hz, outside the "
            "plausible IMU band 1 Hz ... 100 kHz with time_unit 's'",
            f"time_unit 'ms' would give {fmt(rate * 1000)} Hz", "--no-check sample-rate")
    # a wrong interval also makes every turn 1000 times too long: both checks fail
    res = run("import", csv, "--map", m, "-o", out, "--no-check", "sample-rate")
    assert res.exit_code == 1 and "gyro-units" in one_line(res) and not out.exists()
    res = run("import", csv, "--map", m, "-o", out, "--no-check", "all")
    assert res.exit_code == 0, res.output
    checks = read_table(out).meta["plausibility"]
    assert checks["sample-rate"] == {**checks["sample-rate"], "status": "overridden",
                                     "measured": pytest.approx(rate)}
    assert checks["gyro-units"]["status"] == "overridden"
    assert checks["accel-units"]["status"] == "passed"
    # declared right, the same column imports
    res = run("import", csv, "--map", mapping(tmp_path, "ok.yaml", drop=("sample_rate_hz",),
                                              time_unit="ms", columns={
                                                  "gyro": ["gyr_x", "gyr_y", "gyr_z"],
                                                  "accel": ["acc_x", "acc_y", "acc_z"],
                                                  "time": "t_ms"}),
              "-o", out_dir / "ok.parquet")
    assert res.exit_code == 0 and "10376 samples at 102.4 Hz" in res.output


def test_sample_rate_key_outside_the_band(tmp_path, out_dir):
    m = mapping(tmp_path, sample_rate_hz=0.5)
    refused(run("import", CSV, "--map", m, "-o", out_dir / "s.parquet"), out_dir,
            f"the sample_rate_hz (mapping {m}) gives a sample rate of 0.5 Hz, outside the "
            "plausible IMU band 1 Hz ... 100 kHz (override: --no-check sample-rate)")


def test_no_schedule_gyro_above_any_range(tmp_path, out_dir):
    """Without a schedule only the range ceiling (4000 deg/s) can judge the gyro: the
    hand turns' 900 deg/s read as rad/s are far beyond it."""
    m = mapping(tmp_path, drop=("schedule", "schedule_overrides", "static_factor"),
                gyro_unit="rad/s")
    p999 = np.percentile(np.linalg.norm(RAW[:, 1:4], axis=1), 99.9)        # ~773
    refused(run("import", CSV, "--map", m, "-o", out_dir / "s.parquet"), out_dir,
            f"the gyro reads {fmt(p999)} rad/s (99.9th percentile of |rate|; no schedule hold "
            "or turn to compare with)", "above 69.81 rad/s (4000 deg/s",
            "gyro_unit 'deg/s' would give", "--no-check gyro-units")
    # and the accelerometer is judged on every sample against standard gravity
    res = run("import", CSV, "--map", mapping(tmp_path, "ok.yaml",
                                              drop=("schedule", "schedule_overrides",
                                                    "static_factor")),
              "-o", out_dir / "ok.parquet")
    assert res.exit_code == 0, res.output
    acc = read_table(out_dir / "ok.parquet").meta["plausibility"]["accel-units"]
    assert acc["measured"] == pytest.approx(np.median(np.linalg.norm(RAW[:, 4:7], axis=1)))
    assert acc["gravity"] == G_N and "standard gravity" in acc["gravity_what"]
    assert read_table(out_dir / "ok.parquet").meta["plausibility"]["rotation-direction"] == {
        "status": "not applicable", "reason": "no schedule: nothing says how the recording turns"}


# -- rotation direction ------------------------------------------------------------------------

@pytest.fixture(scope="module")
def spatial(tmp_path_factory):
    d = tmp_path_factory.mktemp("spatial")
    out = d / "s.parquet"
    res = run("simulate", "calibration", "-c", CAL / "spatial.yaml", "--seed", 1, "-o", out, "-q")
    assert res.exit_code == 0, res.output
    reversed_ = d / "reversed.yaml"
    text = (CAL / "spatial.yaml").read_text()
    assert text.count("spin_deg_s: 30,") == 8
    reversed_.write_text(text.replace("spin_deg_s: 30,", "spin_deg_s: -30,"))
    return out, reversed_


def test_reversed_schedule_on_a_simulated_session(spatial, out_dir):
    session, reversed_ = spatial
    cal = out_dir / "c.yaml"
    # 3 revolutions at 30 deg/s about the up diagonal +x+y+z in s1: 1080 deg, reversed
    line = refused(run("calibrate", session, "--schedule", reversed_, "-o", cal), out_dir,
                   f"{session}: the schedule turns -1080 deg about [+0.577, +0.577, +0.577] in "
                   "section 's1' but the gyro integrates +1080",
                   "(8 of 8 moving section(s) reversed): rotation direction reversed in the "
                   "schedule, or the sign of gyro_x, gyro_y, gyro_z",
                   "(override: --no-check rotation-direction)")
    assert line.startswith("Error: ")
    # past the direction check, the estimated scale factors (-1) are refused in turn
    refused(run("calibrate", session, "--schedule", reversed_, "-o", cal, "--no-check",
                "rotation-direction"), out_dir,
            "gyro scale factor of axis x estimated -1 (matrix diagonal, nominal 1, accepted "
            "within 1 +- 0.5): wrong sign: the schedule's rotation direction is opposite to the "
            "recording's, or the sign of gyro_x is reversed (override: --no-check scale-factor)")
    res = run("calibrate", session, "--schedule", reversed_, "-o", cal, "--no-check",
              "rotation-direction", "--no-check", "scale-factor")
    assert res.exit_code == 0, res.output
    assert res.stderr.count("warning: check ") == 2
    body = yaml.safe_load(cal.read_text())["plausibility"]
    assert body["rotation-direction"]["status"] == "overridden"
    assert body["rotation-direction"]["sections_reversed"] == [f"s{i}" for i in range(1, 9)]
    assert body["rotation-direction"]["measured"] == pytest.approx(-1.0, abs=1e-3)
    assert np.allclose(body["scale-factor"]["diagonal"]["gyro"], -1.0, atol=1e-3)
    # the schedule it was simulated with passes
    res = run("calibrate", session, "-o", out_dir / "ok.yaml")
    assert res.exit_code == 0 and "directions agree" in res.output


def test_one_gyro_axis_sign_reversed(spatial, tmp_path, out_dir):
    session, _ = spatial
    t = read_table(session)
    data = t.data.copy()
    data["gyro_x"] = -data["gyro_x"]
    flipped = tmp_path / "flipped.parquet"
    write_table(flipped, data, "imu", t.units, {k: v for k, v in t.meta.items() if k != "units"})
    refused(run("calibrate", flipped, "-o", out_dir / "c.yaml"), out_dir,
            "the schedule turns +623.5 deg about x in section 's1' but the gyro integrates "
            "-623.", "(reversed in 8 of 8 section(s) turning about x): rotation direction "
                     "reversed in the schedule, or the sign of gyro_x (override")


def test_reversed_turn_on_the_real_session(tmp_path, out_dir):
    session = tmp_path / "s.parquet"
    assert run("import", CSV, "--map", REAL / "ferraris_mapping.yaml", "-o", session,
               "-q").exit_code == 0
    text = (CAL / "ferraris.yaml").read_text()
    assert "turn_deg: [-360, 0, 0]" in text
    sched = tmp_path / "ferraris_reversed_x.yaml"
    sched.write_text(text.replace("turn_deg: [-360, 0, 0]", "turn_deg: [360, 0, 0]"))
    a, b = SECTIONS["x_rot"]["start"], SECTIONS["x_rot"]["end"]
    x_deg = RAW[a:b, 1].sum() / FS                                        # about -372 deg
    refused(run("calibrate", session, "--schedule", sched, "-o", out_dir / "c.yaml"), out_dir,
            f"the schedule turns +360 deg about +x in section 'x_rot' but the gyro integrates "
            f"{x_deg:+.4g} deg (1 of 3 moving section(s) reversed)", "or the sign of gyro_x")


# -- static-only schedules ------------------------------------------------------------------

def test_static_only_session_gyro_in_deg_s_stored_as_rad_s(tmp_path, out_dir):
    session = tmp_path / "six.parquet"
    assert run("simulate", "calibration", "-c", CAL / "six_position.yaml", "--seed", 2,
               "--set", "sample_rate_hz=10", "-o", session, "-q").exit_code == 0
    t = read_table(session)
    data = t.data.copy()
    for c in ("gyro_x", "gyro_y", "gyro_z"):
        data[c] = np.degrees(data[c])          # deg/s numbers in a rad/s column
    bad = tmp_path / "bad.parquet"
    write_table(bad, data, "imu", t.units, {k: v for k, v in t.meta.items() if k != "units"})
    line = refused(run("calibrate", bad, "-o", out_dir / "c.yaml"), out_dir,
                   f"{bad}: the gyro reads ", "rad/s (median over the static holds of |mean "
                   "rate|) with unit 'rad/s' (of gyro_x..z in the metadata), above 0.3491 rad/s "
                   "(20 deg/s", "unit 'deg/s' would give", "(a factor 57.3)")
    # the config's bias, 0.71 deg/s in norm, is what the holds read
    bias = np.linalg.norm(yaml.safe_load((CAL / "six_position.yaml").read_text())
                          ["gyro"]["bias_deg_s"])
    assert float(line.split("the gyro reads ")[1].split(" ")[0]) == pytest.approx(bias, rel=0.05)
    assert run("calibrate", session, "-o", out_dir / "ok.yaml").exit_code == 0


# -- cross-checks that cannot apply -----------------------------------------------------------

def stitched(tmp_path, pad_rows: int = 0):
    """The real session with everything outside the sections cut out (a copy of the last
    ``pad_rows`` rows of each section put after it: a still IMU, no transition)."""
    lines = CSV.read_text().splitlines()
    head, rows = lines[0], lines[1:]
    out, sections = [], {}
    for name, r in SECTIONS.items():
        a = len(out)
        out += rows[r["start"]:r["end"]]
        sections[name] = {"start": a, "end": len(out)}
        out += rows[r["end"] - pad_rows:r["end"]] if pad_rows else []
    csv = tmp_path / "stitched.csv"
    csv.write_text("\n".join([head] + out) + "\n")
    (tmp_path / "stitched.json").write_text(json.dumps(sections))
    return csv, mapping(tmp_path, "stitched.yaml", sections_json=str(tmp_path / "stitched.json"))


@pytest.mark.parametrize("pad, reason", [
    (0, "no samples between the holds"),
    (150, "no rotation recorded between the holds (the gyro turns")])
def test_tilt_crosscheck_not_applicable_without_transitions(tmp_path, pad, reason):
    csv, m = stitched(tmp_path, pad)
    session, cal = tmp_path / "s.parquet", tmp_path / "c.yaml"
    assert run("import", csv, "--map", m, "-o", session, "-q").exit_code == 0
    res = run("calibrate", session, "-o", cal)
    assert res.exit_code == 0, res.output
    cc = yaml.safe_load(cal.read_text())["crosscheck"]
    tilt = cc["tilt_consistency"]
    assert tilt["not_applicable"] == "no transition between two static holds is in the recording"
    assert tilt["pairs"] == [] and tilt["rms_deg_before"] is None
    assert [p["from"] for p in tilt["pairs_not_applicable"]] == list(HOLDS[:-1])
    assert all(p["reason"].startswith(reason) for p in tilt["pairs_not_applicable"])
    assert cc["gravity_norm"]["not_applicable"].startswith("no quiet window")


def test_no_check_refused_with_study(tmp_path):
    res = run("calibrate", "--study", "-c", REPO / "configs" / "thesis" /
              "calibration_accel_aks05.yaml", "--no-check", "all", "-o", tmp_path / "r.parquet")
    assert res.exit_code == 2 and "--no-check do not apply to --study" in res.output
    res = run("import", CSV, "--map", REAL / "ferraris_mapping.yaml", "-o", tmp_path / "x",
              "--no-check", "nonsense")
    assert res.exit_code == 2 and not (tmp_path / "x").exists()
