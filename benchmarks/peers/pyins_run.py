"""Integrate a sinscli IMU record with pyins (PyPI ``python-ins``) and check the result.

Standalone: runs in pyins's own environment and imports only pyins, numpy, pandas and
pyarrow (never sinscli). Used by ``benchmarks/peers/pyins_peer.py``; by hand::

    build/bench/pyins-venv/bin/python benchmarks/peers/pyins_run.py REC.parquet OUT.parquet

What pyins computes
-------------------
pyins's ``strapdown.Integrator`` is a full strapdown INS, not an attitude integrator. Per
IMU step it (1) turns the raw increments into a rotation vector with a coning correction
and a velocity increment with sculling and rotation corrections
(``compute_increments_from_imu``: one previous sample, linear-rate model); (2) rotates the
body attitude by that vector and the North-East-Down navigation frame by Earth's rate plus
the transport rate (both exact rotation-vector exponentials); (3) integrates velocity in
NED with the Coriolis terms and the WGS-84 normal gravity (with altitude unless
``--no-altitude``); (4) integrates latitude, longitude and altitude (trapezoid); then it
converts every attitude matrix to roll, pitch, heading (scipy) and keeps the whole
trajectory (9 columns per sample) as a pandas DataFrame. sinscli ``integrate`` computes
only (2)'s body rotation. So pyins does more work per sample, and the benchmark says so.

Convention mapping (sinscli ``enu-rfu`` -> pyins)
--------------------------------------------------
* sinscli: reference ENU (x East, y North, z Up), body RFU (x right, y forward, z up);
  ``truth_q`` is scalar-first Hamilton, the rotation of C with v_ref = C v_body.
* pyins: navigation frame NED, ``mat_nb`` with v_n = mat_nb v_b, and
  mat_nb = R_z(heading) R_y(pitch) R_x(roll) (degrees), so its body is FRD
  (x forward, y right, z down).
* Both changes of axes are the same proper rotation M = [[0,1,0],[1,0,0],[0,0,-1]]
  (N = y, E = x, D = -z; F = y, R = x, D = -z): body vectors (gyro, accel) map as
  v_FRD = M v_RFU = (y, x, -z) and the attitude as mat_nb = M C M.
* Gyro increments (rad over [t_k - h, t_k], row time t_k = interval's end) go in as
  pyins ``sensor_type='increment'``. pyins needs one extra "before" sample (its coning
  and sculling corrections use the previous increment); it is a copy of the first sample
  at t0 = t_0 - h, which adds no correction to the first step (a cross product of equal
  vectors). The initial attitude is ``truth_initial_q`` (the truth at t0).
  Rate records (row k = rate at t_k) go in as ``sensor_type='rate'`` starting at t_0.
* The record's specific force (m/s^2 at t_k) becomes pyins's velocity increment over
  [t_k - h, t_k] by the trapezoid rule (the value at t0 is the truth's gravity at t0) for
  increment records; rate records pass it as is.
* Position: latitude from the record (``config.motion.latitude`` or ``latitude_rad``, or
  ``--latitude-deg``), longitude 0, altitude 0; velocity 0 (the sinscli motions are
  rotations about a fixed point).

Earth's rate (``--earth-rate``)
-------------------------------
A ``simulate motion`` record is rotation relative to a non-rotating ENU frame: its gyros
hold no Earth rate, while pyins's NED frame turns with the Earth (15 deg an hour). With
``inject`` (the default) the record is read as the same motion relative to the local
level frame of a site fixed on the Earth at the record's latitude, which is what an IMU
there measures: the body-frame Earth rate C^T w_ie (w_ie = Omega (0, cos lat, sin lat) in
ENU, C from ``truth_q``) is added to every gyro increment (trapezoid over the interval;
gyro increments are integrals of the rate, so they add exactly up to that rule's h^3
term). The specific force is already the site's (normal gravity along Up). pyins's
attitude should then equal the truth up to its algorithm's errors. With ``off`` the
record goes in unchanged and pyins's attitude departs from the truth by about the
Earth's rotation since the start (and the tilt that follows disturbs velocity and
position), which the check prints as it is.

The check compares pyins's attitude with the truth (mapped to NED/FRD) at ``--points``
evenly spaced rows and the last one, as the angle of C_pyins C_truth^T and its NED
components; it also prints pyins's final position and velocity departure from the start.
A summary JSON (``--json FILE``) holds phase times, versions and the check.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq
from pyins import earth, transform
from pyins.strapdown import Integrator, compute_increments_from_imu
from pyins.util import ACCEL_COLS, GYRO_COLS, TRAJECTORY_COLS

#: ENU -> NED and RFU -> FRD (the same matrix; symmetric, its own inverse, det +1)
M = np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])
GYRO = ["gyro_x", "gyro_y", "gyro_z"]
ACCEL = ["accel_x", "accel_y", "accel_z"]
TRUTH = ["truth_q0", "truth_q1", "truth_q2", "truth_q3"]


def quat_to_dcm(q: np.ndarray) -> np.ndarray:
    """Scalar-first Hamilton unit quaternions (n, 4) -> C (n, 3, 3), v_ref = C v_body."""
    q = np.atleast_2d(q)
    q = q / np.linalg.norm(q, axis=1, keepdims=True)
    w, x, y, z = q.T
    return np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
        np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
        np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1),
    ], -2)


def to_body(q, v_ref: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """C^T v_ref, as three component arrays, for the unit quaternions ``q`` (a sequence of
    the four component arrays, or an (n, 4) array) and one reference vector."""
    w, x, y, z = (np.asarray(c, float) for c in (q.T if isinstance(q, np.ndarray) else q))
    a, b, c = v_ref
    # v_b = v - 2 w (u x v) + 2 u x (u x v), u = (x, y, z): the conjugate's rotation
    c0, c1, c2 = y * c - z * b, z * a - x * c, x * b - y * a
    return (a - 2 * w * c0 + 2 * (y * c2 - z * c1),
            b - 2 * w * c1 + 2 * (z * c0 - x * c2),
            c - 2 * w * c2 + 2 * (x * c1 - y * c0))


def rotation_angle(e: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Angle (rad) and rotation vector (n, 3) of rotation matrices ``e`` (n, 3, 3)."""
    s = 0.5 * np.stack([e[:, 2, 1] - e[:, 1, 2], e[:, 0, 2] - e[:, 2, 0],
                        e[:, 1, 0] - e[:, 0, 1]], -1)
    sin = np.linalg.norm(s, axis=1)
    angle = np.arctan2(sin, 0.5 * (np.trace(e, axis1=1, axis2=2) - 1.0))
    scale = np.divide(angle, sin, out=np.ones_like(angle), where=sin > 0)
    return angle, s * scale[:, None]


