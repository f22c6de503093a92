"""The import graph of the sinscli package, read from its sources with :mod:`ast` only.

Nothing is imported or executed: every ``*.py`` under ``sinscli/`` is parsed, and every
``import`` / ``from … import`` statement is collected wherever it stands — at module level,
inside functions and methods (the package defers most heavy imports into functions), in
``try`` / ``if`` blocks — except under ``if TYPE_CHECKING:``, which never runs. Relative
imports are resolved against the importing module's package.

Two questions are asked of the graph, with two edge rules.

**Which files may a module load?** (:func:`closure`, the ``closure`` and ``make``
commands; used for Make prerequisites, so it errs on the side of too many.) From a module
we follow every import statement, and

- ``from P import y`` reaches ``P`` and, when ``P.y`` is a module, ``P.y``;
- importing ``a.b.c`` runs the ``__init__`` of ``a`` and ``a.b`` first, so every package
  prefix of a reached module is reached too;
- a string constant that is exactly the name of a sinscli module (e.g. the registry
  ``SCHEMA_MODULES = ("sinscli.calibration.tables",)``, loaded by ``importlib``) is a
  *lazy* edge and is followed;
- so is a plugin scan, ``pkgutil.iter_modules(P.__path__)`` (``walk_packages``: all
  descendants): it is taken to load every submodule of ``P``
  (``sinscli.integrators.registry.load_methods``). ``P`` must be traceable in the same
  module — an import alias, a module-level string, a parameter default, or
  ``importlib.import_module`` of one of those; an untraceable scan is listed by the
  ``edges`` command as ``unresolved`` (and fails ``tests/test_repo_imports.py``);
- except the entries of a *command table*: a module-level dict whose values are tuples
  starting with a module name (``COMMANDS`` in ``sinscli.cli.main``, ``SIMULATIONS`` in
  ``sinscli.cli.simulate``). A lazy click group loads only the subcommand it runs, so a
  command's closure is that of its chain of groups plus its own module
  (:func:`command_closures`), not of every sibling command.

**Is there an import cycle?** (:func:`cycles`, the ``cycles`` command and
``tests/test_repo_imports.py``.) A cycle is a cycle of module → module edges that import
statements create when they run, deferred (in-function) ones included:

- ``import a.b`` is an edge to ``a.b``;
- ``from P import y`` is an edge to ``P.y`` when that is a module, and an edge to ``P``
  when ``y`` is a name defined in ``P`` (or ``*``);
- importing a module first runs the ``__init__`` of each of its parent packages *that has
  not started yet*: an edge to each package prefix of the target **unless that package
  is an ancestor of the importing module**. A package's ``__init__`` always starts
  before any of its submodules runs, so a submodule importing a sibling
  (``from .rotations import x`` in ``sinscli/attitude/euler.py``) does not depend on its
  own package's ``__init__``, and the usual ``__init__`` that re-exports its submodules
  is not a cycle. Reaching into an ancestor for a *name* (``from sinscli.io import
  read_table`` inside ``sinscli/io/``) is an edge, because that name may not exist yet;
- lazy string references, plugin scans and command tables are not edges: ``importlib``
  resolves them at call time, by design of the registries that hold them (a plugin
  importing the registry it registers with is the point of the registry).

**Do the packages respect their layers?** (:func:`package_edges`, :func:`package_cycles`,
:func:`layer_violations`, the ``packages`` command and ``tests/test_repo_imports.py``.) At
the level of top-level packages (``sinscli.calibration``, ``sinscli.recordings``, …), every
import counts, function-level ones included: no two packages may import each other,
directly or not, and no import may go from a lower layer of ``tools/layers.py`` to a higher
one (a string reference to a module counts too, except from a registry declared there).

Usage (from the repository root, any Python >= 3.11, no dependencies)::

    python tools/import_graph.py closure sinscli.cli.sweep   # .py files it may load
    python tools/import_graph.py commands                    # per-command source lists
    python tools/import_graph.py cycles                      # exit 1 if there is one
    python tools/import_graph.py edges sinscli.report.build  # what a module imports
    python tools/import_graph.py why sinscli.cli.calibrate sinscli.drift.sweep
    python tools/import_graph.py lines [--max 400]           # modules over the limit
    python tools/import_graph.py packages    # package graph, cycles, layers (tools/layers.py)
"""

