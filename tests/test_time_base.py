"""The time base of real recordings: the sample interval fitted by least squares, jitter
within the tolerance accepted and reported, gaps refused (naming the first gap's time and
length) or split into segments, rows out of order refused or sorted, the first stamp kept.

Truths: the real Ferraris session is sampled at 102.4 Hz (configs/real/README.md); the
time columns are made here from the sample index with numpy (rounded to milliseconds,
jittered by a seeded 0.1 us noise, shifted to Unix time in ns), so every expected figure
is computed from those numbers, not by the code under test."""

import re
from pathlib import Path

import numpy as np
import pytest
import yaml
from click.testing import CliRunner

from sinscli.calibration.session import import_schedule
from sinscli.cli.main import cli
from sinscli.errors import ArtefactError
from sinscli.io import read_table
from sinscli.recordings import importer
from sinscli.recordings.time_base import fit_time_base


def import_recording(*args, **kwargs):
    """The importer as ``sinscli import`` calls it: with the calibration\'s reader of
    the schedule a mapping names."""
    return importer.import_recording(*args, resolve_schedule=import_schedule, **kwargs)

REPO = Path(__file__).resolve().parents[1]
REAL = REPO / "configs" / "real"
CSV = REAL / "example_ferraris_session.csv"
FS = 102.4
LINES = CSV.read_text().splitlines()
RAW = np.loadtxt(CSV, delimiter=",", skiprows=1)
N = len(RAW)
MS = np.round(np.arange(N) * 1000.0 / FS).astype(np.int64)         # ms-rounded stamps


def run(*args):
    return CliRunner().invoke(cli, [str(a) for a in args], catch_exceptions=False)


def one_line(res) -> str:
    lines = res.output.strip().splitlines()
    assert len(lines) == 1, res.output
    return lines[0]


def timed(tmp_path, stamps, rows=None, name="rec.csv", unit="ms", **mapping) -> tuple:
    """The real CSV (rows ``rows`` of it, default all) with a time column ``t`` holding
    ``stamps`` (one per kept row), and a mapping without sections (rows may be missing)."""
    rows = np.arange(N) if rows is None else np.asarray(rows)
    body = [LINES[0] + ",t"] + [f"{LINES[1 + i]},{s!r}" if not isinstance(s, str)
                                else f"{LINES[1 + i]},{s}" for i, s in zip(rows, stamps)]
    csv = tmp_path / name
    csv.write_text("\n".join(body) + "\n")
    doc = {"columns": {"gyro": ["gyr_x", "gyr_y", "gyr_z"], "accel": ["acc_x", "acc_y", "acc_z"],
                       "time": "t"}, "gyro_unit": "deg/s", "accel_unit": "m/s^2",
           "time_unit": unit, **mapping}
    m = tmp_path / (name + ".yaml")
    m.write_text(yaml.safe_dump(doc))
    return csv, m


# -- the fit --------------------------------------------------------------------------------

def test_ms_rounded_stamps_of_102_4_hz_give_102_4_hz_not_100(tmp_path):
    """Steps of 9 and 10 ms: their median says 100 Hz; the fit says 102.4 Hz."""
    assert np.median(np.diff(MS)) == 10 and set(np.diff(MS)) == {9, 10}
    csv, m = timed(tmp_path, [int(v) for v in MS])
    (one,) = import_recording(csv, m)
    tb = one.meta["time_base"]
    assert tb["median_step_s"] == pytest.approx(0.010)
    assert 1.0 / one.meta["sample_interval_s"] == pytest.approx(FS, rel=1e-7)
    assert tb["sample_interval_s"] == one.meta["sample_interval_s"]
    # the residual is the rounding: 0.5 ms at most (and the fit's own error, < 1 us),
    # rms 1/sqrt(12) ms
    assert tb["residual_max_s"] <= 0.5e-3 + 1e-6
    assert tb["residual_rms_s"] == pytest.approx(1e-3 / np.sqrt(12), rel=0.02)
    assert tb["within_tolerance"] and tb["gaps"] == [] and tb["segments"] == 1
    assert tb["jitter_tolerance"] == 0.25
    assert tb["jitter_tolerance_s"] == pytest.approx(0.25 / FS, rel=1e-6)
    assert one.data["t"].iloc[0] == 0.0 and one.meta["t0_s"] == 0.0
    assert np.array_equal(one.data["t"].to_numpy(), MS / 1e3)          # stamps, not the grid
    assert tb["step_min_s"] == pytest.approx(0.009) and tb["step_max_s"] == pytest.approx(0.010)
    # the CLI says the rate it fitted
    res = run("import", csv, "--map", m, "-o", tmp_path / "o.parquet")
    assert res.exit_code == 0 and f"{N} samples at 102.4 Hz (fitted; median step 10 ms" \
        in res.output, res.output
    back = read_table(tmp_path / "o.parquet").meta
    assert back["time_base"] == tb and back["sample_interval_s"] == tb["sample_interval_s"]


