"""Whole outputs: a command that writes several files writes all of them or none.

A failure between its writes (injected: the second file's write fails as on a full disk;
or the process is killed with SIGKILL / SIGTERM right after its first write) leaves neither
the new set nor half of it, the previous outputs intact, and the next run succeeds (and
removes what a killed run left behind). Also the atomic set itself: renames, rollback,
deferred removals, and the cleaning of stale temporary files.
"""

from __future__ import annotations

import contextlib
import errno
import hashlib
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from click.testing import CliRunner

from children import default_sigint
from sinscli.cli.main import cli
from sinscli.errors import OutputError
from sinscli.io import atomic
from sinscli.io.atomic import AtomicSet, atomic_path, atomic_set, clean_stale_temporaries

REPO = Path(__file__).resolve().parents[1]
FIG5 = REPO / "configs" / "thesis" / "fig5.yaml"
SIX = REPO / "configs" / "calibration" / "six_position.yaml"
AKS = REPO / "configs" / "thesis" / "calibration_accel_aks05.yaml"


def _cmd(out: Path) -> dict[str, tuple[list, list[Path]]]:
    """name -> (argv without --force, the files of its set)."""
    return {
        "sweep-coning": (["sweep-coning", "-c", FIG5, "--method", "SAKS3h4", "--set",
                          "mu.points=3", "-o", out / "sw.parquet"],
                         [out / "sw.parquet", out / "sw.fits.yaml"]),
        "calibrate --study": (["calibrate", "--study", "-c", AKS, "--set", "runs=2", "--set",
                               "factors=[noise]", "-o", out / "runs.parquet"],
                              [out / "runs.parquet", out / "runs.summary.yaml"]),
        "simulate calibration": (["simulate", "calibration", "-c", SIX, "--set",
                                  "sample_rate_hz=5", "-o", out / "s.parquet"],
                                 [out / "s.parquet", out / "s.stand.parquet"]),
    }


def _invoke(argv):
    return CliRunner().invoke(cli, [str(a) for a in argv], catch_exceptions=False)


def _digest(paths):
    return {p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in paths}


def _listing(folder: Path):
    return sorted(p.name for p in folder.iterdir())


@contextlib.contextmanager
def _failing_write(number: int, exc: BaseException):
    """The ``number``-th member written into an atomic set fails after its data are in
    its temporary file (as a full disk shows at close)."""
    orig = AtomicSet.member
    count = [0]

    @contextlib.contextmanager
    def member(self, path, force=None):
        with orig(self, path, force) as tmp:
            yield tmp
            count[0] += 1
            if count[0] == number:
                assert tmp.exists() and tmp.stat().st_size > 0
                raise exc

    AtomicSet.member = member
    try:
        yield count
    finally:
        AtomicSet.member = orig


def _seed(name: str, seed: int) -> list:
    return [] if name == "sweep-coning" else ["--seed", seed]      # the sweep draws nothing


@pytest.mark.parametrize("name", ["sweep-coning", "calibrate --study", "simulate calibration"])
@pytest.mark.parametrize("fault", ["disk-full", "ctrl-c"])
def test_second_write_fails_leaves_previous_outputs(name, fault, tmp_path):
    argv, files = _cmd(tmp_path)[name]
    assert _invoke(argv + _seed(name, 1) + ["-q"]).exit_code == 0
    before, names = _digest(files), _listing(tmp_path)
    rerun = argv + _seed(name, 2) + ["-q", "--force"]
    exc = OSError(errno.ENOSPC, "No space left on device") if fault == "disk-full" \
        else KeyboardInterrupt()
    with _failing_write(2, exc) as count:
        res = _invoke(rerun)
    assert count[0] == 2
    if fault == "disk-full":
        assert res.exit_code == 1
        assert "cannot write: No space left on device" in res.stderr
    else:
        assert res.exit_code == 130 and "interrupted (Ctrl-C)" in res.stderr
    assert "Traceback" not in res.output
    assert _listing(tmp_path) == names                  # no new file, no temporary file
    assert _digest(files) == before                     # the previous set, whole
    res = _invoke(rerun)
    assert res.exit_code == 0, res.output
    assert _listing(tmp_path) == names
    if name != "sweep-coning":                          # another seed: a new set, whole
        assert all(_digest(files)[p.name] != before[p.name] for p in files)


def test_first_run_that_fails_leaves_nothing(tmp_path):
    argv, files = _cmd(tmp_path)["sweep-coning"]
    with _failing_write(2, OSError(errno.EIO, "Input/output error")):
        res = _invoke(argv)
    assert res.exit_code == 1 and "cannot write: Input/output error" in res.stderr
    assert list(tmp_path.iterdir()) == []


# ------------------------------------------------------------------ killed processes
KILLER = """
import contextlib, os, signal, sys
from sinscli.io import atomic
orig = atomic.AtomicSet.member
count = [0]
sig = getattr(signal, sys.argv[1])

@contextlib.contextmanager
def member(self, path, force=None):
    with orig(self, path, force) as tmp:
        yield tmp
    count[0] += 1
    if count[0] == 1:
        os.kill(os.getpid(), sig)
        import time
        time.sleep(5)

atomic.AtomicSet.member = member
from sinscli.cli.main import main
sys.argv = ["sinscli", *sys.argv[2:]]
main()
"""


