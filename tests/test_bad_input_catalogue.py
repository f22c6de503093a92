"""The bad-input catalogue: every kind of bad input a user can give, as ONE list of cases.

Each :class:`Case` is run through the command line; the test asserts the exit code (1 bad
input, 2 usage, 70 a bug of ours, 130 Ctrl-C), that the message is a single line naming the
culprit (the expected fragment is in it), that no traceback is shown, and that nothing is
left behind: the case's output folder holds exactly what it held before (no new file, no
temporary file, a previous output untouched).

To add a case, append a ``Case`` to :data:`CASES` (or to a list that ``CASES`` sums):

- ``argv`` may use ``{in}`` (shared valid inputs, see :func:`inputs`), ``{repo}`` (the
  repository), ``{case}`` (a folder for this case's own inputs, written by ``make``) and
  ``{out}`` (the output folder, empty unless ``make`` puts a previous output there);
- ``make(case_dir, out_dir, inputs)`` writes the bad input (helpers below);
- ``env`` sets environment variables, ``patch(monkeypatch)`` injects a fault.
"""

from __future__ import annotations

import errno
import os
import shutil
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import numpy as np
import pytest
import yaml
from click.testing import CliRunner

from sinscli.cli.main import cli
from tests.bad_input_makers import both, previous, snapshot, text, yaml_edit
from tests.conftest import imu_frame, write_raw_parquet

REPO = Path(__file__).resolve().parents[1]


@dataclass(frozen=True)
class Case:
    id: str
    argv: tuple[str, ...]
    code: int
    fragment: str
    make: Callable | None = None
    env: dict = field(default_factory=dict)
    patch: Callable | None = None
    absent: tuple[str, ...] = ()


# ------------------------------------------------------------------ shared valid inputs
@pytest.fixture(scope="module")
def inputs(tmp_path_factory) -> Path:
    """Valid artefacts the cases start from (read only by the cases)."""
    d = tmp_path_factory.mktemp("inputs")
    runner = CliRunner()

    def ok(*args):
        res = runner.invoke(cli, [str(a) for a in args], catch_exceptions=False)
        assert res.exit_code == 0, res.output

    ok("simulate", "motion", "--set", "duration=1", "-o", d / "imu.parquet", "-q")
    ok("simulate", "motion", "-c", REPO / "configs/thesis/fig4.yaml", "--set", "duration=1",
       "-o", d / "rate.parquet", "-q")
    ok("simulate", "calibration", "-c", REPO / "configs/calibration/six_position.yaml",
       "--set", "sample_rate_hz=5", "--seed", 1, "-o", d / "session.parquet", "-q")
    ok("sweep-coning", "-c", REPO / "configs/thesis/fig5.yaml", "--method", "SAKS3h4",
       "--set", "mu.points=3", "-o", d / "sweep.parquet", "-q")
    shutil.copy(REPO / "configs/thesis/fig5.yaml", d / "fig5.yaml")
    df, units, meta = imu_frame()
    write_raw_parquet(d / "frame.parquet", df, meta)                 # no truth
    return d


# ------------------------------------------------------------------ bad-input writers
def parquet(df_edit=None, meta_edit=None, name="bad.parquet", meta=True):
    """A make() writing an IMU Parquet from conftest.imu_frame with the data and/or
    metadata edited."""
    def make(case, out, inp):
        df, units, m = imu_frame()
        if df_edit:
            df = df_edit(df)
        if meta_edit:
            m = meta_edit(m)
        write_raw_parquet(case / name, df, m if meta else None)
    return make


def cut_yaml(src: str, name: str, drop_lines: int):
    """A YAML artefact without its last ``drop_lines`` lines (a copy cut short; it still
    parses)."""
    def make(case, out, inp):
        lines = (inp / src).read_text().splitlines(keepends=True)
        (case / name).write_text("".join(lines[:-drop_lines]))
    return make


def session_without(section: str):
    def make(case, out, inp):
        from sinscli.io import read_table, write_table

        t = read_table(inp / "session.parquet")
        data = t.data.copy()
        data.loc[data["section"] == section, "section"] = ""
        write_table(case / "bad.parquet", data, "imu", t.meta["units"],
                    {k: v for k, v in t.meta.items() if k != "units"})
    return make


def small_csv(edit_mapping=None, edit_csv=None):
    """A 40-row CSV and its mapping (as tests/test_import.py), optionally broken."""
    def make(case, out, inp):
        rows = ["time_ms,gx,gy,gz,ax,ay,az,pos"]
        for k in range(40):
            label = "a" if 5 <= k < 15 else "b" if 20 <= k < 30 else ""
            rows.append(f"{k * 20},{0.01 * k},0,-1,0,0,{1.0 if label != 'b' else -1.0},{label}")
        csv = "\n".join(rows) + "\n"
        if edit_csv:
            csv = edit_csv(csv)
        (case / "rec.csv").write_text(csv)
        mapping = {"columns": {"gyro": ["gx", "gy", "gz"], "accel": ["ax", "ay", "az"],
                               "time": "time_ms", "section": "pos"},
                   "gyro_unit": "deg", "accel_unit": "g", "time_unit": "ms"}
        if edit_mapping:
            edit_mapping(mapping)
        (case / "map.yaml").write_text(yaml.safe_dump(mapping))
    return make


def raising(target: str, exc: BaseException):
    """A patch() making ``module.attribute`` raise ``exc`` when called."""
    module, attr = target.rsplit(".", 1)

    def patch(mp):
        def boom(*a, **k):
            raise exc
        mp.setattr(f"{module}.{attr}", boom)
    return patch


def disk_full(mp):
    """Every Parquet write fails as on a full disk (after its temporary file exists)."""
    def full(*a, **k):
        raise OSError(errno.ENOSPC, "No space left on device")
    mp.setattr("pyarrow.parquet.write_table", full)


def unwritable_out(mp):
    """The output folder may not be written (root ignores permission bits: patched too)."""
    real = os.access

    def access(path, mode, *a, **k):
        if (mode & os.W_OK) and Path(path).resolve() == _OUT[0].resolve():
            return False
        return real(path, mode, *a, **k)
    mp.setattr(os, "access", access)


_OUT: list[Path] = [Path(".")]        # the running case's output folder, for unwritable_out

SIM = ("simulate", "motion")
FIG4 = "{repo}/configs/thesis/fig4.yaml"
FIG5 = "{repo}/configs/thesis/fig5.yaml"
SIX = "{repo}/configs/calibration/six_position.yaml"
SPATIAL = "{repo}/configs/calibration/spatial.yaml"
AKS = "{repo}/configs/thesis/calibration_accel_aks05.yaml"
OUT = "{out}/o.parquet"

