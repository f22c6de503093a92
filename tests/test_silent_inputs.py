"""Nothing passes silently: bad inputs that gave a wrong result with exit 0.

Each case starts from a simulated record whose units are known (``simulate calibration``
of a hand-made multipose session: rad/s, m/s^2, a known sample rate), exported to CSV by
the CLI, then spoilt the way a user spoils it (a wrong time unit, gyro unit, kind, swapped
columns, another record's artefact, a contradicting option). The truth each refusal is
judged by is the simulation's: the unit or order it names as the one that fits is the
one the record was made with.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml
from click.testing import CliRunner

from sinscli.cli.main import cli
from sinscli.io import read_table

REPO = Path(__file__).resolve().parents[1]
CAL = REPO / "configs" / "calibration"
COLS = ["t_s", "gyro_x_rad_s", "gyro_y_rad_s", "gyro_z_rad_s", "accel_x_m_s2", "accel_y_m_s2",
        "accel_z_m_s2"]


def run(*args):
    return CliRunner().invoke(cli, [str(a) for a in args], catch_exceptions=False)


def ok(*args):
    res = run(*args)
    assert res.exit_code == 0, res.output
    return res


def refused(res, out: Path, code: int, *fragments) -> str:
    """Exit ``code``, one line holding every fragment, no traceback, nothing written."""
    assert res.exit_code == code, res.output
    lines = res.output.strip().splitlines()
    assert len(lines) == 1, res.output
    assert "Traceback" not in res.output
    for f in fragments:
        assert f in lines[0], (f, lines[0])
    assert not out.exists()
    return lines[0]


def mapping(path: Path, time_unit="s", gyro_unit="rad/s", accel_unit="m/s^2") -> Path:
    path.write_text(yaml.safe_dump({
        "columns": {"time": "t_s", "gyro": COLS[1:4], "accel": COLS[4:7]},
        "time_unit": time_unit, "gyro_unit": gyro_unit, "accel_unit": accel_unit}))
    return path


def session_csv(d: Path, rate_hz: float) -> Path:
    """A multipose hand session at ``rate_hz`` (9 poses, SI units), as the CLI exports it."""
    pq, csv = d / f"mp{rate_hz:g}.parquet", d / f"mp{rate_hz:g}.csv"
    ok("simulate", "calibration", "-c", CAL / "multipose.yaml", "--set",
       f"sample_rate_hz={rate_hz:g}", "--set", "initial_rest_s=5", "--set", "poses=9",
       "--set", "output=null", "--seed", 1, "-o", pq, "-q")
    ok("export", pq, "--columns", "t,gyro_x,gyro_y,gyro_z,accel_x,accel_y,accel_z", "-o", csv,
       "-q")
    assert list(pd.read_csv(csv, nrows=1).columns) == COLS
    return csv


@pytest.fixture(scope="module")
def rec(tmp_path_factory):
    d = tmp_path_factory.mktemp("silent")
    return {"dir": d, 2000: session_csv(d, 2000.0), 10: session_csv(d, 10.0)}


def spoilt(rec, name: str, edit) -> Path:
    df = pd.read_csv(rec[2000])
    edit(df)
    p = rec["dir"] / name
    df.to_csv(p, index=False)
    return p


# -- 1-4: time unit, gyro unit, kind, axes against the turns between holds -------------------

@pytest.mark.parametrize("rate", [2000, 10])
def test_right_units_pass_the_turns_check(rec, tmp_path, rate):
    out = tmp_path / "ok.parquet"
    res = ok("import", rec[rate], "--map", mapping(tmp_path / "m.yaml"), "-o", out)
    check = read_table(out).meta["plausibility"]["gravity-turns"]
    assert check["status"] == "passed" and check["pairs"] >= 5
    # the simulated gyro's scale-factor and cross-coupling errors (2 %) and noise: a few
    # hundredths of each tilt
    assert check["measured"] < 0.15
    assert "turns between holds missed by" in res.output


def test_ms_stamps_of_2khz_declared_s(rec, tmp_path):
    """ms stamps read as s: 2 Hz, inside the rate band; the turns last 1000x too long."""
    csv = spoilt(rec, "ms.csv", lambda d: d.__setitem__("t_s", d["t_s"] * 1000))
    out = tmp_path / "x.parquet"
    refused(run("import", csv, "--map", mapping(tmp_path / "m.yaml"), "-o", out), out, 1,
            f"{csv}: the gyro does not turn gravity the way the accelerometers saw it turn",
            "the sample interval 0.5 s (2 Hz, from the time column 't_s', time_unit 's'",
            "gyro_unit 'rad/s'", "time_unit 'ms' (sample interval 0.0005 s, 2000 Hz)",
            "would fit", "(override: --no-check gravity-turns)")
    # the override lets it through and says so
    res = ok("import", csv, "--map", tmp_path / "m.yaml", "-o", out, "--no-check",
             "gravity-turns")
    assert "warning: check gravity-turns overridden" in res.output
    assert read_table(out).meta["plausibility"]["gravity-turns"]["status"] == "overridden"


def test_s_stamps_of_10hz_declared_ms(rec, tmp_path):
    """s stamps read as ms: 10 kHz, inside the rate band; the turns 1000x too short."""
    out = tmp_path / "x.parquet"
    refused(run("import", rec[10], "--map", mapping(tmp_path / "m.yaml", time_unit="ms"),
                "-o", out), out, 1,
            "the sample interval 0.0001 s (1e+04 Hz", "time_unit 'ms'",
            "time_unit 's' (sample interval 0.1 s, 10 Hz)")


def test_rad_s_gyro_declared_deg_s(rec, tmp_path):
    out = tmp_path / "x.parquet"
    refused(run("import", rec[2000], "--map", mapping(tmp_path / "m.yaml", gyro_unit="deg/s"),
                "-o", out), out, 1, "gyro_unit 'deg/s'", "gyro_unit 'rad/s' (median")


def test_gyro_increments_declared_rates(rec, tmp_path):
    """Increments (rad, m/s per sample) in the columns, the gyro declared rad/s: its turns
    are dt = 1/2000 of the truth (the accelerometer, declared m/s, is right)."""
    dt = 1.0 / 2000

    def edit(d):
        for c in COLS[1:]:
            d[c] = d[c] * dt
    csv = spoilt(rec, "inc.csv", edit)
    out = tmp_path / "x.parquet"
    refused(run("import", csv, "--map", mapping(tmp_path / "m.yaml", accel_unit="m/s"),
                "-o", out), out, 1, "gyro_unit 'rad/s'", "gyro_unit 'rad' (median")
    ok("import", csv, "--map", mapping(tmp_path / "m.yaml", "s", "rad", "m/s"), "-o", out)


def test_swapped_gyro_axes(rec, tmp_path):
    def edit(d):
        d[["gyro_x_rad_s", "gyro_y_rad_s"]] = d[["gyro_y_rad_s", "gyro_x_rad_s"]].to_numpy()
    csv = spoilt(rec, "swapped.csv", edit)
    out = tmp_path / "x.parquet"
    refused(run("import", csv, "--map", mapping(tmp_path / "m.yaml"), "-o", out), out, 1,
            "the gyro axes in the order gyro_y, gyro_x, gyro_z (median")


def test_static_record_leaves_the_turns_unchecked(tmp_path):
    """A record that never turns shows nothing about its time or gyro unit: the check says
    so (not applicable) rather than refusing or passing."""
    pq = tmp_path / "st.parquet"
    ok("simulate", "motion", "--set", "motion.kind=static", "--set", "duration=5", "--set", "gyro_kind=rate", "-o", pq,
       "-q")
    csv = tmp_path / "st.csv"
    ok("export", pq, "--columns", "t,gyro_x,gyro_y,gyro_z,accel_x,accel_y,accel_z", "-o", csv,
       "-q")
    head = list(pd.read_csv(csv, nrows=1).columns)
    m = tmp_path / "m.yaml"
    m.write_text(yaml.safe_dump({"columns": {"time": head[0], "gyro": head[1:4],
                                             "accel": head[4:7]},
                                 "time_unit": "s", "gyro_unit": "rad/s",
                                 "accel_unit": "m/s^2"}))
    out = tmp_path / "x.parquet"
    ok("import", csv, "--map", m, "-o", out)
    check = read_table(out).meta["plausibility"]["gravity-turns"]
    assert check["status"] == "not applicable"
    assert "the time and gyro units are not checked against the turns" in check["reason"]
    assert np.isfinite(read_table(out).data["gyro_x"]).all()


def test_rad_s_gyro_declared_deg_s_on_a_six_position_session(tmp_path):
    """No turn is recorded between the six holds (the stand moves between sections), so
    the turns tell nothing; the Earth's rate does: the holds' mean rates, bias removed,
    change by 1/57.3 of the Earth's rate projected with the schedule's attitudes."""
    pq, csv = tmp_path / "six.parquet", tmp_path / "six.csv"
    ok("simulate", "calibration", "-c", CAL / "six_position.yaml", "--seed", 2, "--set",
       "sample_rate_hz=100", "-o", pq, "-q")
    ok("export", pq, "--columns", "t,gyro_x,gyro_y,gyro_z,accel_x,accel_y,accel_z,section",
       "-o", csv, "-q")

    def m(unit):
        p = tmp_path / f"m{unit.replace('/', '_')}.yaml"
        p.write_text(yaml.safe_dump({
            "columns": {"gyro": COLS[1:4], "accel": COLS[4:7], "section": "section"},
            "sample_rate_hz": 100, "gyro_unit": unit, "accel_unit": "m/s^2",
            "schedule": str(CAL / "six_position.yaml")}))
        return p
    out = tmp_path / "x.parquet"
    line = refused(run("import", csv, "--map", m("deg/s"), "-o", out), out, 1,
                   "the mean gyro rates of 6 static holds change ",
                   "times as much as the Earth's rate projected on the IMU axes",
                   "with gyro_unit 'deg/s'", "gyro_unit 'rad/s' would give",
                   "(override: --no-check earth-rate)")
    scale = float(line.split(" change ")[1].split(" times")[0])
    assert scale == pytest.approx(np.pi / 180, rel=0.3)
    ok("import", csv, "--map", m("rad/s"), "-o", out)
    assert read_table(out).meta["plausibility"]["hold-durations"]["status"] == "passed"
    er = read_table(out).meta["plausibility"]["earth-rate"]
    # the simulated consumer gyro's noise leaves the scale uncertain by about 0.1: the
    # right unit is not judged by it (not applicable), and its estimate is near 1
    assert er["status"] in ("passed", "not applicable")
    assert er["measured"] == pytest.approx(1.0, abs=0.4)


# -- 5: an alignment made from another record ---------------------------------------------------

@pytest.fixture(scope="module")
def stand(tmp_path_factory):
    """Fixed-base records of the chapter-5 IMU (400 Hz): A, the same pose again (another
    seed), another pose, another sample rate; and A's alignment."""
    d = tmp_path_factory.mktemp("stand")
    cfg = REPO / "configs" / "thesis" / "ch5_fixed_base.yaml"
    seg = "segments=[{kind: static, duration_s: 70}]"
    for name, seed, extra in (("A", 1, ()), ("again", 4, ()),
                              ("pose", 2, ("--set", "initial_euler_deg=[120, 2.0, 1.0]")),
                              ("rate", 3, ("--set", "sample_rate_hz=200"))):
        ok("simulate", "stand", "-c", cfg, "--seed", seed, "--set", seg, *extra, "-o",
           d / f"{name}.parquet", "-q")
    ok("align", d / "A.parquet", "--window", "0:60", "-o", d / "al.yaml", "-q")
    return d