def test_the_fit_is_least_squares_of_time_on_index():
    """Against numpy's polyfit on a segment-free record with an uneven jitter."""
    rng = np.random.default_rng(3)
    k = np.arange(5000)
    t = 0.004 * k + rng.uniform(-4e-4, 4e-4, k.size)
    tb = fit_time_base(t - t[0], 0.25, "t")
    slope, intercept = np.polyfit(k, t - t[0], 1)
    assert tb.h == pytest.approx(slope, rel=1e-12)
    assert tb.intercepts[0] == pytest.approx(intercept, abs=1e-12)
    assert np.allclose(tb.residual, (t - t[0]) - (intercept + slope * k), atol=1e-12)


def test_0_1_us_jitter_accepted_and_reported_on_unix_ns_stamps(tmp_path):
    """Unix time in ns (integers, 1.7e18: beyond float64's integer precision) with 0.1 us
    of jitter: subtracted exactly, t0 kept, the jitter measured."""
    rng = np.random.default_rng(1)
    t0_ns = 1_700_000_000_123_456_789
    offs = np.round(np.arange(N) * 1e9 / FS + rng.normal(0.0, 100.0, N)).astype(np.int64)
    stamps = t0_ns + offs
    csv, m = timed(tmp_path, [int(v) for v in stamps], unit="ns")
    (one,) = import_recording(csv, m)
    tb = one.meta["time_base"]
    assert one.meta["t0_s"] == pytest.approx(stamps[0] / 1e9, abs=1e-6)
    assert one.meta["t0"] == {"column": "t", "value": int(stamps[0]), "unit": "ns"}
    assert np.array_equal(one.data["t"].to_numpy(), (stamps - stamps[0]).astype(float) / 1e9)
    assert 1.0 / tb["sample_interval_s"] == pytest.approx(FS, rel=1e-8)
    assert tb["residual_rms_s"] == pytest.approx(1e-7, rel=0.05)
    assert tb["within_tolerance"] and tb["residual_max_s"] < 1e-6


def test_jitter_beyond_the_tolerance_refused_naming_the_stamp(tmp_path):
    late = MS.copy()
    late[300] += 4                                              # 4 ms = 0.41 intervals
    csv, m = timed(tmp_path, [int(v) for v in late])
    out = tmp_path / "out"
    out.mkdir()
    res = run("import", csv, "--map", m, "-o", out / "o.parquet")
    assert res.exit_code == 1
    line = one_line(res)
    assert "time column 't' (ms) jitters beyond the tolerance: the stamp at line 302 " \
           f"(t = {late[300] / 1000:g} s) is " in line, line
    assert "off the fitted uniform grid, more than 0.25 x the 9.766 ms sample interval = " \
           "2.441 ms (1 stamp(s) beyond it" in line and "time_base.jitter_tolerance" in line
    assert list(out.iterdir()) == []
    # a larger tolerance accepts it, and the metadata says how far off it was
    csv, m = timed(tmp_path, [int(v) for v in late], name="wide.csv",
                   time_base={"jitter_tolerance": 0.45})
    (one,) = import_recording(csv, m)
    tb = one.meta["time_base"]
    assert tb["residual_max_row"] == "line 302"
    assert tb["residual_max_s"] == pytest.approx(late[300] / 1000 - 300 / FS, abs=2e-5)


# -- gaps -----------------------------------------------------------------------------------

KEEP = np.r_[0:5000, 5100:N]             # 100 samples (0.977 s) lost after row 4999


