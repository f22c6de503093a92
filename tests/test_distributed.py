"""Sweeps and studies split into tasks (sinscli.distributed), in this process: the result
does not depend on the split (batch sizes), an interrupted run resumes to the very bytes of
an uninterrupted one without redoing finished tasks, the partial-results store is refused
when it belongs to another run, and nothing imports Dask unless a scheduler is asked for
(and a clear message says so when Dask is missing). The runs on a cluster are in
tests/test_distributed_cluster.py."""

from __future__ import annotations

import hashlib
import json
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from children import default_sigint
from sinscli.cli.main import cli
from sinscli.distributed.codecs import Arrays, Rows
from sinscli.distributed.seeding import ReplayedStream, generator, spawn_seeds, split_runs
from sinscli.distributed.store import MANIFEST, parts_path

REPO = Path(__file__).resolve().parents[1]
FIG5 = REPO / "configs" / "thesis" / "fig5.yaml"
GYRO = REPO / "configs" / "thesis" / "calibration_gyro_rl28.yaml"
#: a small sweep (6 tasks) and a small study (3 methods x 4 cases, 5 runs each)
SWEEP = ["sweep-coning", "-c", FIG5, "--method", "SAKS3h4", "--method", "bortz-2sample",
         "--set", "mu.points=6", "-o", "sw.parquet"]
SWEEP_FILES = ["sw.parquet", "sw.fits.yaml"]
STUDY = ["calibrate", "--study", "-c", GYRO, "--set", "runs=5", "--set",
         "factors=[noise, positioning]", "--seed", "4", "-o", "st.parquet"]
STUDY_FILES = ["st.parquet", "st.summary.yaml"]


def invoke(folder: Path, argv, monkeypatch=None):
    """Run the CLI in ``folder`` (relative output names, as the metadata records them)."""
    old = os.getcwd()
    os.chdir(folder)
    try:
        return CliRunner().invoke(cli, [str(a) for a in argv], catch_exceptions=False)
    finally:
        os.chdir(old)


def digests(folder: Path, names) -> dict:
    return {n: hashlib.sha256((folder / n).read_bytes()).hexdigest() for n in names}


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """The uninterrupted, unsplit in-process outputs."""
    d = tmp_path_factory.mktemp("reference")
    for argv in (SWEEP, STUDY):
        res = invoke(d, argv + ["-q"])
        assert res.exit_code == 0, res.output
    return {"dir": d, "sweep": digests(d, SWEEP_FILES), "study": digests(d, STUDY_FILES)}


# ------------------------------------------------------------------ seeds and codecs
def test_spawned_seeds_are_the_generators_spawn_gives():
    a, b = np.random.default_rng(7), np.random.default_rng(7)
    children = a.spawn(5)
    seeds = spawn_seeds(b, 5)
    for g, s in zip(children, seeds):
        assert np.array_equal(g.standard_normal(10), generator(s).standard_normal(10))
    # both parents advanced their spawn count alike: the next children agree too
    assert np.array_equal(a.spawn(1)[0].random(3), generator(spawn_seeds(b, 1)[0]).random(3))


@pytest.mark.parametrize("start,stop", [(0, 9), (0, 1), (3, 7), (8, 9)])
def test_replayed_stream_gives_each_run_its_unsplit_numbers(start, stop):
    whole = np.random.default_rng(3)
    full = [whole.standard_normal((9, 4, 3)), whole.standard_normal(9),
            whole.uniform(0.0, 2.0, (9, 4))]
    part = ReplayedStream(np.random.default_rng(3), 9, start, stop)
    n = stop - start
    got = [part.standard_normal((n, 4, 3)), part.standard_normal((n,)),
           part.uniform(0.0, 2.0, (n, 4))]
    for f, g in zip(full, got):
        assert np.array_equal(f[start:stop], g)
    with pytest.raises(ValueError, match="must lead with the"):
        part.standard_normal((n + 1, 3))
    with pytest.raises(AttributeError):
        part.integers(5)                       # a new kind of draw fails loudly


def test_split_runs():
    assert split_runs(5, None) == [(0, 5)]
    assert split_runs(5, 9) == [(0, 5)]
    assert split_runs(5, 2) == [(0, 2), (2, 4), (4, 5)]


