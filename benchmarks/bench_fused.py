"""The attitude output columns: the fused numba pass against the numpy path.

Prints updates per second (median of repeats, JIT compilation excluded by a warm-up) for the
default columns of `sinscli integrate` with truth (q0..q3, yaw, pitch, roll, err_yaw,
err_pitch, err_roll, err_angle) on K = 2.4e6 updates of a smooth attitude history with a
Poisson method's non-orthonormality (~1e-9): :func:`sinscli.stream.fused.attitude_outputs`
(one core, ``out`` reused) against ``attitude_columns`` + ``error_columns`` (numpy; the
true DCMs built beforehand, outside the timing), their ratio and the largest deviation
between the two. Target (issue): well above 2e7 updates/s. Never asserts timings.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))  # benchmarks/ is no package
from timing import median_seconds  # noqa: E402

K = 2_400_000
DEFAULT = ("q0", "q1", "q2", "q3", "yaw", "pitch", "roll", "err_yaw", "err_pitch", "err_roll",
           "err_angle")


def history(k: int, seed: int = 0):
    """(c (k, 3, 3), truth_q (k, 4)): a tumbling, coning attitude at 1 ms steps, perturbed
    by 1e-9 (non-orthonormal), and a truth 1e-5 rad away."""
    from scipy.spatial.transform import Rotation

    rng = np.random.default_rng(seed)
    t = 1e-3 * np.arange(k)
    rot = Rotation.from_rotvec(np.stack([0.3 * np.sin(t), 0.2 * np.cos(0.7 * t), 0.5 * t], 1))
    c = rot.as_matrix()
    c += 1e-9 * np.einsum("kij,kjl->kil", c, rng.standard_normal((k, 3, 3)))
    truth = rot * Rotation.from_rotvec(1e-5 * rng.standard_normal((k, 3)))
    return c, truth.as_quat()[:, [3, 0, 1, 2]]


def main() -> None:
    from sinscli.attitude import dcm_from_quat
    from sinscli.integrators.attitude_table import attitude_columns, error_columns
    from sinscli.stream.fused import attitude_outputs

    c, tq = history(K)
    conv = "enu-rfu"
    out = np.empty((len(DEFAULT), K))
    attitude_outputs(c[:8], conv, DEFAULT, truth_q=tq[:8])          # compile / load cache
    fused = median_seconds(lambda: attitude_outputs(c, conv, DEFAULT, truth_q=tq, out=out), 5)
    got = attitude_outputs(c, conv, DEFAULT, truth_q=tq, out=out)

    c_true = dcm_from_quat(tq)
    t = np.arange(K) * 1e-3
    ref = {}

    def numpy_path():
        cols = attitude_columns(t, c, conv, None, dcm=False)
        cols.update(error_columns(cols, c_true, conv))
        ref.update(cols)

    base = median_seconds(numpy_path, 3)
    dev = max(float(np.max(np.abs(np.angle(np.exp(1j * (got[n] - ref[n])))))) for n in DEFAULT)
    print(f"K = {K:.2e} updates, columns: {', '.join(DEFAULT)}")
    print(f"{'numpy (attitude_columns + error_columns)':<44} {K / base:12.3e} updates/s  "
          f"({base:.2f} s, baseline)")
    print(f"{'fused (sinscli.stream.fused, 1 core)':<44} {K / fused:12.3e} updates/s  "
          f"({fused:.3f} s, {base / fused:.1f}× the numpy path)")
    print(f"largest deviation between the two over all columns: {dev:.2e}")

    c_rand, tq_rand = history(K // 4, seed=1)
    from scipy.spatial.transform import Rotation

    turn = Rotation.random(K // 4, random_state=2).as_matrix()       # scattered attitudes
    c_rand = turn @ c_rand
    tq_rand = (Rotation.from_matrix(turn) * Rotation.from_quat(tq_rand[:, [1, 2, 3, 0]]))
    tq_rand = tq_rand.as_quat()[:, [3, 0, 1, 2]]
    out = np.empty((len(DEFAULT), K // 4))
    rand = median_seconds(lambda: attitude_outputs(c_rand, conv, DEFAULT, truth_q=tq_rand, out=out), 5)
    print(f"{'fused, random attitudes (branches unpredictable)':<44} {K // 4 / rand:12.3e} "
          "updates/s")
