"""Every ``Example:`` line of every command's ``--help`` runs as written.

The command tree is walked; each example (continuation lines joined) runs in one working
folder that holds the repository's ``configs/`` (a symbolic link) and the empty ``runs/``
and ``runs/thesis/`` folders that ``make reproduce`` makes; an example that reads a file
another example writes runs after it. The ``e.g. --set ...`` of each command's ``--set``
help runs too, added to the command's first config-driven example. And the README's list
of shared options says which commands take each option, as they do.
"""

from __future__ import annotations

import re
import shlex
from pathlib import Path

import pytest
from click import Group
from click.testing import CliRunner

from sinscli.cli.main import cli
from tests.conftest import command_tree

REPO = Path(__file__).resolve().parents[1]
#: options whose value is a file the command writes
OUTPUT_OPTIONS = ("-o", "--output", "--fits", "--summary", "--stand-states")
#: files a command writes beside its -o without being told (cli.outputs.sibling)
SIBLINGS = {"sweep-coning": (".fits.yaml",), "calibrate": (".summary.yaml",),
            "simulate calibration": (".stand.parquet",)}


TREE = command_tree()
LEAVES = {" ".join(p): c for p, c in TREE if not isinstance(c, Group)}


def _help(path) -> str:
    res = CliRunner().invoke(cli, [*path, "--help"])
    assert res.exit_code == 0, res.output
    return res.output


def examples_of(help_text: str) -> list[str]:
    """The command lines under ``Example:``/``Examples:``, continuation lines joined."""
    out, inside, current = [], False, None
    for line in help_text.splitlines():
        text = line.strip()
        if text in ("Example:", "Examples:"):
            inside = True
            continue
        if not inside:
            continue
        if current is None and not text.startswith("sinscli "):
            inside = False                   # a blank line or prose ends the section
            continue
        piece = text.removesuffix("\\").strip()
        current = piece if current is None else f"{current} {piece}"
        if not text.endswith("\\"):
            out.append(current)
            current = None
    return out


def _all_examples() -> list[str]:
    seen = []
    for path, _ in TREE:
        for ex in examples_of(_help(path)):
            if ex not in seen:
                seen.append(ex)
    return seen


def _command_of(words: list[str]) -> str:
    best = ""
    for n in range(1, len(words) + 1):
        if " ".join(words[:n]) in LEAVES:
            best = " ".join(words[:n])
    return best


def _outputs(words: list[str]) -> list[str]:
    cmd = _command_of(words)
    outs = [words[i + 1] for i, w in enumerate(words[:-1]) if w in OUTPUT_OPTIONS]
    for out in list(outs[:1]):
        outs += [out.removesuffix(".parquet") + s for s in SIBLINGS.get(cmd, ())]
    return outs


def _inputs(words: list[str]) -> list[str]:
    outs = set(_outputs(words))
    return [w for w in words if w.startswith("runs/") and w not in outs
            and w.endswith((".parquet", ".yaml"))]


EXAMPLES = _all_examples()


def _producer(path: str) -> str | None:
    for ex in EXAMPLES:
        if path in _outputs(shlex.split(ex)[1:]):
            return ex
    return None


@pytest.fixture(scope="module")
def workspace(tmp_path_factory):
    work = tmp_path_factory.mktemp("examples")
    (work / "configs").symlink_to(REPO / "configs", target_is_directory=True)
    (work / "runs" / "thesis").mkdir(parents=True)
    return {"dir": work, "done": {}}


def _run(line: str, workspace, monkeypatch) -> None:
    """Run ``line`` (after the examples that write what it reads) in the workspace."""
    done = workspace["done"]
    if line in done:
        assert done[line] == 0, f"{line}: failed before"
        return
    words = shlex.split(line)[1:]
    for needed in _inputs(words):
        producer = _producer(needed)
        assert producer is not None, (f"{line}: no example writes {needed} (add the example "
                                      "that makes it to a command's help)")
        _run(producer, workspace, monkeypatch)
    monkeypatch.chdir(workspace["dir"])
    res = CliRunner().invoke(cli, words, catch_exceptions=False)
    done[line] = res.exit_code
    assert res.exit_code == 0, f"{line}\n{res.output}"
    assert "Traceback" not in res.output


def test_every_command_has_examples():
    for path, _ in TREE:
        assert examples_of(_help(path)), " ".join(path) or "sinscli"
    assert len(EXAMPLES) >= 15


@pytest.mark.parametrize("line", EXAMPLES, ids=[e.removeprefix("sinscli ") for e in EXAMPLES])
def test_example_runs_as_written(line, workspace, monkeypatch):
    assert _command_of(shlex.split(line)[1:]), f"{line}: not a command of the tree"
    _run(line, workspace, monkeypatch)


def _set_example(cmd) -> str | None:
    for p in cmd.params:
        if "--set" in p.opts:
            m = re.search(r"e\.g\. --set (\S+?)\.?$", p.help or "")
            assert m, f"--set help of {cmd.name} gives no example"
            return m[1]
    return None


@pytest.mark.parametrize("name", sorted(n for n, c in LEAVES.items() if _set_example(c)))
def test_set_help_example_runs(name, workspace, monkeypatch):
    """``e.g. --set K=V`` of the --set help is a valid override of that command: its first
    config-driven example runs with it (into a new output)."""
    override = _set_example(LEAVES[name])
    base = next(ex for ex in EXAMPLES if _command_of(shlex.split(ex)[1:]) == name
                and ("-c" in ex.split() or "--config" in ex.split()))
    words = shlex.split(base)
    i = next(i for i, w in enumerate(words) if w in ("-o", "--output"))
    words[i + 1] = words[i + 1].replace(".parquet", "_set_example.parquet")
    line = shlex.join(words + ["--set", override])
    _run(line, workspace, monkeypatch)


# ------------------------------------------------------------------ README's shared options
def _readme_options() -> dict[str, set[str]]:
    text = (REPO / "README.md").read_text(encoding="utf-8")
    start = text.index("### Shared options")
    rows = {}
    for line in text[start:].splitlines()[1:]:
        if line.startswith("#"):
            break
        m = re.match(r"\| `([^`]+)`[^|]*\|[^|]*\| (.*) \|$", line)
        if m:
            rows[m[1].split()[0]] = {c.strip() for c in m[2].split(",")}
    return rows


def test_readme_lists_the_shared_options_the_commands_take():
    rows = _readme_options()
    assert rows, "README: no table under '### Shared options'"
    for option, listed in rows.items():
        flags = option.split("/")
        if option == "--debug":
            assert any("--debug" in p.opts for p in cli.params)
            continue
        takes = {name for name, cmd in LEAVES.items()
                 if any(set(flags) & set(p.opts) for p in cmd.params)}
        assert listed == takes, f"README {option}: lists {sorted(listed)}, taken by {sorted(takes)}"
