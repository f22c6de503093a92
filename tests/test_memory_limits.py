"""The memory a run may plan for respects every limit the kernel enforces: the cgroup's
(a container is killed at it), the address space (``ulimit -v``: every allocation past it
fails) and SINSCLI_MEMORY_LIMIT, refused by name when it does not parse."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest
from click.testing import CliRunner

from sinscli.cli.main import cli
from sinscli.memory import _cgroup_room, available_memory

REPO = Path(__file__).resolve().parents[1]


def _tree(tmp_path, files):
    for name, text in files.items():
        p = tmp_path / name
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(text)


def test_cgroup_v2_limit_less_usage(tmp_path):
    _tree(tmp_path, {"proc": "0::/user.slice/job\n",
                     "cg/user.slice/job/memory.max": "1073741824\n",
                     "cg/user.slice/job/memory.current": "314572800\n"})
    room, how = _cgroup_room(str(tmp_path / "proc"), str(tmp_path / "cg"))
    assert room == 1073741824 - 314572800 and "memory.max" in how


def test_cgroup_page_cache_is_not_counted_as_used(tmp_path):
    # memory.current holds 600 MB of which 500 MB is page cache: 100 MB anonymous
    _tree(tmp_path, {"proc": "0::/job\n", "cg/job/memory.max": "1000000000\n",
                     "cg/job/memory.current": "600000000\n",
                     "cg/job/memory.stat": "anon 100000000\nfile 500000000\n"})
    assert _cgroup_room(str(tmp_path / "proc"), str(tmp_path / "cg"))[0] == 900_000_000


def test_cgroup_v2_without_a_limit_and_v1_with_one(tmp_path):
    _tree(tmp_path, {"proc": "4:memory:/docker/abc\n0::/\n",
                     "cg/memory.max": "max\n",
                     "cg/memory/docker/abc/memory.limit_in_bytes": "536870912\n",
                     "cg/memory/docker/abc/memory.usage_in_bytes": "36870912\n"})
    room, how = _cgroup_room(str(tmp_path / "proc"), str(tmp_path / "cg"))
    assert room == 500_000_000 and "limit_in_bytes" in how
    _tree(tmp_path, {"cg/memory/docker/abc/memory.limit_in_bytes": "9223372036854771712\n"})
    assert _cgroup_room(str(tmp_path / "proc"), str(tmp_path / "cg"))[0] is None


@pytest.mark.skipif(not Path("/proc/self/status").exists(), reason="Linux /proc")
def test_the_address_space_limit_refuses_a_run_up_front():
    # 5e6 samples need ~3.6 GB in memory; under ulimit -v 2 GB the run used to die with an
    # internal MemoryError half-way; now refused with both figures before any allocation
    # (Linux: /proc/self/status). `simulate motion` streams the record now
    # (tests/test_simulate_stream.py), so the whole-record library call is the one refused.
    # the limit: 1 GB past what the child has mapped once its libraries are loaded (that
    # differs between machines: thread pools reserve address space)
    code = ("import resource, sys, numpy, pyarrow.parquet, numba, pandas\n"
            "import sinscli\n"
            "from sinscli.errors import ResourceError\n"
            "vm = [int(l.split()[1]) * 1024 for l in open('/proc/self/status') "
            "if l.startswith('VmSize:')][0]\n"
            "resource.setrlimit(resource.RLIMIT_AS, (vm + (1 << 30), vm + (1 << 30)))\n"
            "try:\n"
            "    sinscli.simulate_motion(overrides={'duration': 50000})\n"
            "except ResourceError as exc:\n"
            "    sys.exit(str(exc))\n")
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    env.pop(LIMIT, None)
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                       env=env, timeout=300)
    assert r.returncode == 1, r.stderr
    assert "ulimit -v" in r.stderr and "Traceback" not in r.stderr, r.stderr


LIMIT = "SINSCLI_MEMORY_LIMIT"


@pytest.mark.parametrize("value", ["potato", "-1G", "0", "12 apples"])
def test_a_malformed_memory_limit_is_refused_by_name(monkeypatch, tmp_path, value):
    monkeypatch.setenv(LIMIT, value)
    r = CliRunner().invoke(cli, ["simulate", "motion", "--set", "duration=1", "-o",
                                 str(tmp_path / "m.parquet")])
    assert r.exit_code == 2 and f"{LIMIT}={value!r}" in r.output, r.output
    assert not (tmp_path / "m.parquet").exists()


def test_the_setting_lowers_what_is_available(monkeypatch):
    monkeypatch.setenv(LIMIT, "1M")
    assert available_memory() == (1 << 20, f"{LIMIT}=1M")


def test_a_malformed_memory_limit_is_refused_whatever_command_runs(monkeypatch):
    monkeypatch.setenv(LIMIT, "potato")
    r = CliRunner().invoke(cli, ["methods"])
    assert r.exit_code == 2 and f"{LIMIT}='potato'" in r.output, r.output
