"""One meaning per option, everywhere: -q silences progress and summaries on every command
that writes; the long commands show a progress bar on stderr when it is a terminal;
integrate says and records its initial attitude; info shows floats in full and the whole
resolved config."""

from __future__ import annotations

from pathlib import Path

import pytest
from click.testing import CliRunner

from sinscli.cli.main import cli
from sinscli.io import read_table

REPO = Path(__file__).resolve().parents[1]
C = REPO / "configs"


@pytest.fixture(scope="module")
def made(tmp_path_factory):
    d = tmp_path_factory.mktemp("made")
    for argv in (["simulate", "motion", "--set", "duration=1", "-o", d / "imu.parquet"],
                 ["simulate", "calibration", "-c", C / "calibration/six_position.yaml", "--set",
                  "sample_rate_hz=5", "--seed", 1, "-o", d / "session.parquet"],
                 ["sweep-coning", "-c", C / "thesis/fig5.yaml", "--method", "SAKS3h4", "--set",
                  "mu.points=3", "-o", d / "run" / "fig5" / "sweep.parquet"],
                 ["simulate", "calibration", "-c", C / "noise/static_mems.yaml", "--set",
                  "positions=[{name: hold, up: '+z', north: '+y', duration_s: 60}]", "--seed", 1,
                  "-o", d / "static.parquet"]):
        Path(argv[-1]).parent.mkdir(parents=True, exist_ok=True)
        res = CliRunner().invoke(cli, [str(a) for a in argv] + ["-q"], catch_exceptions=False)
        assert res.exit_code == 0, res.output
    return d


#: command -> (argv writing into {out}, label of its progress bar or None)
COMMANDS = {
    "simulate motion": (["simulate", "motion", "--set", "duration=1", "-o", "{out}/m.parquet"],
                        "simulate motion"),
    "simulate calibration": (["simulate", "calibration", "-c", C / "calibration/spatial.yaml",
                              "--set", "sample_rate_hz=5", "-o", "{out}/s.parquet"],
                             "simulate calibration"),
    "simulate stand": (["simulate", "stand", "-c", C / "thesis/ch5_fixed_base.yaml", "--set",
                        "sample_rate_hz=20", "-o", "{out}/st.parquet"], "simulate stand"),
    "integrate": (["integrate", "{made}/imu.parquet", "-o", "{out}/a.parquet"], "integrate"),
    "sweep-coning": (["sweep-coning", "-c", C / "thesis/fig5.yaml", "--method", "SAKS3h4",
                      "--set", "mu.points=3", "-o", "{out}/sw.parquet"], "sweep"),
    "calibrate --study": (["calibrate", "--study", "-c", C / "thesis/calibration_accel_aks05.yaml",
                           "--set", "runs=2", "--set", "factors=[noise]", "-o",
                           "{out}/r.parquet"], "study"),
    "report": (["report", "{made}/run", "-o", "{out}/report", "--item", "fig5_delta_vs_mu"],
               "report"),
    "calibrate": (["calibrate", "{made}/session.parquet", "-o", "{out}/c.yaml"], None),
    "import": (["import", C / "real/example_ferraris_session.csv", "--map",
                C / "real/ferraris_mapping.yaml", "-o", "{out}/f.parquet"], None),
    "align": (["align", "{made}/session.parquet", "-o", "{out}/al.yaml"], "align"),
    "noise": (["noise", "{made}/static.parquet", "-o", "{out}/n.yaml"], "noise"),
    "align --study": (["align", "--study", "-c", C / "alignment/study.yaml", "--set", "runs=2",
                       "--set", "windows_s=[5]", "-o", "{out}/as.yaml"], "align --study"),
    "export": (["export", "{made}/imu.parquet", "-o", "{out}/imu.csv"], None),
    "plot": (["plot", "{made}/imu.parquet", "-o", "{out}/imu.png"], None),
    "advise": (["advise", "-e", C / "advise/example.yaml", "--rates-hz", "1000,2000", "-o",
                "{out}/ad.yaml"], None),
}


def _argv(name, made, out):
    return [str(a).format(made=made, out=out) for a in COMMANDS[name][0]]


def test_every_command_that_writes_is_listed():
    from tests.test_help_examples import LEAVES

    writes = {n for n, c in LEAVES.items() if any("-o" in p.opts for p in c.params)}
    missing = writes - {n.split(" --")[0] for n in COMMANDS}
    assert not missing, f"commands that write but are not in COMMANDS here: {sorted(missing)}"


@pytest.mark.parametrize("name", sorted(COMMANDS))
def test_quiet_means_silent(name, made, tmp_path):
    res = CliRunner().invoke(cli, _argv(name, made, tmp_path) + ["-q"], catch_exceptions=False)
    assert res.exit_code == 0, res.output
    assert res.stdout == "" and res.stderr == "", res.output


@pytest.mark.parametrize("name", sorted(n for n, (_, label) in COMMANDS.items() if label))
def test_progress_bar_on_a_terminal_only_without_q(name, made, tmp_path, monkeypatch):
    monkeypatch.setattr("sinscli.cli.options.show_progress", lambda quiet: not quiet)
    label = COMMANDS[name][1]
    (tmp_path / "a").mkdir()
    res = CliRunner().invoke(cli, _argv(name, made, tmp_path / "a"), catch_exceptions=False)
    assert res.exit_code == 0, res.output
    assert label in res.stderr.splitlines()[0]
    (tmp_path / "b").mkdir()
    res = CliRunner().invoke(cli, _argv(name, made, tmp_path / "b") + ["-q"],
                             catch_exceptions=False)
    assert res.exit_code == 0 and res.stderr == ""


