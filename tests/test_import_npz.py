"""NumPy .npz recordings: the real VQF record imported through configs/real/vqf_mapping.yaml
with the archive's own sample rate and SI units, checked against numpy on the raw arrays;
other archive layouts (1-D arrays per axis, a time array, a reference array) and the
refusals that name the array."""

from pathlib import Path

import numpy as np
import pytest
import yaml
from click.testing import CliRunner

from sinscli.calibration.session import import_schedule
from sinscli.cli.main import cli
from sinscli.errors import ArtefactError, ConfigError
from sinscli.io import read_table
from sinscli.recordings import importer


def import_recording(*args, **kwargs):
    """The importer as ``sinscli import`` calls it: with the calibration\'s reader of
    the schedule a mapping names."""
    return importer.import_recording(*args, resolve_schedule=import_schedule, **kwargs)

REPO = Path(__file__).resolve().parents[1]
REAL = REPO / "configs" / "real"
NPZ = REAL / "vqf_imu_data.npz"
MAPPING = REAL / "vqf_mapping.yaml"
RAW = dict(np.load(NPZ))


def run(*args):
    return CliRunner().invoke(cli, [str(a) for a in args], catch_exceptions=False)


def test_vqf_record_rate_and_units_from_the_archive(tmp_path):
    fs = float(RAW["sampling_rate"])
    assert fs == pytest.approx(285.714, abs=1e-3) and RAW["gyr"].dtype == np.float32
    out = tmp_path / "vqf.parquet"
    res = run("import", NPZ, "--map", MAPPING, "-o", out)
    assert res.exit_code == 0, res.output
    assert res.output.startswith(f"{out}: 13500 samples at {fs:g} Hz, 0 section(s)")
    t = read_table(out)
    assert t.meta["sample_interval_s"] == 1.0 / fs and t.meta["format"] == "npz"
    assert t.meta["gyro_kind"] == "rate" and t.meta["accel_kind"] == "specific_force"
    assert t.meta["units"]["gyro_x"] == "rad/s" and t.meta["units"]["accel_z"] == "m/s^2"
    assert np.array_equal(t.data[["gyro_x", "gyro_y", "gyro_z"]].to_numpy(),
                          RAW["gyr"].astype(np.float64))
    assert np.array_equal(t.data[["accel_x", "accel_y", "accel_z"]].to_numpy(),
                          RAW["acc"].astype(np.float64))
    assert np.array_equal(t.data["t"].to_numpy(), np.arange(13500) / fs)
    assert t.data["t"].iloc[-1] == pytest.approx(47.25, abs=0.01)
    assert t.meta["time_base"]["source"].startswith("array 'sampling_rate' (sample_rate_key")
    assert t.meta["t0_s"] == 0.0
    # at rest at the start: |f| near g there, by numpy on the raw array
    acc = t.meta["plausibility"]["accel-units"]
    assert acc["status"] == "passed"
    assert acc["measured"] == pytest.approx(np.median(np.linalg.norm(RAW["acc"].astype(float),
                                                                     axis=1)))
    assert set(t.data.columns) == {"t", "gyro_x", "gyro_y", "gyro_z", "accel_x", "accel_y",
                                   "accel_z"}                     # the magnetometer left out


def _archive(tmp_path, name="a.npz", compressed=False, **arrays):
    p = tmp_path / name
    (np.savez_compressed if compressed else np.savez)(p, **arrays)
    return p


def _map(tmp_path, name="m.yaml", **doc):
    p = tmp_path / name
    p.write_text(yaml.safe_dump(doc))
    return p


def test_one_d_arrays_time_array_and_reference(tmp_path):
    n, fs = 2000, 200.0
    rng = np.random.default_rng(2)
    g = rng.normal(0, 0.01, (n, 3))
    t_us = (1_000_000 * 5 + np.round(np.arange(n) * 1e6 / fs)).astype(np.int64)
    q = np.tile([0.0, 0.0, np.sin(0.2), np.cos(0.2)], (n, 1))          # x y z w
    q[10:20] = np.nan                                                     # no fix
    a = _archive(tmp_path, compressed=True, gx=g[:, 0], gy=g[:, 1], gz=g[:, 2],
                 f=np.tile([0.0, 0.0, 1.0], (n, 1)), stamp=t_us, att=q)
    m = _map(tmp_path, columns={"gyro": ["gx", "gy", "gz"], "accel": "f", "time": "stamp"},
             gyro_unit="rad/s", accel_unit="g", time_unit="us",
             reference={"columns": "att", "order": "scalar_last"})
    (one,) = import_recording(a, m)
    assert np.array_equal(one.data["gyro_y"], g[:, 1])
    assert one.data["accel_z"].iloc[0] == 9.80665
    assert one.meta["t0_s"] == 5.0 and one.data["t"].iloc[1] == 0.005
    assert 1 / one.meta["sample_interval_s"] == pytest.approx(fs, rel=1e-12)
    ref = one.data[["ref_q0", "ref_q1", "ref_q2", "ref_q3"]].to_numpy()
    assert np.isnan(ref[10:20]).all() and ref[0] == pytest.approx([np.cos(0.2), 0, 0,
                                                                   np.sin(0.2)])
    assert one.meta["reference"]["rows_without_fix"] == 10


