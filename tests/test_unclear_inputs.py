"""Nothing passes silently, nothing is refused unclearly: inputs that used to give a wrong
result with exit 0, or an error a user could not act on. Each test reproduces the case as a
new user meets it (through the command line) and checks the exit code and the message."""

from __future__ import annotations

import os
import signal
import subprocess
import sys

from pathlib import Path

import numpy as np
import pytest
import yaml

from sinscli.io import read_yaml_artefact
from sinscli.noise.synth import NoiseModel, record
from tests.test_noise_cli import _imu

REPO = Path(__file__).resolve().parents[1]
FIG4 = REPO / "configs" / "thesis" / "fig4.yaml"


def _one_line(res):
    lines = [ln for ln in res.output.splitlines() if ln.strip()]
    assert "Traceback" not in res.output
    return lines


# ------------------------------------------------------------------ A1 noise: short record
def test_noise_leaves_out_terms_the_record_is_too_short_for(run, tmp_path):
    """A 4 s record: rate ramp / rate random walk would rest on the last octaves only (4
    independent clusters of τ ≈ 0.9 s): they are left out, with the record they need."""
    h = 0.01
    rng = np.random.default_rng(1)
    g = np.stack([record(NoiseModel(white=1e-4, rrw=1e-4), h, 400, rng) for _ in range(3)],
                 axis=1)
    rec = _imu(tmp_path / "short.parquet", g / h, h, "rate")
    out = tmp_path / "n.yaml"
    res = run("noise", rec, "-o", out)
    assert res.exit_code == 0, res.output
    doc = read_yaml_artefact(out, "noise_terms")
    left = [(axis, label, term) for axis, terms in doc["gyro"].items()
            for label, term in terms.items() if isinstance(term, dict) and term.get("left_out")]
    assert left, doc["gyro"]
    from sinscli.noise.analysis import MIN_CLUSTERS

    for axis, label, term in left:
        assert term["resolved"] is False and "value" not in term
        assert term["clusters"] < MIN_CLUSTERS
        assert term["record_needed_s"] == pytest.approx(MIN_CLUSTERS * term["tau_s"], rel=1e-3)
        assert term["record_needed_s"] > doc["window"]["duration_s"]
        assert any(f"gyro_{axis}: " in n and "left out" in n and "record of" in n
                   for n in doc["notes"])
    # every value still claimed rests on τ with enough clusters
    for terms in doc["gyro"].values():
        for label, term in terms.items():
            if isinstance(term, dict) and term.get("resolved"):
                assert 400 * h / term["tau_range_s"][0] >= MIN_CLUSTERS, (label, term)
    assert "left out" in res.output


# ------------------------------------------------------------------ A2 report inputs
@pytest.fixture(scope="module")
def fig4_run(tmp_path_factory):
    """A run folder with a short Fig. 4 record integrated by RK4 (as the Makefile does) and
    by another method."""
    from click.testing import CliRunner

    from sinscli.cli.main import cli

    d = tmp_path_factory.mktemp("fig4run")
    runner = CliRunner()

    def ok(*args):
        res = runner.invoke(cli, [str(a) for a in args], catch_exceptions=False)
        assert res.exit_code == 0, res.output

    ok("simulate", "motion", "-c", FIG4, "--set", "duration=20", "-o", d / "imu.parquet", "-q")
    ok("integrate", d / "imu.parquet", "-m", "poisson-rk4", "--initial", "truth",
       "-o", d / "rk4.parquet", "-q")
    ok("integrate", d / "imu.parquet", "-m", "poisson-rk4-hold", "--initial", "truth",
       "-o", d / "hold.parquet", "-q")
    return d


def _run_dir(tmp_path, fig4_run, attitude="rk4.parquet", sweep: bytes | None = None):
    run_dir = tmp_path / "runs"
    (run_dir / "fig4").mkdir(parents=True)
    (run_dir / "fig4" / "attitude.parquet").write_bytes((fig4_run / attitude).read_bytes())
    if sweep is not None:
        (run_dir / "fig5").mkdir()
        (run_dir / "fig5" / "sweep.parquet").write_bytes(sweep)
    return run_dir