# ------------------------------------------------------------------ the catalogue
ARTEFACT_CASES = [
    Case("missing-file", ("info", "{case}/nope.parquet"), 1, "nope.parquet: no such file"),
    Case("input-is-folder", ("integrate", "{case}", "-o", OUT), 2,
         "Invalid value for 'RECORD'"),
    Case("yaml-input-is-folder", ("calibrate", "{in}/session.parquet", "--schedule", "{case}",
                                  "-o", "{out}/c.yaml"), 2, "Invalid value for '--schedule'"),
    Case("not-parquet", ("info", "{case}/bad.parquet"), 1, "not a readable Parquet file",
         text("bad.parquet", "this is not parquet")),
    Case("no-sinscli-metadata", ("info", "{case}/bad.parquet"), 1, "no sinscli metadata",
         parquet(meta=False)),
    Case("wrong-schema", ("integrate", "{case}/bad.parquet", "-o", OUT), 1,
         "bad.parquet: schema is 'attitude', expected 'imu'",
         parquet(meta_edit=lambda m: {**m, "schema": "attitude"})),
    Case("newer-schema-version", ("info", "{case}/bad.parquet"), 1,
         "schema version 9 is not readable by this sinscli",
         parquet(meta_edit=lambda m: {**m, "schema_version": 9})),
    Case("missing-column", ("info", "{case}/bad.parquet"), 1, "missing column 'gyro_y'",
         parquet(df_edit=lambda d: d.drop(columns="gyro_y"))),
    Case("nan-value", ("integrate", "{case}/bad.parquet", "-o", OUT), 1,
         "column 'gyro_z' has 1 NaN or infinite value(s), first at row 7",
         parquet(df_edit=lambda d: d.assign(gyro_z=np.where(np.arange(len(d)) == 7, np.nan, 0)))),
    Case("inf-value", ("info", "{case}/bad.parquet"), 1,
         "column 'gyro_x' has 1 NaN or infinite value(s), first at row 3",
         parquet(df_edit=lambda d: d.assign(gyro_x=np.where(np.arange(len(d)) == 3, np.inf, 0)))),
    Case("time-not-increasing", ("info", "{case}/bad.parquet"), 1,
         "column 't' is not strictly increasing (at row 10)",
         parquet(df_edit=lambda d: d.assign(t=np.where(np.arange(len(d)) == 10, d["t"].shift(1),
                                                        d["t"])))),
    Case("wrong-units", ("info", "{case}/bad.parquet"), 1, "column 'gyro_x' has units 'deg'",
         parquet(meta_edit=lambda m: {**m, "units": {**m["units"], "gyro_x": "deg"}})),
    Case("units-vs-gyro-kind", ("info", "{case}/bad.parquet"), 1,
         "gyro_kind 'increment' needs 'rad'",
         parquet(meta_edit=lambda m: {**m, "units": {**m["units"], "gyro_x": "rad/s"}})),
    Case("unknown-frame", ("info", "{case}/bad.parquet"), 1, "metadata 'frame' is 'xyz'",
         parquet(meta_edit=lambda m: {**m, "frame": "xyz"})),
    Case("yaml-cut-short", ("info", "{case}/f.fits.yaml"), 1,
         "f.fits.yaml: damaged coning_fits artefact: it does not end with 'end: true'",
         cut_yaml("sweep.fits.yaml", "f.fits.yaml", 2)),
    Case("yaml-missing-key", ("info", "{case}/f.fits.yaml"), 1,
         "damaged coning_fits artefact: missing key 'fits.poisson-picard-s3n4[0].points_used'",
         yaml_edit("sweep.fits.yaml", "f.fits.yaml",
                     lambda d: d["fits"][next(iter(d["fits"]))][0].pop("points_used"))),
    Case("yaml-missing-top-key", ("info", "{case}/f.fits.yaml"), 1,
         "damaged coning_fits artefact: missing key 'source'",
         yaml_edit("sweep.fits.yaml", "f.fits.yaml", lambda d: d.pop("source"))),
    Case("yaml-unknown-kind", ("info", "{case}/f.yaml"), 0,
         "kind 'mystery' is unknown to this sinscli",
         text("f.yaml", "kind: mystery\nversion: 1\nanswer: 42\n")),
    Case("yaml-newer-version", ("info", "{case}/f.yaml"), 0,
         "version 7 of kind 'coning_fits' is unknown: this sinscli reads up to version 1",
         text("f.yaml", "kind: coning_fits\nversion: 7\n")),
    Case("info-config-absent", ("info", "--show-config", "{case}/bad.parquet"), 1,
         "bad.parquet: no resolved config in its metadata", parquet()),
]

CONFIG_CASES = [
    Case("config-missing", (*SIM, "-c", "{case}/no.yaml", "-o", OUT), 1, "no.yaml: no such file"),
    Case("config-unknown-key", (*SIM, "-c", "{case}/c.yaml", "-o", OUT), 1,
         "c.yaml: unknown key 'motion.amplitud_deg'",
         text("c.yaml", "motion:\n  kind: coning\n  amplitud_deg: 3\nduration: 1\n")),
    Case("config-does-not-parse", (*SIM, "-c", "{case}/c.yaml", "-o", OUT), 1,
         "c.yaml: YAML does not parse at line", text("c.yaml", "motion: [unclosed\n")),
    Case("config-not-a-mapping", (*SIM, "-c", "{case}/c.yaml", "-o", OUT), 1,
         "c.yaml: expected a YAML mapping at the top, got list", text("c.yaml", "- 1\n- 2\n")),
    Case("config-not-utf8", (*SIM, "-c", "{case}/c.yaml", "-o", OUT), 1,
         "c.yaml: not a text (UTF-8) file", text("c.yaml", b"\xff\xfe\x00bad")),
    Case("config-out-of-bounds", (*SIM, "-c", "{case}/c.yaml", "-o", OUT), 1,
         "c.yaml: key 'motion.theta_m_deg' must be <= 45 (got 80)",
         text("c.yaml", "motion: {theta_m_deg: 80}\n")),
    Case("config-two-spellings", (*SIM, "-c", "{case}/c.yaml", "-o", OUT), 1,
         "give the same value twice",
         text("c.yaml", "motion: {theta_m: 0.1, theta_m_deg: 5}\n")),
    Case("config-mu-above-limit", (*SIM, "-c", "{case}/c.yaml", "-o", OUT), 1,
         "c.yaml: μ = ω h from keys 'motion.omega' and 'sample_interval' is 6.283 rad; at most 3",
         text("c.yaml", "motion: {omega_hz: 10}\nsample_interval: 0.1\n")),
    Case("cone-mu-above-limit", (*SIM, "--set", "motion.kind=cone", "--set",
                                 "motion.coning_rate=400", "-o", OUT), 1,
         "μ = |Ω| h from keys 'motion.coning_rate' and 'sample_interval' is 4 rad"),
    Case("sweep-mu-above-limit", ("sweep-coning", "-c", "{case}/s.yaml", "-o", OUT), 1,
         "s.yaml: keys 'frequency.max' and 'frequency.h' give μ = ω h = 3.77 rad; at most 3",
         text("s.yaml", "frequency: {h: 0.01, min_hz: 1, max_hz: 60}\n")),
    Case("study-schedule-missing", ("calibrate", "--study", "-c", "{case}/st.yaml", "-o", OUT), 1,
         "st.yaml: methods[0].schedule: no such file",
         text("st.yaml", "name: x\ntriad: accel\nruns: 2\nmethods: [{schedule: none.yaml}]\n"
                         "accel: {}\n")),
]

