"""Same seed, same bytes: every command that takes --seed, run twice with one seed (in two
folders, with the same relative output names), writes byte-identical files — Parquet data
and metadata, YAML summaries — and another seed changes the data."""

from __future__ import annotations

from pathlib import Path

import pytest
from click import Context, Group
from click.testing import CliRunner

from sinscli.cli.main import cli
from sinscli.io import read_table

REPO = Path(__file__).resolve().parents[1]

#: command path -> (arguments before --seed, the files it writes, relative to its folder)
RECIPES = {
    "simulate calibration": (
        ["simulate", "calibration", "-c", REPO / "configs/calibration/spatial.yaml",
         "--set", "sample_rate_hz=20", "-o", "s.parquet"],
        ["s.parquet", "s.stand.parquet"]),
    "simulate stand": (
        ["simulate", "stand", "-c", REPO / "configs/thesis/ch5_coning.yaml",
         "--set", "sample_rate_hz=50", "-o", "st.parquet"],
        ["st.parquet"]),
    "align": (
        ["align", "--study", "-c", REPO / "configs/alignment/study.yaml", "--set", "runs=2",
         "--set", "windows_s=[5]", "-o", "st.yaml"],
        ["st.yaml"]),
    "calibrate": (
        ["calibrate", "--study", "-c", REPO / "configs/thesis/calibration_gyro_rl28.yaml",
         "--set", "runs=3", "-o", "runs.parquet"],
        ["runs.parquet", "runs.summary.yaml"]),
}


def _commands_with_seed() -> set[str]:
    found = set()

    def walk(group, path):
        ctx = Context(group)
        for name in group.list_commands(ctx):
            cmd = group.get_command(ctx, name)
            if isinstance(cmd, Group):
                walk(cmd, path + [name])
            elif any("--seed" in p.opts for p in cmd.params):
                found.add(" ".join(path + [name]))
    walk(cli, [])
    return found


def test_every_seeded_command_has_a_recipe():
    seeded = _commands_with_seed()
    assert not seeded - set(RECIPES), f"take --seed but have no recipe in RECIPES: " \
        f"{sorted(seeded - set(RECIPES))}"
    assert not set(RECIPES) - seeded, f"recipes of commands without --seed: " \
        f"{sorted(set(RECIPES) - seeded)}"


def _run(folder: Path, argv, seed, monkeypatch):
    folder.mkdir()
    monkeypatch.chdir(folder)
    res = CliRunner().invoke(cli, [str(a) for a in argv] + ["--seed", str(seed), "-q"],
                             catch_exceptions=False)
    assert res.exit_code == 0, res.output


@pytest.mark.parametrize("name", sorted(RECIPES))
def test_same_seed_same_bytes(name, tmp_path, monkeypatch):
    argv, files = RECIPES[name]
    _run(tmp_path / "a", argv, 7, monkeypatch)
    _run(tmp_path / "b", argv, 7, monkeypatch)
    _run(tmp_path / "c", argv, 8, monkeypatch)
    for f in files:
        a, b = tmp_path / "a" / f, tmp_path / "b" / f
        if f.endswith(".parquet"):
            ta, tb = read_table(a), read_table(b)
            assert ta.meta == tb.meta, f                    # metadata, seed included
            assert ta.meta["seed"] == 7
            assert ta.data.equals(tb.data), f               # data, exactly
            assert not ta.data.equals(read_table(tmp_path / "c" / f).data) or \
                "stand" in f and _stand_is_seed_free(ta)
        assert a.read_bytes() == b.read_bytes(), f          # and the files, byte for byte
    assert sorted(p.name for p in (tmp_path / "a").iterdir()) == sorted(files)


def _stand_is_seed_free(table) -> bool:
    """Stand states hold drawn stand errors unless the schedule has none."""
    return "act_yaw" in table.data and (table.data["act_yaw"] == table.data["cmd_yaw"]).all()