def test_gap_refused_naming_its_time_and_length(tmp_path):
    csv, m = timed(tmp_path, [int(v) for v in MS[KEEP]], rows=KEEP)
    out = tmp_path / "out"
    out.mkdir()
    res = run("import", csv, "--map", m, "-o", out / "o.parquet")
    assert res.exit_code == 1
    length_ms = MS[5100] - MS[4999]
    assert one_line(res).endswith(
        f"rec.csv: 1 gap(s) in time column 't' (ms), the first after line 5001 "
        f"at t = {MS[4999] / 1000:g} s: {length_ms} ms without a sample (about 100 missing at "
        f"102.4 Hz; a gap is a step over 14.65 ms); split the recording into segments with "
        f"--split-gaps (mapping {m} time_base.gaps: split)"), res.output
    assert list(out.iterdir()) == []


def test_gap_split_into_segments_on_request(tmp_path):
    csv, m = timed(tmp_path, [int(v) for v in MS[KEEP]], rows=KEEP)
    out = tmp_path / "out"
    out.mkdir()
    res = run("import", csv, "--map", m, "-o", out / "o.parquet", "--split-gaps")
    assert res.exit_code == 0, res.output
    assert sorted(p.name for p in out.iterdir()) == ["o.seg1.parquet", "o.seg2.parquet"]
    one, two = (read_table(out / f"o.seg{k}.parquet") for k in (1, 2))
    assert len(one.data) == 5000 and len(two.data) == N - 5100
    assert np.array_equal(one.data["t"], MS[:5000] / 1000.0)
    assert np.array_equal(two.data["t"], MS[5100:] / 1000.0)         # one time axis
    assert np.allclose(np.degrees(two.data["gyro_x"]), RAW[5100:, 1], rtol=1e-15)
    for k, t in ((1, one), (2, two)):
        seg, tb = t.meta["segment"], t.meta["time_base"]
        assert seg["index"] == k and seg["count"] == 2
        assert 1.0 / t.meta["sample_interval_s"] == pytest.approx(FS, rel=1e-6)
        assert tb["gaps"] == [] and tb["within_tolerance"] and tb["segments"] == 1
        (gap,) = tb["recording_gaps"]
        assert gap["after_row"] == "line 5001"
        assert gap["t_s"] == MS[4999] / 1000 and gap["length_s"] == pytest.approx(
            (MS[5100] - MS[4999]) / 1000) and gap["missing_samples"] == 100
    assert two.meta["segment"]["first_row"] == "line 5002"
    assert one.meta["t0_s"] == two.meta["t0_s"] == 0.0
    # the fitted grid of segment 2 starts at its first stamp (within the rounding)
    assert two.meta["time_base"]["fit_intercept_s"] == pytest.approx(5100 / FS, abs=6e-4)
    # the mapping key does the same
    csv, m = timed(tmp_path, [int(v) for v in MS[KEEP]], rows=KEEP, name="k.csv",
                   time_base={"gaps": "split"})
    assert [len(t.data) for t in import_recording(csv, m)] == [5000, N - 5100]


def test_split_without_gaps_writes_one_segment(tmp_path):
    csv, m = timed(tmp_path, [int(v) for v in MS])
    res = run("import", csv, "--map", m, "-o", tmp_path / "o.parquet", "--split-gaps", "-q")
    assert res.exit_code == 0 and res.output == ""
    assert not (tmp_path / "o.parquet").exists()
    assert read_table(tmp_path / "o.seg1.parquet").meta["segment"]["count"] == 1


# -- order ----------------------------------------------------------------------------------

def test_rows_out_of_order_refused_or_sorted(tmp_path):
    swapped = np.arange(N)
    swapped[[700, 701]] = [701, 700]
    csv, m = timed(tmp_path, [int(v) for v in MS[swapped]], rows=swapped)
    with pytest.raises(ArtefactError, match=r"rows out of time order: column 't' goes back at "
                       r"line 703 \(6836 after 6846; 1 such step\(s\)\); sort "
                       r"them with sort \(mapping .* sort: true\)"):
        import_recording(csv, m)
    (good,) = import_recording(*timed(tmp_path, [int(v) for v in MS], name="good.csv"))
    res = run("import", csv, "--map", m, "-o", tmp_path / "s.parquet", "--sort")
    assert res.exit_code == 0, res.output
    back = read_table(tmp_path / "s.parquet")
    assert back.data.equals(good.data)                       # the rows of the ordered file
    assert back.meta["time_base"]["order"] == {"sorted": True, "steps_back": 1, "rows_moved": 2}
    csv, m = timed(tmp_path, [int(v) for v in MS[swapped]], rows=swapped, name="k.csv",
                   sort=True)
    assert import_recording(csv, m)[0].data.equals(good.data)