SET_CASES = [
    Case("set-not-key-value", (*SIM, "--set", "novalue", "-o", OUT), 2,
         "Invalid value for '--set': 'novalue' is not KEY=VALUE"),
    Case("set-unknown-key", ("sweep-coning", "-c", FIG5, "--set", "motion.omega_hz=20",
                             "-o", OUT), 1, "--set motion.omega_hz=20: unknown key 'motion'"),
    Case("set-not-a-number", (*SIM, "--set", "duration=abc", "-o", OUT), 1,
         "--set duration=abc: key 'duration' must be a number (got 'abc')"),
    Case("set-out-of-bounds", (*SIM, "-c", FIG4, "--set", "motion.theta_m_deg=80", "-o", OUT), 1,
         "--set motion.theta_m_deg=80: key 'motion.theta_m_deg' must be <= 45"),
    Case("set-mu-above-limit", (*SIM, "-c", FIG4, "--set", "motion.omega_hz=20", "-o", OUT), 1,
         "--set motion.omega_hz=20: μ = ω h from keys 'motion.omega' and 'sample_interval' "
         "is 6.283 rad; at most 3 rad"),
    Case("set-study-runs", ("calibrate", "--study", "-c", AKS, "--set", "runs=1", "-o", OUT), 1,
         "--set runs=1: key 'runs' must be >= 2 (got 1)"),
    Case("set-schedule-rate", ("simulate", "calibration", "-c", SIX, "--set",
                               "sample_rate_hz=-5", "-o", OUT), 1,
         "--set sample_rate_hz=-5: key 'sample_rate_hz' must be > 0"),
]

OUTPUT_CASES = [
    Case("output-exists", (*SIM, "--set", "duration=0.1", "-o", OUT), 1,
         "o.parquet: output exists (use --force to overwrite)", previous("o.parquet")),
    Case("output-folder-missing", (*SIM, "--set", "duration=0.1", "-o", "{out}/no/o.parquet"),
         1, "output folder {out}/no does not exist"),
    Case("output-trailing-slash", (*SIM, "--set", "duration=0.1", "-o", "{out}/runs/"), 2,
         "'{out}/runs/' names a folder (it ends with '/')"),
    Case("output-is-folder", (*SIM, "--set", "duration=0.1", "-o", "{out}"), 2,
         "is a directory"),
    Case("fits-trailing-slash", ("sweep-coning", "-c", FIG5, "--fits", "{out}/", "-o", OUT), 2,
         "Invalid value for '--fits'"),
    Case("output-is-input", ("integrate", "{in}/imu.parquet", "-o", "{in}/imu.parquet",
                             "--force"), 1, "imu.parquet: the same file as the input"),
    Case("two-outputs-one-file", ("sweep-coning", "-c", FIG5, "-o", OUT, "--fits", OUT), 1,
         "o.parquet: the same file as the output"),
    Case("sibling-exists", ("sweep-coning", "-c", FIG5, "-o", OUT), 1,
         "o.fits.yaml: output exists (use --force to overwrite)", previous("o.fits.yaml")),
    Case("stand-states-exist", ("simulate", "calibration", "-c", SIX, "-o", OUT), 1,
         "o.stand.parquet: output exists", previous("o.stand.parquet")),
    Case("output-folder-unwritable", (*SIM, "--set", "duration=0.1", "-o", OUT), 1,
         "output folder {out} is not writable", patch=unwritable_out),
    Case("disk-full", ("sweep-coning", "-c", FIG5, "--method", "SAKS3h4", "--set",
                       "mu.points=3", "-o", OUT), 1,
         "o.parquet: cannot write: No space left on device", patch=disk_full),
    Case("report-into-run-folder", ("report", "{in}", "-o", "{in}", "--force"), 1,
         "the same file as the input"),
    Case("report-run-folder-missing", ("report", "{case}/none", "-o", "{out}/r"), 1,
         "none: no such run folder"),
    Case("report-unknown-item", ("report", "{in}", "-o", "{out}/r", "--item", "nope"), 1,
         "unknown report item(s) ['nope']"),
]

MEMORY = {"SINSCLI_MEMORY_LIMIT": "2G"}
MEMORY_CASES = [
    Case("memory-import", ("import", "{repo}/configs/real/example_ferraris_session.csv", "--map",
                           "{repo}/configs/real/ferraris_mapping.yaml", "-o", OUT), 1,
         "example_ferraris_session.csv: 0.9955 MB of CSV text: the run needs about 5.97 MB of memory",
         env={"SINSCLI_MEMORY_LIMIT": "1M"}),
    # `simulate motion` streams (issue 21): its memory is a row group's, whatever the record
    # (tests/test_simulate_stream.py); the in-memory sinscli.simulate_motion is still
    # refused ahead (tests/test_memory_limits.py)
    Case("memory-simulate-calibration", ("simulate", "calibration", "-c", SPATIAL, "--set",
                                         "sample_rate_hz=1e6", "-o", OUT), 1,
         "2.88e+08 samples (key 'sample_rate_hz' 1e+06 Hz over 288 s of positions): the run "
         "needs about 115 GB of memory", env=MEMORY),
    Case("memory-sweep", ("sweep-coning", "-c", FIG5, "--set", "mu.min=1e-5", "--set",
                          "periods=30", "-o", OUT), 1,
         "1.88e+07 gyro samples in the largest case (key 'periods' 30, smallest μ 1e-05 rad "
         "from key 'mu.min')", env=MEMORY),
    # a streamed integration needs a batch, whatever the record: only the options that hold
    # the whole record in memory (here the coning compensation) estimate what they need
    Case("memory-integrate", ("integrate", "{in}/imu.parquet", "--coning-compensation",
                              "-o", OUT), 1,
         "imu.parquet: 100 gyro samples in one coning window: the run needs about 20 kB of memory",
         env={"SINSCLI_MEMORY_LIMIT": "10K"}),
    Case("memory-study", ("calibrate", "--study", "-c", AKS, "--set", "runs=100000", "-o", OUT),
         1, "per-run rows (key 'runs' 100000 x 3 methods", env=MEMORY),
]

