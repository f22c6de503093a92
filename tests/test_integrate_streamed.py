"""`sinscli integrate` streamed: the attitude is bit for bit the same whatever the batch
size — batches that cut through updates, and one batch holding the whole record — for
methods that carry history, share a node with the next update, keep a quaternion or hold
their last sample, and for the whole-history passes (coning compensation); and the
pipeline's two drivers (a file streamed, a table in memory) give the same table."""

from __future__ import annotations

import numpy as np
import pytest

from sinscli.io import read_table

SAMPLES = 9001          # not a multiple of any method's span, nor of 64 updates


@pytest.fixture(scope="module")
def records(tmp_path_factory):
    """Thesis coning at μ = 0.05 with truth, as increments and as rates."""
    from click.testing import CliRunner

    from sinscli.cli.main import cli

    d = tmp_path_factory.mktemp("streamed")
    for kind in ("increment", "rate"):
        r = CliRunner().invoke(cli, ["simulate", "motion", "--set", "motion.kind=coning",
                                     "--set", "motion.theta_m=0.1", "--set", "motion.phi_m=0.1",
                                     "--set", "motion.omega=25", "--set", "motion.epsilon_deg=60",
                                     "--set", "sample_interval=0.002", "--set",
                                     f"duration={SAMPLES * 0.002}", "--set", f"gyro_kind={kind}",
                                     "-o", str(d / f"{kind}.parquet"), "-q"])
        assert r.exit_code == 0, r.output
    return d


CASES = [
    ("SAKS3h4", "increment", ()),
    ("SAKS3h4", "increment", ("--earth-rate", "--latitude-deg", "50", "--every", "7")),
    ("SAKS3h4", "increment", ("--mounting-euler-deg", "10", "-3", "2", "--columns",
                              "time,quaternion,euler,dcm,errors")),
    ("bortz-1sample-prev", "increment", ()),       # reads the previous update's increment
    ("bortz-opt-s4", "increment", ("--window", "1.5:14.2")),
    ("quat-rk4", "rate", ()),
    ("poisson-rk4", "rate", ("--every", "4")),     # nodes 0, 1, 2: shares one per update
    ("poisson-rect", "rate", ()),                  # holds its last sample past the record
    ("SAKS3h4", "rate", ("--rate-to-increment", "cubic", "--window", "0.5:17")),
    ("SAKS3h4", "rate", ("--rate-to-increment", "trapezoid")),
    # whole-history passes: the coning estimates and the cone axis, then the writing pass
    ("SAKS3h4", "increment", ("--coning-compensation", "--coning-window", "2")),
    ("SAKS3h4", "rate", ("--rate-to-increment", "cubic", "--coning-compensation")),
]


def _integrate(run, src, out, method, extra, batch):
    args = ["integrate", str(src), "-m", method, "--initial", "truth", "-o", str(out),
            "--force", "-q", *extra]
    if batch is not None:
        args += ["--batch-rows", str(batch)]
    r = run(*args)
    assert r.exit_code == 0, r.output
    return read_table(out)


@pytest.mark.parametrize("method,kind,extra", CASES, ids=[f"{c[0]}{'-'.join(c[2])}"
                                                           for c in CASES])
def test_batch_size_does_not_change_a_bit(run, records, tmp_path, method, kind, extra):
    """Batches of 1024 and 1031 rows (a prime: they cut through updates and through the
    kernels' 64-update blocks) and one batch of the whole record give identical tables."""
    src = records / f"{kind}.parquet"
    ref = _integrate(run, src, tmp_path / "one.parquet", method, extra, 10 ** 6)
    assert ref.meta["streamed"]["batch_rows"] == 10 ** 6
    for batch in (1024, 1031):
        t = _integrate(run, src, tmp_path / f"b{batch}.parquet", method, extra, batch)
        assert list(t.data.columns) == list(ref.data.columns)
        for c in ref.data.columns:
            assert np.array_equal(t.data[c].to_numpy(), ref.data[c].to_numpy(),
                                  equal_nan=True), (batch, c)


@pytest.mark.parametrize("method,kind,extra", CASES[:1] + CASES[2:3] + CASES[4:6] + CASES[8:],
                         ids=lambda v: str(v))
def test_the_two_drivers_give_the_same_table(records, method, kind, extra):
    """The pipeline's two drivers — a Parquet record streamed to a Parquet attitude
    (:func:`integrate_file`) and a table in memory integrated as one batch
    (:func:`run_pipeline`) — are one loop: the same rows, bit for bit, and the same
    metadata."""
    import tempfile

    from sinscli.io import read_table as read
    from sinscli.pipeline import PipelineSpec, run_pipeline
    from sinscli.pipeline.run import integrate_file

    src = records / f"{kind}.parquet"
    opts = dict(zip(extra[::2], extra[1:][::2]))
    spec = PipelineSpec(method=method, initial="truth", dcm=True,
                        mounting_euler_deg=tuple(float(v) for v in extra[1:4])
                        if extra[:1] == ("--mounting-euler-deg",) else None,
                        window=tuple(map(float, opts["--window"].split(":")))
                        if "--window" in opts else None,
                        rate_to_increment=opts.get("--rate-to-increment"))
    whole, _, meta_w, _ = run_pipeline(read(src, "imu"), spec, "record")
    with tempfile.TemporaryDirectory() as d:
        out = f"{d}/a.parquet"
        meta_s, _, n = integrate_file(src, PipelineSpec(**{**spec.__dict__,
                                                           "batch_rows": 2048}), out)
        streamed = read(out).data
    assert n == len(whole) and list(streamed.columns) == list(whole.columns)
    for c in whole.columns:
        assert np.array_equal(streamed[c].to_numpy(), whole[c].to_numpy(), equal_nan=True), c
    for key in ("method", "frame", "update_interval_s", "initial_attitude", "span",
                "time_base", "columns"):
        assert meta_s[key] == meta_w[key], key


