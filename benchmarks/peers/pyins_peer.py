"""pyins (PyPI ``python-ins`` 1.0.1) as a benchmark peer of ``sinscli integrate``.

:func:`measure_pyins` runs ``pyins_run.py`` (beside this file) on a sinscli IMU record in
pyins's own virtual environment, ``build/bench/pyins-venv`` (git-ignored through
``build/``), which it creates once and reuses while its pyins imports. It measures each
run as a child process: wall time around it and the peak resident set size of that child
alone (``os.wait4``'s rusage, so figures of other children of this process do not leak in).

Standalone on purpose: standard library only, no sinscli import, so any benchmark may load
it by path or as ``peers.pyins_peer``.
"""

from __future__ import annotations

import contextlib
import json
import os
import shutil
import signal
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[1]
VENV = REPO / "build" / "bench" / "pyins-venv"
RUNNER = HERE / "pyins_run.py"
PYINS_VERSION = "1.0.1"
#: what ``pip install python-ins==1.0.1 numpy pandas pyarrow`` resolved to for Python 3.11
#: when this peer was written; if that set cannot be installed, the unpinned one is tried
PINNED = [f"python-ins=={PYINS_VERSION}", "numpy==2.4.6", "pandas==3.1.2", "pyarrow==26.0.1",
          "numba==0.68.1", "llvmlite==0.50.0", "scipy==1.17.1"]
UNPINNED = [f"python-ins=={PYINS_VERSION}", "numpy", "pandas", "pyarrow"]
INSTALL_TIMEOUT_S = 900
READY = ".sinscli-bench-ready"          # written last: a venv without it is half-made
PROBE = ("import json, importlib.metadata as m, numpy, pandas, pyarrow, pyins.strapdown; "
         "print(json.dumps({n: m.version(n) for n in "
         "('python-ins', 'numpy', 'pandas', 'pyarrow', 'numba', 'scipy')}))")


def _python(venv: Path) -> Path:
    return venv / ("Scripts/python.exe" if os.name == "nt" else "bin/python")


def _probe(venv: Path) -> dict | None:
    """Versions in ``venv`` if it is complete and its pyins imports, else None."""
    py = _python(venv)
    if not (venv / READY).is_file() or not py.exists():
        return None
    try:
        out = subprocess.run([str(py), "-c", PROBE], capture_output=True, text=True,
                             timeout=120, check=True).stdout
        versions = json.loads(out.strip().splitlines()[-1])
    except (OSError, subprocess.SubprocessError, ValueError, IndexError):
        return None
    return versions if versions.get("python-ins") == PYINS_VERSION else None


def _last_line(text: str) -> str:
    lines = [ln.strip() for ln in (text or "").splitlines()
             if ln.strip() and not ln.startswith("WARNING: Location")]
    errors = [ln for ln in lines if ln.startswith("ERROR")]
    return (errors or lines or ["no output"])[-1][:300]


def _pip_install(py: Path, requirements: list[str], deadline: float) -> str | None:
    """None on success, else a one-line reason."""
    left = deadline - time.monotonic()
    if left <= 0:
        return "install time-out"
    cmd = [str(py), "-m", "pip", "install", "--quiet", "--disable-pip-version-check",
           "--no-input", "--timeout", "30", "--retries", "2", *requirements]
    try:
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=left,
                           stdin=subprocess.DEVNULL)
    except subprocess.TimeoutExpired:
        return f"pip install timed out after {INSTALL_TIMEOUT_S} s"
    except OSError as e:
        return f"pip could not run: {e}"
    return None if r.returncode == 0 else f"pip failed: {_last_line(r.stderr)}"


