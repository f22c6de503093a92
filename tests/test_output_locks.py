"""Two runs writing one output cannot both succeed: the output's lock refuses the second
while the first writes, a lock left by a killed run is taken over, and without --force the
rename does not clobber an output that appeared meanwhile."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest
from click.testing import CliRunner

from sinscli.cli.main import cli
from sinscli.errors import OutputError
from sinscli.io.atomic import atomic_path, atomic_set
from sinscli.io.temporaries import is_temporary, lock_name

REPO = Path(__file__).resolve().parents[1]
SIM = ["simulate", "motion", "-c", str(REPO / "configs/thesis/fig4.yaml")]


def _dead_pid() -> int:
    p = subprocess.Popen([sys.executable, "-c", "pass"])
    p.wait()
    return p.pid


HOLD = """
import fcntl, os, sys, time
from sinscli.io.temporaries import lock_output
lock = lock_output(__import__("pathlib").Path(sys.argv[1]))
print("held", flush=True)
time.sleep(60)
"""


def test_a_live_lock_refuses_the_second_writer_and_a_killed_ones_is_taken(tmp_path):
    out = tmp_path / "m.parquet"
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    holder = subprocess.Popen([sys.executable, "-c", HOLD, str(out)], env=env,
                              stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout.readline().strip() == "held"
        res = CliRunner().invoke(cli, [*SIM, "-o", str(out)])
        assert res.exit_code == 1, res.output
        assert f"another sinscli run (PID {holder.pid}) is writing it now" in res.output
        assert not out.exists() and lock_name(out).read_text() == str(holder.pid)
    finally:
        holder.kill()
        holder.wait()
    # SIGKILL leaves the file but not the flock: the next writer takes it, then removes it
    res = CliRunner().invoke(cli, [*SIM, "-o", str(out)])
    assert res.exit_code == 0, res.output
    assert sorted(p.name for p in tmp_path.iterdir()) == ["m.parquet"]


def test_own_pid_in_a_left_lock_is_no_obstacle(tmp_path):
    """A container's entry point has the same PID on every start: a lock file naming it,
    left by a killed run, must not refuse the next run."""
    out = tmp_path / "m.parquet"
    lock_name(out).write_text(str(os.getpid()))
    res = CliRunner().invoke(cli, [*SIM, "-o", str(out)])
    assert res.exit_code == 0, res.output
    assert not lock_name(out).exists()


def test_a_lock_left_by_a_killed_run_is_taken_over(tmp_path):
    out = tmp_path / "m.parquet"
    lock_name(out).write_text(str(_dead_pid()))
    res = CliRunner().invoke(cli, [*SIM, "-o", str(out)])
    assert res.exit_code == 0, res.output
    assert out.is_file() and not lock_name(out).exists()
    assert is_temporary(lock_name(out).name)


def test_no_clobber_without_force(tmp_path):
    out = tmp_path / "x.txt"
    with pytest.raises(OutputError, match="written meanwhile by another run"):
        with atomic_path(out) as tmp:
            tmp.write_text("mine")
            out.write_text("theirs")            # another run got there first
    assert out.read_text() == "theirs"
    assert [p.name for p in tmp_path.iterdir()] == ["x.txt"]
    other = tmp_path / "b.txt"
    with pytest.raises(OutputError, match="written meanwhile"):
        with atomic_set() as files:
            files.path(tmp_path / "a.txt").write_text("a")
            files.path(other).write_text("mine")
            other.write_text("theirs too")
    assert other.read_text() == "theirs too" and not (tmp_path / "a.txt").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["b.txt", "x.txt"]
    with atomic_path(out, force=True) as tmp:
        tmp.write_text("forced")
    assert out.read_text() == "forced"


@pytest.mark.slow
def test_two_runs_started_together_one_wins(tmp_path):
    out = tmp_path / "m.parquet"
    cmd = [sys.executable, "-m", "sinscli", *SIM, "--set", "duration=20", "-o", str(out)]
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    procs = [subprocess.Popen(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                              text=True) for _ in range(2)]
    results = [(p.wait(timeout=300), p.stderr.read()) for p in procs]
    codes = sorted(code for code, _ in results)
    assert codes == [0, 1], results
    loser = next(err for code, err in results if code == 1)
    assert any(s in loser for s in ("is writing it now", "output exists",
                                    "written meanwhile")), loser
    assert out.is_file()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["m.parquet"]
