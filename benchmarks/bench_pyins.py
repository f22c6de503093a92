"""pyins (PyPI ``python-ins`` 1.0.1) on a short sinscli record: wall time and peak memory.

Makes a 60 s, 2 kHz coning record (``sinscli simulate motion``, Fig. 4 motion, gyro
increments) in a temporary folder and runs pyins on it through
``peers.pyins_peer.measure_pyins`` (pyins in its own venv, ``build/bench/pyins-venv``,
installed on first use; skipped with a message when it cannot be installed). Prints the
figures and the attitude check against the record's truth; asserts no timing.
Alone: ``.venv/bin/python benchmarks/run.py pyins``.
"""

from __future__ import annotations

import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
REPO = HERE.parent
DURATION_S = 60
SAMPLE_INTERVAL_S = 0.0005
REPEATS = 3


def make_record(path: Path, duration: float = DURATION_S) -> None:
    """A coning record of ``duration`` s at 2 kHz, made by the sinscli CLI."""
    subprocess.run([sys.executable, "-m", "sinscli", "simulate", "motion", "-q",
                    "-c", str(REPO / "configs" / "thesis" / "fig4.yaml"),
                    "--set", f"duration={duration}",
                    "--set", f"sample_interval={SAMPLE_INTERVAL_S}",
                    "--set", "gyro_kind=increment", "-o", str(path)], check=True)


def main() -> None:
    if str(HERE) not in sys.path:
        sys.path.insert(0, str(HERE))
    from peers.pyins_peer import measure_pyins

    with tempfile.TemporaryDirectory(prefix="bench-pyins-") as tmp:
        record = Path(tmp) / "record.parquet"
        make_record(record)
        result = measure_pyins(record, Path(tmp) / "pyins.parquet", repeats=REPEATS)
    if isinstance(result, str):
        print(f"pyins skipped: {result}")
        return
    n = result["samples"]
    ph = result["phases"]
    print(f"pyins {result['version']} on {DURATION_S} s at {1 / SAMPLE_INTERVAL_S:g} Hz "
          f"({n} samples), median of {REPEATS} runs, whole process (Parquet in and out):")
    print(f"  wall {result['seconds']:.2f} s, peak RSS {result['peak_rss_mb']:.0f} MiB "
          f"(runs: {', '.join(f'{w:.2f}' for w in result['walls'])} s)")
    print("  phases: " + ", ".join(f"{k[:-2]} {v:.2f} s" for k, v in ph.items()))
    print(f"  pyins itself (increments + integrate, JIT excluded): "
          f"{n / ph['pyins_s']:.3e} samples/s")
    check = result["attitude_check"]
    if "max_rad" in check:
        print(f"  attitude vs truth at {check['points']} points: max {check['max_rad']:.2e} "
              f"rad, end {check['end_rad']:.2e} rad")
    print("  end position departure NED (m): "
          + ", ".join(f"{v:.2g}" for v in check["end_position_ned_m"]))


if __name__ == "__main__":
    main()