def test_report_builds_fig4_from_its_own_method(run, tmp_path, fig4_run):
    run_dir = _run_dir(tmp_path, fig4_run)
    res = run("report", run_dir, "-o", tmp_path / "rep", "--item", "fig4_yaw_error", "-q")
    assert res.exit_code == 0, res.output


def test_report_refuses_an_artefact_of_another_method(run, tmp_path, fig4_run):
    """fig4/attitude.parquet made by poisson-rk4-hold is not Fig. 4 (RK4, mid-step rate)."""
    run_dir = _run_dir(tmp_path, fig4_run, attitude="hold.parquet")
    res = run("report", run_dir, "-o", tmp_path / "rep", "--item", "fig4_yaw_error", "-q")
    assert res.exit_code == 1, res.output
    text = res.output
    assert "fig4_yaw_error (damaged)" in text
    assert "fig4/attitude.parquet: made by method poisson-rk4-hold" in text
    assert "-m poisson-rk4" in text and "Traceback" not in text


@pytest.mark.parametrize("damage", ["cut", "garbled"])
def test_report_names_a_damaged_optional_input(run, tmp_path, fig4_run, damage):
    """fig5/sweep.parquet is optional for Fig. 4; there but unreadable, it is not skipped."""
    good = (fig4_run / "rk4.parquet").read_bytes()
    bad = good[: len(good) // 2] if damage == "cut" else b"PAR1" + b"\x00garbage" * 50
    run_dir = _run_dir(tmp_path, fig4_run, sweep=bad)
    res = run("report", run_dir, "-o", tmp_path / "rep", "--item", "fig4_yaw_error", "-q")
    assert res.exit_code == 1, res.output
    assert "fig4_yaw_error (damaged)" in res.output
    assert "optional input sweep is damaged" in res.output
    assert "fig5/sweep.parquet" in res.output


def test_report_names_a_damaged_optional_yaml(run, tmp_path):
    """fig5/sweep.fits.yaml is optional for Fig. 5: cut in the middle, it is named."""
    from click.testing import CliRunner

    from sinscli.cli.main import cli

    run_dir = tmp_path / "runs"
    (run_dir / "fig5").mkdir(parents=True)
    res = CliRunner().invoke(cli, ["sweep-coning", "-c", str(REPO / "configs/thesis/fig5.yaml"),
                                   "--method", "SAKS3h4", "--set", "mu.points=3",
                                   "-o", str(run_dir / "fig5" / "sweep.parquet"), "-q"])
    assert res.exit_code == 0, res.output
    fits = run_dir / "fig5" / "sweep.fits.yaml"
    fits.write_text(fits.read_text()[:200] + "\n  - [unclosed\n")
    res = run("report", run_dir, "-o", tmp_path / "rep", "--item", "fig5_delta_vs_mu", "-q")
    assert res.exit_code == 1, res.output
    assert "fig5_delta_vs_mu (damaged)" in res.output and "sweep.fits.yaml" in res.output


# ------------------------------------------------------------------ B3 jitter, not gaps
def _csv(folder: Path, t_ms, extra_mapping=None, name="rec.csv"):
    rows = ["time_ms,gx,gy,gz,ax,ay,az"]
    rows += [f"{v:.3f},0.01,0,0,0,0,1.0" for v in t_ms]
    (folder / name).write_text("\n".join(rows) + "\n")
    mapping = {"columns": {"gyro": ["gx", "gy", "gz"], "accel": ["ax", "ay", "az"],
                           "time": "time_ms"},
               "gyro_unit": "deg/s", "accel_unit": "g", "time_unit": "ms"}
    mapping.update(extra_mapping or {})
    (folder / "map.yaml").write_text(yaml.safe_dump(mapping))
    return folder / name, folder / "map.yaml"


def test_heavy_jitter_is_called_jitter_with_the_tolerance_to_raise(run, tmp_path):
    t = 20.0 * np.arange(400) + np.random.default_rng(0).uniform(-7, 7, 400)   # ±0.35 h
    csv, mp = _csv(tmp_path, t)
    res = run("import", csv, "--map", mp, "-o", tmp_path / "o.parquet")
    assert res.exit_code == 1, res.output
    (line,) = _one_line(res)
    assert "jitters, it does not gap" in line and "gap(s)" not in line
    assert "lose no sample" in line and "x the interval" in line
    assert "time_base.jitter_tolerance: 0.38" in line
    assert not (tmp_path / "o.parquet").exists()
    # the tolerance it names accepts the recording
    _csv(tmp_path, t, {"time_base": {"jitter_tolerance": 0.38}})
    assert run("import", csv, "--map", mp, "-o", tmp_path / "o.parquet", "-q").exit_code == 0


def test_jitter_over_half_an_interval_says_no_tolerance_can_take_it(run, tmp_path):
    t = 20.0 * np.arange(400) + np.random.default_rng(0).uniform(-12, 12, 400)
    t = np.sort(t)
    csv, mp = _csv(tmp_path, t)
    res = run("import", csv, "--map", mp, "-o", tmp_path / "o.parquet")
    assert res.exit_code == 1, res.output
    (line,) = _one_line(res)
    assert "jitters, it does not gap" in line and "more than half an interval" in line
    assert "sample_rate_hz" in line


def test_a_real_gap_with_jitter_is_still_a_gap(run, tmp_path):
    t = 20.0 * np.arange(400) + np.random.default_rng(0).uniform(-3, 3, 400)
    t[200:] += 100.0                                   # 5 samples lost
    csv, mp = _csv(tmp_path, t)
    res = run("import", csv, "--map", mp, "-o", tmp_path / "o.parquet")
    assert res.exit_code == 1 and "1 gap(s)" in res.output and "jitters" not in res.output


# ------------------------------------------------------------------ B4 YAML of the wrong kind
@pytest.fixture(scope="module")
def kinds(tmp_path_factory):
    """A calibration, an alignment and a record to hand to the wrong options."""
    from click.testing import CliRunner

    from sinscli.cli.main import cli

    d = tmp_path_factory.mktemp("kinds")
    runner = CliRunner()

    def ok(*args):
        res = runner.invoke(cli, [str(a) for a in args], catch_exceptions=False)
        assert res.exit_code == 0, res.output

    ok("simulate", "calibration", "-c", REPO / "configs/calibration/six_position.yaml",
       "--set", "sample_rate_hz=5", "--seed", 1, "-o", d / "session.parquet", "-q")
    ok("calibrate", d / "session.parquet", "-o", d / "cal.yaml", "-q")
    ok("simulate", "motion", "--set", "duration=1", "-o", d / "imu.parquet", "-q")
    (d / "al.yaml").write_text(yaml.safe_dump({"kind": "alignment", "version": 1}))
    real = REPO / "configs" / "real"
    mapping = yaml.safe_load((real / "ferraris_mapping.yaml").read_text())
    mapping["schedule"] = str(d / "cal.yaml")                 # a calibration as the schedule
    mapping["sections_json"] = str(real / "example_ferraris_session_list.json")
    (d / "schedule_is_cal.yaml").write_text(yaml.safe_dump(mapping))
    return d


C = "{repo}/configs"
WRONG_KIND = [
    # (argv, what the file is, what was expected)
    (("import", "{d}/imu.parquet", "--map", "{d}/cal.yaml"), "this is a calibration file",
     "expected an import mapping"),
    (("import", "{d}/imu.parquet", "--map", C + "/thesis/fig4.yaml"), "this is a motion config",
     "expected an import mapping"),
    (("integrate", "{d}/imu.parquet", "--alignment", "{d}/cal.yaml"),
     "this is a calibration file", "expected an alignment file"),
    (("integrate", "{d}/imu.parquet", "--alignment", C + "/real/vqf_mapping.yaml"),
     "this is an import mapping", "expected an alignment file"),
    (("integrate", "{d}/imu.parquet", "--calibration", "{d}/al.yaml"),
     "this is an alignment file", "expected a calibration file"),
    (("integrate", "{d}/imu.parquet", "--calibration", C + "/thesis/fig5.yaml"),
     "this is a coning-sweep config", "expected a calibration file"),
    (("simulate", "calibration", "-c", "{d}/cal.yaml"), "this is a calibration file",
     "expected a calibration schedule"),
    (("simulate", "motion", "-c", C + "/real/ferraris_mapping.yaml"),
     "this is an import mapping", "expected a motion config"),
    (("simulate", "stand", "-c", C + "/thesis/fig5.yaml"), "this is a coning-sweep config",
     "expected a stand-session config"),
    (("sweep-coning", "-c", C + "/calibration/six_position.yaml"),
     "this is a calibration schedule", "expected a coning-sweep config"),
    (("noise", "{d}/imu.parquet", "-c", C + "/advise/example.yaml"),
     "this is an advise environment", "expected a noise config"),
    (("align", "{d}/imu.parquet", "-c", C + "/noise/allan.yaml", "--latitude-deg", "50"),
     "this is a noise config", "expected an alignment config"),
    (("align", "--study", "-c", C + "/alignment/mems.yaml"), "this is an alignment config",
     "expected an alignment study config"),
    (("calibrate", "--study", "-c", C + "/thesis/fig4.yaml"), "this is a motion config",
     "expected a calibration study config"),
    (("import", "{repo}/configs/real/example_ferraris_session.csv", "--map",
      "{d}/schedule_is_cal.yaml"), "cal.yaml: this is a calibration file",
     "expected a calibration schedule"),
    (("advise", "-e", "{d}/cal.yaml"), "this is a calibration file",
     "expected an advise environment"),
    (("advise", "-e", C + "/thesis/fig4.yaml"), "this is a motion config",
     "expected an advise environment"),
]


@pytest.mark.parametrize("argv,found,expected", WRONG_KIND,
                         ids=[f"{a[0]}-{i}" for i, (a, _, _) in enumerate(WRONG_KIND)])
def test_a_yaml_of_the_wrong_kind_is_named_as_such(run, kinds, tmp_path, argv, found,
                                                   expected):
    out = tmp_path / ("o.yaml" if argv[0] in ("noise", "align", "advise") else "o.parquet")
    args = [a.format(d=kinds, repo=REPO) for a in argv]
    res = run(*args, "-o", out)
    assert res.exit_code == 1, res.output
    (line,) = _one_line(res)
    assert found in line and expected in line, line
    assert not out.exists()


# ------------------------------------------------------------------ B5 --every past the record
def test_every_past_the_last_update_is_refused_with_the_updates_there_are(run, tmp_path):
    rec = tmp_path / "imu.parquet"
    assert run("simulate", "motion", "--set", "duration=1", "-o", rec, "-q").exit_code == 0
    out = tmp_path / "att.parquet"
    res = run("integrate", rec, "--every", "100000", "-o", out)
    assert res.exit_code == 1, res.output
    (line,) = _one_line(res)
    assert "--every 100000" in line and "33 update(s)" in line and "at most --every 33" in line
    assert not out.exists()
    res = run("integrate", rec, "--every", "33", "-o", out, "-q")       # the last one: fine
    assert res.exit_code == 0, res.output


# ------------------------------------------------------------------ B6 time windows
WINDOW_OPTIONS = [("noise", "{static}", "--window", "-o", "n.yaml"),
                  ("align", "{session}", "--window", "--latitude-deg", "50", "-o", "a.yaml"),
                  ("integrate", "{imu}", "--window", "-o", "i.parquet"),
                  ("integrate", "{imu}", "--bias-window", "--earth-rate", "--latitude-deg",
                   "50", "-o", "i.parquet"),
                  ("integrate", "{imu}", "--estimate-mounting", "-o", "i.parquet")]


@pytest.fixture(scope="module")
def window_inputs(kinds, tmp_path_factory):
    d = tmp_path_factory.mktemp("windows")
    h = 0.01
    rng = np.random.default_rng(2)
    g = np.stack([record(NoiseModel(white=1e-4), h, 2000, rng) for _ in range(3)], axis=1)
    _imu(d / "static.parquet", g / h, h, "rate")
    return {"static": d / "static.parquet", "session": kinds / "session.parquet",
            "imu": kinds / "imu.parquet"}


def _window_argv(spec, inputs, out_dir, window):
    cmd, rec, option, *rest = spec
    argv = [cmd, rec.format(**inputs), option, window]
    for a in rest:
        argv.append(str(out_dir / a) if a.endswith((".yaml", ".parquet")) else a)
    return argv


@pytest.mark.parametrize("spec", WINDOW_OPTIONS, ids=[f"{s[0]}{s[2]}" for s in WINDOW_OPTIONS])
@pytest.mark.parametrize("window,which", [("nan:5", "T0"), ("0:nan", "T1"), ("-inf:1", "T0")])
def test_a_window_that_is_not_a_number_says_so(run, window_inputs, tmp_path, spec, window,
                                               which):
    res = run(*_window_argv(spec, window_inputs, tmp_path, window))
    assert res.exit_code == 2, res.output
    assert f"{spec[2]}': '{window}': {which} is not a finite time" in res.output
    assert "must be after" not in res.output


@pytest.mark.parametrize("spec", WINDOW_OPTIONS[:4], ids=[f"{s[0]}{s[2]}" for s in
                                                          WINDOW_OPTIONS[:4]])
@pytest.mark.parametrize("window", ["-10:0.5", "0.5:5000"])
def test_a_window_partly_outside_the_record_is_refused(run, window_inputs, tmp_path, spec,
                                                       window):
    res = run(*_window_argv(spec, window_inputs, tmp_path, window))
    assert res.exit_code == 1, res.output
    (line,) = _one_line(res)
    assert f"{window} s" in line and "reaches outside the record (time stamps " in line, line
    assert not any(tmp_path.iterdir())


# ------------------------------------------------------------------ B7 a tcp:// that is not Dask
def _server(kind: str):
    """A loopback server that accepts and never answers ("silent") or an HTTP server; its
    port and a stop function."""
    import socket
    import threading

    if kind == "http":
        from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer

        class Quiet(BaseHTTPRequestHandler):
            def log_message(self, *a):
                pass

        class Server(ThreadingHTTPServer):
            def handle_error(self, request, client_address):
                pass                            # the probe hangs up unasked: no traceback

        httpd = Server(("127.0.0.1", 0), Quiet)
        threading.Thread(target=httpd.serve_forever, daemon=True).start()
        return httpd.server_address[1], lambda: (httpd.shutdown(), httpd.server_close())
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    s.listen(8)
    held, stop = [], threading.Event()

    def accept():
        s.settimeout(0.2)
        while not stop.is_set():
            try:
                held.append(s.accept()[0])
            except OSError:
                pass
    threading.Thread(target=accept, daemon=True).start()

    def close():
        stop.set()
        for c in held:
            c.close()
        s.close()
    return s.getsockname()[1], close


@pytest.mark.parametrize("kind,fragment", [
    ("silent", "it accepts connections but sent nothing within 1 s"),
    ("http", "an HTTP server answers there"),
])
def test_a_tcp_scheduler_that_is_not_dask_times_out_clearly(run, tmp_path, monkeypatch, kind,
                                                            fragment):
    import time

    pytest.importorskip("distributed")
    monkeypatch.setenv("SINSCLI_SCHEDULER_TIMEOUT", "1")
    port, stop = _server(kind)
    try:
        start = time.monotonic()
        res = run("sweep-coning", "-c", REPO / "configs/thesis/fig5.yaml", "--method",
                  "SAKS3h4", "--set", "mu.points=3", "--scheduler", f"tcp://127.0.0.1:{port}",
                  "-o", tmp_path / "s.parquet")
        took = time.monotonic() - start
    finally:
        stop()
    assert res.exit_code == 1, res.output
    (line,) = _one_line(res)
    assert line.startswith(f"Error: --scheduler tcp://127.0.0.1:{port}: ") and fragment in line
    assert "not a Dask scheduler" in line
    assert took < 15, took                  # 1 s to connect + 1 s to greet + 1 s to ask
    assert not any(tmp_path.iterdir())


# ------------------------------------------------------------------ B8 Ctrl-C while parsing a CSV
def _reading(pid: int, path: Path) -> bool:
    """Whether process ``pid`` holds ``path`` open past its first 4 MiB (parsing it)."""
    fd_dir = Path(f"/proc/{pid}/fd")
    try:
        for fd in fd_dir.iterdir():
            try:
                if Path(os.readlink(fd)) == path:
                    pos = int((Path(f"/proc/{pid}/fdinfo") / fd.name).read_text()
                              .split()[1])
                    if pos > 4 << 20:          # past the sniffed head: parsing
                        return True
            except OSError:
                continue
    except OSError:
        pass
    return False


@pytest.mark.slow
def test_ctrl_c_while_parsing_a_csv_exits_130_leaving_nothing(tmp_path):
    """A child started with SIGINT's default action restored (so that the test holds under
    nohup, which makes the parent ignore it) is sent SIGINT while pandas parses the CSV."""
    import time

    csv = tmp_path / "big.csv"
    n = 2_000_000
    csv.write_text("time_ms,gx,gy,gz,ax,ay,az\n"
                   + "".join(f"{10 * i},0.01,0,0,0,0,1\n" for i in range(n)))
    (tmp_path / "map.yaml").write_text(yaml.safe_dump(
        {"columns": {"gyro": ["gx", "gy", "gz"], "accel": ["ax", "ay", "az"],
                     "time": "time_ms"},
         "gyro_unit": "deg/s", "accel_unit": "g", "time_unit": "ms"}))
    out = tmp_path / "out" / "rec.parquet"
    out.parent.mkdir()
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    child = subprocess.Popen(
        [sys.executable, "-m", "sinscli", "import", str(csv), "--map",
         str(tmp_path / "map.yaml"), "-o", str(out), "--no-check", "all"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env, cwd=tmp_path,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    try:
        deadline = time.monotonic() + 120
        while not _reading(child.pid, csv) and child.poll() is None:
            assert time.monotonic() < deadline, "the child never started reading the CSV"
            time.sleep(0.01)
        assert child.poll() is None, child.communicate()
        child.send_signal(signal.SIGINT)
        _, err = child.communicate(timeout=120)
    finally:
        if child.poll() is None:
            child.kill()
    assert child.returncode == 130, err
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert lines == ["Error: interrupted (Ctrl-C); no output was left half-written"], err
    assert list(out.parent.iterdir()) == []


# ------------------------------------------------------------------ B9 no library text leaks
LEAKS = ("np.float64(", "np.int64(", "np.str_(", "Error tokenizing data", "C error",
         "array must not contain infs or NaNs", "RuntimeWarning")

_ROWS = ["0,1,0,0,0,0,1", "10,1,0,0,0,0,1", "20,1,0,0,0,0,1", "30,1,0,0,0,0,1"]


def _import_case(folder: Path, rows, time_unit="ms"):
    (folder / "rec.csv").write_text("time_ms,gx,gy,gz,ax,ay,az\n" + "\n".join(rows) + "\n")
    (folder / "map.yaml").write_text(yaml.safe_dump(
        {"columns": {"gyro": ["gx", "gy", "gz"], "accel": ["ax", "ay", "az"],
                     "time": "time_ms"},
         "gyro_unit": "deg/s", "accel_unit": "g", "time_unit": time_unit}))
    return ("import", folder / "rec.csv", "--map", folder / "map.yaml", "--no-check", "all",
            "-o", folder / "o.parquet")


LEAK_CASES = {
    "extra-fields": (lambda d: _import_case(d, [*_ROWS[:2], "20,1,0,0,0,0,1,5,6", _ROWS[3]]),
                     "line 4 has 9 fields, the rows before it 7"),
    "numbers-as-datetimes": (lambda d: _import_case(d, _ROWS, "datetime"),
                             "first at line 2 ('0')"),
    "non-numeric": (lambda d: _import_case(d, [_ROWS[0], "10,x,0,0,0,0,1", *_ROWS[2:]]),
                    "column 'gx' has 1 missing or non-numeric value(s)"),
    "repeated-stamp": (lambda d: _import_case(d, [_ROWS[0], _ROWS[1], "10,1,0,0,0,0,1"]),
                       "repeats the stamp 10"),
}


@pytest.mark.parametrize("name", list(LEAK_CASES))
def test_messages_show_no_numpy_pandas_or_scipy_text(run, tmp_path, name):
    make, fragment = LEAK_CASES[name]
    res = run(*make(tmp_path))
    assert res.exit_code == 1, res.output
    (line,) = _one_line(res)
    assert fragment in line, line
    assert not any(t in res.output for t in LEAKS), line


def test_noise_on_a_record_without_noise_says_so_not_scipy(run, kinds, tmp_path):
    """A smooth simulated motion has no noise terms: the fit's failure is ours to explain."""
    res = run("noise", kinds / "imu.parquet", "-o", tmp_path / "n.yaml")
    assert res.exit_code == 1, res.output
    (line,) = _one_line(res)
    assert "no noise model fits its curve" in line and "is the stretch static" in line
    assert not any(t in res.output for t in LEAKS), res.output


# ------------------------------------------------------------------ B10 one row convention
def _lines_case(folder: Path, edit):
    """A CSV with two comment lines and a blank line before the data, so that a data row's
    index, its count from 1 and its line in the file all differ; ``edit(rows)`` breaks one
    row and returns the 1-based file line the message must name."""
    rows = [f"{20 * k},0.01,0,0,0,0,1.0" for k in range(60)]
    bad_row = edit(rows)
    head = ["# logger v1", "# 50 Hz", "time_ms,gx,gy,gz,ax,ay,az", ""]
    (folder / "rec.csv").write_text("\n".join(head + rows) + "\n")
    (folder / "map.yaml").write_text(yaml.safe_dump(
        {"columns": {"gyro": ["gx", "gy", "gz"], "accel": ["ax", "ay", "az"],
                     "time": "time_ms"}, "csv": {"comment": "#"},
         "gyro_unit": "deg/s", "accel_unit": "g", "time_unit": "ms"}))
    return len(head) + bad_row + 1          # the file's line of data row ``bad_row``


def _non_numeric(rows):
    rows[30] = rows[30].replace("0.01", "0.0x1")
    return 30


def _gap(rows):
    del rows[41:46]
    return 40


def _late(rows):
    rows[25] = rows[25].replace(rows[25].split(",")[0], str(20 * 25 + 7), 1)
    return 25


def _back(rows):
    rows[10], rows[11] = rows[11], rows[10]
    return 11


def _repeat(rows):
    rows[12] = rows[11]
    return 11


LINE_CASES = {"non-numeric": (_non_numeric, "first at line {n} ("),
              "gap": (_gap, "the first after line {n} at t"),
              "jitter": (_late, "the stamp at line {n} (t ="),
              "out-of-order": (_back, "goes back at line {n} ("),
              "repeated": (_repeat, "at line {n} and line {m} (")}


@pytest.mark.parametrize("name", list(LINE_CASES))
def test_import_messages_name_the_files_1_based_line(run, tmp_path, name):
    edit, fragment = LINE_CASES[name]
    n = _lines_case(tmp_path, edit)
    assert (tmp_path / "rec.csv").read_text().splitlines()[n - 1].strip()     # a data line
    res = run("import", tmp_path / "rec.csv", "--map", tmp_path / "map.yaml", "--no-check",
              "all", "-o", tmp_path / "o.parquet")
    assert res.exit_code == 1, res.output
    (line,) = _one_line(res)
    assert fragment.format(n=n, m=n + 1) in line, line
    assert "data row" not in line and "row " not in line.replace("header row", ""), line


def test_jitter_is_not_split_into_segments_either(run, tmp_path):
    t = 20.0 * np.arange(400) + np.random.default_rng(0).uniform(-7, 7, 400)
    csv, mp = _csv(tmp_path, t)
    res = run("import", csv, "--map", mp, "--split-gaps", "-o", tmp_path / "o.parquet")
    assert res.exit_code == 1 and "jitters, it does not gap" in res.output, res.output
    assert sorted(p.name for p in tmp_path.iterdir()) == ["map.yaml", "rec.csv"]