def test_repeated_stamp_refused_even_when_sorting(tmp_path):
    rep = MS.copy()
    rep[51] = rep[50]
    csv, m = timed(tmp_path, [int(v) for v in rep], sort=True)
    with pytest.raises(ArtefactError, match=r"column 't' repeats the stamp 488 at line 52 "
                       r"and line 53 \(1 repeated stamp\(s\)\)"):
        import_recording(csv, m)


def test_rate_given_has_an_exact_time_base():
    (one,) = import_recording(CSV, REAL / "ferraris_mapping.yaml")
    tb = one.meta["time_base"]
    assert tb["method"] == "sample rate given" and tb["residual_max_s"] == 0.0
    assert one.meta["sample_interval_s"] == 1 / FS and one.meta["t0_s"] == 0.0
    assert np.array_equal(one.data["t"], np.arange(N) / FS)


@pytest.mark.parametrize("edit,fragment", [
    (lambda m: m.update(t0_s=float("nan")), "metadata 't0_s' must be a finite number"),
    (lambda m: m["time_base"].update(sample_interval_s=0.01),
     "metadata 'time_base.sample_interval_s' is 0.01 but 'sample_interval_s'"),
    (lambda m: m["time_base"].update(jitter_tolerance_s=-1.0),
     "metadata 'time_base.jitter_tolerance_s' must be a finite number >= 0"),
    (lambda m: m["time_base"].pop("fit_intercept_s"),
     "metadata 'time_base.fit_intercept_s' must be a finite number (got None)"),
    (lambda m: m["time_base"].update(gaps="none"), "metadata 'time_base.gaps' must be a list"),
])
def test_damaged_time_metadata_is_refused_on_reading(tmp_path, edit, fragment):
    import json

    import pyarrow.parquet as pq

    csv, m = timed(tmp_path, [int(v) for v in MS])
    out = tmp_path / "o.parquet"
    assert run("import", csv, "--map", m, "-o", out, "-q").exit_code == 0
    table = pq.read_table(out)
    meta = json.loads(table.schema.metadata[b"sinscli"])
    edit(meta)
    pq.write_table(table.replace_schema_metadata({b"sinscli": json.dumps(meta).encode()}),
                   tmp_path / "bad.parquet")
    with pytest.raises(ArtefactError, match=fragment.replace("(", r"\(").replace(")", r"\)")):
        read_table(tmp_path / "bad.parquet")


def test_segments_of_an_earlier_import_are_replaced_whole(tmp_path):
    """Three segments, then two: with --force the third goes too; without, refused."""
    three = np.r_[0:3000, 3100:6000, 6100:N]
    csv3, m3 = timed(tmp_path, [int(v) for v in MS[three]], rows=three, name="three.csv")
    csv2, m2 = timed(tmp_path, [int(v) for v in MS[KEEP]], rows=KEEP, name="two.csv")
    out = tmp_path / "out"
    out.mkdir()
    assert run("import", csv3, "--map", m3, "-o", out / "o.parquet", "--split-gaps",
               "-q").exit_code == 0
    assert sorted(p.name for p in out.iterdir()) == [f"o.seg{k}.parquet" for k in (1, 2, 3)]
    res = run("import", csv2, "--map", m2, "-o", out / "o.parquet", "--split-gaps")
    assert res.exit_code == 1 and "o.seg1.parquet: output exists" in res.output
    res = run("import", csv2, "--map", m2, "-o", out / "o.parquet", "--split-gaps", "--force",
              "-q")
    assert res.exit_code == 0, res.output
    assert sorted(p.name for p in out.iterdir()) == ["o.seg1.parquet", "o.seg2.parquet"]
    assert len(read_table(out / "o.seg2.parquet").data) == N - 5100


