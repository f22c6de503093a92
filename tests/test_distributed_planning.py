"""Where a split run's tasks go (sinscli.distributed.planner, runner): bundles of about equal
estimated cost, each task in one; a ``processes`` job too small to pay for a pool runs in
this process, says so, and writes the very bytes of the serial run; tasks run beside the
others in a thread, or not kept in the store, change no result. The pool itself is
exercised in tests/test_distributed_cluster.py."""

from __future__ import annotations

import pytest

from sinscli.distributed import Task, execute
from sinscli.distributed.codecs import Rows
from sinscli.distributed.planner import POOL_MIN_S, bundles, idle_cores, pool_min_seconds, \
    use_pool
from test_distributed import STUDY, STUDY_FILES, SWEEP, SWEEP_FILES, digests, invoke


def _tasks(costs):
    return [Task(f"t{i:03d}", str(i), (i,), cost=c) for i, c in enumerate(costs)]


@pytest.mark.parametrize("workers", [1, 2, 3])
def test_bundles_hold_every_task_once_and_even_out(workers):
    costs = [3.0, 0.2, 1.5, 0.7, 0.7, 2.2, 0.1, 0.9, 1.1, 0.4, 0.05, 1.8]
    got = bundles(_tasks(costs), workers)
    ids = [t.id for b in got for t in b]
    assert sorted(ids) == [f"t{i:03d}" for i in range(len(costs))]
    assert len(got) <= 3 * workers
    loads = [sum(t.cost for t in b) for b in got]
    assert loads == sorted(loads, reverse=True)                 # the dearest first
    assert max(loads) - min(loads) <= max(costs)                # longest-first greedy
    for b in got:
        assert [t.id for t in b] == sorted(t.id for t in b)     # in the order given


def test_cheap_tasks_make_fewer_bundles():
    assert len(bundles(_tasks([0.01] * 12), 2)) == 2            # 0.12 s: 2 of >= 0.05 s
    assert len(bundles(_tasks([0.001] * 5), 4)) == 1
    assert bundles([], 2) == []


def test_pool_threshold_and_its_override(monkeypatch):
    monkeypatch.delenv("SINSCLI_POOL_MIN_S", raising=False)
    assert pool_min_seconds() == POOL_MIN_S
    monkeypatch.setattr("sinscli.distributed.planner.idle_cores", lambda: 2.0)
    small, large = _tasks([0.1] * 5), _tasks([1.0] * 5)
    assert use_pool(large)[0] and not use_pool(small)[0]
    assert use_pool(small)[1].startswith("ran in this process: ~0.5 s of work")
    monkeypatch.setattr("sinscli.distributed.planner.idle_cores", lambda: 0.4)
    busy = use_pool(large)
    assert not busy[0] and "only 0.4 core(s) of" in busy[1]
    monkeypatch.setenv("SINSCLI_POOL_MIN_S", "0")
    assert use_pool(small)[0] and use_pool(large)[0]
    monkeypatch.setenv("SINSCLI_POOL_MIN_S", "soon")
    from sinscli.distributed.scheduler import DistributedError

    with pytest.raises(DistributedError, match="SINSCLI_POOL_MIN_S='soon'"):
        pool_min_seconds()


def test_idle_cores_are_a_share_of_the_cores():
    import os

    idle = idle_cores(0.05)
    assert idle is None or 0.0 <= idle <= (os.cpu_count() or 1)


def _square(shared, i):
    return [{"i": i, "v": (shared + i) ** 0.5}]


def test_tasks_beside_and_not_kept_change_no_result(tmp_path):
    from sinscli.distributed.store import Parts

    plain = _tasks([1.0] * 8)
    mixed = [Task(t.id, t.label, t.args, beside=i % 3 == 0, keep=i % 2 == 0)
             for i, t in enumerate(plain)]
    parts = Parts(tmp_path / "o.parquet.parts", {"command": "test", "config": {}})
    parts.check()
    assert execute(mixed, _square, 7.0, Rows, parts=parts) == execute(plain, _square, 7.0, Rows)
    assert sorted(p.stem for p in parts.path.glob("t*.parquet")) == [
        t.id for t in mixed if t.keep]


def test_run_sweep_laws_as_tasks_equal_the_law_table():
    import pandas as pd

    from sinscli.config import load_config
    from sinscli.drift.sweep import SweepConfig, add_laws, law_table, run_sweep, sweep_point

    cfg = load_config(SWEEP[2], SweepConfig, {"methods": ["SAKS3h4", "bortz-2sample"],
                                              "mu": {"points": 6}})
    df = pd.DataFrame([r for a in cfg.amplitude for e in cfg.epsilon
                       for (w, h) in cfg.points() for r in sweep_point(cfg, a, e, w, h)])
    add_laws(df, cfg, law_table(cfg))
    pd.testing.assert_frame_equal(run_sweep(cfg), df, check_exact=True)


@pytest.mark.parametrize("argv,files,command", [(SWEEP, SWEEP_FILES, "sweep-coning"),
                                                (STUDY, STUDY_FILES, "calibrate --study")])
def test_a_small_processes_job_runs_here_says_so_and_gives_the_serial_bytes(
        argv, files, command, tmp_path, monkeypatch):
    pytest.importorskip("distributed")
    monkeypatch.delenv("SINSCLI_POOL_MIN_S", raising=False)
    serial, pooled = tmp_path / "serial", tmp_path / "pooled"
    serial.mkdir()
    pooled.mkdir()
    assert invoke(serial, argv + ["-q"]).exit_code == 0
    res = invoke(pooled, argv + ["--scheduler", "processes"])
    assert res.exit_code == 0, res.output
    assert f"{command}: ran in this process: ~" in res.stderr
    assert "too little to pay for a local pool" in res.stderr
    assert digests(pooled, files) == digests(serial, files)
    assert sorted(p.name for p in pooled.iterdir()) == sorted(files)
