"""Reference attitude columns (another system's attitude, e.g. motion capture) stored as
ref_q0..ref_q3: quaternions in scalar-last and scalar-first order, Euler angles in
intrinsic and extrinsic sequences, the inverse direction and another frame convention,
all converted to sinscli's convention (sinscli/attitude/conventions.py: C body ->
reference, v_ref = C v_body, scalar-first Hamilton quaternion).

The independent reference is scipy.spatial.transform.Rotation (its as_matrix is the
active rotation, v_ref = R v_body, the same meaning as sinscli's C); the frame change is
checked by physical axes (the body's forward and up axes seen in the reference frame) and
by aerospace angles read as sinscli's enu-rfu angles (heading = -yaw, pitch and roll
alike)."""

from pathlib import Path

import numpy as np
import pytest
import yaml
from scipy.spatial.transform import Rotation

from sinscli.attitude import dcm_from_quat, euler_from_dcm
from sinscli.calibration.session import import_schedule
from sinscli.errors import ArtefactError, ConfigError
from sinscli.io.schemas import REF_Q
from sinscli.recordings import importer


def import_recording(*args, **kwargs):
    """The importer as ``sinscli import`` calls it: with the calibration\'s reader of
    the schedule a mapping names."""
    return importer.import_recording(*args, resolve_schedule=import_schedule, **kwargs)

REPO = Path(__file__).resolve().parents[1]
CSV = REPO / "configs" / "real" / "example_ferraris_session.csv"
LINES = CSV.read_text().splitlines()
N = 300
ROT = Rotation.random(N, random_state=7)


def record(tmp_path, ref_cols: dict, reference: dict, name="ref"):
    """The first N rows of the real session with reference columns beside them."""
    names = list(ref_cols)
    body = [LINES[0] + "," + ",".join(names)]
    for k in range(N):
        cells = ["" if np.isnan(ref_cols[c][k]) else repr(float(ref_cols[c][k])) for c in names]
        body.append(LINES[1 + k] + "," + ",".join(cells))
    csv = tmp_path / f"{name}.csv"
    csv.write_text("\n".join(body) + "\n")
    m = tmp_path / f"{name}.yaml"
    m.write_text(yaml.safe_dump({
        "columns": {"gyro": ["gyr_x", "gyr_y", "gyr_z"], "accel": ["acc_x", "acc_y", "acc_z"]},
        "gyro_unit": "deg/s", "sample_rate_hz": 102.4,
        "reference": {"columns": names, **reference}}))
    return csv, m


def ref_q(tmp_path, ref_cols, reference, name="ref"):
    (one,) = import_recording(*record(tmp_path, ref_cols, reference, name))
    return one.data[list(REF_Q)].to_numpy(), one.meta


def test_scalar_last_quaternion_as_scipy_gives_it(tmp_path):
    q = ROT.as_quat()                                         # x, y, z, w
    q, meta = ref_q(tmp_path, {"qx": q[:, 0], "qy": q[:, 1], "qz": q[:, 2], "qw": q[:, 3]},
                    {"order": "scalar_last"})
    assert np.allclose(dcm_from_quat(q), ROT.as_matrix(), atol=1e-13)
    want = ROT.as_quat(scalar_first=True)
    assert np.allclose(q, want * np.sign(want[:, :1]), atol=1e-13)      # sign: q0 >= 0
    assert (q[:, 0] >= 0).all() and meta["reference"]["order"] == "scalar_last"


def test_scalar_first_quaternion_and_missing_fixes(tmp_path):
    q = ROT.as_quat(scalar_first=True) * 1.004                # slightly off unit: normalised
    q[5:9] = np.nan                                           # the reference lost the body
    cols = {f"q{j}": q[:, j] for j in range(4)}
    cols["q2"][40] = np.nan                                   # one component missing
    out, meta = ref_q(tmp_path, cols, {"order": "scalar_first"})
    assert np.isnan(out[5:9]).all() and np.isnan(out[40]).all()
    ok = np.isfinite(out[:, 0])
    assert ok.sum() == N - 5 and meta["reference"]["rows_without_fix"] == 5
    assert np.allclose(dcm_from_quat(out[ok]), ROT.as_matrix()[ok], atol=1e-13)
    assert meta["reference"]["norm_max_deviation"] == pytest.approx(0.004, rel=1e-9)


@pytest.mark.parametrize("seq,unit", [("ZXY", "deg"), ("ZYX", "rad"), ("xyz", "deg"),
                                      ("zxz", "rad"), ("YXY", "deg")])
def test_euler_angles_in_scipys_sequences(tmp_path, seq, unit):
    ang = ROT.as_euler(seq, degrees=unit == "deg")
    cols = {f"a{k}": ang[:, k] for k in range(3)}
    q, meta = ref_q(tmp_path, cols, {"kind": "euler", "sequence": seq, "angle_unit": unit},
                    name=seq)
    assert np.allclose(dcm_from_quat(q), ROT.as_matrix(), atol=1e-12)
    assert meta["reference"]["sequence"] == seq