def read_record(path: Path, latitude_deg: float | None):
    table = pq.read_table(path)
    raw = (table.schema.metadata or {}).get(b"sinscli")
    if raw is None:
        sys.exit(f"{path}: no sinscli metadata (key b'sinscli'); not a sinscli IMU record")
    meta = json.loads(raw)
    if meta.get("frame", "enu-rfu") != "enu-rfu":
        sys.exit(f"{path}: frame {meta.get('frame')!r}; this script maps 'enu-rfu' only")
    if meta.get("accel_kind", "specific_force") != "specific_force":
        sys.exit(f"{path}: accel_kind {meta.get('accel_kind')!r}; expected 'specific_force'")
    kind = meta.get("gyro_kind")
    if kind not in ("increment", "rate"):
        sys.exit(f"{path}: gyro_kind {kind!r}; expected 'increment' or 'rate'")
    if latitude_deg is None:
        lat = meta.get("latitude_rad", (meta.get("config") or {}).get("motion", {})
                       .get("latitude"))
        if lat is None:
            sys.exit(f"{path}: no latitude in the metadata; pass --latitude-deg")
        latitude_deg = float(np.rad2deg(lat))
    cols = {name: table.column(name).to_numpy() for name in ["t", *GYRO, *ACCEL]}
    truth = ([table.column(c).to_numpy() for c in TRUTH]
             if all(c in table.column_names for c in TRUTH) else None)
    del table
    h = float(meta.get("sample_interval_s", np.median(np.diff(cols["t"][:1000]))))
    q0 = meta.get("truth_initial_q")
    return cols, truth, np.asarray(q0, float) if q0 is not None else None, kind, h, \
        latitude_deg, meta