COMMAND_CASES = [
    Case("unknown-method", ("integrate", "{in}/imu.parquet", "-m", "nope", "-o", OUT), 1,
         "-m/--method nope: unknown method 'nope'"),
    Case("columns-unknown", ("integrate", "{in}/imu.parquet", "--columns", "time,nope", "-o",
                             OUT), 2, "'nope' is not an attitude column or group"),
    Case("columns-errors-without-reference", ("integrate", "{in}/imu.parquet", "--columns",
                                              "time,ref_errors", "-o", OUT), 1,
         "{in}/imu.parquet: --columns ref_err_yaw: the record has no reference attitude columns"),
    Case("batch-rows-too-small", ("integrate", "{in}/imu.parquet", "--batch-rows", "10", "-o",
                                  OUT), 2, "Invalid value for '--batch-rows'"),
    Case("method-wrong-input", ("integrate", "{in}/rate.parquet", "-m", "SAKS3h4", "-o", OUT),
         1, "takes gyro increments, the data are rates"),
    Case("initial-truth-absent", ("integrate", "{in}/frame.parquet", "--initial", "truth",
                                  "-o", OUT), 1, "frame.parquet: the record has no truth"),
    Case("initial-twice", ("integrate", "{in}/imu.parquet", "--initial", "truth",
                           "--initial-euler-deg", "0", "0", "0", "-o", OUT), 2,
         "give --initial or --initial-euler-deg, not both"),
    Case("earth-rate-no-latitude", ("integrate", "{in}/imu.parquet", "--earth-rate", "-o", OUT),
         2, "--earth-rate needs --latitude-deg"),
    Case("latitude-out-of-range", ("integrate", "{in}/imu.parquet", "--earth-rate",
                                   "--latitude-deg", "95", "-o", OUT), 2, "'--latitude-deg'"),
    Case("motion-has-no-seed", (*SIM, "--seed", "1", "-o", OUT), 2, "No such option '--seed'"),
    Case("calibrate-seed-outside-study", ("calibrate", "{in}/session.parquet", "-o",
                                          "{out}/c.yaml", "--seed", "1"), 2,
         "--config, --summary, --set and --seed apply to --study only"),
    Case("study-without-config", ("calibrate", "--study", "-o", OUT), 2,
         "--study needs --config"),
    Case("simulate-calibration-without-config", ("simulate", "calibration", "-o", OUT), 2,
         "Missing option '--config'"),
    Case("session-section-missing", ("calibrate", "{case}/bad.parquet", "-o", "{out}/c.yaml"),
         1, "bad.parquet: section 'z_a' missing (schedule six_position needs", session_without("z_a")),
    Case("import-missing-column", ("import", "{case}/rec.csv", "--map", "{case}/map.yaml",
                                   "-o", OUT), 1, "rec.csv: no column 'gq'",
         small_csv(edit_mapping=lambda m: m["columns"].update(gyro=["gx", "gy", "gq"]))),
    Case("import-bad-unit", ("import", "{case}/rec.csv", "--map", "{case}/map.yaml", "-o", OUT),
         1, "key 'gyro_unit' is 'rpm'; choose one of",
         small_csv(edit_mapping=lambda m: m.update(gyro_unit="rpm"))),
    Case("import-non-numeric", ("import", "{case}/rec.csv", "--map", "{case}/map.yaml",
                                "-o", OUT), 1,
         "rec.csv: column 'time_ms' has 1 missing or non-numeric value(s), first at line 12 ('200x')",
         small_csv(edit_csv=lambda c: c.replace("\n200,", "\n200x,", 1))),
    Case("import-mapping-missing", ("import", "{repo}/configs/real/example_ferraris_session.csv",
                                    "--map", "{case}/m.yaml", "-o", OUT), 1, "m.yaml: no such file"),
    Case("import-neither-map-nor-guess", ("import", "{repo}/configs/real/vqf_imu_data.npz",
                                          "-o", OUT), 2,
         "Missing option '--map' (give a mapping, or --guess to have one proposed"),
    Case("import-guess-with-output", ("import", "{repo}/configs/real/vqf_imu_data.npz",
                                      "--guess", "-o", OUT), 2,
         "--guess prints a proposed mapping and writes nothing"),
    Case("import-guess-not-a-recording", ("import", "{repo}/README.md", "--guess"), 1,
         "README.md: not a recording --guess can read (no line of numbers"),
]

FAULT_CASES = [
    Case("internal-error", (*SIM, "--set", "duration=0.1", "-o", OUT), 70,
         "internal error: ZeroDivisionError: boom (a bug of sinscli: please report it; rerun "
         "with --debug for the traceback)",
         patch=raising("sinscli.motion.record_stream.record_parts", ZeroDivisionError("boom"))),
    Case("memory-error-slipped-through", (*SIM, "--set", "duration=0.1", "-o", OUT), 70,
         "internal error: MemoryError: out of memory although the memory estimate allowed",
         patch=raising("sinscli.motion.record_stream.record_parts", MemoryError())),
    Case("ctrl-c", ("sweep-coning", "-c", FIG5, "-o", OUT), 130, "interrupted (Ctrl-C)",
         patch=raising("sinscli.drift.sweep.run_sweep", KeyboardInterrupt())),
    Case("ctrl-c-while-writing", ("sweep-coning", "-c", FIG5, "--method", "SAKS3h4", "--set",
                                  "mu.points=3", "-o", OUT), 130, "interrupted (Ctrl-C)",
         patch=raising("pyarrow.parquet.write_table", KeyboardInterrupt())),
    Case("unreadable-config", (*SIM, "-c", "{case}/c.yaml", "-o", OUT), 1,
         "c.yaml: cannot read: Permission denied", text("c.yaml", "duration: 1\n"),
         patch=lambda mp: mp.setattr(Path, "read_text", _denied)),
]


def _denied(self, *a, **k):
    raise PermissionError(errno.EACCES, "Permission denied", str(self))


# ------------------------------------------------------------------ plausibility
REAL = "{repo}/configs/real"
FERRARIS_CSV = REAL + "/example_ferraris_session.csv"


def real_mapping(name="map.yaml", drop=(), csv=None, **changes):
    """A make() writing the real Ferraris mapping with absolute paths and some keys changed
    (declared units that do not fit the data); ``csv`` = an edit of the CSV text."""
    def make(case, out, inp):
        real = REPO / "configs" / "real"
        doc = yaml.safe_load((real / "ferraris_mapping.yaml").read_text())
        doc["sections_json"] = str(real / doc["sections_json"])
        doc["schedule"] = str((real / doc["schedule"]).resolve())
        doc.update(changes)
        for key in drop:
            doc.pop(key)
        (case / name).write_text(yaml.safe_dump(doc))
        if csv is not None:
            (case / "rec.csv").write_text(csv((real / "example_ferraris_session.csv").read_text()))
    return make


def _ms_column(text: str) -> str:
    lines = text.splitlines()
    return "\n".join([lines[0] + ",t_ms"] + [f"{r},{int(r.split(',')[0]) * 1000.0 / 102.4!r}"
                                             for r in lines[1:]]) + "\n"


def reversed_spatial(case, out, inp):
    """A simulated spatial session and its schedule with the spin direction reversed."""
    res = CliRunner().invoke(cli, ["simulate", "calibration", "-c",
                                   str(REPO / "configs/calibration/spatial.yaml"), "--seed", "1",
                                   "--set", "sample_rate_hz=20", "-o", str(case / "sp.parquet"),
                                   "-q"], catch_exceptions=False)
    assert res.exit_code == 0, res.output
    doc = yaml.safe_load((REPO / "configs/calibration/spatial.yaml").read_text())
    for position in doc["positions"]:
        position["spin_deg_s"] = -position["spin_deg_s"]
    (case / "reversed.yaml").write_text(yaml.safe_dump(doc, sort_keys=False))