def test_columns_and_every_choose_what_is_written(run, records, tmp_path):
    src = records / "increment.parquet"
    full = _integrate(run, src, tmp_path / "f.parquet", "SAKS3h4", ("--columns", "time,euler,errors,dcm"), None)
    some = _integrate(run, src, tmp_path / "s.parquet", "SAKS3h4",
                      ("--columns", "yaw,err_angle", "--every", "10"), None)
    assert list(some.data.columns) == ["t", "yaw", "err_angle"]
    assert some.meta["every"] == 10 and some.meta["columns"] == ["t", "yaw", "err_angle"]
    for c in ("t", "yaw", "err_angle"):
        np.testing.assert_array_equal(some.data[c], full.data[c].to_numpy()[::10])
    default = _integrate(run, src, tmp_path / "d.parquet", "SAKS3h4", (), None)
    assert list(default.data.columns) == ["t", "q0", "q1", "q2", "q3", "yaw", "pitch", "roll",
                                          "err_yaw", "err_pitch", "err_roll", "err_angle"]
    r = run("integrate", str(src), "--columns", "time,nope", "-o", str(tmp_path / "x.parquet"))
    assert r.exit_code == 2 and "'nope' is not an attitude column or group" in r.output
    assert not (tmp_path / "x.parquet").exists()
    # an --every longer than a batch's updates: batches holding no kept update write nothing
    sparse = _integrate(run, src, tmp_path / "e.parquet", "SAKS3h4",
                        ("--columns", "yaw,err_angle", "--every", "500"), 1024)
    for c in ("t", "yaw", "err_angle"):
        np.testing.assert_array_equal(sparse.data[c], full.data[c].to_numpy()[::500])


@pytest.mark.parametrize("method", ["SAKS3h4", "poisson-rk4", "bortz-1sample-prev",
                                    "quat-picard-s2n4"])
def test_long_coning_records_stream_to_the_same_drift(method):
    """The sweeps' drift measurement on a record integrated in batches (as records longer
    than LONG_SAMPLES are) gives the one-pass result bit for bit."""
    from sinscli.drift import measure

    args = (method, 0.1, 0.1, 2.0, 0.6, 0.02)
    one = measure.coning_drift(*args, periods=4)
    old = measure.CHUNK_SAMPLES
    try:
        measure.CHUNK_SAMPLES = 1000     # many batches that cut through updates
        batched = measure.coning_drift(*args, periods=4, long_samples=10)
    finally:
        measure.CHUNK_SAMPLES = old
    assert batched == one


@pytest.mark.parametrize("rule", ["cubic", "trapezoid"])
def test_rate_to_increment_conversion_in_pieces_is_the_one_pass_result(rule):
    """Jittered stamps cut at random places, at the last sample and the one before it: the
    pieces' increments are the whole record's, bit for bit (end intervals included)."""
    from sinscli.pipeline.conversion import StreamedConversion, rates_to_increments

    rng = np.random.default_rng(3)
    n = 3000
    t = np.cumsum(0.01 + 0.001 * rng.uniform(-1, 1, n))
    w = np.stack([np.sin(3 * t), np.cos(2 * t), 0.3 * np.sin(t) ** 2], axis=1)
    one = rates_to_increments(w, t, rule)
    cut_sets = [[n - 1], [n - 2, n - 1], [1, 2, 3]] + \
        [np.sort(rng.choice(np.arange(1, n), rng.integers(1, 30), replace=False))
         for _ in range(10)]
    for cuts in cut_sets:
        conv = StreamedConversion(rule, 0.01)
        parts = np.split(np.arange(n), cuts)
        out = np.concatenate([conv.push(w[p], t[p], final=i == len(parts) - 1)
                              for i, p in enumerate(parts)])
        assert np.array_equal(out, one), list(cuts)


def test_only_the_columns_used_are_read(run, records, tmp_path):
    """integrate reads the stamps, gyros and truth, not the accelerometers: a NaN there
    changes nothing (the same table bit for bit), while a NaN in a gyro is refused."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    src = records / "increment.parquet"
    table = pq.read_table(src)
    spoiled = {}
    for col in ("accel_y", "gyro_y"):
        values = table.column(col).to_numpy().copy()
        values[5] = np.nan
        t = table.set_column(table.schema.get_field_index(col), col, pa.array(values))
        spoiled[col] = tmp_path / f"nan_{col}.parquet"
        pq.write_table(t, spoiled[col])
    clean = _integrate(run, src, tmp_path / "a.parquet", "SAKS3h4", (), None)
    accel = _integrate(run, spoiled["accel_y"], tmp_path / "b.parquet", "SAKS3h4", (), None)
    assert clean.data.equals(accel.data)
    r = run("integrate", str(spoiled["gyro_y"]), "-m", "SAKS3h4", "-o", str(tmp_path / "c.parquet"))
    assert r.exit_code == 1 and "column 'gyro_y' has 1 NaN" in r.output