def test_codecs_round_trip_bit_for_bit():
    rng = np.random.default_rng(0)
    arrays = {"a": rng.standard_normal(4), "b": rng.standard_normal((4, 2, 3)) * 1e-300,
              "c": np.array([0.0, -0.0, np.inf, np.nan]), "k": np.arange(4)}
    back = Arrays.decode(Arrays.encode(arrays))
    for k, v in arrays.items():
        assert back[k].dtype == v.dtype and back[k].shape == v.shape
        assert back[k].tobytes() == v.tobytes()
    rows = [{"m": "x", "v": 0.1, "n": 3, "nan": float("nan")}, {"m": "y", "v": 1 / 3, "n": 4,
                                                                "nan": 1.0}]
    out = Rows.decode(Rows.encode(rows))
    assert out[0]["m"] == "x" and out[1]["v"] == 1 / 3 and out[1]["n"] == 4


# ------------------------------------------------------------------ no Dask by default
NO_DASK = """
import sys
from sinscli.cli.main import cli
for argv in ({sweep!r}, {study!r}):
    try:
        cli([str(a) for a in argv] + ["-q"])
    except SystemExit as e:
        assert e.code in (0, None), e.code
loaded = sorted(m for m in sys.modules if m.split(".")[0] in ("dask", "distributed"))
print("LOADED", loaded)
"""


def test_in_process_runs_never_import_dask(tmp_path):
    script = NO_DASK.format(sweep=[str(a) for a in SWEEP], study=[str(a) for a in STUDY])
    res = subprocess.run([sys.executable, "-c", script], cwd=tmp_path, capture_output=True,
                         text=True, timeout=300)
    assert res.returncode == 0, res.stderr
    assert "LOADED []" in res.stdout, res.stdout
    assert all((tmp_path / f).exists() for f in SWEEP_FILES + STUDY_FILES)


HIDE_DASK = """
import importlib.abc, sys

class HideDask(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] in ("dask", "distributed"):
            raise ModuleNotFoundError(f"No module named {name!r}", name=name)
        return None

sys.meta_path.insert(0, HideDask())
from sinscli.cli.main import main
sys.argv = ["sinscli", *sys.argv[1:]]
main()
"""


@pytest.mark.parametrize("argv,files", [(SWEEP, SWEEP_FILES), (STUDY, STUDY_FILES)])
def test_scheduler_without_dask_is_refused_in_one_line(argv, files, tmp_path):
    def run(*extra):
        return subprocess.run([sys.executable, "-c", HIDE_DASK, *map(str, argv), *extra],
                              cwd=tmp_path, capture_output=True, text=True, timeout=300)

    for scheduler in ("processes", "tcp://127.0.0.1:8786"):
        res = run("--scheduler", scheduler)
        assert res.returncode == 1, res.stderr
        lines = res.stderr.strip().splitlines()
        assert len(lines) == 1 and lines[0].startswith(f"Error: --scheduler {scheduler}: "
                                                       "Dask is not installed"), res.stderr
        assert "pip install 'sinscli[dask]'" in lines[0]
        assert list(tmp_path.iterdir()) == []              # refused before any work
    res = run("-q")                                        # without --scheduler: runs
    assert res.returncode == 0, res.stderr
    assert all((tmp_path / f).exists() for f in files)


# ------------------------------------------------------------------ the split does not matter
@pytest.mark.parametrize("batch", ["1", "2", "100"])
def test_study_batch_size_does_not_change_a_byte(batch, reference, tmp_path):
    res = invoke(tmp_path, STUDY + ["--batch", batch, "-q"])
    assert res.exit_code == 0, res.output
    assert digests(tmp_path, STUDY_FILES) == reference["study"]
    assert not parts_path(tmp_path / "st.parquet").exists()


def test_study_library_batches_equal_the_unsplit_run():
    from sinscli.calibration.study import load_study, run_study

    cfg = load_study(GYRO, {"runs": 7})
    whole = run_study(cfg, GYRO, np.random.default_rng(11))
    split = run_study(cfg, GYRO, np.random.default_rng(11), batch=3)
    assert whole.runs.equals(split.runs)
    assert whole.summary == split.summary


# ------------------------------------------------------------------ interrupted, resumed
STOP_AFTER = """
import os, signal, sys
from sinscli.distributed import store
orig = store.Parts.write
count = [0]
after, sig = int(sys.argv[1]), getattr(signal, sys.argv[2])

def write(self, tid, table):
    orig(self, tid, table)
    count[0] += 1
    if count[0] == after:
        os.kill(os.getpid(), sig)

store.Parts.write = write
from sinscli.cli.main import main
sys.argv = ["sinscli", *sys.argv[3:]]
main()
"""