PLAUSIBILITY_CASES = [
    Case("import-accel-declared-g", ("import", FERRARIS_CSV, "--map", "{case}/map.yaml", "-o", OUT),
         1, "median |f| over the static holds is 95.1 m/s^2 with accel_unit 'g'",
         real_mapping(accel_unit="g")),
    Case("import-gyro-declared-rad-s", ("import", FERRARIS_CSV, "--map", "{case}/map.yaml",
                                        "-o", OUT), 1, "gyro_unit 'deg/s' would give",
         real_mapping(gyro_unit="rad/s")),
    Case("import-time-ms-declared-s", ("import", "{case}/rec.csv", "--map", "{case}/map.yaml",
                                       "-o", OUT), 1,
         "gives a sample rate of 0.1024 Hz, outside the plausible IMU band 1 Hz ... 100 kHz",
         real_mapping(drop=("sample_rate_hz",), csv=_ms_column, source="rec.csv",
                      columns={"gyro": ["gyr_x", "gyr_y", "gyr_z"],
                               "accel": ["acc_x", "acc_y", "acc_z"], "time": "t_ms"},
                      time_unit="s")),
    Case("import-sample-rate-key-outside-band", ("import", FERRARIS_CSV, "--map",
                                                 "{case}/map.yaml", "-o", OUT), 1,
         "gives a sample rate of 0.5 Hz, outside the plausible IMU band",
         real_mapping(sample_rate_hz=0.5)),
    Case("calibrate-reversed-schedule", ("calibrate", "{case}/sp.parquet", "--schedule",
                                         "{case}/reversed.yaml", "-o", "{out}/c.yaml"), 1,
         "moving section(s) reversed", reversed_spatial),
    Case("calibrate-no-check-with-study", ("calibrate", "--study", "-c",
                                           "{repo}/configs/thesis/calibration_accel_aks05.yaml",
                                           "--no-check", "all", "-o", OUT), 2,
         "--no-check do not apply to --study"),
]

# ------------------------------------------------------------------ recordings (import)
def stamped(edit=None, name="rec.csv", rows=None, **mapping):
    """A make() writing the first 2000 rows of the real Ferraris CSV (``rows`` of them)
    with a millisecond time column ``t`` (102.4 Hz, rounded), ``edit(stamps)`` applied,
    and a mapping without sections (``mapping`` keys added)."""
    def make(case, out, inp):
        lines = (REPO / "configs/real/example_ferraris_session.csv").read_text().splitlines()
        keep = np.arange(2000) if rows is None else np.asarray(rows)
        stamps = np.round(keep * 1000.0 / 102.4).astype(np.int64)
        if edit is not None:
            stamps = edit(stamps)
        body = [lines[0] + ",t"] + [f"{lines[1 + k]},{int(s)}" for k, s in zip(keep, stamps)]
        (case / name).write_text("\n".join(body) + "\n")
        doc = {"columns": {"gyro": ["gyr_x", "gyr_y", "gyr_z"],
                           "accel": ["acc_x", "acc_y", "acc_z"], "time": "t"},
               "gyro_unit": "deg/s", "accel_unit": "m/s^2", "time_unit": "ms", **mapping}
        (case / "map.yaml").write_text(yaml.safe_dump(doc))
    return make


def _late(stamps):
    stamps = stamps.copy()
    stamps[300] += 4
    return stamps


def _swapped(stamps):
    stamps = stamps.copy()
    stamps[[700, 701]] = stamps[[701, 700]]
    return stamps


def _repeated(stamps):
    stamps = stamps.copy()
    stamps[51] = stamps[50]
    return stamps


def archive(name="a.npz", edit=None, **mapping):
    """A make() writing an .npz (gyr 100 x 3 rad/s, acc 100 x 3 m/s^2, fs 100 Hz), the
    arrays edited by ``edit(dict)``, and its mapping (``mapping`` keys replace the
    defaults)."""
    def make(case, out, inp):
        arrays = {"gyr": np.zeros((100, 3)), "acc": np.tile([0.0, 0.0, 9.81], (100, 1)),
                  "fs": np.float64(100.0)}
        if edit is not None:
            edit(arrays)
        np.savez(case / name, **arrays)
        doc = {"columns": {"gyro": "gyr", "accel": "acc"}, "gyro_unit": "rad/s",
               "sample_rate_key": "fs", **mapping}
        (case / "map.yaml").write_text(yaml.safe_dump(doc))
    return make


def _nan_at_17(arrays):
    arrays["gyr"][17, 1] = np.nan


def _transposed(arrays):
    arrays["gyr"] = arrays["gyr"].T.copy()


IMPORT = ("import", "{case}/rec.csv", "--map", "{case}/map.yaml", "-o", OUT)
IMPORT_NPZ = ("import", "{case}/a.npz", "--map", "{case}/map.yaml", "-o", OUT)
KEEP = [*range(1000), *range(1100, 2000)]
RECORDING_CASES = [
    Case("import-gap", IMPORT, 1, "1 gap(s) in time column 't' (ms), the first after line "
         "1001 at t = 9.756 s: 986 ms without a sample (about 100 missing at "
         "102.4 Hz", stamped(rows=KEEP)),
    Case("import-gap-split-existing-segment", (*IMPORT, "--split-gaps"), 1,
         "o.seg2.parquet: output exists (use --force to overwrite)",
         both(stamped(rows=KEEP), previous("o.seg2.parquet"))),
    Case("import-jitter-beyond-tolerance", IMPORT, 1, "jitters beyond the tolerance: the "
         "stamp at line 302 (t = 2.934 s) is 4.307 ms off the fitted uniform "
         "grid, more than 0.25 x the 9.766 ms sample interval = 2.441 ms", stamped(_late)),
    Case("import-jitter-tolerance-out-of-range", IMPORT, 1,
         "key 'time_base.jitter_tolerance' must be < 0.5 (got 0.6)",
         stamped(time_base={"jitter_tolerance": 0.6})),
    Case("import-rows-out-of-order", IMPORT, 1, "rows out of time order: column 't' goes back "
         "at line 703 (6836 after 6846; 1 such step(s)); sort them with --sort",
         stamped(_swapped)),
    Case("import-repeated-stamp", (*IMPORT, "--sort"), 1, "column 't' repeats the stamp 488 at "
         "line 52 and line 53", stamped(_repeated)),
    Case("import-saturated-gyro", IMPORT, 1, "gyro column 'gyr_z' is at the rail at line "
         "1421 (t = 13.857 s): 410.4 deg/s, |value| >= 0.99 x the range 400 deg/s "
         "(gyro_range, mapping {case}/map.yaml); 27 sample(s) saturated in gyr_z",
         stamped(gyro_range_deg_s=400)),
    Case("import-unknown-time-unit", IMPORT, 1, "key 'time_unit' is 'min'; choose one of s, "
         "ms, us, ns", stamped(time_unit="min")),
    Case("import-unknown-reference-order", IMPORT, 1, "key 'reference.order' is 'wxyz'; "
         "choose one of scalar_first, scalar_last",
         stamped(reference={"columns": ["a", "b", "c", "d"], "order": "wxyz"})),
    Case("import-reference-column-missing", IMPORT, 1, "rec.csv: no column 'qw' (mapping "
         "{case}/map.yaml reference.columns); the CSV has n_samples, gyr_x",
         stamped(reference={"columns": ["qw", "qx", "qy", "qz"], "order": "scalar_first"})),
    Case("import-npz-array-missing", IMPORT_NPZ, 1, "a.npz: no array 'gyro' (mapping "
         "{case}/map.yaml columns.gyro); the archive has gyr 100x3, acc 100x3, fs scalar",
         archive(columns={"gyro": "gyro"})),
    Case("import-npz-rate-key-missing", IMPORT_NPZ, 1, "a.npz: no array 'sampling_rate' "
         "(mapping {case}/map.yaml sample_rate_key)", archive(sample_rate_key="sampling_rate")),
    Case("import-npz-nan", IMPORT_NPZ, 1, "a.npz: array 'gyr[:, 1]' has 1 NaN or infinite "
         "value(s), first at index 17 (nan)", archive(edit=_nan_at_17)),
    Case("import-npz-transposed", IMPORT_NPZ, 1, "a.npz: array 'gyr' (mapping {case}/map.yaml "
         "columns.gyro) has shape (3, 100), expected (N, 3) (transposed? store it as N x k)",
         archive(edit=_transposed)),
    Case("import-npz-unknown-unit", IMPORT_NPZ, 1, "key 'accel_unit' is 'ft/s^2'; choose one "
         "of", archive(accel_unit="ft/s^2")),
    Case("memory-import-npz", ("import", "{repo}/configs/real/vqf_imu_data.npz", "--map",
                               "{repo}/configs/real/vqf_mapping.yaml", "-o", OUT), 1,
         "vqf_imu_data.npz: 0.4865 MB of arrays (uncompressed): the run needs about 3.89 MB",
         env={"SINSCLI_MEMORY_LIMIT": "1M"}),
    Case("import-csv-rate-key", ("import", FERRARIS_CSV, "--map", "{case}/map.yaml", "-o", OUT),
         1, "sample_rate_key names an array of an .npz archive; "
         "{repo}/configs/real/example_ferraris_session.csv is read as CSV", archive()),
]

