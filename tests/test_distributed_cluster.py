"""Sweeps and studies on Dask, on loopback only: a small sweep and a small Monte Carlo give
the very same bytes in-process, on ``--scheduler processes`` (a LocalCluster of this
machine) and on ``--scheduler tcp://127.0.0.1:PORT`` (a scheduler and two workers started
here as separate processes with Dask's own command-line tools, torn down at the end); a
worker killed during a study changes nothing: every task is done and kept exactly once."""

from __future__ import annotations

import hashlib
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from children import default_sigint
from sinscli.distributed.scheduler import local_cores

pytest.importorskip("distributed")           # `make test` installs it (the test extra)

REPO = Path(__file__).resolve().parents[1]
FIG5 = REPO / "configs" / "thesis" / "fig5.yaml"
GYRO = REPO / "configs" / "thesis" / "calibration_gyro_rl28.yaml"
SWEEP = ["sweep-coning", "-c", FIG5, "--method", "SAKS3h4", "--method", "bortz-2sample",
         "--set", "mu.points=8", "-o", "sw.parquet", "-q"]
SWEEP_FILES = ["sw.parquet", "sw.fits.yaml"]
STUDY = ["calibrate", "--study", "-c", GYRO, "--set", "runs=9", "--set",
         "factors=[noise, positioning, mounting]", "--seed", "8", "-o", "st.parquet", "-q"]
STUDY_FILES = ["st.parquet", "st.summary.yaml"]
#: bound of any one step of starting, using or stopping the cluster
STEP_S = 120


#: a pool even for the small jobs here (they would run in-process: too small to pay)
POOL = dict(os.environ, SINSCLI_POOL_MIN_S="0")


def sinscli(folder: Path, *argv, env=None) -> str:
    res = subprocess.run([sys.executable, "-m", "sinscli", *map(str, argv)], cwd=folder,
                         capture_output=True, text=True, timeout=STEP_S * 3, env=env)
    assert res.returncode == 0, res.stderr
    if "-q" in argv:
        assert res.stderr == "", res.stderr            # -q: no Dask chatter either
    return res.stderr


def digests(folder: Path, names) -> dict:
    return {n: hashlib.sha256((folder / n).read_bytes()).hexdigest() for n in names}


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _stop(proc: subprocess.Popen) -> None:
    if proc.poll() is None:
        proc.terminate()
        try:
            proc.wait(timeout=30)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait(timeout=30)


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    """``dask scheduler`` and ``dask worker --nworkers 2`` on 127.0.0.1, as subprocesses."""
    from dask.distributed import Client

    logs = tmp_path_factory.mktemp("dask")
    port = _free_port()
    address = f"tcp://127.0.0.1:{port}"
    procs = []

    def start(name, *args):
        log = open(logs / f"{name}.log", "w")
        procs.append(subprocess.Popen([sys.executable, "-m", "dask", *args], cwd=logs,
                                      stdout=log, stderr=subprocess.STDOUT))

    try:
        start("scheduler", "scheduler", "--host", "127.0.0.1", "--port", str(port),
              "--no-dashboard", "--dashboard-address", "127.0.0.1:0")
        start("worker", "worker", address, "--nworkers", "2", "--nthreads", "1", "--host",
              "127.0.0.1", "--no-dashboard", "--death-timeout", str(STEP_S))
        client = Client(address, timeout=STEP_S)
        client.wait_for_workers(2, timeout=STEP_S)
        yield {"address": address, "client": client}
        client.close()
    finally:
        for proc in reversed(procs):                   # workers first, then the scheduler
            _stop(proc)


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    d = tmp_path_factory.mktemp("in_process")
    sinscli(d, *SWEEP)
    sinscli(d, *STUDY)
    return {"sweep": digests(d, SWEEP_FILES), "study": digests(d, STUDY_FILES)}


def test_processes_pool_gives_the_in_process_bytes(reference, tmp_path):
    sinscli(tmp_path, *SWEEP, "--scheduler", "processes", env=POOL)
    sinscli(tmp_path, *STUDY, "--scheduler", "processes", "--batch", "4", env=POOL)
    assert digests(tmp_path, SWEEP_FILES) == reference["sweep"]
    assert digests(tmp_path, STUDY_FILES) == reference["study"]
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(SWEEP_FILES + STUDY_FILES)