def test_alignment_of_another_pose_refused(stand, tmp_path):
    out = tmp_path / "att.parquet"
    line = refused(run("integrate", stand / "pose.parquet", "--alignment", stand / "al.yaml",
                       "-o", out), out, 1,
                   f"(made from {stand / 'A.parquet'}): over its window",
                   "this record's mean specific force points",
                   "the alignment was made from another record")
    # the truth: the poses differ in tilt by the angle between their gravity directions
    from sinscli.attitude import dcm_from_euler

    def down(e):
        return dcm_from_euler(np.radians(e), "enu-rfu").T @ np.array([0, 0, 1.0])
    truth = np.degrees(np.arccos(down([30, 0.5, -0.3]) @ down([120, 2.0, 1.0])))
    got = float(line.split("points ")[1].split("°")[0])
    assert got == pytest.approx(truth, abs=0.05)


def test_alignment_of_another_sample_rate_refused(stand, tmp_path):
    out = tmp_path / "att.parquet"
    refused(run("integrate", stand / "rate.parquet", "--alignment", stand / "al.yaml", "-o",
                out), out, 1, "was made at a sample interval of 0.0025 s (400 Hz",
            "this record's is 0.005 s (200 Hz)", "align this record")


def test_alignment_of_the_same_pose_and_of_itself_accepted(stand, tmp_path):
    """Another run of the same IMU in the same pose levels the same: accepted (an
    alignment is judged on the data, not on the file it names)."""
    for rec in ("A", "again"):
        out = tmp_path / f"{rec}.parquet"
        res = ok("integrate", stand / f"{rec}.parquet", "--alignment", stand / "al.yaml",
                 "-o", out, "-q")
        check = read_table(out).meta["alignment_check"]
        assert check["tilt_deg"] < 0.01
        if rec == "A":
            assert check["tilt_deg"] < 1e-9 and "warning" not in res.output