def test_euler_default_sequence_is_the_records_euler_krylov(tmp_path):
    """Without a sequence the angles are the convention's [yaw, pitch, roll]; for enu-rfu
    C = R_z(yaw) R_x(pitch) R_y(roll), scipy's intrinsic 'ZXY'."""
    ang = ROT.as_euler("ZXY", degrees=True)
    q, meta = ref_q(tmp_path, {"yaw": ang[:, 0], "pitch": ang[:, 1], "roll": ang[:, 2]},
                    {"kind": "euler", "angle_unit": "deg"})
    assert meta["reference"]["sequence"] == "ZXY"
    assert np.allclose(np.degrees(euler_from_dcm(dcm_from_quat(q))), ang, atol=1e-9)


def test_reference_to_body_direction_is_inverted(tmp_path):
    q = ROT.inv().as_quat()
    out, _ = ref_q(tmp_path, {c: q[:, j] for j, c in enumerate("xyzw")},
                   {"order": "scalar_last", "direction": "reference_to_body"})
    assert np.allclose(dcm_from_quat(out), ROT.as_matrix(), atol=1e-13)


def test_ned_frd_reference_into_an_enu_rfu_record(tmp_path):
    """A body -> NED attitude of an FRD body, stored in the record's enu-rfu frames."""
    q = ROT.as_quat()
    out, meta = ref_q(tmp_path, {c: q[:, j] for j, c in enumerate("xyzw")},
                      {"order": "scalar_last", "convention": "ned-frd"})
    c_enu, c_ned = dcm_from_quat(out), ROT.as_matrix()

    def ned_to_enu(v):                                   # (N, E, D) -> (E, N, U)
        return np.stack([v[..., 1], v[..., 0], -v[..., 2]], axis=-1)
    # the body's forward axis: FRD x = RFU y; its down axis: FRD z = -(RFU z)
    assert np.allclose(c_enu @ [0, 1, 0], ned_to_enu(c_ned @ [1, 0, 0]), atol=1e-13)
    assert np.allclose(c_enu @ [0, 0, -1], ned_to_enu(c_ned @ [0, 0, 1]), atol=1e-13)
    assert np.allclose(c_enu @ [1, 0, 0], ned_to_enu(c_ned @ [0, 1, 0]), atol=1e-13)
    assert meta["reference"]["convention"] == "ned-frd"
    assert meta["reference"]["record_frame"] == "enu-rfu"


def test_aerospace_angles_read_as_enu_rfu_angles(tmp_path):
    """Heading 30 deg, pitch 10 deg nose up, roll 20 deg right wing down, as an aircraft's
    NED/FRD yaw-pitch-roll: in enu-rfu the same attitude has yaw -30 deg (heading = -yaw),
    pitch 10 deg, roll 20 deg (conventions.py)."""
    heading, pitch, roll = np.full(N, 30.0), np.full(N, 10.0), np.full(N, 20.0)
    q, meta = ref_q(tmp_path, {"psi": heading, "theta": pitch, "phi": roll},
                    {"kind": "euler", "angle_unit": "deg", "convention": "ned-frd"})
    assert meta["reference"]["sequence"] == "ZYX"
    assert np.allclose(np.degrees(euler_from_dcm(dcm_from_quat(q), "enu-rfu")),
                       [-30.0, 10.0, 20.0], atol=1e-10)


def test_reference_refusals(tmp_path):
    q = ROT.as_quat(scalar_first=True)
    q[77] *= 1.5
    with pytest.raises(ArtefactError, match=r"ref.csv: reference quaternion q0, q1, q2, q3 has "
                       r"norm 1.5 at line 79 \(1 row\(s\) off 1 by more than "
                       r"0.01\): not a unit quaternion; check reference.columns and "
                       r"reference.order"):
        ref_q(tmp_path, {f"q{j}": q[:, j] for j in range(4)}, {"order": "scalar_first"})
    with pytest.raises(ConfigError, match="reference.order is needed for a quaternion"):
        ref_q(tmp_path, {f"q{j}": q[:, j] for j in range(4)}, {})
    with pytest.raises(ConfigError, match="reference.columns needs 3 names for kind 'euler'"):
        ref_q(tmp_path, {f"q{j}": q[:, j] for j in range(4)},
              {"kind": "euler", "angle_unit": "deg"})
    with pytest.raises(ConfigError, match="reference.sequence 'ZZY'"):
        ref_q(tmp_path, {f"q{j}": q[:, j] for j in range(3)},
              {"kind": "euler", "angle_unit": "deg", "sequence": "ZZY"})
    with pytest.raises(ConfigError, match="reference.angle_unit is needed for Euler angles"):
        ref_q(tmp_path, {f"q{j}": q[:, j] for j in range(3)}, {"kind": "euler"})
    csv, m = record(tmp_path, {f"q{j}": q[:, j] for j in range(4)}, {"order": "scalar_first"})
    doc = yaml.safe_load(m.read_text())
    doc["reference"]["columns"][2] = "qq"
    m.write_text(yaml.safe_dump(doc))
    with pytest.raises(ArtefactError, match=r"no column 'qq' \(mapping .* reference.columns\)"):
        import_recording(csv, m)
