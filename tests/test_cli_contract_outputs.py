"""The output and seed contract, command by command: an output never overwrites an input
or another output (even with --force), existing outputs need --force, siblings are named
one way, and --seed exists exactly where randomness enters and repeats the run."""

import os
import shutil
from pathlib import Path

import numpy as np
import pytest

from sinscli.cli.outputs import prepare_outputs, seeded, sibling
from sinscli.errors import ArtefactError
from sinscli.io import read_table, read_yaml

REPO = Path(__file__).resolve().parents[1]
CAL = REPO / "configs" / "calibration"
THESIS = REPO / "configs" / "thesis"
REAL = REPO / "configs" / "real"
SUFFIX = "(an output must differ from every input and every other output)"


def _copy(src: Path, folder: Path) -> Path:
    """Inputs are copied: a contract bug must not be able to overwrite a shipped config."""
    dst = folder / src.name
    shutil.copyfile(src, dst)
    return dst


def _refused(res, out, role, other):
    assert res.exit_code == 1, res.output
    assert res.output.strip() == f"Error: {out}: the same file as the {role} {other} {SUFFIX}"


@pytest.fixture
def imu(run, tmp_path):
    path = tmp_path / "imu.parquet"
    assert run("simulate", "motion", "--set", "duration=0.1", "--set", "gyro_kind=increment",
               "-o", path).exit_code == 0
    return path


# ------------------------------------------------------------------ one helper, one naming
@pytest.mark.parametrize("output,suffix,expected", [
    ("runs/fig5.parquet", ".fits.yaml", "runs/fig5.fits.yaml"),
    ("runs/gyro_runs.parquet", ".summary.yaml", "runs/gyro_runs.summary.yaml"),
    ("s.parquet", ".stand.parquet", "s.stand.parquet"),
    ("runs/fig5.v2", ".fits.yaml", "runs/fig5.v2.fits.yaml"),     # only .parquet is replaced
    ("a.parquet.parquet", ".fits.yaml", "a.parquet.fits.yaml"),
])
def test_sibling_replaces_only_the_parquet_extension(output, suffix, expected):
    assert sibling(Path(output), suffix) == Path(expected)
    assert sibling(output, suffix) == Path(expected)


def test_prepare_outputs_names_both_files_and_ignores_force(tmp_path):
    a = tmp_path / "a.parquet"
    a.write_bytes(b"input")
    with pytest.raises(ArtefactError) as exc:
        prepare_outputs([tmp_path / "o.yaml", a], [tmp_path / "cfg.yaml", a], force=True)
    assert str(exc.value) == f"{a}: the same file as the input {a} {SUFFIX}"
    with pytest.raises(ArtefactError, match="the same file as the output"):
        prepare_outputs([tmp_path / "x.yaml", tmp_path / "sub" / ".." / "x.yaml"])
    assert prepare_outputs([tmp_path / "new.yaml", None], [None, a]) == [tmp_path / "new.yaml"]
    assert a.read_bytes() == b"input"


def test_links_to_an_input_are_the_input(tmp_path):
    src = tmp_path / "in.parquet"
    src.write_bytes(b"input")
    soft, hard = tmp_path / "soft.parquet", tmp_path / "hard.parquet"
    soft.symlink_to(src)
    os.link(src, hard)
    for link in (soft, hard):
        with pytest.raises(ArtefactError, match=f"{link.name}: the same file as the input "):
            prepare_outputs([link], [src], force=True)


# ------------------------------------------------------------------ every command
def test_import_output_is_not_the_recording_or_the_mapping(run, tmp_path):
    csv, mapping = _copy(REAL / "example_ferraris_session.csv", tmp_path), \
        _copy(REAL / "ferraris_mapping.yaml", tmp_path)
    before = csv.read_bytes()
    _refused(run("import", csv, "--map", mapping, "-o", csv, "--force"), csv, "input", csv)
    _refused(run("import", csv, "--map", mapping, "-o", mapping, "--force"), mapping, "input",
             mapping)
    assert csv.read_bytes() == before


def test_calibrate_output_is_not_the_session_or_the_schedule(run, tmp_path):
    session = tmp_path / "s.parquet"
    assert run("simulate", "calibration", "-c", CAL / "six_position.yaml", "--seed", 1,
               "--set", "sample_rate_hz=5", "-o", session, "-q").exit_code == 0
    before = session.read_bytes()
    _refused(run("calibrate", session, "-o", session, "--force"), session, "input", session)
    schedule = _copy(CAL / "six_position.yaml", tmp_path)
    _refused(run("calibrate", session, "--schedule", schedule, "-o", schedule, "--force"),
             schedule, "input", schedule)
    assert session.read_bytes() == before


def test_study_outputs_are_not_the_config_nor_each_other(run, tmp_path):
    config = _copy(THESIS / "calibration_accel_aks05.yaml", tmp_path)
    _refused(run("calibrate", "--study", "-c", config, "-o", config, "--force"), config,
             "input", config)
    out = tmp_path / "r.parquet"
    _refused(run("calibrate", "--study", "-c", config, "-o", out, "--summary", config,
                 "--force"), config, "input", config)
    _refused(run("calibrate", "--study", "-c", config, "-o", out, "--summary", out), out,
             "output", out)
    # the default summary exists: refused before anything is written
    sibling(out, ".summary.yaml").write_text("precious")
    res = run("calibrate", "--study", "-c", config, "-o", out)
    assert res.exit_code == 1
    assert res.output.strip() == (f"Error: {tmp_path / 'r.summary.yaml'}: output exists "
                                  "(use --force to overwrite)")
    assert not out.exists()