# -- 5: a calibration given to align / integrate ------------------------------------------------

@pytest.fixture(scope="module")
def six(tmp_path_factory):
    """Six-position sessions of one simulated sensor at 100 Hz and 10 Hz, their
    calibrations, and the 100 Hz session calibrated."""
    d = tmp_path_factory.mktemp("six")
    for rate in (100, 10):
        ok("simulate", "calibration", "-c", CAL / "six_position.yaml", "--seed", 2, "--set",
           f"sample_rate_hz={rate}", "-o", d / f"s{rate}.parquet", "-q")
        ok("calibrate", d / f"s{rate}.parquet", "-o", d / f"c{rate}.yaml", "-q")
    ok("calibrate", "apply", d / "c100.yaml", d / "s100.parquet", "-o", d / "cal100.parquet",
       "-q")
    return d


def test_align_calibration_on_an_uncalibrated_record_is_applied(six, tmp_path):
    """align corrects a raw record by --calibration before leveling (and its standard
    errors are the biases left), so the accuracy it writes belongs to what it leveled on;
    the alignment names the calibration (tests/test_alignment_calibration.py checks the
    leveling against the truth)."""
    from sinscli.alignment import read_alignment

    out = tmp_path / "al.yaml"
    ok("align", six / "s100.parquet", "--window", "250:290", "--latitude-deg", 50.45,
       "--calibration", six / "c100.yaml", "-o", out, "-q")
    assert read_alignment(out).calibration["file"] == str(six / "c100.yaml")