def test_no_progress_bar_without_a_terminal(made, tmp_path):
    res = CliRunner().invoke(cli, _argv("sweep-coning", made, tmp_path), catch_exceptions=False)
    assert res.exit_code == 0
    assert res.stderr.strip() == f"wrote {tmp_path}/sw.parquet (3 rows) and {tmp_path}/sw.fits.yaml"


@pytest.mark.parametrize("args,source,euler", [
    ([], "level, zero yaw (the default", [0.0, 0.0, 0.0]),
    (["--initial", "level"], "level, zero yaw (--initial level)", [0.0, 0.0, 0.0]),
    (["--initial", "truth"], "truth (metadata 'truth_initial_q' of the record)",
     [0.0, 5.729577951308233, 0.0]),
    (["--initial-euler-deg", "10", "2", "-3"], "--initial-euler-deg", [10.0, 2.0, -3.0]),
])
def test_integrate_says_and_records_its_initial_attitude(args, source, euler, made, tmp_path):
    out = tmp_path / "a.parquet"
    res = CliRunner().invoke(cli, ["integrate", str(made / "imu.parquet"), "-o", str(out),
                                   *args], catch_exceptions=False)
    assert res.exit_code == 0, res.output
    line = res.stderr.splitlines()[0]
    assert line.startswith(f"initial attitude: {source}") and "deg (enu-rfu)" in line
    init = read_table(out).meta["initial_attitude"]
    assert init["source"].startswith(source) and init["frame"] == "enu-rfu"
    assert init["euler_deg"] == pytest.approx(euler, abs=1e-9)
    assert len(init["q"]) == 4


def test_info_shows_floats_in_full_and_the_resolved_config(tmp_path):
    out = tmp_path / "m.parquet"
    res = CliRunner().invoke(cli, ["simulate", "motion", "--set", "duration=0.1", "--set",
                                   "motion.omega=0.30000000000000004", "-o", str(out), "-q"])
    assert res.exit_code == 0, res.output
    res = CliRunner().invoke(cli, ["info", str(out)])
    assert "sample_interval_s: 0.01\n" in res.stdout
    assert "config: {4 keys: motion, sample_interval, duration, gyro_kind} (sinscli info " \
        "--show-config shows it)" in res.stdout          # summarised, never cut mid-number
    res = CliRunner().invoke(cli, ["info", "--show-config", str(out)])
    lines = res.stdout.splitlines()
    assert "config.motion.omega: 0.30000000000000004" in lines
    assert "config.duration: 0.1" in lines and "config.gyro_kind: increment" in lines


def test_methods_json_is_the_registry_one_object_per_line():
    import json

    from sinscli.integrators import REGISTRY

    res = CliRunner().invoke(cli, ["methods", "--json"])
    assert res.exit_code == 0, res.output
    rows = [json.loads(line) for line in res.stdout.splitlines()]
    assert [r["name"] for r in rows] == list(REGISTRY)
    saks = next(r for r in rows if r["name"] == "poisson-picard-s3n4")
    assert saks["aliases"] == ["SAKS3h4"] and saks["samples"] == 3 and saks["order"] == 4
    res = CliRunner().invoke(cli, ["methods", "--json", "--equation", "bortz"])
    assert {json.loads(line)["equation"] for line in res.stdout.splitlines()} == {"bortz"}


def test_info_json_holds_what_the_text_says(made):
    import json

    res = CliRunner().invoke(cli, ["info", "--json", str(made / "imu.parquet")])
    assert res.exit_code == 0, res.output
    doc = json.loads(res.stdout)
    table = read_table(made / "imu.parquet")
    assert doc["schema"] == "imu" and doc["rows"] == len(table.data)
    assert doc["columns"] == {c: table.units[c] for c in table.data.columns}
    assert doc["metadata"]["sample_interval_s"] == table.meta["sample_interval_s"]


@pytest.mark.parametrize("name", sorted(n for n in COMMANDS if n != "report"))
def test_an_output_named_with_another_extension_is_refused(name, made, tmp_path):
    """`-o att.csv` from a command that writes Parquet (or YAML, PNG...) is refused, the
    right extension named, nothing written; `-o -` likewise, except where it streams."""
    argv = _argv(name, made, tmp_path)
    i = argv.index("-o") + 1
    right = Path(argv[i]).suffix
    wrong = ".txt" if right != ".txt" else ".csv"
    argv[i] = str(Path(argv[i]).with_suffix(wrong))
    res = CliRunner().invoke(cli, argv)
    assert res.exit_code == 2, res.output
    assert right in res.output and (f"not {wrong}" in res.output or name == "export"), \
        res.output
    assert list(tmp_path.iterdir()) == []
    if name != "export":
        argv[i] = "-"
        res = CliRunner().invoke(cli, argv)
        assert res.exit_code == 2 and "standard output" in res.output, res.output


@pytest.mark.parametrize("name", sorted(COMMANDS))
def test_summaries_on_stderr_data_on_stdout(name, made, tmp_path):
    """What a command says it did goes to stderr, so that stdout carries data only (a
    pipeline reading `sinscli export -o -` or `sinscli methods` is never polluted)."""
    res = CliRunner().invoke(cli, _argv(name, made, tmp_path), catch_exceptions=False)
    assert res.exit_code == 0, res.output
    assert res.stdout == "", res.stdout
    assert res.stderr.strip(), "a command without -q says what it wrote"
