"""The kernels built ahead of time (sinscli.compiled) against numba's JIT of the same
source, their argument guard, their staleness check, and commands that run on the build
alone (numba never imported)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import sinscli.compiled as compiled
from sinscli.compiled import guard

REPO = Path(__file__).resolve().parents[1]
BUILT = compiled.status()["built"]
needs_build = pytest.mark.skipif(not BUILT, reason="no ahead-of-time build in this checkout "
                                 f"({compiled.status()['why']}): make venv builds it")

# every exported kernel on inputs like those the pipeline gives it; outputs saved as npz
CALLS = r"""
import sys
import numpy as np
from sinscli.drift.jets_kernel import cauchy33
from sinscli.integrators import kernels
from sinscli.integrators.picard_kernel import poisson_picard_into
from sinscli.noise.allan_kernel import _second_difference_sums
from sinscli.stream.fused import attitude_outputs
from sinscli.stream.fused_kernel import _polar
from sinscli.stream.prepare import gyro_samples, non_finite, step_figures

rng = np.random.default_rng(7)
out = {}
v = rng.normal(scale=2e-3, size=(500, 3, 3))
L = np.ascontiguousarray(rng.normal(size=(3, 3)))
left = np.linalg.qr(rng.normal(size=(3, 3)))[0]
for chain in (True, False):
    o = np.empty((501 if chain else 500, 3, 3))
    poisson_picard_into(v, L, 4, np.eye(3), np.ascontiguousarray(left), chain, o)
    out[f"picard_{chain}"] = o
out["quat_picard"] = kernels.quat_picard(v, L, 4)
out["bortz_picard"] = kernels.bortz_picard(v, L, 4)
out["coning"] = kernels.coning_rotvec(v[:, :2].copy(), np.ascontiguousarray(L[:2, :2]))
out["chain_dcm"] = kernels.chain_dcm(np.eye(3), out["picard_False"], np.ascontiguousarray(left))
q = rng.normal(size=(500, 4))
out["chain_quat"] = kernels.chain_quat(np.array([1.0, 0, 0, 0]), q, np.array([1.0, 0, 0, 0]))
c = out["picard_True"] + rng.normal(scale=1e-7, size=(501, 3, 3))
tq = rng.normal(size=(501, 4))
cols = attitude_outputs(c, "enu-rfu", ["q0", "q1", "q2", "q3", "yaw", "pitch", "roll",
                                       "err_yaw", "err_pitch", "err_roll", "err_angle"],
                        truth_q=tq)
out.update({f"fused_{k}": x for k, x in cols.items()})
out["polar"] = np.array(_polar(*c[3].ravel()))
t = np.cumsum(rng.uniform(0.9e-3, 1.1e-3, 1000))
out["gyro"] = gyro_samples(*rng.normal(size=(3, 1000)), t, t[0] - 1e-3, np.array([1e-3, 2e-3, 3e-3]), True)
x = rng.normal(size=1000)
x[[5, 700]] = np.nan
out["bad"] = np.array(non_finite(x, False))
out["steps"] = np.array(step_figures(t, np.nan, 1e-3, t[0], 0, True))
z = np.cumsum(rng.normal(size=4000))
sums, counts = np.zeros(3), np.zeros(3, dtype=np.int64)
_second_difference_sums(z, 0, np.array([1, 7, 50], dtype=np.int64), sums, counts)
out["avar_sums"], out["avar_counts"] = sums, counts
a = rng.normal(size=(4, 30, 3, 3))
out["cauchy"] = cauchy33(a, a[::-1].copy(), np.arange(4), np.arange(4), 3)
np.savez(sys.argv[1], **out)
import sinscli.compiled as c
print(c.status()["built"], "numba" in sys.modules)
"""


def _run_calls(path: Path, mode: str) -> str:
    env = {**os.environ, "SINSCLI_KERNELS": mode}
    res = subprocess.run([sys.executable, "-c", CALLS, str(path)], capture_output=True,
                         text=True, env=env, cwd=REPO, timeout=600)
    assert res.returncode == 0, res.stderr[-3000:]
    return res.stdout.split()


@needs_build
@pytest.mark.slow
def test_built_kernels_equal_the_jit_bit_for_bit(tmp_path):
    """The build is numba's own compilation of each kernel with the kernel's options, for
    the same CPU: every output equal to the JIT's, bit for bit, and the built process never
    imports numba."""
    built, jit = tmp_path / "built.npz", tmp_path / "jit.npz"
    assert _run_calls(built, "aot") == ["True", "False"]
    assert _run_calls(jit, "jit") == ["False", "True"]
    a, b = np.load(built), np.load(jit)
    assert sorted(a.files) == sorted(b.files)
    for name in a.files:
        assert a[name].dtype == b[name].dtype and a[name].shape == b[name].shape, name
        assert np.array_equal(a[name], b[name], equal_nan=True), name


@needs_build
def test_guard_sends_other_arguments_to_the_jit():
    """numba's built entries read a strided or int64 array as contiguous float64 bits; the
    guard hands such calls to the JIT, which gives numpy's answer."""
    from sinscli.stream.prepare_kernels import _first_bad

    assert hasattr(_first_bad, "built")
    x = np.arange(20.0)
    x[[4, 9, 13]] = np.nan
    strided = x[::3]                         # rows 0, 3, …: NaN at 9 only
    assert _first_bad(strided, False) == (1, 3)
    assert _first_bad(np.arange(10), False) == (0, -1)   # int64: no NaN
    assert _first_bad(np.ascontiguousarray(strided), False) == (1, 3)