def test_the_pool_runs_bundles_and_this_process_helps_while_it_starts(reference, tmp_path):
    """The report line of a pool run: its workers, how many tasks this process ran while
    the pool started, the rest in bundles (each task still its own part), the workers'
    peak memory; and the bytes of the in-process run."""
    import re

    err = sinscli(tmp_path, *[a for a in SWEEP if a != "-q"], "--scheduler", "processes",
                  env=POOL)
    line = next((ln for ln in err.splitlines() if ln.startswith("sweep-coning: ran on ")), err)
    m = re.fullmatch(r"sweep-coning: ran on processes: (\d) worker\(s\) \((\d) used\), "
                     r"pool ready after "
                     r"[0-9.]+ s \(this process ran (\d+) of (\d+) tasks meanwhile\), then "
                     r"(\d+) tasks in (\d+) bundles; workers' peak memory [0-9, ]+ MB", line)
    assert m, line
    workers, used, here, total, rest, n_bundles = map(int, m.groups())
    assert 1 <= used <= workers <= local_cores()
    assert here + rest == total == 8 + 2                        # the points, the laws
    assert 1 <= n_bundles <= max(rest, 1)
    assert digests(tmp_path, SWEEP_FILES) == reference["sweep"]


def test_tcp_scheduler_gives_the_in_process_bytes(cluster, reference, tmp_path):
    cluster["client"].wait_for_workers(2, timeout=STEP_S)
    sinscli(tmp_path, *SWEEP, "--scheduler", cluster["address"])
    sinscli(tmp_path, *STUDY, "--scheduler", cluster["address"], "--batch", "2")
    assert digests(tmp_path, SWEEP_FILES) == reference["sweep"]
    assert digests(tmp_path, STUDY_FILES) == reference["study"]


def test_processes_pool_has_at_most_one_worker_per_core():
    from sinscli.distributed import parse_scheduler
    from sinscli.distributed.scheduler import local_cores

    s = parse_scheduler("processes")
    assert s.kind == "processes" and 1 <= s.workers == local_cores() <= os.cpu_count()


def test_a_worker_killed_during_a_study_loses_nothing(cluster, tmp_path):
    """One of the two workers is SIGKILLed as the first task finishes; its nanny restarts
    it, Dask reruns what it held, and every task is kept exactly once."""
    from sinscli.calibration.study import load_study, run_study, study_parts
    from sinscli.distributed import parse_scheduler

    client = cluster["client"]
    client.wait_for_workers(2, timeout=STEP_S)
    pids = client.run(os.getpid)
    victim = sorted(pids.values())[0]
    cfg = load_study(GYRO, {"runs": 60, "factors": ["noise", "positioning", "mounting"]})
    expected = run_study(cfg, GYRO, np.random.default_rng(2), batch=3)
    parts = study_parts(cfg, GYRO, tmp_path / "st.parquet", 2, 3)
    killed = []

    def progress(done, total, label):
        if not killed:
            os.kill(victim, signal.SIGKILL)
            killed.append(time.monotonic())

    got = run_study(cfg, GYRO, np.random.default_rng(2), progress=progress,
                    scheduler=parse_scheduler(cluster["address"]), parts=parts, batch=3)
    n_tasks = 3 * 5 * 20
    assert killed and parts.written == n_tasks                # each task kept once
    assert sorted(p.name for p in parts.path.glob("*.parquet")) == sorted(
        f"m{m:03d}-c{c:03d}-r{r:07d}.parquet" for m in range(3) for c in range(5)
        for r in range(0, 60, 3))
    key = ["method", "factor", "run"]
    assert not got.runs.duplicated(key).any() and len(got.runs) == 3 * 5 * 60
    assert got.runs.equals(expected.runs) and got.summary == expected.summary
    client.wait_for_workers(2, timeout=STEP_S)                # the nanny restarted it
    assert victim not in client.run(os.getpid).values()


def test_ctrl_c_in_a_terminal_stops_the_pool_quietly_and_keeps_the_tasks(tmp_path):
    """Ctrl-C reaches the whole process group, the pool's workers too: they ignore it,
    the command closes the cluster, keeps the finished tasks and says so in two lines."""
    argv = ["sweep-coning", "-c", REPO / "configs" / "thesis" / "all_methods.yaml", "--set",
            "mu.points=21", "-o", "all.parquet"]
    proc = subprocess.Popen([sys.executable, "-m", "sinscli", *map(str, argv), "--scheduler",
                             "processes"], cwd=tmp_path, start_new_session=True,
                            preexec_fn=default_sigint,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    parts = tmp_path / "all.parquet.parts"
    try:
        deadline = time.monotonic() + STEP_S
        while not list(parts.glob("p*.parquet")) and time.monotonic() < deadline:
            assert proc.poll() is None, proc.communicate()
            time.sleep(0.02)
        os.killpg(proc.pid, signal.SIGINT)
        out, err = proc.communicate(timeout=STEP_S)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
    assert proc.returncode == 130, err
    lines = err.strip().splitlines()
    kept = len(list(parts.glob("p*.parquet")))
    assert 1 <= kept < 21
    assert lines == [f"sweep-coning: {kept} finished task(s) kept in all.parquet.parts (add "
                     "--resume to continue)",
                     "Error: interrupted (Ctrl-C); no output was left half-written"], err
    sinscli(tmp_path, *argv, "--resume", "-q")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["all.fits.yaml", "all.parquet"]