def prepare(cols, truth, q0, kind, h, latitude_deg, earth_rate):
    """pyins's Imu DataFrame (FRD axes, with the "before" row for increments) and its
    initial Pva (named by its time t0)."""
    t = cols["t"]
    first = 1 if kind == "increment" else 0
    if kind == "increment" and q0 is None:
        sys.exit("an increment record needs truth_initial_q (the attitude at t0)")
    if earth_rate == "inject" and truth is None:
        sys.exit("--earth-rate inject needs the truth_q columns")
    q_start = q0 if kind == "increment" or truth is None else np.array([c[0] for c in truth])
    lat = np.deg2rad(latitude_deg)
    w_ie = earth.RATE * np.array([0.0, np.cos(lat), np.sin(lat)])       # ENU, rad/s
    w_b = to_body(truth, w_ie) if earth_rate == "inject" else None     # RFU, rad/s
    if first:
        w_b0 = [float(v[0]) for v in to_body(q0[None], w_ie)]
        f = np.array([cols[c][0] for c in ACCEL])                    # gravity only: at t0
        f0 = [float(v[0]) for v in to_body(q0[None], np.array([0.0, 0.0, np.linalg.norm(f)]))]
    data = np.empty((len(t) + first, 6))
    body = data[first:]
    half = 0.5 * h
    for j, (i, sign) in enumerate(((1, 1.0), (0, 1.0), (2, -1.0))):   # FRD = (y, x, -z)
        gyro, accel = cols[GYRO[i]], cols[ACCEL[i]]
        np.multiply(gyro, sign, out=body[:, j])
        if kind == "increment":
            if w_b is not None:                   # trapezoid over [t_k - h, t_k]
                body[1:, j] += (sign * half) * (w_b[i][1:] + w_b[i][:-1])
                body[0, j] += sign * half * (w_b[i][0] + w_b0[i])
            body[1:, 3 + j] = (sign * half) * (accel[1:] + accel[:-1])
            body[0, 3 + j] = sign * half * (accel[0] + f0[i])
        else:
            if w_b is not None:
                body[:, j] += sign * w_b[i]
            np.multiply(accel, sign, out=body[:, 3 + j])
    del w_b
    if first:
        data[0] = data[1]                       # pyins's "before" sample (see docstring)
        index, t0 = np.concatenate([[t[0] - h], t]), float(t[0] - h)
    else:
        index, t0 = t, float(t[0])
    imu = pd.DataFrame(data, index=pd.Index(index, name="time"),
                       columns=GYRO_COLS + ACCEL_COLS, copy=False)
    rph0 = transform.mat_to_rph(M @ quat_to_dcm(q_start)[0] @ M)
    pva = pd.Series([latitude_deg, 0.0, 0.0, 0.0, 0.0, 0.0, *rph0], index=TRAJECTORY_COLS,
                    name=t0)
    return imu, pva


def check_rows(n: int, points: int) -> np.ndarray:
    """Row numbers of the attitude check: ``points`` evenly spaced, the last included."""
    return np.unique(np.r_[np.linspace(0, n - 1, max(points, 1)).round().astype(int), n - 1])


def check(trajectory: pd.DataFrame, times: np.ndarray, truth: np.ndarray | None,
          pva: pd.Series) -> dict:
    """pyins's attitude against ``truth`` (quaternions at ``times``), and its end state."""
    out = {}
    if truth is not None:
        ours = trajectory.loc[times, ["roll", "pitch", "heading"]].to_numpy()
        c_p = transform.mat_from_rph(ours)
        c_t = M @ quat_to_dcm(truth) @ M
        angle, vec = rotation_angle(c_p @ np.transpose(c_t, (0, 2, 1)))
        out = {
            "points": len(times),
            "times_s": times.tolist(),
            "angle_rad": angle.tolist(),
            "max_rad": float(angle.max()),
            "end_rad": float(angle[-1]),
            "end_ned_rad": vec[-1].tolist(),
            "earth_rotation_at_end_rad": float(earth.RATE * (times[-1] - pva.name)),
        }
    last = trajectory.iloc[-1]
    dr = transform.compute_lla_difference(last[["lat", "lon", "alt"]].to_numpy(float),
                                          pva[["lat", "lon", "alt"]].to_numpy(float))
    out["end_position_ned_m"] = dr.tolist()
    out["end_velocity_ned_mps"] = last[["VN", "VE", "VD"]].to_numpy(float).tolist()
    return out


def write_trajectory(trajectory: pd.DataFrame, output: Path, info: dict) -> None:
    table = pa.Table.from_pandas(trajectory, preserve_index=True)
    table = table.replace_schema_metadata({**(table.schema.metadata or {}),
                                           b"pyins_run": json.dumps(info).encode()})
    output.parent.mkdir(parents=True, exist_ok=True)
    tmp = output.with_name(f".{output.name}.tmp-{os.getpid()}")
    try:
        pq.write_table(table, tmp)
        os.replace(tmp, output)
    finally:
        tmp.unlink(missing_ok=True)