def test_align_calibration_other_than_the_records_refused(six, tmp_path):
    out = tmp_path / "al.yaml"
    refused(run("align", six / "cal100.parquet", "--window", "250:290", "--latitude-deg",
                50.45, "--calibration", six / "c10.yaml", "-o", out), out, 1,
            f"is calibrated by {six / 'c100.yaml'}, whose coefficients differ from "
            f"{six / 'c10.yaml'}'s")
    ok("align", six / "cal100.parquet", "--window", "250:290", "--latitude-deg", 50.45,
       "--calibration", six / "c100.yaml", "-o", out, "-q")


def test_integrate_calibration_of_a_session_at_another_rate_warns(six, tmp_path):
    """A calibration applies to other records of the same sensor (not refused), but one
    made at another sample rate is said."""
    out = tmp_path / "att.parquet"
    res = ok("integrate", six / "s100.parquet", "--window", "250:290", "--rate-to-increment",
             "cubic", "--calibration", six / "c10.yaml", "-o", out, "-q")
    assert (f"warning: {six / 'c10.yaml'} was made from session {six / 's10.parquet'} sampled "
            "at 10 Hz, applied to a record at 100 Hz") in res.output
    assert "warning" in read_table(out).meta["calibration"]
    res = ok("integrate", six / "s100.parquet", "--window", "250:290", "--rate-to-increment",
             "cubic", "--calibration", six / "c100.yaml", "-o", tmp_path / "b.parquet", "-q")
    assert "warning" not in res.output