def test_simulate_calibration_outputs(run, tmp_path):
    config = _copy(CAL / "six_position.yaml", tmp_path)
    _refused(run("simulate", "calibration", "-c", config, "-o", config, "--force"), config,
             "input", config)
    out = tmp_path / "s.parquet"
    _refused(run("simulate", "calibration", "-c", config, "-o", out, "--stand-states", config,
                 "--force"), config, "input", config)
    _refused(run("simulate", "calibration", "-c", config, "-o", out, "--stand-states", out),
             out, "output", out)
    (tmp_path / "s.stand.parquet").write_bytes(b"precious")
    res = run("simulate", "calibration", "-c", config, "-o", out)
    assert res.exit_code == 1 and "s.stand.parquet: output exists" in res.output
    assert not out.exists()


def test_simulate_motion_output_is_not_the_config(run, tmp_path):
    config = _copy(THESIS / "fig4.yaml", tmp_path)
    before = config.read_bytes()
    _refused(run("simulate", "motion", "-c", config, "-o", config, "--force"), config, "input",
             config)
    assert config.read_bytes() == before


def test_integrate_output_is_not_the_record(run, imu):
    before = imu.read_bytes()
    _refused(run("integrate", imu, "-o", imu, "--force"), imu, "input", imu)
    assert imu.read_bytes() == before


def test_sweep_outputs_are_not_the_config_nor_each_other(run, tmp_path):
    config = _copy(THESIS / "fig5.yaml", tmp_path)
    _refused(run("sweep-coning", "-c", config, "-o", config, "--force"), config, "input", config)
    out = tmp_path / "sw.parquet"
    _refused(run("sweep-coning", "-c", config, "-o", out, "--fits", config, "--force"), config,
             "input", config)
    _refused(run("sweep-coning", "-c", config, "-o", out, "--fits", out), out, "output", out)
    (tmp_path / "sw.fits.yaml").write_text("precious")
    res = run("sweep-coning", "-c", config, "-o", out)
    assert res.exit_code == 1 and "sw.fits.yaml: output exists" in res.output
    assert not out.exists()


def test_report_folder_is_not_the_run_folder(run, tmp_path):
    (tmp_path / "kept.txt").write_text("artefact")
    _refused(run("report", tmp_path, "-o", tmp_path, "--force"), tmp_path, "input", tmp_path)
    assert [p.name for p in tmp_path.iterdir()] == ["kept.txt"]


# ------------------------------------------------------------------ the seed
def test_seeded_is_pcg64_of_the_seed_and_draws_one_when_absent():
    rng, meta = seeded(7)
    assert meta == {"seed": 7}
    assert np.array_equal(rng.standard_normal(5), np.random.default_rng(7).standard_normal(5))
    _, drawn = seeded(None)
    assert isinstance(drawn["seed"], int) and 0 <= drawn["seed"] < 2**32


def test_recorded_seed_repeats_a_simulated_session(run, tmp_path):
    a, b = tmp_path / "a.parquet", tmp_path / "b.parquet"
    common = ("simulate", "calibration", "-c", CAL / "six_position.yaml", "--set",
              "sample_rate_hz=5", "-q")
    assert run(*common, "-o", a).exit_code == 0
    seed = read_table(a).meta["seed"]
    assert read_table(tmp_path / "a.stand.parquet").meta["seed"] == seed
    assert run(*common, "--seed", seed, "-o", b).exit_code == 0
    assert read_table(a).data.equals(read_table(b).data)
    assert run(*common, "--seed", seed + 1, "-o", tmp_path / "c.parquet").exit_code == 0
    assert not read_table(a).data.equals(read_table(tmp_path / "c.parquet").data)


def test_study_records_its_seed_in_both_artefacts(run, tmp_path):
    out = tmp_path / "r.parquet"
    assert run("calibrate", "--study", "-c", THESIS / "calibration_accel_aks05.yaml", "--set",
               "runs=2", "--set", "factors=[noise]", "-o", out, "-q").exit_code == 0
    seed = read_table(out).meta["seed"]
    assert read_yaml(tmp_path / "r.summary.yaml")["seed"] == seed


def test_calibrating_a_session_takes_no_seed(run, tmp_path):
    res = run("calibrate", tmp_path / "s.parquet", "-o", tmp_path / "c.yaml", "--seed", 1)
    assert res.exit_code == 2
    assert "Error: --config, --summary, --set and --seed apply to --study only." in res.output


def test_simulate_motion_has_no_seed(run, tmp_path):
    """The motion is exact and deterministic: a --seed would change nothing, so there is none."""
    out = tmp_path / "m.parquet"
    res = run("simulate", "motion", "--set", "duration=0.1", "--seed", 1, "-o", out)
    assert res.exit_code == 2 and "No such option '--seed'" in res.output
    assert not out.exists()
    assert run("simulate", "motion", "--set", "duration=0.1", "-o", out).exit_code == 0
    assert "seed" not in read_table(out).meta