def _versions() -> dict:
    out = {}
    for name in ("python-ins", "numpy", "pandas", "pyarrow", "numba", "scipy"):
        try:
            out[name] = version(name)
        except PackageNotFoundError:
            out[name] = None
    out["python"] = sys.version.split()[0]
    return out


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("record", type=Path, help="sinscli IMU Parquet (frame enu-rfu)")
    p.add_argument("output", type=Path, help="pyins trajectory Parquet to write")
    p.add_argument("--earth-rate", choices=("inject", "off"), default="inject")
    p.add_argument("--latitude-deg", type=float, default=None)
    p.add_argument("--no-altitude", action="store_true",
                   help="pyins with_altitude=False (vertical channel held)")
    p.add_argument("--points", type=int, default=7, help="rows of the attitude check")
    p.add_argument("--json", type=Path, default=None, help="write the summary here")
    args = p.parse_args(argv)

    phases = {}
    t_start = time.perf_counter()
    cols, truth, q0, kind, h, lat_deg, meta = read_record(args.record, args.latitude_deg)
    phases["read_s"] = time.perf_counter() - t_start
    t = cols["t"]

    tic = time.perf_counter()
    imu, pva = prepare(cols, truth, q0, kind, h, lat_deg, args.earth_rate)
    del cols
    rows = check_rows(len(t), args.points)
    times = t[rows]
    truth = (np.stack([c[rows] for c in truth], -1)          # only what the check reads
             if truth is not None else None)
    phases["prepare_s"] = time.perf_counter() - tic

    tic = time.perf_counter()                    # numba compiles pyins's loop on first use
    warm = Integrator(pva, with_altitude=not args.no_altitude)
    warm.integrate(compute_increments_from_imu(imu.iloc[:3], kind))
    del warm
    phases["jit_s"] = time.perf_counter() - tic

    tic = time.perf_counter()
    increments = compute_increments_from_imu(imu, kind)
    phases["increments_s"] = time.perf_counter() - tic
    del imu
    tic = time.perf_counter()
    integrator = Integrator(pva, with_altitude=not args.no_altitude)
    integrator.integrate(increments)
    trajectory = integrator.trajectory
    phases["integrate_s"] = time.perf_counter() - tic
    del increments

    info = {"record": str(args.record), "samples": int(len(t)), "gyro_kind": kind,
            "sample_interval_s": h, "latitude_deg": lat_deg, "earth_rate": args.earth_rate,
            "with_altitude": not args.no_altitude, "versions": _versions(),
            "mapping": "NED = M ENU, FRD = M RFU, M = [[0,1,0],[1,0,0],[0,0,-1]]"}
    tic = time.perf_counter()
    write_trajectory(trajectory, args.output, info)
    phases["write_s"] = time.perf_counter() - tic

    tic = time.perf_counter()
    result = check(trajectory, times, truth, pva)
    phases["check_s"] = time.perf_counter() - tic
    phases["pyins_s"] = phases["increments_s"] + phases["integrate_s"]
    phases["total_s"] = time.perf_counter() - t_start
    info.update(phases=phases, attitude_check=result, rows_out=int(len(trajectory)))

    print(f"pyins {info['versions']['python-ins']}: {len(t)} samples "
          f"({kind}, h = {h:g} s, lat {lat_deg:.4f} deg, Earth rate {args.earth_rate})")
    print("  " + ", ".join(f"{k[:-2]} {v:.2f} s" for k, v in phases.items()))
    if "max_rad" in result:
        print(f"  attitude vs truth at {result['points']} points: max "
              f"{result['max_rad']:.3e} rad, end {result['end_rad']:.3e} rad "
              f"(NED {', '.join(f'{v:.2e}' for v in result['end_ned_rad'])}); Earth turned "
              f"{result['earth_rotation_at_end_rad']:.3e} rad meanwhile")
    print("  end position departure NED (m): "
          + ", ".join(f"{v:.3g}" for v in result["end_position_ned_m"])
          + "; velocity (m/s): " + ", ".join(f"{v:.3g}" for v in result["end_velocity_ned_mps"]))
    if args.json:
        args.json.write_text(json.dumps(info, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
