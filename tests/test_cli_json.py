"""`sinscli --json CMD`: one JSON object on stdout at the end (the command, ok, exit
code, outputs, summary lines, error) and nothing else there; `methods`/`info` print their
data as JSON; `-m` completes method names in the shell."""

from __future__ import annotations

import json
from pathlib import Path

from click.shell_completion import ShellComplete
from click.testing import CliRunner

from sinscli.cli.main import cli
from sinscli.integrators.registry import load_methods

C = Path(__file__).resolve().parents[1] / "configs"


def _run(*args):
    return CliRunner().invoke(cli, [str(a) for a in args])


def test_json_report_of_a_run_and_of_a_failure(tmp_path):
    res = _run("--json", "simulate", "motion", "--set", "duration=1", "-o", tmp_path / "m.parquet")
    assert res.exit_code == 0, res.output
    body = json.loads(res.stdout)
    assert body["ok"] and body["exit_code"] == 0 and body["command"] == "simulate motion"
    assert body["elapsed_s"] > 0 and body["peak_memory_mb"] > 10
    assert body["outputs"] == [str(tmp_path / "m.parquet")]
    assert any("m.parquet" in line for line in body["summary"]) and body["error"] is None
    assert res.stderr == ""                      # the summary went into the object
    res = _run("--json", "integrate", tmp_path / "m.parquet", "-m", "nope", "-o",
               tmp_path / "a.parquet")
    assert res.exit_code == 1
    body = json.loads(res.stdout)
    assert not body["ok"] and body["exit_code"] == 1 and "unknown method 'nope'" in body["error"]
    assert not (tmp_path / "a.parquet").exists()
    res = _run("--json", "integrate", tmp_path / "m.parquet", "-o", tmp_path / "a.csv")
    assert res.exit_code == 2 and json.loads(res.stdout)["exit_code"] == 2


def test_json_methods_and_info_print_their_data(tmp_path):
    res = _run("--json", "methods")
    rows = [json.loads(line) for line in res.stdout.splitlines()]
    assert [r["name"] for r in rows] == list(load_methods())
    _run("simulate", "motion", "--set", "duration=1", "-o", tmp_path / "m.parquet")
    info = json.loads(_run("--json", "info", tmp_path / "m.parquet").stdout)
    assert info["schema"] == "imu"


def test_method_completes_in_the_shell():
    comp = ShellComplete(cli, {}, "sinscli", "_SINSCLI_COMPLETE")
    words = [c.value for c in comp.get_completions(["integrate", "x.parquet", "-m"], "SAK")]
    assert "SAKS3h4" in words and all(w.lower().startswith("sak") for w in words)
    words = [c.value for c in comp.get_completions(["sweep-coning", "--method"], "bortz-opt")]
    assert words and all(w.startswith("bortz-opt") for w in words)
    assert set(words) <= set(load_methods())


def test_verbose_says_time_and_memory_on_stderr(tmp_path):
    res = _run("-v", "simulate", "motion", "--set", "duration=1", "-o", tmp_path / "m.parquet")
    assert res.exit_code == 0 and res.stdout == ""
    last = res.stderr.strip().splitlines()[-1]
    assert last.startswith("sinscli simulate motion: ") and "peak memory" in last


def test_json_keeps_stdout_data_clean_and_reports_group_errors(tmp_path):
    import yaml

    res = _run("--json", "import", C / "real/example_ferraris_session.csv", "--guess")
    assert res.exit_code == 0
    assert yaml.safe_load(res.stdout)["columns"]["gyro"] == ["gyr_x", "gyr_y", "gyr_z"]
    assert json.loads(res.stderr.strip().splitlines()[-1])["ok"]
    res = _run("--json", "nosuch")
    assert res.exit_code == 2
    body = json.loads(res.stdout)
    assert not body["ok"] and "No such command 'nosuch'" in body["error"]


def test_open_windows_only_where_they_mean_something(tmp_path):
    _run("simulate", "motion", "--set", "duration=2", "-o", tmp_path / "m.parquet")
    res = _run("align", tmp_path / "m.parquet", "--window", "1:", "-o", tmp_path / "a.yaml")
    assert res.exit_code == 2 and "give the end too" in res.output
    res = _run("integrate", tmp_path / "m.parquet", "--window", "50:", "-o", tmp_path / "x.parquet")
    assert res.exit_code == 1 and "lies outside the record" in res.output
    res = _run("integrate", tmp_path / "m.parquet", "--window", "1:", "-o", tmp_path / "x.parquet")
    assert res.exit_code == 0, res.output