@pytest.mark.parametrize("token, good, bad", [
    ("f8[::1]", np.zeros(3), [np.zeros(6)[::2], np.zeros(3, dtype=np.int64), np.zeros((1, 3)),
                              [0.0, 0.0]]),
    ("f8[:,:,::1]", np.zeros((2, 3, 3)), [np.zeros((3, 3)), np.zeros((3, 3, 2)).transpose(0, 2, 1)]),
    ("i8[::1]", np.zeros(2, dtype=np.int64), [np.zeros(2), np.zeros(2, dtype=np.int32)]),
    ("i8", 3, [3.0, True, np.float64(1)]),
    ("f8", 0.5, [1, True, "x"]),
    ("b1", True, [1, 0.0]),
    ("UniTuple(i8,3)", (0, 1, np.int64(2)), [(0, 1), [0, 1, 2], (0, 1, 2.0)]),
])
def test_guard_checks(token, good, bad):
    check = guard._checker(token)
    assert check(good)
    for value in bad:
        assert not check(value), value


def test_spec_tokens_refused():
    for token in ("f8[:]", "f8[:,:]", "f4[::1]", "Tuple(f8)", "int"):
        with pytest.raises(ValueError, match="kernel spec"):
            guard.parse(token)


def test_stale_build_is_not_used(monkeypatch, tmp_path):
    """A stamp made for other sources, another CPU or another Python is refused, naming why."""
    from sinscli.compiled import build

    good = {"build_tag": compiled._build_tag(), "cpu": compiled.cpu_signature(),
            "sources": {m: "0" * 64 for m in build.KERNEL_MODULES}}
    for stamp, why in ((good, "changed since the build"),
                       ({**good, "cpu": "other"}, "another CPU"),
                       ({**good, "build_tag": "cpython-99"}, "not this Python")):
        path = tmp_path / "stamp.json"
        path.write_text(json.dumps(stamp))
        monkeypatch.setattr(compiled, "STAMP", path)
        monkeypatch.setattr(compiled, "_state", {})
        assert why in build.check()
    monkeypatch.setattr(compiled, "STAMP", tmp_path / "none.json")
    monkeypatch.setattr(compiled, "_state", {})
    assert "no ahead-of-time build" in build.check()


COMMAND = r"""
import sys
from sinscli.cli.main import cli
try:
    cli.main(sys.argv[1:], standalone_mode=False)
finally:
    print("NUMBA", "numba" in sys.modules, file=sys.stderr)
"""