# ------------------------------------------------------------------ split runs (Dask, resume)
def hide_dask(mp):
    """Dask is not installed (its imports fail)."""
    import sys

    for name in ("dask", "distributed"):
        mp.setitem(sys.modules, name, None)


def kept_parts(config: str = "0" * 64, manifest: str | None = None):
    """A partial-results folder out/o.parquet.parts of an interrupted sweep-coning run
    (its config digest ``config``; or a ``manifest`` text as given) with one finished part."""
    def make(case, out, inp):
        import json

        from sinscli import __version__

        parts = out / "o.parquet.parts"
        parts.mkdir()
        doc = {"kind": "sinscli_parts", "key": "k", "command": "sweep-coning",
               "version": __version__, "config": config, "seed": None,
               "split": "one task per (amplitude, epsilon, point)"}
        (parts / "manifest.json").write_text(manifest if manifest is not None
                                             else json.dumps(doc))
        (parts / "p00000.parquet").write_bytes(b"PAR1")
    return make


SWEEP3 = ("sweep-coning", "-c", FIG5, "--method", "SAKS3h4", "--set", "mu.points=3")
DISTRIBUTED_CASES = [
    Case("scheduler-dask-missing", (*SWEEP3, "--scheduler", "processes", "-o", OUT), 1,
         "--scheduler processes: Dask is not installed (dask missing); install it with pip "
         "install 'sinscli[dask]'", patch=hide_dask),
    Case("study-scheduler-dask-missing", ("calibrate", "--study", "-c", AKS, "--scheduler",
                                          "tcp://127.0.0.1:8786", "-o", OUT), 1,
         "--scheduler tcp://127.0.0.1:8786: Dask is not installed", patch=hide_dask),
    Case("scheduler-bad-value", (*SWEEP3, "--scheduler", "localhost:8786", "-o", OUT), 2,
         "Invalid value for '--scheduler': 'localhost:8786' is neither 'processes' (a local "
         "pool) nor tcp://HOST:PORT"),
    Case("scheduler-bad-port", (*SWEEP3, "--scheduler", "tcp://127.0.0.1:99999", "-o", OUT), 2,
         "Invalid value for '--scheduler': 'tcp://127.0.0.1:99999' is neither"),
    Case("scheduler-nothing-listening", ("calibrate", "--study", "-c", AKS, "--set", "runs=2",
                                         "--scheduler", "tcp://127.0.0.1:9", "-o", OUT), 1,
         "--scheduler tcp://127.0.0.1:9: no Dask scheduler answered within 1 s",
         env={"SINSCLI_SCHEDULER_TIMEOUT": "1"}),
    Case("scheduler-timeout-not-a-number", (*SWEEP3, "--scheduler", "tcp://127.0.0.1:9", "-o",
                                            OUT), 1,
         "SINSCLI_SCHEDULER_TIMEOUT='soon': give a number of seconds > 0",
         env={"SINSCLI_SCHEDULER_TIMEOUT": "soon"}),
    Case("scheduler-without-study", ("calibrate", "{in}/session.parquet", "--scheduler",
                                     "processes", "-o", "{out}/c.yaml"), 2,
         "--scheduler, --resume and --batch apply to --study only"),
    Case("study-batch-zero", ("calibrate", "--study", "-c", AKS, "--batch", "0", "-o", OUT), 2,
         "Invalid value for '--batch': 0 is not in the range x>=1"),
    Case("resume-config-changed", (*SWEEP3, "--resume", "-o", OUT), 1,
         "--resume: {out}/o.parquet.parts was written for config digest 000000000000, not for "
         "config digest", kept_parts()),
    Case("resume-manifest-damaged", (*SWEEP3, "--resume", "-o", OUT), 1,
         "o.parquet.parts/manifest.json: damaged", kept_parts(manifest="{not json")),
    Case("parts-kept-without-resume", (*SWEEP3, "-o", OUT), 1,
         "{out}/o.parquet.parts: holds 1 finished task(s) of an interrupted run: add --resume "
         "to continue it, or --force to start over", kept_parts()),
]

# ------------------------------------------------------------------ integrate pipeline
def stand(name="st.parquet", rate_hz=50.0, segments=None, **extra):
    """A make() writing a small simulated stand session (noiseless unless ``extra`` says)."""
    def make(case, out, inp):
        import yaml as _yaml

        cfg = {"name": "st", "sample_rate_hz": rate_hz, "gyro_kind": "increment",
               "accel_kind": "specific_force", "segments": segments or [
                   {"kind": "static", "duration_s": 4.0},
                   {"kind": "rotation", "duration_s": 1.0, "rate_deg_s": [0, 0, 90]},
                   {"kind": "static", "duration_s": 2.0}], **extra}
        (case / "st.yaml").write_text(_yaml.safe_dump(cfg))
        res = CliRunner().invoke(cli, ["simulate", "stand", "-c", str(case / "st.yaml"), "--seed",
                                       "1", "-o", str(case / name), "-q"], catch_exceptions=False)
        assert res.exit_code == 0, res.output
    return make


def with_reference(src="st.parquet", name="ref.parquet"):
    """A make() adding ref_q columns (the truth) to a record of {case}."""
    def make(case, out, inp):
        from sinscli.io import read_table, write_table

        t = read_table(case / src)
        df = t.data.assign(**{f"ref_q{i}": t.data[f"truth_q{i}"] for i in range(4)})
        units = {**t.units, **{f"ref_q{i}": "-" for i in range(4)}}
        meta = {k: v for k, v in t.meta.items()
                if k not in ("schema", "schema_version", "units", "package_version")}
        write_table(case / name, df, "imu", units, meta)
    return make