def _run_killed(sig: str, argv) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", KILLER, sig, *map(str, argv)],
                          capture_output=True, text=True, timeout=300, cwd=REPO,
                          preexec_fn=default_sigint)


@pytest.mark.parametrize("name", ["sweep-coning", "simulate calibration"])
def test_killed_between_writes(name, tmp_path):
    argv, files = _cmd(tmp_path)[name]
    assert _invoke(argv + _seed(name, 1) + ["-q"]).exit_code == 0
    before, names = _digest(files), _listing(tmp_path)
    seed2 = _seed(name, 2)
    res = _run_killed("SIGKILL", argv + seed2 + ["-q", "--force"])
    assert res.returncode == -signal.SIGKILL
    assert _digest(files) == before                     # the previous set, whole
    left = sorted(set(_listing(tmp_path)) - set(names))
    assert left and all(atomic.is_temporary(n) for n in left)   # only recognisable temporaries
    res = _invoke(argv + seed2 + ["-q", "--force"])     # the next run cleans them up
    assert res.exit_code == 0, res.output
    assert _listing(tmp_path) == names


@pytest.mark.parametrize("sig,code,said", [("SIGTERM", 143, "SIGTERM"), ("SIGINT", 130, "Ctrl-C")])
def test_sigterm_or_ctrl_c_between_writes_cleans_up(sig, code, said, tmp_path):
    argv, files = _cmd(tmp_path)["sweep-coning"]
    assert _invoke(argv + ["-q"]).exit_code == 0
    before, names = _digest(files), _listing(tmp_path)
    res = _run_killed(sig, argv + ["-q", "--force"])
    assert res.returncode == code, res.stderr
    assert res.stderr.strip() == f"Error: interrupted ({said}); no output was left half-written"
    assert _listing(tmp_path) == names and _digest(files) == before


# ------------------------------------------------------------------ the report
@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    run = tmp_path_factory.mktemp("run")
    (run / "fig5").mkdir()
    res = _invoke(["sweep-coning", "-c", FIG5, "--method", "SAKS3h4", "--set", "mu.points=5",
                   "-o", run / "fig5" / "sweep.parquet", "-q"])
    assert res.exit_code == 0, res.output
    return run


def test_report_is_written_whole_or_not_at_all(run_dir, tmp_path):
    out = tmp_path / "report"
    argv = ["report", run_dir, "-o", out, "--item", "fig5_delta_vs_mu", "-q"]
    res = _invoke(argv)
    assert res.exit_code == 0, res.output
    files = sorted(out.iterdir())
    assert len(files) >= 3                               # PNG, SVG, index.html
    before = _digest(files)
    with _failing_write(2, OSError(errno.ENOSPC, "No space left on device")):
        res = _invoke(argv + ["--force"])
    assert res.exit_code == 1, res.output
    assert "cannot write: No space left on device" in res.stderr
    assert sorted(out.iterdir()) == files and _digest(files) == before
    assert _invoke(argv + ["--force"]).exit_code == 0
    assert sorted(out.iterdir()) == files


def test_report_first_run_failing_leaves_no_folder(run_dir, tmp_path):
    out = tmp_path / "report"
    with _failing_write(1, OSError(errno.ENOSPC, "No space left on device")):
        res = _invoke(["report", run_dir, "-o", out, "--item", "fig5_delta_vs_mu", "-q"])
    assert res.exit_code == 1
    assert not out.exists()


def test_report_rerun_after_a_kill_is_not_refused_for_its_temporaries(run_dir, tmp_path):
    out = tmp_path / "report"
    res = _run_killed("SIGKILL", ["report", run_dir, "-o", out, "--item", "fig5_delta_vs_mu",
                                  "-q"])
    assert res.returncode == -signal.SIGKILL
    assert out.is_dir() and all(atomic.is_temporary(p.name) for p in out.iterdir())
    res = _invoke(["report", run_dir, "-o", out, "--item", "fig5_delta_vs_mu", "-q"])
    assert res.exit_code == 0, res.output                 # not "folder is not empty"
    assert not any(atomic.is_temporary(p.name) for p in out.iterdir())


# ------------------------------------------------------------------ the atomic set itself
def test_set_renames_all_at_the_end_in_order(tmp_path):
    a, b = tmp_path / "a.txt", tmp_path / "b.txt"
    with atomic_set() as files:
        with atomic_path(a) as tmp:
            tmp.write_text("A")
        assert not a.exists()                            # waits for the end of the set
        b_tmp = files.path(b)
        b_tmp.write_text("B")
        assert files.members == [a, b]
    assert a.read_text() == "A" and b.read_text() == "B"
    assert files.committed == [a, b]
    assert _listing(tmp_path) == ["a.txt", "b.txt"]