@needs_build
@pytest.mark.slow
def test_commands_run_on_the_build_alone(tmp_path):
    """simulate, integrate (default columns, errors against truth), noise and a sweep in
    fresh processes with SINSCLI_KERNELS=aot (a fallback would raise): numba is never
    imported, so nothing is compiled or loaded from its cache on a first call."""
    env = {**os.environ, "SINSCLI_KERNELS": "aot"}
    rec, att = tmp_path / "rec.parquet", tmp_path / "att.parquet"
    commands = [
        ["simulate", "motion", "-c", str(REPO / "configs/thesis/fig4.yaml"), "--set",
         "duration=2", "--set", "sample_interval=0.0005", "--set", "gyro_kind=increment",
         "-o", str(rec), "-q"],
        ["integrate", str(rec), "-m", "SAKS3h4", "--initial", "truth", "-o", str(att), "-q"],
        ["integrate", str(rec), "-m", "bortz-picard-s3n4", "--initial", "truth", "-o",
         str(tmp_path / "b.parquet"), "-q"],
        ["simulate", "calibration", "-c", str(REPO / "configs/noise/static_mems.yaml"),
         "--seed", "1", "-o", str(tmp_path / "static.parquet"), "-q"],
        ["noise", str(tmp_path / "static.parquet"), "-o", str(tmp_path / "n.yaml"), "-q"],
        ["sweep-coning", "-c", str(REPO / "configs/thesis/fig5.yaml"), "-o",
         str(tmp_path / "sweep.parquet"), "-q"],
    ]
    for argv in commands:
        res = subprocess.run([sys.executable, "-c", COMMAND, *argv], capture_output=True,
                             text=True, env=env, cwd=tmp_path, timeout=300)
        assert res.returncode == 0, (argv, res.stderr[-2000:])
        assert "NUMBA False" in res.stderr, (argv, res.stderr[-2000:])


def test_make_rebuilds_when_any_kernel_source_changes():
    """The Makefile's KERNEL_SRCS (what make rebuilds the build on) names every module the
    builder compiles, and the builder's own files."""
    import re

    from sinscli.compiled import build

    text = (REPO / "Makefile").read_text()
    block = re.search(r"KERNEL_SRCS := (.*?)\n\n", text, re.S).group(1)
    listed = set(block.replace("\\", " ").split())
    wanted = {m.replace(".", "/") + ".py" for m in build.KERNEL_MODULES}
    wanted |= {f"sinscli/compiled/{f}.py" for f in ("__init__", "build", "guard")}
    assert listed == wanted


def test_the_alignment_study_uses_no_kernel(tmp_path):
    """mk/ch5.mk lets `align --study` run while the kernels are built (make -j2): it must
    not load any kernel module (it would compile them on numba's JIT meanwhile)."""
    script = (
        "import sys\n"
        "from sinscli.cli.main import cli\n"
        "cli.main(['align', '--study', '-c', sys.argv[1], '--seed', '1', '--set', 'runs=3',\n"
        "          '-o', sys.argv[2], '-q'], standalone_mode=False)\n"
        "import sinscli.compiled as c\n"
        "print('KERNEL MODULES', sorted({m for m, *_ in c.REGISTRY}))\n")
    res = subprocess.run([sys.executable, "-c", script, str(REPO / "configs/alignment/study.yaml"),
                          str(tmp_path / "a.yaml")], capture_output=True, text=True, cwd=REPO,
                         timeout=300)
    assert res.returncode == 0, res.stderr[-2000:]
    assert "KERNEL MODULES []" in res.stdout
    assert "| $(BASE)\n" in (REPO / "mk/ch5.mk").read_text()


@needs_build
@pytest.mark.slow
def test_a_fallback_compiles_the_helpers_it_calls():
    """A built kernel called with a strided array goes to the JIT, which must find numba
    dispatchers for the helpers it calls (here chain_dcm -> picard_kernel._is_identity, a
    plain function while the build serves): the same result as the build's, bit for bit."""
    from sinscli.integrators import kernels

    rng = np.random.default_rng(3)
    a = np.linalg.qr(rng.normal(size=(40, 3, 3)))[0]
    left = np.linalg.qr(rng.normal(size=(3, 3)))[0]
    built = kernels.chain_dcm(np.eye(3), np.ascontiguousarray(a), np.ascontiguousarray(left))
    strided = np.zeros((40, 3, 6))
    strided[:, :, ::2] = a
    jit = kernels.chain_dcm(np.eye(3), strided[:, :, ::2], np.ascontiguousarray(left))
    assert np.array_equal(built, jit)


def test_a_bad_kernels_setting_is_one_clear_line(tmp_path):
    rec = tmp_path / "r.parquet"
    env = {**os.environ, "SINSCLI_KERNELS": "fast"}
    res = subprocess.run([sys.executable, "-m", "sinscli", "simulate", "motion", "--set",
                          "duration=0.1", "-o", str(rec), "-q"], capture_output=True, text=True,
                         env=env, cwd=tmp_path, timeout=120)
    assert res.returncode == 1
    assert res.stderr.strip().splitlines() == [
        "Error: SINSCLI_KERNELS='fast': use auto, jit or aot (or leave it unset)"]
    assert not rec.exists()
