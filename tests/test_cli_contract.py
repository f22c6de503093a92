"""The command-line contract held in code: every entry of the command tables is a real
click command, ``--help`` lists exactly the table, and the library never imports click."""

import ast
import importlib
from pathlib import Path

import click
import pytest

from sinscli.cli.main import COMMANDS
from sinscli.cli.simulate import SIMULATIONS

PACKAGE = Path(__file__).resolve().parents[1] / "sinscli"
TABLES = [("", COMMANDS), ("simulate", SIMULATIONS)]


@pytest.mark.parametrize("group,name,spec", [(g, n, s) for g, table in TABLES
                                             for n, s in table.items()],
                         ids=lambda v: v if isinstance(v, str) else None)
def test_every_table_entry_imports_to_a_click_command(group, name, spec):
    module, attribute, one_line = spec
    command = getattr(importlib.import_module(module), attribute)
    assert isinstance(command, click.Command), (group, name)
    assert command.name == name, (group, name, command.name)
    assert one_line and not one_line.endswith(" ")


def _listed_commands(help_text: str) -> dict[str, str]:
    lines = help_text.splitlines()
    start = lines.index("Commands:") + 1
    out = {}
    for line in lines[start:]:
        if not line.startswith("  "):
            break
        name, _, text = line.strip().partition(" ")
        out[name] = text.strip()
    return out


@pytest.mark.parametrize("group,table", TABLES, ids=["sinscli", "simulate"])
def test_help_lists_exactly_the_table(run, group, table):
    r = run(*([group] if group else []), "--help")
    assert r.exit_code == 0, r.output
    assert _listed_commands(r.output) == {n: s[2] for n, s in table.items()}


def test_a_table_entry_without_module_fails_loudly():
    """A missing module is an error the user sees, not a command that quietly vanishes."""
    from sinscli.cli.main import LazyGroup

    group = LazyGroup(name="g", lazy_commands={"ghost": ("sinscli.cli.no_such", "ghost", "x")})
    ctx = click.Context(group)
    assert group.list_commands(ctx) == ["ghost"]
    with pytest.raises(ModuleNotFoundError, match="sinscli.cli.no_such"):
        group.get_command(ctx, "ghost")


def test_library_never_imports_click():
    """Outside sinscli/cli no module imports click or the CLI layer (which would bring
    click in): the library must be usable without the command line. ``python -m sinscli``
    (``__main__``) is the command line's entry point, not library."""
    offenders = []
    for path in PACKAGE.rglob("*.py"):
        if path.relative_to(PACKAGE).parts[0] in ("cli", "__main__.py"):
            continue
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            names = ([a.name for a in node.names] if isinstance(node, ast.Import)
                     else [node.module or ""] if isinstance(node, ast.ImportFrom) else [])
            offenders += [f"{path}: {n}" for n in names
                          if n.split(".")[0] == "click" or n.startswith("sinscli.cli")]
    assert offenders == []