# -- 6: a latitude contradicting the record's metadata --------------------------------------------

@pytest.mark.parametrize("lat", ["-50.45", "0.8805"])        # a sign slip; radians given as deg
def test_latitude_contradicting_the_record_refused(stand, tmp_path, lat):
    """The simulated stand record says 50.45° (its config's site)."""
    out = tmp_path / "al.yaml"
    refused(run("align", stand / "A.parquet", "--window", "0:60", "--latitude-deg", lat,
                "-o", out), out, 1, f"--latitude-deg {float(lat):g}: ",
            f"contradicts {stand / 'A.parquet'}: its metadata 'latitude_rad' is 50.45°",
            "at most 1° accepted")
    out = tmp_path / "att.parquet"
    refused(run("integrate", stand / "A.parquet", "--earth-rate", "--latitude-deg", lat,
                "--initial", "truth", "-o", out), out, 1,
            "its metadata 'latitude_rad' is 50.45°")
    # not refused: a latitude within 1° of the record's, and any latitude against a
    # placeholder
    ok("align", stand / "A.parquet", "--window", "0:60", "--latitude-deg", "50.9", "-o",
       tmp_path / "al.yaml", "-q")
    # the real Ferraris session's site latitude is a placeholder (earth_rate: false)
    real = REPO / "configs" / "real"
    rec = tmp_path / "fer.parquet"
    ok("import", real / "example_ferraris_session.csv", "--map", real / "ferraris_mapping.yaml",
       "-o", rec, "-q")
    ok("align", rec, "--latitude-deg", "10", "-o", tmp_path / "f.yaml", "-q")


# -- 7: an alignment window too short to estimate anything ------------------------------------------

@pytest.mark.parametrize("window, n", [("0:0.01", 4), ("0:0.5", 200)])
def test_alignment_window_too_short_refused(stand, tmp_path, window, n):
    """400 Hz, detector windows of 0.5 s = 200 samples: at least 2 of them (400, 1 s)."""
    out = tmp_path / "al.yaml"
    refused(run("align", stand / "A.parquet", "--window", window, "-o", out), out, 1,
            f"window {window} s holds {n} samples", "at least 400 (1 s) are needed to align",
            "2 of the static detector's windows of 200 samples (key 'detector.window_s' 0.5 s "
            "at 400 Hz)")
    ok("align", stand / "A.parquet", "--window", "0:1", "-o", out, "-q")


def test_gyrocompassing_names_the_window_it_needs(tmp_path):
    """The chapter-5 IMU with a gyro 17x noisier (ARW 0.05 °/√h) at 50.45°: SNR grows as
    √T, so a window where Ω cos L is under 10 noise σ of its mean says how long one must
    be (the closed form), and a window that long gyrocompasses."""
    rec = tmp_path / "noisy.parquet"
    ok("simulate", "stand", "-c", REPO / "configs" / "thesis" / "ch5_fixed_base.yaml", "--seed",
       1, "--set", "segments=[{kind: static, duration_s: 40}]", "--set",
       "gyro.noise_density_deg_rth=0.05", "-o", rec, "-q")
    out = tmp_path / "al.yaml"
    ok("align", rec, "--window", "0:4", "-o", out, "-q")
    doc = yaml.safe_load(out.read_text())
    snr = doc["gyrocompass"]["checks"]["snr"]
    assert not snr["ok"] and doc["heading"] == "unknown"
    assert "gyrocompassing needs a window of at least" in doc["heading_reason"]
    # the closed form: σ of the mean east rate = ARW / √T, so T_min = (10 ARW / Ω cos L)²
    arw = np.radians(0.05) / 60.0                                        # rad/√s
    horiz = 7.292115e-5 * np.cos(np.radians(50.45))
    t_min = snr["min_window_s"]
    assert t_min == pytest.approx((10 * arw / horiz) ** 2, rel=0.35)
    ok("align", rec, "--window", f"0:{1.3 * t_min:.3f}", "-o", out, "-q", "--force")
    assert yaml.safe_load(out.read_text())["gyrocompass"]["checks"]["snr"]["ok"]