def test_iso_8601_date_times(tmp_path):
    """A logger's wall-clock column: ISO 8601 text, microseconds, a zone; t0 kept as written,
    t0_s in Unix seconds (numpy's datetime64 as the reference)."""
    start = np.datetime64("2021-05-01T12:00:00", "us")
    us = np.round(np.arange(N) * 1e6 / FS).astype(np.int64)
    text = [f"{np.datetime_as_string(start + np.timedelta64(int(v), 'us'))}+00:00" for v in us]
    csv, m = timed(tmp_path, text, unit="datetime")
    (one,) = import_recording(csv, m)
    assert one.meta["t0"] == {"column": "t", "unit": "datetime", "value": text[0]}
    assert one.meta["t0_s"] == start.astype("datetime64[us]").astype(np.int64) / 1e6
    assert np.array_equal(one.data["t"].to_numpy(), us / 1e6)
    assert 1.0 / one.meta["sample_interval_s"] == pytest.approx(FS, rel=1e-9)
    bad = list(text)
    bad[9] = "yesterday"
    with pytest.raises(ArtefactError, match=r"column 't' has 1 value\(s\) that are not ISO "
                       r"8601 date-times \(mapping .* time_unit: datetime\), first at line "
                       r"11 \('yesterday'\)"):
        import_recording(*timed(tmp_path, bad, name="bad.csv", unit="datetime"))
    back = list(text)
    back[20], back[21] = text[21], text[20]
    with pytest.raises(ArtefactError, match=r"goes back at line 23 "
                       + re.escape(f"('{text[20]}' after '{text[21]}'")):
        import_recording(*timed(tmp_path, back, name="back.csv", unit="datetime"))


def test_datetime64_array_of_an_archive(tmp_path):
    n = 500
    t = np.datetime64("2024-01-01T00:00:00.000000000") + \
        (np.arange(n) * 5_000_000).astype("timedelta64[ns]")           # 200 Hz
    np.savez(tmp_path / "a.npz", gyr=np.zeros((n, 3)), t=t)
    (tmp_path / "m.yaml").write_text(yaml.safe_dump({
        "columns": {"gyro": "gyr", "time": "t"}, "gyro_unit": "rad/s", "time_unit": "datetime"}))
    (one,) = import_recording(tmp_path / "a.npz", tmp_path / "m.yaml")
    assert one.meta["sample_interval_s"] == pytest.approx(0.005, rel=1e-12)
    assert one.meta["t0_s"] == 1704067200.0 and one.data["t"].iloc[-1] == pytest.approx(2.495)


def test_coarse_stamps_of_a_fast_sensor_are_jitter_not_gaps(tmp_path):
    """1 ms stamps of 700 Hz: steps of 1 and 2 ms (median 1 ms, so every 2 ms step would
    look like a gap); the stamps sit up to 0.35 intervals off the grid: refused as jitter
    at the default quarter interval, accepted at 0.4."""
    fs, n = 700.0, 3000
    ms = np.round(np.arange(n) * 1000.0 / fs).astype(np.int64)
    assert np.median(np.diff(ms)) == 1
    rows = np.arange(n) % N
    csv, m = timed(tmp_path, [int(v) for v in ms], rows=rows)
    with pytest.raises(ArtefactError, match="jitters beyond the tolerance"):
        import_recording(csv, m)
    csv, m = timed(tmp_path, [int(v) for v in ms], rows=rows, name="wide.csv",
                   time_base={"jitter_tolerance": 0.4})
    (one,) = import_recording(csv, m, no_check=("all",))
    assert 1.0 / one.meta["sample_interval_s"] == pytest.approx(fs, rel=1e-6)
    assert one.meta["time_base"]["gaps"] == []


@pytest.mark.parametrize("seed", range(5))
def test_random_dropouts_are_found_exactly(seed):
    """Blocks of 1 to 50 samples dropped at random from a jittered 1 kHz record: every
    block is one gap, at its place, with its missing count, and h is the clock's."""
    from sinscli.recordings.time_base import gaps

    rng = np.random.default_rng(seed)
    n, h = 20000, 1e-3
    starts = np.sort(rng.choice(np.arange(100, n - 100, 100), 20, replace=False))
    lengths = rng.integers(1, 51, 20)
    keep = np.ones(n, dtype=bool)
    for a, k in zip(starts, lengths):
        keep[a:a + k] = False
    t = (np.arange(n) * h + rng.normal(0, 20e-6, n))[keep]
    tb = fit_time_base(t - t[0], 0.25, "t")
    assert tb.h == pytest.approx(h, rel=1e-6)
    found = gaps(tb, t - t[0], str, 0.0)
    assert [g["missing_samples"] for g in found] == list(lengths)
    kept_index = np.flatnonzero(keep)
    assert [kept_index[int(g["after_row"])] + 1 for g in found] == list(starts)