def test_set_inside_a_set_joins_it(tmp_path):
    with atomic_set() as outer:
        with atomic_set() as inner:
            with atomic_path(tmp_path / "x") as tmp:
                tmp.write_text("x")
        assert inner is outer and not (tmp_path / "x").exists()
    assert (tmp_path / "x").read_text() == "x"


def test_set_failure_caught_by_the_caller_still_aborts(tmp_path):
    """A member whose write failed aborts the set even if the caller went on (the report
    catches errors per item): the set is never renamed with a member missing."""
    (tmp_path / "a").write_text("old")
    with pytest.raises(OutputError, match="cannot write: No space left"):
        with atomic_set(force=True):
            with atomic_path(tmp_path / "a", force=True) as tmp:
                tmp.write_text("new")
            with contextlib.suppress(OutputError):
                with atomic_path(tmp_path / "b", force=True):
                    raise OSError(errno.ENOSPC, "No space left on device")
    assert _listing(tmp_path) == ["a"] and (tmp_path / "a").read_text() == "old"


def test_rename_failure_rolls_back(tmp_path, monkeypatch):
    for name in "ab":
        (tmp_path / name).write_text(f"old {name}")
    real = os.replace
    calls = []

    def replace(src, dst):
        calls.append(dst)
        if len(calls) == 2:
            raise OSError(errno.EIO, "Input/output error")
        return real(src, dst)

    monkeypatch.setattr(atomic.os, "replace", replace)
    with pytest.raises(OutputError, match="b: cannot write: Input/output error"):
        with atomic_set(force=True):
            for name in "ab":
                with atomic_path(tmp_path / name, force=True) as tmp:
                    tmp.write_text(f"new {name}")
    monkeypatch.undo()
    assert _listing(tmp_path) == ["a", "b"]
    assert (tmp_path / "a").read_text() == "old a" and (tmp_path / "b").read_text() == "old b"


def test_removal_waits_for_the_renames(tmp_path):
    stale = tmp_path / "stale.png"
    stale.write_text("old figure")
    with pytest.raises(RuntimeError):
        with atomic_set() as files:
            files.remove(stale)
            raise RuntimeError("failed later")
    assert stale.exists()
    with atomic_set() as files:
        files.remove(stale)
        assert stale.exists()
    assert not stale.exists()


def _dead_pid() -> int:
    p = subprocess.Popen([sys.executable, "-c", "pass"])
    p.wait()
    return p.pid


def test_stale_temporaries_are_cleaned_but_not_a_live_runs(tmp_path):
    dead = tmp_path / f".a.parquet{atomic.TMP_TAG}{_dead_pid()}-0123abcd"
    live = tmp_path / f".b.parquet{atomic.TMP_TAG}{os.getppid()}-0123abcd"
    # PID 1 started at boot, before this file: a hard-link backup of an old output made by
    # a live run. Its mtime is the old file's; its ctime (set by link()) is now, so it is
    # kept (a PID reused since a file was last changed cannot be made here: ctime cannot
    # be set back)
    old = tmp_path / "old.parquet"
    old.write_text("old")
    os.utime(old, (0, 0))
    backup = tmp_path / f".c.parquet{atomic.TMP_TAG}1-0123abcd"
    os.link(old, backup)
    ours = tmp_path / f".d.parquet{atomic.TMP_TAG}{os.getpid()}-0123abcd"
    foreign = tmp_path / ".e.parquet.tmp"                             # not ours: kept
    for p in (dead, live, ours, foreign):
        p.write_text("half")
    removed = clean_stale_temporaries(tmp_path)
    assert sorted(removed) == [dead]
    assert live.exists() and ours.exists() and foreign.exists() and backup.exists()


def test_temporary_names_are_recognisable(tmp_path):
    name = atomic.temporary_name(tmp_path / "fig5.fits.yaml").name
    assert name.startswith(".fig5.fits.yaml.sinscli-tmp-") and atomic.is_temporary(name)
    assert f"-{os.getpid()}-" in name
    assert not atomic.is_temporary("fig5.fits.yaml") and not atomic.is_temporary(".x.tmp")


def test_killed_single_file_write_is_cleaned_by_the_next_write(tmp_path):
    tmp = tmp_path / f".o.parquet{atomic.TMP_TAG}{_dead_pid()}-00ff00ff"
    tmp.write_text("half")
    time.sleep(0.01)
    res = _invoke(["simulate", "motion", "--set", "duration=0.1", "-o", tmp_path / "o.parquet",
                   "-q"])
    assert res.exit_code == 0
    assert _listing(tmp_path) == ["o.parquet"]


def test_protected_folder_comes_back_on_failure(tmp_path):
    """A writer that deletes a stale file directly (not through remove()) still cannot lose
    the previous outputs of a failed set."""
    fig = tmp_path / "fig.png"
    fig.write_text("old")
    with pytest.raises(RuntimeError):
        with atomic_set() as files:
            files.protect(tmp_path)
            os.unlink(fig)
            raise RuntimeError("failed later")
    assert _listing(tmp_path) == ["fig.png"] and fig.read_text() == "old"
    with atomic_set() as files:
        files.protect(tmp_path)
        os.unlink(fig)
    assert _listing(tmp_path) == []