# -- 8: contradictory heading options ---------------------------------------------------------------

@pytest.mark.parametrize("mode, asks", [("unknown", "leave it unknown"),
                                        ("gyrocompass", "gyrocompass it")])
def test_heading_given_and_asked_otherwise_is_a_usage_error(stand, tmp_path, mode, asks):
    """Before, the given heading silently won over --heading unknown / gyrocompass."""
    out = tmp_path / "al.yaml"
    res = run("align", stand / "A.parquet", "--window", "0:60", "--heading-deg", "30",
              "--heading", mode, "-o", out)
    assert res.exit_code == 2, res.output
    assert (f"Error: --heading-deg 30 gives the heading, --heading {mode} asks to {asks}: "
            "give one of them") in res.output
    assert not out.exists()
    # the same contradiction between a config key and an option
    cfg = tmp_path / "c.yaml"
    cfg.write_text(f"heading: {mode}\n")
    refused(run("align", stand / "A.parquet", "-c", cfg, "--window", "0:60", "--heading-deg",
                "30", "-o", out), out, 1, "key 'given_heading_deg' (or --heading-deg) gives the "
            f"heading, key 'heading' (or --heading) '{mode}' asks to {asks}")


# -- 3 (already handled on main, no test of it before): the accelerometer gives increments
# away at once, |f| at rest = g dt instead of g (and rates read as increments, g / dt)

@pytest.mark.parametrize("accel_unit, values, fits, factor", [
    ("m/s^2", "increments", "m/s", "0.0005"), ("m/s", "rates", "m/s^2", "2000")])
def test_accel_increments_and_rates_mistaken(rec, tmp_path, accel_unit, values, fits, factor):
    dt = 1.0 / 2000
    csv = rec[2000]
    gyro_unit = "rad/s" if values == "rates" else "rad"
    if values == "increments":
        def edit(d):
            for c in COLS[1:]:
                d[c] = d[c] * dt
        csv = spoilt(rec, "inc_a.csv", edit)
    out = tmp_path / "x.parquet"
    line = refused(run("import", csv, "--map", mapping(tmp_path / "m.yaml", gyro_unit=gyro_unit,
                                                       accel_unit=accel_unit), "-o", out),
                   out, 1, f"with accel_unit {accel_unit!r}", f"accel_unit {fits!r} would give",
                   f"(a factor {factor})", "(override: --no-check accel-units)")
    measured = float(line.split("median |f| over all samples (no static hold labelled) is ")[1]
                     .split(" ")[0])
    g = 9.965                     # the simulated session's median |f| (gravity + its errors)
    assert measured == pytest.approx(g * dt if values == "increments" else g / dt, rel=0.01)


def test_sample_rate_off_by_ten_on_a_six_position_session(tmp_path):
    """100 Hz data declared 1 kHz (inside the rate band; no motion recorded, a consumer
    gyro that cannot see the Earth's rate): the holds last 6 s where the schedule holds
    them 60 s."""
    pq, csv = tmp_path / "six.parquet", tmp_path / "six.csv"
    ok("simulate", "calibration", "-c", CAL / "six_position.yaml", "--seed", 2, "--set",
       "sample_rate_hz=100", "-o", pq, "-q")
    ok("export", pq, "--columns", "gyro_x,gyro_y,gyro_z,accel_x,accel_y,accel_z,section",
       "-o", csv, "-q")
    m = tmp_path / "m.yaml"
    m.write_text(yaml.safe_dump({
        "columns": {"gyro": COLS[1:4], "accel": COLS[4:7], "section": "section"},
        "sample_rate_hz": 1000, "gyro_unit": "rad/s", "accel_unit": "m/s^2",
        "schedule": str(CAL / "six_position.yaml")}))
    out = tmp_path / "x.parquet"
    refused(run("import", csv, "--map", m, "-o", out), out, 1,
            "the schedule's sections last 0.1 times their scheduled durations",
            "6000 samples = 6 s at 1000 Hz from the sample_rate_hz", "holds it 60 s",
            "a sample rate of 100 Hz would fit", "(override: --no-check hold-durations)")
