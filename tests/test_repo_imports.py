"""The package's import graph (tools/import_graph.py): no import cycles between modules or
between packages (function-level imports counted), no import from a lower layer of
tools/layers.py to a higher one, no module over 400 lines, nothing the graph cannot see;
and the tool's rules on small packages made here."""

import json
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "tools"))

import import_graph as ig  # noqa: E402
import layers  # noqa: E402

MAX_LINES = 400


@pytest.fixture(scope="module")
def graph():
    return ig.build_graph(REPO)


def test_no_import_cycles(graph):
    found = ig.cycles(graph)
    report = "\n".join(ig.describe_cycles(graph, component) for component in found)
    assert not found, f"{len(found)} group(s) of sinscli modules import each other:\n{report}"


def test_no_package_cycles_with_function_level_imports(graph):
    found = ig.package_cycles(graph)
    listing = "\n".join("  " + " -> ".join(path) for comp in found for path in comp)
    assert not found, f"sinscli packages that import each other:\n{listing}"


def test_no_import_goes_up_a_layer_and_every_package_is_placed(graph):
    bad = ig.layer_violations(graph)
    assert not bad, "layering (tools/layers.py) broken:\n  " + "\n  ".join(bad)


def test_module_and_function_level_imports_both_make_package_edges(graph):
    edges = ig.package_edges(graph)
    assert ("sinscli.cli", "sinscli.report") in edges        # only inside a function
    assert all(e.deferred for e in edges[("sinscli.cli", "sinscli.report")])
    assert ("sinscli.recordings", "sinscli.calibration") not in edges   # the cut cycle


def test_no_module_over_400_lines(graph):
    long = ig.long_modules(graph, MAX_LINES)
    listing = "\n".join(f"  {path}: {n} lines" for path, n in long)
    assert not long, f"{len(long)} module(s) over {MAX_LINES} lines:\n{listing}"


def test_every_import_resolves(graph):
    """An import of a sinscli module that does not exist, or a plugin scan whose package
    the tool cannot trace, would make the Make prerequisites (SRC_*) incomplete."""
    bad = [f"  {m.rel}:{line}: {what}"
           for m in graph.values() for line, what in m.unresolved]
    assert not bad, "imports the import graph cannot resolve:\n" + "\n".join(bad)


def test_every_command_has_a_source_list(graph):
    closures = ig.command_closures(graph, REPO)
    for command in ("simulate motion", "simulate calibration", "integrate", "sweep-coning",
                    "calibrate", "import", "report"):
        assert command in closures, sorted(closures)
        names = closures[command]
        assert ig.entry_module(REPO) in names and "sinscli" in names
    assert "sinscli.cli.sweep" in closures["sweep-coning"]
    assert "sinscli.cli.integrate" not in closures["sweep-coning"]


def test_closure_covers_what_commands_load(graph, tmp_path):
    """What a command really imports (``--help`` of each, and ``sinscli methods`` run in
    full) is inside the static closure of that command."""
    closures = ig.command_closures(graph, REPO)
    probe = textwrap.dedent("""
        import json, sys
        from sinscli.cli.main import cli
        try:
            cli(sys.argv[2:], prog_name="sinscli")
        except SystemExit:
            pass
        mods = sorted(m for m in sys.modules if m == "sinscli" or m.startswith("sinscli."))
        open(sys.argv[1], "w").write(json.dumps(mods))
    """)
    script = tmp_path / "probe.py"
    script.write_text(probe)
    runs = [(c, c.split() + ["--help"]) for c in closures] + [("methods", ["methods"])]
    for command, argv in runs:
        out = tmp_path / "mods.json"
        subprocess.run([sys.executable, str(script), str(out), *argv], cwd=REPO, check=True,
                       capture_output=True)
        loaded = set(json.loads(out.read_text()))
        missed = loaded - set(closures[command])
        assert not missed, f"`sinscli {' '.join(argv)}` loaded {sorted(missed)} outside SRC"


# --- the rules, on packages written here --------------------------------------------------

def make_package(root: Path, files: dict[str, str]) -> dict[str, ig.Module]:
    for rel, text in files.items():
        path = root / "sinscli" / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(textwrap.dedent(text))
    (root / "pyproject.toml").write_text(
        '[project]\nname = "x"\n[project.scripts]\nsinscli = "sinscli.cli:main"\n')
    return ig.build_graph(root)


def targets(graph, name, how=None):
    return {e.target for e in graph[name].edges if how is None or e.how == how}


def test_edges_inside_functions_relative_and_submodules(tmp_path):
    g = make_package(tmp_path, {
        "__init__.py": "",
        "a/__init__.py": "from .b import f\n",
        "a/b.py": "def f():\n    from ..c import g\n    import sinscli.d.e\n",
        "a/z.py": "from sinscli.a import b, f\n",
        "c.py": "from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    import sinscli.d\n"
                "def g():\n    pass\n",
        "d/__init__.py": "",
        "d/e.py": "",
    })
    assert targets(g, "sinscli.a") == {"sinscli.a.b"}
    assert targets(g, "sinscli.a.b") == {"sinscli.c", "sinscli.d.e"}
    assert all(e.deferred for e in g["sinscli.a.b"].edges)
    # `from sinscli.a import b, f`: b is a submodule, f a name defined in sinscli.a
    assert targets(g, "sinscli.a.z", "submodule") == {"sinscli.a.b"}
    assert targets(g, "sinscli.a.z", "name") == {"sinscli.a"}
    assert targets(g, "sinscli.c") == set()                  # TYPE_CHECKING never runs
    # closure: package prefixes are run, so sinscli.d comes with sinscli.d.e
    assert ig.closure(g, ["sinscli.a.b"]) == ["sinscli", "sinscli.a", "sinscli.a.b",
                                              "sinscli.c", "sinscli.d", "sinscli.d.e"]