@contextlib.contextmanager
def _lock(path: Path):
    """An exclusive lock on ``path`` (one venv builder at a time), where fcntl exists."""
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w") as f:
        try:
            import fcntl
        except ImportError:                     # not POSIX: no lock
            yield
            return
        fcntl.flock(f, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(f, fcntl.LOCK_UN)


def ensure_venv(venv: Path | None = None, quiet: bool = False) -> dict | str:
    """pyins's environment: its package versions, or a one-line reason it cannot be had.

    Reused when complete and its pyins imports; otherwise (re)made from scratch: a venv of
    this interpreter, then the pinned requirements (the unpinned ones if those fail).
    """
    venv = VENV if venv is None else Path(venv)
    versions = _probe(venv)
    if versions:
        return versions
    with _lock(venv.parent / ".pyins-venv.lock"):
        versions = _probe(venv)                  # another process may have made it
        if versions:
            return versions
        if not quiet:
            print(f"pyins peer: installing python-ins=={PYINS_VERSION} into {venv} ...",
                  flush=True)
        shutil.rmtree(venv, ignore_errors=True)
        deadline = time.monotonic() + INSTALL_TIMEOUT_S
        try:
            subprocess.run([sys.executable, "-m", "venv", str(venv)], capture_output=True,
                           text=True, timeout=300, check=True)
        except subprocess.CalledProcessError as e:
            shutil.rmtree(venv, ignore_errors=True)
            return f"cannot create a venv: {_last_line(e.stderr)}"
        except (OSError, subprocess.TimeoutExpired) as e:
            shutil.rmtree(venv, ignore_errors=True)
            return f"cannot create a venv: {e}"
        py = _python(venv)
        reason = _pip_install(py, PINNED, deadline)
        if reason is not None:
            unpinned = _pip_install(py, UNPINNED, deadline)
            if unpinned is not None:
                shutil.rmtree(venv, ignore_errors=True)
                return f"python-ins=={PYINS_VERSION} cannot be installed ({unpinned})"
        (venv / READY).write_text(" ".join(PINNED if reason is None else UNPINNED) + "\n")
        versions = _probe(venv)
        if not versions:
            shutil.rmtree(venv, ignore_errors=True)
            return f"python-ins=={PYINS_VERSION} installed but pyins does not import"
        return versions


def _run_child(cmd: list[str], timeout: float, log: Path) -> tuple[int, float, float]:
    """Run ``cmd``; its exit code, wall seconds and peak RSS (MB) of that child alone."""
    with open(log, "w") as out:
        t0 = time.perf_counter()
        proc = subprocess.Popen(cmd, stdout=out, stderr=subprocess.STDOUT,
                                stdin=subprocess.DEVNULL)
        timer = threading.Timer(timeout, lambda: proc.send_signal(signal.SIGKILL))
        timer.start()
        try:
            _, status, usage = os.wait4(proc.pid, 0)
        finally:
            timer.cancel()
        wall = time.perf_counter() - t0
    proc.returncode = os.waitstatus_to_exitcode(status)   # reaped here, not by Popen
    scale = 1 / 1024 if sys.platform != "darwin" else 1 / 2 ** 20   # ru_maxrss: KiB / B
    return proc.returncode, wall, usage.ru_maxrss * scale


def measure_pyins(record: Path, output: Path, repeats: int = 1, *,
                  extra_args: tuple[str, ...] = (), timeout: float = 1800.0,
                  venv: Path | None = None) -> dict | str:
    """Wall time and peak memory of pyins integrating ``record`` into ``output``.

    Each repeat is one child process: read the sinscli Parquet, build pyins's input
    (FRD axes, Earth rate injected: see ``pyins_run.py``), numba compile,
    ``compute_increments_from_imu`` + ``Integrator.integrate`` over the whole record,
    write pyins's trajectory Parquet, check its attitude against the record's truth.

    Returns ``{"seconds": median wall s, "peak_rss_mb": max over repeats, "version":
    pyins version, "attitude_check": {...}, "phases": {...} (of the median run),
    "samples": n, "walls": [...], "versions": {...}}``, or a one-line reason string when
    pyins cannot be installed or its run fails; never raises for those. ``peak_rss_mb`` is
    in MiB (ru_maxrss / 1024). ``extra_args`` go to ``pyins_run.py`` (e.g.
    ``("--earth-rate", "off")``); ``venv`` overrides ``build/bench/pyins-venv``.
    """
    record, output = Path(record), Path(output)
    venv = VENV if venv is None else Path(venv)
    try:
        versions = ensure_venv(venv)
    except OSError as e:                         # e.g. build/ not writable
        return f"cannot prepare pyins's venv {venv}: {e}"
    if isinstance(versions, str):
        return versions
    if not record.is_file():
        return f"no record {record}"
    runs = []
    with tempfile.TemporaryDirectory(prefix="pyins-peer-") as tmp:
        for i in range(max(1, repeats)):
            summary = Path(tmp) / f"summary{i}.json"
            log = Path(tmp) / f"log{i}.txt"
            cmd = [str(_python(venv)), str(RUNNER), str(record), str(output),
                   "--json", str(summary), *extra_args]
            try:
                code, wall, rss = _run_child(cmd, timeout, log)
            except OSError as e:
                return f"pyins run could not start: {e}"
            if code != 0 or not summary.is_file():
                why = "killed at the time-out" if code == -signal.SIGKILL else f"exit {code}"
                return f"pyins run failed ({why}): {_last_line(log.read_text())}"
            runs.append((wall, rss, json.loads(summary.read_text())))
    walls = [w for w, _, _ in runs]
    median = statistics.median(walls)
    _, _, info = min(runs, key=lambda r: abs(r[0] - median))
    return {"seconds": median, "peak_rss_mb": max(r for _, r, _ in runs),
            "version": versions["python-ins"], "attitude_check": info["attitude_check"],
            "phases": info["phases"], "samples": info["samples"], "walls": walls,
            "versions": info["versions"]}