def test_archive_refusals(tmp_path):
    n = 100
    g = np.zeros((n, 3))
    ok = {"columns": {"gyro": "gyr"}, "gyro_unit": "rad/s", "sample_rate_key": "fs"}
    a = _archive(tmp_path, gyr=g, fs=np.float64(100.0))
    with pytest.raises(ArtefactError, match=r"a.npz: no array 'gyro' \(mapping .*m.yaml "
                       r"columns.gyro\); the archive has gyr 100x3, fs scalar"):
        import_recording(a, _map(tmp_path, **{**ok, "columns": {"gyro": "gyro"}}))
    with pytest.raises(ArtefactError, match=r"no array 'rate' \(mapping .*m2.yaml "
                       "sample_rate_key\\)"):
        import_recording(a, _map(tmp_path, "m2.yaml", **{**ok, "sample_rate_key": "rate"}))
    b = _archive(tmp_path, "b.npz", gyr=g.T.copy(), fs=np.float64(100.0))
    with pytest.raises(ArtefactError, match=r"b.npz: array 'gyr' \(mapping .* columns.gyro\) "
                       r"has shape \(3, 100\), expected \(N, 3\) \(transposed\? store it as "
                       r"N x k\)"):
        import_recording(b, _map(tmp_path, **ok))
    bad = g.copy()
    bad[17, 1] = np.nan
    c = _archive(tmp_path, "c.npz", gyr=bad, fs=np.float64(100.0))
    with pytest.raises(ArtefactError, match=r"c.npz: array 'gyr\[:, 1\]' has 1 NaN or "
                       r"infinite value\(s\), first at index 17 \(nan\)"):
        import_recording(c, _map(tmp_path, **ok))
    d = _archive(tmp_path, "d.npz", gyr=g, fs=np.array([100.0, 200.0]))
    with pytest.raises(ArtefactError, match=r"array 'fs' \(mapping .* sample_rate_key\) holds "
                       r"2 value\(s\) of float64, expected one number"):
        import_recording(d, _map(tmp_path, **ok))
    e = _archive(tmp_path, "e.npz", gyr=g, acc=np.zeros((n - 1, 3)), fs=np.float64(100.0))
    with pytest.raises(ArtefactError, match=r"e.npz: array acc \(mapping .* columns.accel\) has "
                       r"99 rows, the gyro 100"):
        import_recording(e, _map(tmp_path, **{**ok, "columns": {"gyro": "gyr", "accel": "acc"}}))
    junk = tmp_path / "junk.npz"
    junk.write_bytes(b"not a zip")
    with pytest.raises(ArtefactError, match="junk.npz: not a readable .npz archive"):
        import_recording(junk, _map(tmp_path, **ok))
    with pytest.raises(ConfigError, match="m.yaml: sample_rate_key names an .npz array; a "
                       "CSV gives sample_rate_hz or columns.time"):
        import_recording(REAL / "example_ferraris_session.csv",
                         _map(tmp_path, **{**ok, "format": "csv"}))
    with pytest.raises(ConfigError, match=r"m.yaml: sample_rate_key names an array of an .npz "
                       r"archive; .*example_ferraris_session.csv is read as CSV"):
        import_recording(REAL / "example_ferraris_session.csv", _map(tmp_path, **ok))


def test_plausibility_checks_judge_the_archive(tmp_path):
    """The VQF arrays with a wrong accelerometer unit or a rate stored in kHz: refused
    naming the figure measured here with numpy and the unit that would fit."""
    f = float(np.median(np.linalg.norm(RAW["acc"].astype(float), axis=1)))
    doc = yaml.safe_load(MAPPING.read_text())
    m = _map(tmp_path, "g.yaml", **{**doc, "accel_unit": "g"})
    with pytest.raises(Exception, match=rf"median \|f\| over all samples \(no static hold "
                       rf"labelled\) is {f * 9.80665:.4g} m/s\^2 with accel_unit 'g' "
                       rf"\(mapping .*g.yaml\).*accel_unit 'm/s\^2' would give {f:.4g} m/s\^2"):
        import_recording(NPZ, m)
    khz = _archive(tmp_path, "khz.npz", gyr=RAW["gyr"], acc=RAW["acc"],
                   sampling_rate=np.float64(RAW["sampling_rate"] / 1000))
    m = _map(tmp_path, "k.yaml", **{**doc, "source": "khz.npz"})
    with pytest.raises(Exception, match=r"khz.npz: the array 'sampling_rate' \(sample_rate_key, "
                       r"mapping .*k.yaml\) gives a sample rate of 0.2857 Hz, outside the "
                       r"plausible IMU band 1 Hz ... 100 kHz"):
        import_recording(khz, m)