def calibration_yaml(units=None, session_columns=None):
    """A make() writing {case}/cal.yaml for {case}/st.parquet; ``units`` replaces its units,
    ``session_columns`` makes its session a copy of the record imported with other gyro
    columns (another sensor layout)."""
    def make(case, out, inp):
        from sinscli.io import read_table, write_table

        session = case / "st.parquet"
        if session_columns is not None:
            t = read_table(session)
            meta = {k: v for k, v in t.meta.items()
                    if k not in ("schema", "schema_version", "units", "package_version")}
            meta["mapping_config"] = {"columns": {"gyro": session_columns}}
            session = case / "other_session.parquet"
            write_table(session, t.data, "imu", t.units, meta)
        eye = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
        doc = {"kind": "calibration", "version": 1, "session": str(session), "method": "x",
               "schedule": "x", "model": "U = bias + matrix @ x",
               "units": units or {"gyro": "rad/s", "accel": "m/s^2"}, "positions_used": [],
               "positions": {}, "gyro": {"bias": [0.0, 0.0, 0.0], "matrix": eye}, "end": True}
        (case / "cal.yaml").write_text(yaml.safe_dump(doc, sort_keys=False))
    return make


def aligned(window="0:3", heading="auto"):
    """A make() aligning {case}/st.parquet on ``window`` into {case}/al.yaml."""
    def make(case, out, inp):
        res = CliRunner().invoke(cli, ["align", str(case / "st.parquet"), "--window", window,
                                       "--latitude-deg", "50", "--heading", heading, "-o",
                                       str(case / "al.yaml"), "-q"], catch_exceptions=False)
        assert res.exit_code == 0, res.output
    return make


ST = "{case}/st.parquet"
INTEGRATE_CASES = [
    Case("calibration-other-layout", ("integrate", ST, "--calibration", "{case}/cal.yaml", "-o",
                                      OUT), 1,
         "cal.yaml: the calibration was made for another sensor layout: gyro_columns "
         "['gy', 'gx', 'gz'] (its session, {case}/other_session.parquet) but native in "
         "{case}/st.parquet", both(stand(), calibration_yaml(session_columns=["gy", "gx", "gz"]))),
    Case("calibration-other-units", ("integrate", ST, "--calibration", "{case}/cal.yaml", "-o",
                                     OUT), 1,
         "cal.yaml: the calibration was made for gyro outputs in 'raw', but {case}/st.parquet "
         "has gyro outputs in 'rad' (gyro_kind 'increment'): other units",
         both(stand(), calibration_yaml(units={"gyro": "raw"}))),
    Case("align-window-moves", ("align", ST, "--window", "3:6", "--latitude-deg", "50", "-o",
                                "{out}/a.yaml"), 1,
         "window 3:6 s is not static: gyro rate ", stand()),
    Case("mounting-window-outside", ("integrate", "{case}/ref.parquet", "--initial", "reference",
                                     "--estimate-mounting", "5:60", "-o", OUT), 1,
         "--estimate-mounting 5:60 s: lies outside the record's span integrated",
         both(stand(), with_reference())),
    Case("mounting-without-reference", ("integrate", ST, "--estimate-mounting", "1:2", "-o", OUT),
         1, "{case}/st.parquet: --estimate-mounting 1:2 s: the record has no reference attitude (columns ref_q0",
         stand()),
    Case("mounting-single-axis", ("integrate", "{case}/ref.parquet", "--initial", "reference",
                                  "--estimate-mounting", "3:6", "-o", OUT), 1,
         "the IMU turns about one axis only there", both(stand(), with_reference())),
    Case("rate-to-increment-nothing-to-convert", ("integrate", "{in}/imu.parquet",
                                                  "--rate-to-increment", "cubic", "-o", OUT), 1,
         "--rate-to-increment: the data are increments and method 'poisson-picard-s3n4' takes "
         "increments: nothing to convert"),
    Case("alignment-window-not-the-start", ("integrate", ST, "--alignment", "{case}/al.yaml",
                                            "--window", "5:7", "-o", OUT), 1,
         "al.yaml: the alignment holds on its static window 0.02–3 s, but the integration starts "
         "at 4.98 s", both(stand(), aligned())),
    Case("earth-rate-heading-unknown", ("integrate", ST, "--alignment", "{case}/al.yaml",
                                        "--earth-rate", "-o", OUT), 1,
         "the alignment's heading is unknown, so the direction of the Earth's horizontal rate "
         "is too", both(stand(), aligned(heading="unknown"))),
    Case("latitude-not-the-alignments", ("integrate", ST, "--alignment", "{case}/al.yaml",
                                         "--earth-rate", "--latitude-deg", "40", "-o", OUT), 1,
         "--latitude-deg 40: but {case}/al.yaml was made at latitude 50°", both(stand(), aligned())),
    Case("bias-window-moves", ("integrate", ST, "--bias-window", "3:6", "-o", OUT), 1,
         "--bias-window 3:6 s: the window is not static: gyro rate", stand()),
    Case("bias-window-outside", ("integrate", ST, "--bias-window", "10:20", "-o", OUT), 1,
         "--bias-window 10:20 s: lies outside the record", stand()),
    Case("initial-quaternion-not-unit", ("integrate", "{in}/imu.parquet", "--initial-quaternion",
                                         "1", "1", "0", "0", "-o", OUT), 1,
         "--initial-quaternion: |q| = 1.41421, not a unit quaternion"),
    Case("initial-twice-alignment", ("integrate", "{in}/imu.parquet", "--initial", "truth",
                                     "--alignment", "{case}/al.yaml", "-o", OUT), 2,
         "give --initial or --alignment, not both"),
    Case("section-unknown", ("integrate", "{in}/session.parquet", "--section", "nope", "-o", OUT),
         1, "{in}/session.parquet: --section nope: no such section (the record has"),
    Case("raw-gyro-without-calibration", ("integrate", "{case}/bad.parquet", "-o", OUT), 1,
         "gyro outputs are raw (uncalibrated): calibrate the record first (--calibration FILE)",
         parquet(meta_edit=lambda m: {**m, "gyro_kind": "raw",
                                      "units": {**m["units"], **{f"gyro_{a}": "raw" for a in "xyz"}}})),
    # coning compensation
    Case("coning-window-not-positive", ("integrate", "{in}/imu.parquet", "--coning-compensation",
                                        "--coning-window", "0", "-o", OUT), 2,
         "--coning-window"),
    Case("coning-model-missing", ("integrate", "{in}/imu.parquet", "--coning-compensation",
                                  "{case}/nope.fits.yaml", "-o", OUT), 2,
         "nope.fits.yaml: no such file"),
    Case("coning-model-other-method", ("integrate", "{in}/imu.parquet", "-m",
                                       "poisson-picard-s2n2", "--coning-compensation",
                                       "{in}/sweep.fits.yaml", "-o", OUT), 1,
         "{in}/sweep.fits.yaml: no fits for method 'poisson-picard-s2n2'"),
    Case("sweep-coning-model-missing", ("sweep-coning", "-c", "{in}/fig5.yaml",
                                        "--coning-compensation", "{case}/nope.fits.yaml",
                                        "-o", OUT), 2, "nope.fits.yaml: no such file"),
]