def _stopped(folder: Path, argv, after: int, sig: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", STOP_AFTER, str(after), sig, *map(str, argv)],
                          cwd=folder, capture_output=True, text=True, timeout=300,
                          preexec_fn=default_sigint)


def _count_tasks(monkeypatch, module: str, name: str) -> list:
    import importlib

    mod = importlib.import_module(module)
    real, calls = getattr(mod, name), []

    def counting(shared, *args):
        calls.append(args)
        return real(shared, *args)

    monkeypatch.setattr(mod, name, counting)
    return calls


@pytest.mark.parametrize("what", ["sweep", "study"])
def test_killed_run_resumes_to_the_same_bytes_without_redoing(what, reference, tmp_path,
                                                              monkeypatch):
    argv, files = (SWEEP, SWEEP_FILES) if what == "sweep" else (STUDY + ["--batch", "2"],
                                                                STUDY_FILES)
    total = 6 if what == "sweep" else 3 * 4 * 3
    res = _stopped(tmp_path, argv + ["-q"], 4, "SIGKILL")
    assert res.returncode == -9, res.stderr
    parts = parts_path(tmp_path / files[0])
    kept = sorted(p.name for p in parts.glob("*.parquet"))
    assert len(kept) == 4 and (parts / MANIFEST).is_file()
    assert not any((tmp_path / f).exists() for f in files)   # no final artefact yet
    module, fn = (("sinscli.drift.sweep", "sweep_point") if what == "sweep"
                  else ("sinscli.calibration.study", "study_batch"))
    calls = _count_tasks(monkeypatch, module, fn)
    res = invoke(tmp_path, argv + ["--resume", "-q"])
    assert res.exit_code == 0, res.output
    assert len(calls) == total - 4                            # only the missing tasks ran
    assert digests(tmp_path, files) == reference[what]
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(files)   # store removed


def test_ctrl_c_keeps_finished_tasks_and_says_so(reference, tmp_path):
    res = _stopped(tmp_path, STUDY, 5, "SIGINT")
    assert res.returncode == 130, res.stderr
    lines = res.stderr.strip().splitlines()
    assert lines[-1] == "Error: interrupted (Ctrl-C); no output was left half-written"
    assert lines[0] == ("calibrate --study: 5 finished task(s) kept in st.parquet.parts "
                        "(add --resume to continue)")
    # --resume without --seed continues with the seed the interrupted run recorded
    argv = [a for a in STUDY if a not in ("--seed", "4")]
    res = invoke(tmp_path, argv + ["--resume", "-q"])
    assert res.exit_code == 0, res.output
    assert digests(tmp_path, STUDY_FILES) == reference["study"]


def test_sigterm_keeps_finished_tasks(reference, tmp_path):
    res = _stopped(tmp_path, SWEEP + ["-q"], 2, "SIGTERM")
    assert res.returncode == 143, res.stderr
    assert len(list(parts_path(tmp_path / "sw.parquet").glob("p*.parquet"))) == 2
    res = invoke(tmp_path, SWEEP + ["--resume", "-q"])
    assert res.exit_code == 0, res.output
    assert digests(tmp_path, SWEEP_FILES) == reference["sweep"]


def test_resume_with_nothing_kept_runs_everything(reference, tmp_path):
    res = invoke(tmp_path, SWEEP + ["--resume", "-q"])
    assert res.exit_code == 0, res.output
    assert digests(tmp_path, SWEEP_FILES) == reference["sweep"]


