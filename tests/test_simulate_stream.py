"""`sinscli simulate motion` streamed: the file is the whole-record path's file byte for
byte whatever the part size, its values meet closed forms, an interrupted run leaves
nothing, and memory is bounded by the parts and row groups, not the record."""

import hashlib
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import pytest

import sinscli
from sinscli.api_simulate import load_settings
from sinscli.errors import ArtefactError, OutputError
from sinscli.io import parquet
from sinscli.motion import ThesisConing, coning_parts, record_stream
from sinscli.motion.config import SimulationConfig
from sinscli.motion.record_stream import record_parts, write_record
from tests.test_motion import _coning_increments_bessel

REPO = Path(__file__).resolve().parent.parent
FIG4 = REPO / "configs" / "thesis" / "fig4.yaml"

VARIANTS = {
    "coning-increment": {"gyro_kind": "increment", "duration": 3.0, "sample_interval": 0.001},
    "coning-rate": {"gyro_kind": "rate", "duration": 3.0, "sample_interval": 0.001},
    # μ = 2 and φ = 0.5: 16 quadrature nodes, the general rule
    "coning-16-nodes": {"gyro_kind": "increment", "duration": 60.0, "sample_interval": 0.02,
                        "motion": {"omega": 100.0, "phi_m": 0.5}},
    "cone": {"gyro_kind": "increment", "duration": 2.5, "sample_interval": 0.001,
             "motion": {"kind": "cone", "coning_rate": -3.0}},
    "rotation": {"gyro_kind": "rate", "duration": 2.0, "sample_interval": 0.0007,
                 "motion": {"kind": "rotation", "rate_body": [0.3, -0.2, 1.1]}},
    "static": {"gyro_kind": "increment", "duration": 2.0, "sample_interval": 0.001,
               "motion": {"kind": "static", "euler": [0.1, 0.2, 0.3]}},
}


def _cfg(overrides):
    return load_settings(SimulationConfig, str(FIG4), overrides)


