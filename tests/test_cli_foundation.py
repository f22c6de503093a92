"""The command group, help, version and the bad-input paths of the foundation."""

import subprocess
import sys

import numpy as np
import pytest

from sinscli import __version__
from sinscli.cli.main import COMMANDS
from tests.conftest import imu_frame, write_raw_parquet


def test_version(run):
    r = run("--version")
    assert r.exit_code == 0 and __version__ in r.output


@pytest.mark.parametrize("name", ["", *[c for c in COMMANDS]])
def test_every_command_has_help_with_example(run, name):
    r = run(*([name] if name else []), "--help")
    assert r.exit_code == 0, r.output
    assert "Example" in r.output


def test_help_does_not_import_numpy():
    code = ("import sys; from sinscli.cli.main import cli;"
            "import click.testing as t; t.CliRunner().invoke(cli, ['--help']);"
            "print('numpy' in sys.modules, 'pandas' in sys.modules, 'matplotlib' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False False False"


def test_missing_file(run, tmp_path):
    r = run("info", tmp_path / "nope.parquet")
    assert r.exit_code == 1
    assert r.output.strip() == f"Error: {tmp_path / 'nope.parquet'}: no such file"


def test_not_parquet(run, tmp_path):
    p = tmp_path / "junk.parquet"
    p.write_text("this is not parquet")
    r = run("info", p)
    assert r.exit_code == 1 and "not a readable Parquet file" in r.output
    assert "Traceback" not in r.output


def test_parquet_without_sinscli_metadata(run, tmp_path):
    df, _, _ = imu_frame()
    p = tmp_path / "foreign.parquet"
    write_raw_parquet(p, df, None)
    r = run("info", p)
    assert r.exit_code == 1 and "no sinscli metadata" in r.output and "sinscli import" in r.output


def test_wrong_schema(run, tmp_path):
    df, units, meta = imu_frame()
    p = tmp_path / "att.parquet"
    write_raw_parquet(p, df, {**meta, "schema": "attitude"})
    r = run("integrate", p, "-o", tmp_path / "out.parquet")
    assert r.exit_code == 1
    assert f"{p}: schema is 'attitude', expected 'imu'" in r.output
    assert not (tmp_path / "out.parquet").exists()


def test_missing_column(run, tmp_path):
    df, units, meta = imu_frame()
    p = tmp_path / "m.parquet"
    write_raw_parquet(p, df.drop(columns="gyro_y"), meta)
    r = run("info", p)
    assert r.exit_code == 1 and "missing column 'gyro_y'" in r.output


@pytest.mark.parametrize("bad", [np.nan, np.inf])
def test_nan_or_inf(run, tmp_path, bad):
    df, units, meta = imu_frame()
    df.loc[7, "gyro_z"] = bad
    p = tmp_path / "n.parquet"
    write_raw_parquet(p, df, meta)
    r = run("info", p)
    assert r.exit_code == 1
    assert "column 'gyro_z' has 1 NaN or infinite value(s), first at row 7" in r.output


def test_non_increasing_time(run, tmp_path):
    df, units, meta = imu_frame()
    df.loc[10, "t"] = df.loc[9, "t"]
    p = tmp_path / "t.parquet"
    write_raw_parquet(p, df, meta)
    r = run("info", p)
    assert r.exit_code == 1 and "column 't' is not strictly increasing (at row 10)" in r.output


def test_mismatched_units(run, tmp_path):
    df, units, meta = imu_frame()
    meta["units"] = {**units, "gyro_x": "deg"}
    p = tmp_path / "u.parquet"
    write_raw_parquet(p, df, meta)
    r = run("info", p)
    assert r.exit_code == 1 and "column 'gyro_x' has units 'deg'" in r.output
    meta["units"] = {**units, "gyro_x": "rad/s"}
    write_raw_parquet(p, df, meta)
    r = run("info", p)
    assert r.exit_code == 1 and "gyro_kind 'increment' needs 'rad'" in r.output


def test_yaml_unknown_key(run, tmp_path):
    cfg = tmp_path / "c.yaml"
    cfg.write_text("motion:\n  kind: coning\n  amplitud_deg: 3\nduration: 1\n")
    out = tmp_path / "o.parquet"
    r = run("simulate", "motion", "-c", cfg, "-o", out)
    assert r.exit_code == 1 and f"{cfg}: unknown key 'motion.amplitud_deg'" in r.output
    assert not out.exists()


def test_yaml_does_not_parse(run, tmp_path):
    cfg = tmp_path / "c.yaml"
    cfg.write_text("motion: [unclosed\n")
    r = run("simulate", "motion", "-c", cfg, "-o", tmp_path / "o.parquet")
    assert r.exit_code == 1 and "YAML does not parse at line" in r.output


def test_output_exists_without_force(run, tmp_path):
    out = tmp_path / "o.parquet"
    out.write_bytes(b"precious")
    r = run("simulate", "motion", "--set", "duration=0.1", "-o", out)
    assert r.exit_code == 1 and "output exists (use --force to overwrite)" in r.output
    assert out.read_bytes() == b"precious"
    r = run("simulate", "motion", "--set", "duration=0.1", "-o", out, "--force")
    assert r.exit_code == 0 and out.read_bytes() != b"precious"


def test_output_folder_missing(run, tmp_path):
    out = tmp_path / "no" / "such" / "o.parquet"
    r = run("simulate", "motion", "--set", "duration=0.1", "-o", out)
    assert r.exit_code == 1 and "output folder" in r.output and "does not exist" in r.output


def test_usage_error_is_exit_2(run, tmp_path):
    r = run("integrate")
    assert r.exit_code == 2
    r = run("simulate", "motion", "--set", "novalue", "-o", tmp_path / "x.parquet")
    assert r.exit_code == 2 and "--set" in r.output


def test_bad_value_names_key(run, tmp_path):
    r = run("simulate", "motion", "--set", "motion.theta_m_deg=80", "-o", tmp_path / "x.parquet")
    assert r.exit_code == 1 and "key 'motion.theta_m_deg' must be <=" in r.output


def test_no_partial_file_on_failure(tmp_path):
    from sinscli.io import atomic_path

    target = tmp_path / "a.bin"
    with pytest.raises(RuntimeError):
        with atomic_path(target) as tmp:
            tmp.write_bytes(b"half")
            raise RuntimeError("interrupted")
    assert list(tmp_path.iterdir()) == []


def _all_commands():
    from tests.conftest import command_tree

    return command_tree()[1:]                  # the subcommands, not the group itself


@pytest.mark.parametrize("path", [p for p, _ in _all_commands()], ids=" ".join)
def test_help_examples_name_real_commands_and_files(run, path):
    """Every example in every --help names an existing command path and, for configs in
    the repository, an existing file."""
    from pathlib import Path

    r = run(*path, "--help")
    assert r.exit_code == 0 and "Example" in r.output
    commands = {" ".join(p) for p, _ in _all_commands()}
    examples = [line.strip() for line in r.output.splitlines() if line.strip().startswith("sinscli ")]
    assert examples
    for ex in examples:
        words = ex.split()[1:]
        sub = []
        for w in words:
            if w.startswith("-") or "/" in w or "." in w:
                break
            sub.append(w)
        assert " ".join(sub) in commands, ex
        for w in words:
            if w.startswith("configs/"):
                assert Path(w).exists(), ex