def test_a_damaged_part_is_computed_again(reference, tmp_path, monkeypatch):
    assert _stopped(tmp_path, SWEEP + ["-q"], 3, "SIGKILL").returncode == -9
    parts = parts_path(tmp_path / "sw.parquet")
    victim = sorted(parts.glob("p*.parquet"))[1]
    data = bytearray(victim.read_bytes())
    n = len(data)
    data[n // 4:n // 2] = bytes(n // 2 - n // 4)              # as a power cut may leave it
    victim.write_bytes(bytes(data))
    calls = _count_tasks(monkeypatch, "sinscli.drift.sweep", "sweep_point")
    res = invoke(tmp_path, SWEEP + ["--resume", "-q"])
    assert res.exit_code == 0, res.output
    assert len(calls) == 6 - 3 + 1
    assert digests(tmp_path, SWEEP_FILES) == reference["sweep"]


# ------------------------------------------------------------------ refusals of the store
@pytest.fixture
def interrupted(tmp_path):
    """A study killed after 3 finished tasks (--batch 2)."""
    res = _stopped(tmp_path, STUDY + ["--batch", "2", "-q"], 3, "SIGKILL")
    assert res.returncode == -9, res.stderr
    return tmp_path


def _listing(folder: Path) -> dict:
    return {str(p.relative_to(folder)): p.stat().st_mtime_ns for p in folder.rglob("*")}


@pytest.mark.parametrize("extra,fragment", [
    (["--batch", "2", "--set", "check_rate=0.1"], "was written for config digest"),
    (["--batch", "3"], "was written with the task split --batch 2, not with the task split "
                       "--batch 3 (give the same --batch)"),
    ([], "with the task split --batch 2, not with the task split none"),
])
def test_resume_of_another_run_is_refused(extra, fragment, interrupted):
    before = _listing(interrupted)
    res = invoke(interrupted, STUDY + extra + ["--resume"])
    assert res.exit_code == 1, res.output
    err = res.stderr.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("Error: --resume: st.parquet.parts was "), err
    assert fragment in err[0], err[0]
    assert "rerun without --resume and with --force to start over" in err[0]
    assert _listing(interrupted) == before


def test_resume_with_another_seed_is_refused(interrupted):
    argv = [a if a != "4" else "5" for a in STUDY]
    res = invoke(interrupted, argv + ["--batch", "2", "--resume"])
    assert res.exit_code == 1
    assert "was written with --seed 4, not with --seed 5" in res.stderr


def test_kept_tasks_without_resume_are_refused_unless_force(interrupted, reference):
    before = _listing(interrupted)
    res = invoke(interrupted, STUDY + ["--batch", "2"])
    assert res.exit_code == 1
    assert ("st.parquet.parts: holds 3 finished task(s) of an interrupted run: add --resume "
            "to continue it, or --force to start over") in res.stderr
    assert _listing(interrupted) == before
    res = invoke(interrupted, STUDY + ["--force", "-q"])     # starts over, another split
    assert res.exit_code == 0, res.output
    assert digests(interrupted, STUDY_FILES) == reference["study"]
    assert not parts_path(interrupted / "st.parquet").exists()


def test_manifest_records_what_the_parts_belong_to(interrupted):
    doc = json.loads((parts_path(interrupted / "st.parquet") / MANIFEST).read_text())
    assert doc["kind"] == "sinscli_parts" and doc["command"] == "calibrate --study"
    assert doc["seed"] == 4 and doc["split"] == "--batch 2" and len(doc["config"]) == 64


def test_scheduler_options_apply_to_the_study_only(tmp_path):
    session = tmp_path / "s.parquet"
    for extra in (["--scheduler", "processes"], ["--resume"], ["--batch", "3"]):
        res = invoke(tmp_path, ["calibrate", session, "-o", "c.yaml", *extra])
        assert res.exit_code == 2
        assert "--scheduler, --resume and --batch apply to --study only" in res.output


def test_progress_counts_finished_and_resumed_tasks(interrupted):
    from sinscli.calibration.study import load_study, run_study, study_parts

    cfg = load_study(GYRO, {"runs": 5, "factors": ["noise", "positioning"]})
    parts = study_parts(cfg, GYRO, interrupted / "st.parquet", 4, 2, resume=True)
    seen = []
    run_study(cfg, GYRO, np.random.default_rng(4), progress=lambda *a: seen.append(a),
              parts=parts, batch=2)
    assert seen[0] == (3, 36, "resumed")
    assert [d for d, _, _ in seen] == list(range(3, 37))
    assert seen[-1][2].endswith("runs 4-4")


def test_store_write_failure_names_the_output(tmp_path, monkeypatch):
    import errno

    def full(*a, **k):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr("pyarrow.parquet.write_table", full)
    res = invoke(tmp_path, SWEEP)
    assert res.exit_code == 1
    assert res.stderr.strip() == ("Error: sw.parquet: cannot write: No space left on device "
                                  "(keeping finished task p00000 in sw.parquet.parts)")
    assert list(tmp_path.iterdir()) == []


def test_no_task_module_imports_dask_at_import_time():
    code = textwrap.dedent("""
        import sys
        import sinscli.distributed, sinscli.distributed.runner, sinscli.distributed.store
        import sinscli.drift.sweep, sinscli.calibration.study, sinscli.cli.sweep
        import sinscli.cli.calibrate
        print(sorted(m for m in sys.modules if m.split(".")[0] in ("dask", "distributed")))
    """)
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=120, check=True).stdout
    assert out.strip() == "[]"