def _sha(path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def _whole(cfg, path) -> Path:
    """Today's path: the whole record in memory, one write_table."""
    rec = sinscli.simulate_motion(cfg)
    rec.meta["command"] = "simulate motion"
    return rec.save(path)


@pytest.mark.parametrize("name", list(VARIANTS))
def test_the_streamed_file_is_the_whole_record_file_whatever_the_part_size(
        name, tmp_path, monkeypatch):
    # small row groups so that part edges fall inside, on and across row-group edges
    monkeypatch.setattr(parquet, "ROW_GROUP_ROWS", 1000)
    cfg = _cfg(VARIANTS[name])
    want = _sha(_whole(cfg, tmp_path / "whole.parquet"))
    assert pq.ParquetFile(tmp_path / "whole.parquet").metadata.num_row_groups > 1
    for chunk in (1, 7, 999, 1000, 4096, cfg.samples + 5):
        if chunk == 1 and cfg.samples > 3000:
            continue
        out = tmp_path / f"s{chunk}.parquet"
        assert write_record(cfg, out, chunk_rows=chunk) == cfg.samples
        assert _sha(out) == want, f"chunk_rows={chunk}"


def test_the_cli_writes_the_whole_record_file(run, tmp_path):
    cfg = _cfg({"duration": 2.0, "sample_interval": 0.0005, "gyro_kind": "increment"})
    want = _sha(_whole(cfg, tmp_path / "whole.parquet"))
    r = run("simulate", "motion", "-c", FIG4, "--set", "duration=2", "--set",
            "sample_interval=0.0005", "--set", "gyro_kind=increment", "-o", tmp_path / "o.parquet")
    assert r.exit_code == 0, r.output
    assert _sha(tmp_path / "o.parquet") == want
    assert "4000 samples" in r.output


def test_the_streamed_record_meets_the_closed_forms(tmp_path):
    """Independent truths: the Jacobi–Anger series of the x and z increments, row by row
    and summed over the record; the telescoped y increments; the truth quaternion as the
    product of the two elementary rotations' quaternions."""
    cfg = _cfg({"duration": 20.0, "sample_interval": 0.005, "gyro_kind": "increment",
                "motion": {"theta_m": 0.3, "phi_m": 0.2, "omega": 2.0, "epsilon": 0.4}})
    write_record(cfg, tmp_path / "o.parquet", chunk_rows=333)
    rec = sinscli.Record.load(tmp_path / "o.parquet")
    m = cfg.motion.build()
    h, t, g, q = cfg.sample_interval, rec.t, rec.gyro, rec.data[
        ["truth_q0", "truth_q1", "truth_q2", "truth_q3"]].to_numpy()
    x, z = _coning_increments_bessel(m, t - h, t)
    # the series sums primitives that grow as θ_m ω t: a few ulps of that
    tol = 8 * np.spacing(max(1.0, m.theta_m * m.omega * t[-1]))
    assert np.abs(g[:, 0] - x).max() < tol and np.abs(g[:, 2] - z).max() < tol
    xs, zs = _coning_increments_bessel(m, 0.0, t[-1])
    assert abs(g[:, 0].sum() - xs) < 1e-12 and abs(g[:, 2].sum() - zs) < 1e-12
    assert abs(g[:, 1].sum() - m.phi_m * np.sin(m.omega * t[-1])) < 1e-12
    theta, gamma = m.theta_m * np.sin(m.omega * t + m.epsilon), m.phi_m * np.sin(m.omega * t)
    c1, s1, c2, s2 = np.cos(theta / 2), np.sin(theta / 2), np.cos(gamma / 2), np.sin(gamma / 2)
    assert np.abs(q - np.stack([c1 * c2, s1 * c2, c1 * s2, s1 * s2], axis=1)).max() < 4e-16
    # the specific force is gravity in body axes
    from sinscli.earth import normal_gravity

    gravity = normal_gravity(cfg.motion.latitude)
    assert np.allclose(np.linalg.norm(rec.accel, axis=1), gravity, rtol=1e-14, atol=0)


@pytest.mark.parametrize("kind", ["increment", "rate"])
def test_the_coning_rows_are_the_general_rows_at_any_angle(kind):
    # angles past π/2: Shepperd's other rows are chosen; t = 0 has zero factors (the
    # general path redoes those rows)
    m = ThesisConing(3.0, 2.5, 1.3, 0.3)
    h, g = 0.01, 9.8
    span = 0.01
    for a, n in ((0, 700), (700, 911)):
        fast = coning_parts.coning_rows(m, h, a, n, kind, span, g,
                                        lambda t: record_stream._truth(m, t, g))
        general = record_stream._general_rows(m, h, a, n, kind, span, g)
        for i, (x, y) in enumerate(zip(fast, general)):
            assert record_stream._same_bits(x, y), (a, i)


def test_a_fast_path_that_differs_falls_back_to_the_general_path(monkeypatch):
    cfg = _cfg({"duration": 1.0, "sample_interval": 0.001})
    want = [dict(p) for p in record_parts(cfg, 300)]
    real = coning_parts.coning_rows

    def off_by_one_ulp(*args):
        cols = real(*args)
        cols[4] = np.nextafter(cols[4], np.inf)
        return cols

    monkeypatch.setattr(coning_parts, "coning_rows", off_by_one_ulp)
    got = list(record_parts(cfg, 300))
    assert len(got) == len(want)
    for p, w in zip(got, want):
        assert all(record_stream._same_bits(p[k], w[k]) for k in w)


def test_an_interrupted_write_leaves_nothing(tmp_path, monkeypatch):
    cfg = _cfg({"duration": 1.0, "sample_interval": 0.001})
    real = record_stream.record_parts

    def broken(*args, **kw):
        for i, part in enumerate(real(*args, **kw)):
            if i == 2:
                raise RuntimeError("disk gone")
            yield part

    monkeypatch.setattr(record_stream, "record_parts", broken)
    with pytest.raises(RuntimeError, match="disk gone"):
        write_record(cfg, tmp_path / "o.parquet", chunk_rows=100)
    assert [p.name for p in tmp_path.iterdir() if "lock" not in p.name] == []


def test_values_are_validated_as_write_table_validates_them(tmp_path):
    from sinscli.stream.parquet_parts import write_table_parts

    units = {"t": "s", "gyro_x": "rad/s", "gyro_y": "rad/s", "gyro_z": "rad/s"}
    meta = {"gyro_kind": "rate", "accel_kind": "specific_force", "sample_interval_s": 1.0,
            "frame": "enu-rfu"}

    def parts(t):
        for i in range(0, len(t), 2):
            yield {k: np.asarray(t[i:i + 2], float) for k in units}

    t = [0.0, 1.0, 2.0, 2.0]                     # not increasing inside a part
    with pytest.raises(ArtefactError, match="not strictly increasing"):
        write_table_parts(tmp_path / "a.parquet", parts(t), 4, "imu", units, meta)
    t = [0.0, 1.0, 1.0, 2.0]                     # ... and across a part's edge
    with pytest.raises(ArtefactError, match="at row 2"):
        write_table_parts(tmp_path / "b.parquet", parts(t), 4, "imu", units, meta)
    with pytest.raises(ArtefactError, match="3 rows written of the 4"):
        write_table_parts(tmp_path / "c.parquet", parts([0.0, 1.0, 2.0]), 4, "imu", units, meta)
    assert not any(p.suffix == ".parquet" for p in tmp_path.iterdir())


def _peak_rss(code: str) -> int:
    """Peak RSS (bytes) of a child running ``code``, from os.wait4."""
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    proc = subprocess.Popen([sys.executable, "-c", textwrap.dedent(code)], env=env,
                            stderr=subprocess.PIPE)
    _, status, usage = os.wait4(proc.pid, 0)
    assert os.waitstatus_to_exitcode(status) == 0, proc.stderr.read().decode()
    return usage.ru_maxrss * 1024


@pytest.mark.slow
@pytest.mark.skipif(not hasattr(os, "wait4"), reason="os.wait4")
def test_memory_is_bounded_by_the_parts_not_the_record(tmp_path):
    group_rows, rows = 1 << 16, 3_000_000
    setup = f"""
        import numpy, pandas, pyarrow.parquet, sinscli.cli.main
        from sinscli.io import parquet
        from sinscli.api_simulate import load_settings
        from sinscli.motion.config import SimulationConfig
        from sinscli.motion.record_stream import write_record
        parquet.ROW_GROUP_ROWS = {group_rows}
        cfg = load_settings(SimulationConfig, None, {{"duration": {rows} * 0.0005,
                            "sample_interval": 0.0005, "gyro_kind": "increment"}})
        # the compiled kernel loaded (numba's machinery) before the measured run
        small = load_settings(SimulationConfig, None, {{"duration": 0.1}})
        write_record(small, {str(tmp_path / 'small.parquet')!r}, force=True)
    """
    base = _peak_rss(setup)
    peak = _peak_rss(setup + f"\n        write_record(cfg, {str(tmp_path / 'o.parquet')!r})")
    assert pq.ParquetFile(tmp_path / "o.parquet").metadata.num_rows == rows
    columns = 11 * 8                                        # bytes per row
    # two row groups (one filling, one being written), a part's
    # temporaries (a few dozen columns), and the writer's encoding buffers
    bound = 2 * group_rows * columns + record_stream.CHUNK_ROWS * 8 * 80 + (48 << 20)
    assert peak - base < bound, (peak - base, bound)
    assert bound < rows * columns / 2                      # well below the record itself


def test_a_failing_writer_stops_the_run_and_leaves_nothing(tmp_path, monkeypatch):
    # the writer thread fails on its third row group; the buffers it then never gives back
    # must not leave the producer waiting
    monkeypatch.setattr(parquet, "ROW_GROUP_ROWS", 100)
    real = pq.ParquetWriter.write_table
    calls = []

    def failing(self, *args, **kw):
        calls.append(1)
        if len(calls) == 3:
            raise OSError("no space left on device")
        return real(self, *args, **kw)

    monkeypatch.setattr(pq.ParquetWriter, "write_table", failing)
    cfg = _cfg({"duration": 2.0, "sample_interval": 0.001})
    with pytest.raises(OutputError, match="o.parquet: cannot write: no space left"):
        write_record(cfg, tmp_path / "o.parquet", chunk_rows=37)
    assert [p.name for p in tmp_path.iterdir() if "lock" not in p.name] == []


def test_the_schema_is_the_one_from_pandas_gives():
    """The streamed writer builds the Arrow schema without pandas: it must be the bytes
    ``Table.from_pandas`` gives (the pandas metadata with both versions)."""
    import pandas as pd
    import pyarrow as pa

    from sinscli.stream.parquet_parts import arrow_schema

    names = ["t", "gyro_x", "truth_q3"]
    meta = {"schema": "imu", "units": {"t": "s"}}
    frame = pd.DataFrame({n: np.arange(3.0) for n in names})
    want = pa.Table.from_pandas(frame, preserve_index=False).schema
    got = arrow_schema(names, meta)
    assert got.metadata[b"pandas"] == want.metadata[b"pandas"]
    assert got.remove_metadata() == want.remove_metadata()
    assert got.metadata[b"sinscli"] == b'{"schema": "imu", "units": {"t": "s"}}'