from __future__ import annotations

import argparse
import ast
import sys
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = "sinscli"


@dataclass(frozen=True)
class Edge:
    """One import of ``target`` by ``source`` at ``line``.

    ``how`` is ``import`` (``import a.b``), ``submodule`` (``from P import m``, m a module),
    ``name`` (``from P import x``, x defined in P), ``package`` (the ``P`` of a
    ``from P import m``, run if not yet started), ``lazy`` (a string naming a module) or
    ``command`` (an entry of a command table); ``lazy`` also covers a plugin scan.
    """

    source: str
    target: str
    line: int
    how: str
    deferred: bool  # inside a function or method: runs when it is called


@dataclass
class Module:
    name: str
    path: Path
    rel: str          # path relative to the repository root, as Make and messages use it
    is_package: bool
    lines: int
    edges: list[Edge] = field(default_factory=list)
    commands: dict[str, str] = field(default_factory=dict)  # command table: name -> module
    unresolved: list[tuple[int, str]] = field(default_factory=list)

    @property
    def package(self) -> str:
        return self.name if self.is_package else self.name.rpartition(".")[0]


def module_name(path: Path, root: Path = ROOT) -> str:
    parts = list(path.relative_to(root).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def prefixes(name: str) -> list[str]:
    """``a.b.c`` -> ``["a", "a.b"]`` (the packages run before ``a.b.c``)."""
    parts = name.split(".")
    return [".".join(parts[:i]) for i in range(1, len(parts))]


def is_ancestor(package: str, module: str) -> bool:
    return module.startswith(package + ".")


class _Collector(ast.NodeVisitor):
    def __init__(self, module: Module, known: set[str]):
        self.module = module
        self.known = known
        self.depth = 0            # function nesting
        self.table_strings: set[int] = set()  # id() of Constant nodes inside command tables
        self.aliases: dict[str, str] = {}     # local name -> module it is bound to

    # -- scopes ---------------------------------------------------------------------------
    def _function(self, node):
        # parameters whose default names a module (``package: str = ITEMS_PACKAGE``)
        saved = dict(self.aliases)
        args = node.args
        positional = args.posonlyargs + args.args
        pairs = list(zip(positional[len(positional) - len(args.defaults):], args.defaults))
        pairs += [(a, d) for a, d in zip(args.kwonlyargs, args.kw_defaults) if d is not None]
        for arg, default in pairs:
            target = self._module_of(default)
            if target:
                self.aliases[arg.arg] = target
        self.depth += 1
        self.generic_visit(node)
        self.depth -= 1
        self.aliases = saved

    visit_FunctionDef = visit_AsyncFunctionDef = visit_Lambda = _function

    def _module_of(self, expr) -> str | None:
        """The sinscli module an expression names: a string constant, a name bound to one
        (import alias, module-level string, parameter default), or
        ``importlib.import_module(<one of those>)``."""
        if isinstance(expr, ast.Constant) and isinstance(expr.value, str):
            return expr.value if expr.value in self.known else None
        if isinstance(expr, ast.Name):
            return self.aliases.get(expr.id)
        if isinstance(expr, ast.Call) and expr.args:
            func = expr.func
            fname = func.attr if isinstance(func, ast.Attribute) else getattr(func, "id", None)
            if fname == "import_module":
                return self._module_of(expr.args[0])
        return None

    def visit_If(self, node: ast.If):
        test = node.test
        name = test.id if isinstance(test, ast.Name) else getattr(test, "attr", None)
        if name == "TYPE_CHECKING":
            for child in node.orelse:
                self.visit(child)
            return
        self.generic_visit(node)

    # -- edges ----------------------------------------------------------------------------
    def _add(self, target: str, line: int, how: str):
        self.module.edges.append(Edge(self.module.name, target, line, how, self.depth > 0))

    def _resolve(self, dotted: str, line: int) -> str | None:
        """The longest known module that ``dotted`` names (or starts with)."""
        if dotted != PACKAGE and not dotted.startswith(PACKAGE + "."):
            return None
        name = dotted
        while name and name not in self.known:
            name = name.rpartition(".")[0]
        if name != dotted:
            self.module.unresolved.append((line, dotted))
        return name or None

    def visit_Import(self, node: ast.Import):
        for alias in node.names:
            target = self._resolve(alias.name, node.lineno)
            if target:
                self._add(target, node.lineno, "import")
                if alias.asname and target == alias.name:
                    self.aliases[alias.asname] = target

    def visit_ImportFrom(self, node: ast.ImportFrom):
        if node.level:
            base = self.module.package.split(".")
            if node.level > 1:
                base = base[: len(base) - (node.level - 1)]
            dotted = ".".join(base + ([node.module] if node.module else []))
        else:
            dotted = node.module or ""
        base_mod = self._resolve(dotted, node.lineno)
        if not base_mod:
            return
        names_from_base = False
        for alias in node.names:
            sub = f"{dotted}.{alias.name}"
            if alias.name != "*" and sub in self.known:
                self._add(sub, node.lineno, "submodule")
                self.aliases[alias.asname or alias.name] = sub
            else:
                names_from_base = True
        self._add(base_mod, node.lineno, "name" if names_from_base else "package")

    def visit_Assign(self, node):
        self._command_table(node, node.value)
        self.generic_visit(node)
        target = self._module_of(node.value)
        for name in node.targets:
            if isinstance(name, ast.Name):
                if target:
                    self.aliases[name.id] = target
                else:
                    self.aliases.pop(name.id, None)

    def visit_AnnAssign(self, node):
        if node.value is not None:
            self._command_table(node, node.value)
            target = self._module_of(node.value)
            if target and isinstance(node.target, ast.Name):
                self.aliases[node.target.id] = target
        self.generic_visit(node)

    def _command_table(self, node, value):
        if self.depth or not isinstance(value, ast.Dict) or not value.values:
            return
        entries = {}
        for key, val in zip(value.keys, value.values):
            if not (isinstance(key, ast.Constant) and isinstance(key.value, str)
                    and isinstance(val, (ast.Tuple, ast.List)) and val.elts
                    and isinstance(val.elts[0], ast.Constant)
                    and val.elts[0].value in self.known):
                return
            entries[key.value] = val.elts[0]
        for cmd, const in entries.items():
            self.table_strings.add(id(const))
            self.module.commands[cmd] = const.value
            self._add(const.value, const.lineno, "command")

    def visit_Call(self, node: ast.Call):
        # plugin discovery: pkgutil.iter_modules(P.__path__) / walk_packages(P.__path__)
        func = node.func
        fname = func.attr if isinstance(func, ast.Attribute) else getattr(func, "id", None)
        if fname in ("iter_modules", "walk_packages"):
            package = None
            arg = node.args[0] if node.args else None
            if isinstance(arg, ast.Attribute) and arg.attr == "__path__":
                package = self._module_of(arg.value)
            elif isinstance(arg, ast.Name) and arg.id == "__path__" and self.module.is_package:
                package = self.module.name
            if package is None:
                self.module.unresolved.append((node.lineno, f"{fname}(...)"))
            else:
                deep = fname == "walk_packages"
                for name in sorted(self.known):
                    rest = name[len(package) + 1:] if is_ancestor(package, name) else None
                    if rest and (deep or "." not in rest):
                        self._add(name, node.lineno, "lazy")
        self.generic_visit(node)

    def visit_Constant(self, node: ast.Constant):
        if (isinstance(node.value, str) and node.value in self.known
                and "." in node.value and id(node) not in self.table_strings):
            self._add(node.value, node.lineno, "lazy")


def build_graph(root: Path = ROOT) -> dict[str, Module]:
    """Parse every module of the package under ``root``; name -> :class:`Module`."""
    paths = sorted((root / PACKAGE).rglob("*.py"))
    modules = {}
    for path in paths:
        name = module_name(path, root)
        text = path.read_text(encoding="utf-8")
        modules[name] = Module(name, path, str(path.relative_to(root)), path.name == "__init__.py",
                               len(text.splitlines()))
    known = set(modules)
    for mod in modules.values():
        tree = ast.parse(mod.path.read_text(encoding="utf-8"), filename=str(mod.path))
        _Collector(mod, known).visit(tree)
    return modules


# --- closure (Make prerequisites) --------------------------------------------------------

def closure(modules: dict[str, Module], roots) -> list[str]:
    """Every module the ``roots`` may load (themselves and their packages included),
    following imports, package prefixes and lazy strings, but not command tables."""
    seen: set[str] = set()
    todo = [r for r in roots]
    for r in todo:
        if r not in modules:
            raise KeyError(f"unknown module {r!r}")
    while todo:
        name = todo.pop()
        if name in seen:
            continue
        seen.add(name)
        todo.extend(p for p in prefixes(name) if p in modules)
        todo.extend(e.target for e in modules[name].edges if e.how != "command")
    return sorted(seen)


def why(modules: dict[str, Module], roots, target: str) -> list[Edge]:
    """A shortest chain of closure edges from ``roots`` to ``target`` (empty if none)."""
    prev: dict[str, Edge | None] = {r: None for r in roots}
    queue = list(roots)
    while queue:
        name = queue.pop(0)
        if name == target:
            chain = []
            while prev[name] is not None:
                chain.append(prev[name])
                name = prev[name].source
            return chain[::-1]
        steps = [Edge(name, p, 0, "parent package", False) for p in prefixes(name)]
        steps += [e for e in modules[name].edges if e.how != "command"]
        for e in steps:
            if e.target in modules and e.target not in prev:
                prev[e.target] = e
                queue.append(e.target)
    return []


def files(modules: dict[str, Module], names) -> list[str]:
    return sorted(modules[n].rel for n in names)


def entry_module(root: Path = ROOT) -> str:
    """The module of the ``sinscli`` console script (``[project.scripts]``)."""
    data = tomllib.loads((root / "pyproject.toml").read_text(encoding="utf-8"))
    return data["project"]["scripts"][PACKAGE].partition(":")[0]


def command_closures(modules: dict[str, Module], root: Path = ROOT) -> dict[str, list[str]]:
    """Command path (``"sweep-coning"``, ``"simulate motion"``) -> modules it may load.

    A group with its own command table (``simulate``) gets an entry too: the union of its
    subcommands' lists.
    """
    result: dict[str, list[str]] = {}

    def walk(path: list[str], chain: list[str]) -> set[str]:
        table = modules[chain[-1]].commands
        if table:
            names: set[str] = set()
            for cmd, target in sorted(table.items()):
                if target in modules:
                    names |= walk(path + [cmd], chain + [target])
        else:
            names = set(closure(modules, chain))
        if path:
            result[" ".join(path)] = sorted(names)
        return names

    walk([], [entry_module(root)])
    return dict(sorted(result.items()))


# --- cycles ------------------------------------------------------------------------------

def cycle_edges(modules: dict[str, Module]) -> dict[str, dict[str, Edge]]:
    """source -> {target: the first edge that creates it}, by the cycle rule above."""
    graph: dict[str, dict[str, Edge]] = {name: {} for name in modules}
    for mod in modules.values():
        for e in mod.edges:
            if e.how in ("lazy", "command"):
                continue
            targets = []
            if e.how != "package" or not is_ancestor(e.target, mod.name):
                targets.append(e.target)
            targets += [p for p in prefixes(e.target)
                        if p in modules and not is_ancestor(p, mod.name)]
            for t in targets:
                if t != mod.name:
                    graph[mod.name].setdefault(t, Edge(mod.name, t, e.line, e.how, e.deferred))
    return graph


def _sccs(graph: dict[str, dict[str, Edge]]) -> list[list[str]]:
    """Strongly connected components with more than one module (Tarjan, iterative)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    out = []
    counter = 0
    for start in sorted(graph):
        if start in index:
            continue
        work = [(start, iter(sorted(graph[start])))]
        index[start] = low[start] = counter
        counter += 1
        stack.append(start)
        on_stack.add(start)
        while work:
            node, it = work[-1]
            for nxt in it:
                if nxt not in index:
                    index[nxt] = low[nxt] = counter
                    counter += 1
                    stack.append(nxt)
                    on_stack.add(nxt)
                    work.append((nxt, iter(sorted(graph[nxt]))))
                    break
                if nxt in on_stack:
                    low[node] = min(low[node], index[nxt])
            else:
                work.pop()
                if work:
                    low[work[-1][0]] = min(low[work[-1][0]], low[node])
                if low[node] == index[node]:
                    comp = []
                    while True:
                        m = stack.pop()
                        on_stack.discard(m)
                        comp.append(m)
                        if m == node:
                            break
                    if len(comp) > 1:
                        out.append(sorted(comp))
    return sorted(out)


def _shortest_cycle(graph, start: str, members: set[str]) -> list[str]:
    """A shortest cycle through ``start`` inside its component, as a closed path."""
    prev: dict[str, str | None] = {start: None}
    queue = [start]
    while queue:
        node = queue.pop(0)
        for nxt in sorted(graph[node]):
            if nxt == start:
                path = [node]
                while prev[path[-1]] is not None:
                    path.append(prev[path[-1]])
                return path[::-1] + [start]
            if nxt in members and nxt not in prev:
                prev[nxt] = node
                queue.append(nxt)
    raise AssertionError(f"no cycle through {start} in its component")


def cycles(modules: dict[str, Module]) -> list[list[list[str]]]:
    """Per strongly connected component of the cycle graph (modules that import each
    other, directly or not), a shortest closed path ``[a, b, …, a]`` through each of its
    modules, duplicates dropped. An empty list means the graph is acyclic."""
    return _cycle_paths(cycle_edges(modules))


def _cycle_paths(graph) -> list[list[list[str]]]:
    """Per strongly connected component of ``graph``, a shortest closed path through each
    of its nodes, duplicates dropped."""
    out = []
    for comp in _sccs(graph):
        paths, seen = [], set()
        for start in comp:
            path = _shortest_cycle(graph, start, set(comp))
            key = frozenset(zip(path, path[1:]))
            if key not in seen:
                seen.add(key)
                paths.append(path)
        out.append(paths)
    return out


def describe_cycles(modules: dict[str, Module], component: list[list[str]]) -> str:
    """The component's modules, then each cycle with the line of every import in it."""
    graph = cycle_edges(modules)
    members = sorted({m for path in component for m in path})
    lines = [f"import cycle among {', '.join(members)}:"]
    for path in component:
        lines.append("  " + " -> ".join(path))
        for a, b in zip(path, path[1:]):
            e = graph[a][b]
            where = "in a function" if e.deferred else "at module level"
            lines.append(f"    {modules[a].rel}:{e.line} imports {b} ({where})")
    return "\n".join(lines)


# --- packages and layers ----------------------------------------------------------------

def top_package(name: str) -> str:
    """``sinscli.a.b.c`` -> ``sinscli.a`` (the top-level package or module it lies in)."""
    return ".".join(name.split(".")[:2])


def package_edges(modules: dict[str, Module], lazy: bool = False) -> dict[tuple[str, str], list[Edge]]:
    """(package, package) -> the imports that make it, between top-level packages and
    modules of sinscli: every import statement, at module level or inside a function,
    under the cycle rule's targets (an import runs its target's packages). With ``lazy``,
    string references to modules (registries, plugin scans) count too; command tables never
    do. Imports of the root package ``sinscli`` (which every import runs first) are left
    out."""
    out: dict[tuple[str, str], list[Edge]] = {}
    for mod in modules.values():
        for e in mod.edges:
            if e.how == "command" or (e.how == "lazy" and not lazy):
                continue
            a, b = top_package(mod.name), top_package(e.target)
            if a != b and b != PACKAGE:
                out.setdefault((a, b), []).append(e)
    return dict(sorted(out.items()))


def package_cycles(modules: dict[str, Module]) -> list[list[list[str]]]:
    """:func:`cycles` on the package graph: groups of top-level packages that import each
    other, function-level imports counted (lazy references not)."""
    names = sorted({top_package(n) for n in modules})
    graph: dict[str, dict[str, Edge]] = {n: {} for n in names}
    for (a, b), edges in package_edges(modules).items():
        graph[a][b] = edges[0]
    return _cycle_paths(graph)


def layer_violations(modules: dict[str, Module]) -> list[str]:
    """Against the layer table (``tools/layers.py``): top-level packages it does not place,
    and every import (function-level included; lazy references too, except from a declared
    registry) from a lower layer to a higher one, one line each."""
    import layers

    rank = layers.layer_of()
    problems = [f"{name}: not placed in a layer (tools/layers.py LAYERS)"
                for name in sorted({top_package(n) for n in modules}) if name not in rank]
    problems += [f"{name}: placed in tools/layers.py but not in the package"
                 for name in sorted(rank) if name not in {top_package(n) for n in modules}]
    for (a, b), edges in package_edges(modules, lazy=True).items():
        if a not in rank or b not in rank or rank[a] >= rank[b]:
            continue
        for e in edges:
            if e.how == "lazy" and e.source in layers.REGISTRIES:
                continue
            where = "in a function" if e.deferred else "at module level"
            if e.how == "lazy":
                where = "by name (string)"
            problems.append(f"{modules[e.source].rel}:{e.line}: {e.source} ({layers.layer_name(rank[a])})"
                            f" imports {e.target} ({layers.layer_name(rank[b])}) {where}")
    return problems


def long_modules(modules: dict[str, Module], limit: int = 400) -> list[tuple[str, int]]:
    return sorted(((m.rel, m.lines) for m in modules.values()
                   if m.lines > limit), key=lambda t: -t[1])


# --- command line ------------------------------------------------------------------------

def make_name(command: str) -> str:
    return "SRC_" + command.replace(" ", "_").replace("-", "_")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = parser.add_subparsers(dest="cmd", required=True)
    p = sub.add_parser("closure", help="the .py files MODULE(s) may load")
    p.add_argument("module", nargs="+")
    p.add_argument("--modules", action="store_true", help="print module names, not files")
    p = sub.add_parser("why", help="how MODULE may load TARGET (a shortest chain)")
    p.add_argument("module")
    p.add_argument("target")
    sub.add_parser("commands", help="each sinscli command and the files it may load")
    sub.add_parser("cycles", help="print import cycles; exit 1 if any")
    p = sub.add_parser("edges", help="the imports of MODULE (all modules if omitted)")
    p.add_argument("module", nargs="?")
    sub.add_parser("packages", help="the package import graph (function-level imports "
                                    "counted), its cycles and layer violations; exit 1 if any")
    p = sub.add_parser("lines", help="modules longer than --max lines; exit 1 if any")
    p.add_argument("--max", type=int, default=400)
    args = parser.parse_args(argv)

    modules = build_graph()
    if args.cmd == "closure":
        try:
            names = closure(modules, args.module)
        except KeyError as exc:
            parser.error(exc.args[0])
        print("\n".join(names if args.modules else files(modules, names)))
    elif args.cmd == "why":
        chain = why(modules, [args.module], args.target)
        for e in chain:
            tag = " (in a function)" if e.deferred else ""
            print(f"{e.source}:{e.line} -> {e.target} [{e.how}]{tag}")
        if not chain:
            print(f"{args.module} does not load {args.target}")
            return 1
    elif args.cmd == "commands":
        for cmd, names in command_closures(modules).items():
            print(f"{make_name(cmd)} ({cmd}): {len(names)} modules")
            print("    " + " ".join(files(modules, names)))
    elif args.cmd == "cycles":
        found = cycles(modules)
        for component in found:
            print(describe_cycles(modules, component))
        print(f"{len(found)} group(s) of modules in import cycles, among {len(modules)} modules")
        return 1 if found else 0
    elif args.cmd == "edges":
        for mod in modules.values():
            if args.module and mod.name != args.module:
                continue
            for e in mod.edges:
                tag = " (in a function)" if e.deferred else ""
                print(f"{mod.name}:{e.line} -> {e.target} [{e.how}]{tag}")
            for line, dotted in mod.unresolved:
                print(f"{mod.name}:{line} -> {dotted} [unresolved]")
    elif args.cmd == "packages":
        for (a, b), edges in package_edges(modules).items():
            deferred = sum(e.deferred for e in edges)
            print(f"{a} -> {b}: {len(edges)} import(s), {deferred} in functions")
        found = package_cycles(modules)
        for component in found:
            for path in component:
                print("package cycle: " + " -> ".join(path))
        bad = layer_violations(modules)
        print("\n".join(bad))
        print(f"{len(found)} package cycle group(s), {len(bad)} layer violation(s)")
        return 1 if found or bad else 0
    elif args.cmd == "lines":
        found = long_modules(modules, args.max)
        for path, n in found:
            print(f"{path}: {n} lines")
        print(f"{len(found)} module(s) over {args.max} lines")
        return 1 if found else 0
    return 0


if __name__ == "__main__":
    sys.exit(main())