#: the whole catalogue
CASES: list[Case] = (ARTEFACT_CASES + CONFIG_CASES + SET_CASES + OUTPUT_CASES + MEMORY_CASES
                     + COMMAND_CASES + FAULT_CASES + PLAUSIBILITY_CASES
                     + RECORDING_CASES + DISTRIBUTED_CASES + INTEGRATE_CASES)


def test_catalogue_is_large_and_unique():
    assert len(CASES) >= 40
    ids = [c.id for c in CASES]
    assert len(ids) == len(set(ids)), sorted(i for i in ids if ids.count(i) > 1)


#: text of numpy, pandas or scipy that a message must never show a user
LEAKS = ("np.float64(", "np.int64(", "np.str_(", "Error tokenizing data", "C error",
         "array must not contain infs or NaNs")


@pytest.mark.parametrize("case", CASES, ids=lambda c: c.id)
def test_bad_input(case: Case, inputs: Path, tmp_path: Path, monkeypatch):
    case_dir, out = tmp_path / "case", tmp_path / "out"
    case_dir.mkdir()
    out.mkdir()
    _OUT[0] = out
    if case.make is not None:
        case.make(case_dir, out, inputs)
    subst = {"in": str(inputs), "repo": str(REPO), "case": str(case_dir), "out": str(out)}
    argv = [a.format(**subst) for a in case.argv]
    before_out, before_in = snapshot(out), snapshot(inputs)
    for key, value in case.env.items():
        monkeypatch.setenv(key, value)
    if case.patch is not None:
        case.patch(monkeypatch)
    res = CliRunner().invoke(cli, argv, catch_exceptions=False)
    monkeypatch.undo()
    fragment = case.fragment.format(**subst)
    assert res.exit_code == case.code, res.output
    assert "Traceback" not in res.output
    # no library's own words: numpy reprs, pandas' tokenizer, scipy's checks
    assert not any(t in res.output for t in LEAKS), res.output
    if case.code == 0:
        assert fragment in res.stdout, res.output
    else:
        err = [line for line in res.stderr.splitlines() if line.strip()]
        if case.code == 2:
            err = err[-1:]                       # after click's Usage / Try lines
        assert len(err) == 1 and err[0].startswith("Error: "), res.output
        assert fragment in err[0], err[0]
        assert "Error" not in res.stdout
    assert snapshot(out) == before_out          # nothing new, nothing half-written, nothing lost
    assert snapshot(inputs) == before_in
    for path in case.absent:
        assert not Path(path.format(**subst)).exists()


# ------------------------------------------------------------------ environment faults
def _copy_package(dest: Path) -> Path:
    """A copy of the sinscli package without any compiled cache, nor the ahead-of-time
    build (sinscli.compiled): its kernels run on numba's JIT, whose cache is the subject."""
    shutil.copytree(REPO / "sinscli", dest / "sinscli",
                    ignore=shutil.ignore_patterns("__pycache__", "*.nbi", "*.nbc", "*.pyc",
                                                  "_kernels*"))
    return dest


SCRIPT = """
import os, sys
from sinscli.cli.main import cli
import sinscli, sinscli.integrators.kernels as k
print("PACKAGE", sinscli.__file__)
print("CACHE", k._JIT["cache"], os.environ.get("NUMBA_CACHE_DIR", ""))
try:
    cli(["simulate", "motion", "--set", "duration=1", "-o", sys.argv[1] + "/m.parquet", "-q"])
except SystemExit as e:
    assert e.code in (0, None), e.code
try:
    cli(["integrate", sys.argv[1] + "/m.parquet", "-o", sys.argv[1] + "/a.parquet", "-q"])
except SystemExit as e:
    assert e.code in (0, None), e.code
print("OK")
"""


def _run_isolated(pkg: Path, home: Path, tmpdir: Path, work: Path, preexec=None):
    import subprocess
    import sys

    env = {k: v for k, v in os.environ.items()
           if k not in ("NUMBA_CACHE_DIR", "XDG_CACHE_HOME", "PYTHONPATH")}
    env.update({"HOME": str(home), "TMPDIR": str(tmpdir), "PYTHONPATH": str(pkg),
                "PYTHONDONTWRITEBYTECODE": "1"})
    return subprocess.run([sys.executable, "-c", SCRIPT, str(work)], env=env, cwd=work,
                          capture_output=True, text=True, timeout=600, preexec_fn=preexec)


def test_kernels_work_when_install_and_home_cannot_be_written(tmp_path):
    """The package's __pycache__ and ~/.cache cannot be made (a file stands in their way,
    which stops root too): numba's cache falls back to a private temporary folder."""
    pkg = _copy_package(tmp_path / "pkg")
    (pkg / "sinscli" / "integrators" / "__pycache__").write_text("not a folder")
    home = tmp_path / "home"
    home.mkdir()
    (home / ".cache").write_text("not a folder")
    tmpdir = tmp_path / "tmp"
    tmpdir.mkdir()
    work = tmp_path / "work"
    work.mkdir()
    res = _run_isolated(pkg, home, tmpdir, work)
    assert res.returncode == 0, res.stderr
    assert f"PACKAGE {pkg}" in res.stdout and "OK" in res.stdout
    fallback = tmpdir / f"sinscli-numba-cache-{os.getuid()}"
    assert f"CACHE True {fallback}" in res.stdout
    assert any(fallback.rglob("*.nbi"))                     # the cache was written there
    assert (work / "a.parquet").exists()


def test_kernels_work_without_any_cache(tmp_path, monkeypatch):
    """No folder can be written at all: no cache, still correct (checked in-process on the
    decision function, since the real temporary folder is always writable here)."""
    import tempfile

    from sinscli import numba_cache

    blocked = tmp_path / "file"
    blocked.write_text("x")
    monkeypatch.delenv("NUMBA_CACHE_DIR", raising=False)
    monkeypatch.setenv("XDG_CACHE_HOME", str(blocked / "cache"))
    monkeypatch.setattr(tempfile, "gettempdir", lambda: str(blocked / "tmp"))
    assert numba_cache.cache_setting(blocked / "src" / "kernels.py") is False
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path / "given"))
    assert numba_cache.cache_setting(blocked / "src" / "kernels.py") is True


def test_fallback_cache_folder_of_another_user_is_not_used(tmp_path, monkeypatch):
    import tempfile

    from sinscli import numba_cache

    blocked = tmp_path / "file"
    blocked.write_text("x")
    shared = tmp_path / "shared"
    shared.mkdir()
    target = shared / f"{numba_cache.FALLBACK_NAME}-{os.getuid()}"
    target.mkdir(mode=0o777)
    os.chmod(target, 0o777)                         # writable by anyone: refused
    monkeypatch.delenv("NUMBA_CACHE_DIR", raising=False)
    monkeypatch.setenv("XDG_CACHE_HOME", str(blocked / "cache"))
    monkeypatch.setattr(tempfile, "gettempdir", lambda: str(shared))
    assert numba_cache.cache_setting(blocked / "src" / "kernels.py") is False