def test_package_init_is_not_a_cycle_but_names_from_it_are(tmp_path):
    g = make_package(tmp_path, {
        "__init__.py": "",
        "p/__init__.py": "from sinscli.p.x import X\nfrom sinscli.p.y import Y\nLIMIT = 3\n",
        "p/x.py": "from sinscli.p import z\nX = 1\n",            # sibling submodule: fine
        "p/y.py": "from sinscli.p import LIMIT\nY = 2\n",        # a name of the __init__
        "p/z.py": "",
    })
    found = ig.cycles(g)
    assert [sorted({m for path in comp for m in path}) for comp in found] == [
        ["sinscli.p", "sinscli.p.y"]]


def test_cycles_reported_with_lines(tmp_path):
    g = make_package(tmp_path, {
        "__init__.py": "",
        "r/__init__.py": "",
        "r/build.py": "def run():\n    from sinscli.r import html\n",
        "r/html.py": "from sinscli.r.build import run\n",
        "s.py": "import sinscli.t\n",
        "t.py": "import sinscli.u\n",
        "u.py": "def f():\n    import sinscli.s\n",
    })
    found = ig.cycles(g)
    assert len(found) == 2
    text = "\n".join(ig.describe_cycles(g, comp) for comp in found)
    assert "sinscli.r.build -> sinscli.r.html -> sinscli.r.build" in text
    assert "sinscli/r/build.py:2 imports sinscli.r.html (in a function)" in text
    assert "sinscli/r/html.py:1 imports sinscli.r.build (at module level)" in text
    assert "sinscli.s -> sinscli.t -> sinscli.u -> sinscli.s" in text


def test_command_tables_lazy_strings_and_plugin_scans(tmp_path):
    g = make_package(tmp_path, {
        "__init__.py": "",
        "cli/__init__.py": ('COMMANDS = {"run": ("sinscli.cli.run", "run", "Run."),\n'
                            '            "show": ("sinscli.cli.show", "show", "Show.")}\n'
                            "def main():\n    pass\n"),
        "cli/run.py": "from sinscli import cli\nfrom sinscli import reg\n",
        "cli/show.py": "import sinscli.io\n",
        "io.py": 'MODULES = ("sinscli.tables",)\n',
        "tables.py": "import sinscli.io\n",
        "reg.py": ("import importlib, pkgutil\nPKG = 'sinscli.plugins'\n"
                   "def load(package=PKG):\n    pkg = importlib.import_module(package)\n"
                   "    for info in pkgutil.iter_modules(pkg.__path__):\n        pass\n"),
        "plugins/__init__.py": "",
        "plugins/one.py": "from sinscli import reg\n",
    })
    closures = ig.command_closures(g, tmp_path)
    assert set(closures) == {"run", "show"}
    assert "sinscli.cli.show" not in closures["run"]            # siblings stay out
    assert "sinscli.plugins.one" in closures["run"]             # the plugin scan
    assert "sinscli.tables" in closures["show"]                 # the lazy string
    assert not ig.cycles(g)          # registries (lazy edges) and command tables: no cycle
    assert all(not m.unresolved for m in g.values())


def test_package_cycles_and_layers_on_a_small_package(tmp_path, monkeypatch):
    g = make_package(tmp_path, {
        "__init__.py": "",
        "low.py": "def f():\n    from sinscli.high import g\n",          # up, in a function
        "high/__init__.py": "from sinscli.low import f\n",
        "high/reg.py": 'NAMES = ("sinscli.top.x",)\n',                  # up, by name
        "top/__init__.py": "",
        "top/x.py": "import sinscli.high.reg\n",
        "stray.py": "",
    })
    found = ig.package_cycles(g)
    assert [sorted({m for p in c for m in p}) for c in found] == [["sinscli.high", "sinscli.low"]]
    monkeypatch.setattr(layers, "LAYERS", {"base": ("sinscli", "sinscli.low"),
                                           "mid": ("sinscli.high",), "top": ("sinscli.top",)})
    monkeypatch.setattr(layers, "REGISTRIES", {})
    bad = ig.layer_violations(g)
    assert any("sinscli.stray: not placed" in b for b in bad)
    assert any("low.py:2: sinscli.low (base) imports sinscli.high (mid) in a function" in b
               for b in bad)
    assert any("sinscli.high.reg (mid) imports sinscli.top.x (top) by name" in b for b in bad)
    monkeypatch.setattr(layers, "REGISTRIES", {"sinscli.high.reg": "a registry"})
    assert not any("by name" in b for b in ig.layer_violations(g))
