"""The registry of report items: every figure and table is one function in one module.

Adding a figure is adding one file to :mod:`sinscli.report.items` (nothing else)::

    from sinscli.report import thesis
    from sinscli.report.plotting import new_figure
    from sinscli.report.registry import Output, figure, parquet

    @figure("fig5_delta_vs_mu", title="Thesis Fig. 5 — ...", claim=thesis.FIG5_CLAIM,
            sweep=parquet("fig5/sweep.parquet", "coning_sweep"))
    def fig5(src):
        fig = new_figure()
        ...
        return Output(figure=fig, measured=["N = 4.00"], config=src.config("sweep"))

:func:`discover_items` imports every module of that package (``pkgutil.iter_modules``
over its ``__path__``, so a folder appended to ``sinscli.report.items.__path__`` is
scanned too), and the decorators register the items. This module imports no item.

Each keyword argument of the decorator names an :class:`Input`: a path (or glob pattern)
relative to the run folder and the artefact kind it must hold. The builder runs an item
only when its required inputs exist; reading errors (:class:`~sinscli.errors.ArtefactError`)
mark the item *damaged*, other exceptions *failed*, and the rest of the report is still
built (:mod:`sinscli.report.build`).
"""

from __future__ import annotations

import glob
import importlib
import os
import pkgutil
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

from sinscli.errors import ArtefactError, SinsError


@dataclass(frozen=True)
class Input:
    """An artefact an item reads.

    pattern : path relative to the run folder; may hold glob wildcards (``*``, ``**``),
        in which case the first match (sorted) of the right kind is used.
    kind : Parquet schema name (``format='parquet'``) or YAML artefact ``kind``.
    required : if False the item still runs without it (``Sources.has`` tells).
    accept : for YAML globs, a test of the parsed document (e.g. "holds gyro results"),
        so that one pattern can pick the right one of several artefacts of one kind.
    method : the integration method the item shows (name or alias): a table whose
        metadata ``method`` names another one is refused (damaged), so that a figure
        titled for one method never plots another's result.
    """

    pattern: str
    kind: str
    format: str = "parquet"          # "parquet" or "yaml"
    required: bool = True
    accept: Callable[[dict], bool] | None = field(default=None, compare=False)
    method: str | None = None

    @property
    def is_glob(self) -> bool:
        return glob.has_magic(self.pattern)


def parquet(pattern: str, schema: str, required: bool = True,
            method: str | None = None) -> Input:
    """A Parquet input of schema ``schema`` (e.g. ``"coning_sweep"``, ``"attitude"``);
    ``method``: the integration method its metadata must name."""
    return Input(pattern, schema, "parquet", required, method=method)


def yaml_artefact(pattern: str, kind: str, required: bool = True,
                  accept: Callable[[dict], bool] | None = None) -> Input:
    """A YAML artefact input of ``kind`` (``accept`` picks one of several by content)."""
    return Input(pattern, kind, "yaml", required, accept)


@dataclass
class Output:
    """What an item function returns.

    figure : a matplotlib Figure (saved as PNG and SVG) — for figures.
    table : a DataFrame (saved as CSV and Markdown, shown as an HTML table) — for tables.
    measured : our numbers, one short statement each, shown next to the thesis's claim.
    caption : what is plotted and how to read it (assumptions stated here).
    config : the config that produced the inputs (artefact metadata 'config').
    notes : warnings (e.g. an optional input was missing).
    formats : column -> format spec for the Markdown/HTML rendering of ``table``.
    """

    figure: Any = None
    table: Any = None
    measured: list[str] = field(default_factory=list)
    caption: str = ""
    config: dict | None = None
    notes: list[str] = field(default_factory=list)
    formats: dict[str, str] = field(default_factory=dict)


@dataclass(frozen=True)
class Item:
    """A registered figure or table: its files are ``name.png/.svg`` or ``name.csv/.md``."""

    name: str                       # file stem of the outputs, e.g. "fig5_delta_vs_mu"
    kind: str                       # "figure" or "table"
    title: str
    claim: str                      # what the thesis says (shown next to our numbers)
    inputs: dict[str, Input]
    func: Callable[["Sources"], Output] = field(compare=False, repr=False)
    order: int = 0

    def output_files(self) -> tuple[str, ...]:
        ext = ("png", "svg") if self.kind == "figure" else ("csv", "md")
        return tuple(f"{self.name}.{e}" for e in ext)


REGISTRY: dict[str, Item] = {}


def _register(kind: str, name: str, title: str, claim: str, order: int | None,
              inputs: dict[str, Input]):
    if not inputs:
        raise ValueError(f"report item {name!r} declares no inputs")

    def decorator(func):
        if name in REGISTRY:
            raise ValueError(f"report item {name!r} registered twice")
        REGISTRY[name] = Item(name, kind, title, claim, dict(inputs), func,
                              len(REGISTRY) if order is None else order)
        return func
    return decorator


def figure(name: str, *, title: str, claim: str = "", order: int | None = None,
           **inputs: Input):
    """Register a figure function (``Sources -> Output`` with ``figure`` set)."""
    return _register("figure", name, title, claim, order, inputs)


def table(name: str, *, title: str, claim: str = "", order: int | None = None,
          **inputs: Input):
    """Register a table function (``Sources -> Output`` with ``table`` set)."""
    return _register("table", name, title, claim, order, inputs)


#: the package whose modules are the report's items
ITEMS_PACKAGE = "sinscli.report.items"


def discover_items(package: str = ITEMS_PACKAGE) -> dict[str, Item]:
    """Import every module of ``package`` (each registers its items); return the registry.

    Modules whose name starts with ``_`` are skipped. Importing twice registers nothing
    twice: a module is imported once per process.
    """
    pkg = importlib.import_module(package)
    for info in sorted(pkgutil.iter_modules(pkg.__path__), key=lambda i: i.name):
        if not info.name.startswith("_"):
            importlib.import_module(f"{package}.{info.name}")
    return REGISTRY


def _check_method(path: Path, meta: dict, expected: str, item: str) -> None:
    from sinscli.report.format import canonical

    got = meta.get("method")
    if got is None or canonical(str(got)) != canonical(expected):
        raise ArtefactError(f"{path}: made by method {got if got is not None else 'none'} "
                            f"(metadata 'method'), but report item {item} shows {expected}: "
                            f"integrate it with -m {expected}")


# --- resolving inputs ------------------------------------------------------------------

class Missing(Exception):
    """A required input is not in the run folder (not an error of the artefact)."""


def resolve(run_dir: Path, inp: Input) -> Path:
    """The file an input refers to; :class:`Missing` if absent, ArtefactError if only
    unreadable or wrong-kind candidates match a glob."""
    run_dir = Path(run_dir)
    if not inp.is_glob:
        path = run_dir / inp.pattern
        if not path.exists():
            raise Missing(f"{path}: not found")
        return path
    matches = sorted(Path(p) for p in glob.glob(str(run_dir / inp.pattern), recursive=True)
                     if os.path.isfile(p))
    if not matches:
        raise Missing(f"{run_dir / inp.pattern}: no file matches")
    if inp.format != "yaml":
        return matches[0]
    from sinscli.io import read_yaml

    problems = []
    for path in matches:
        try:
            doc = read_yaml(path, error=ArtefactError)
        except ArtefactError as exc:
            problems.append(str(exc))
            continue
        if doc.get("kind") != inp.kind:
            problems.append(f"{path}: kind {doc.get('kind')!r}")
        elif inp.accept is not None and not inp.accept(doc):
            problems.append(f"{path}: not the {inp.kind} wanted here")
        else:
            return path
    if all("kind " in p or "not the " in p for p in problems):
        raise Missing(f"{run_dir / inp.pattern}: no suitable {inp.kind} artefact "
                      f"({'; '.join(problems[:3])})")
    raise ArtefactError(f"no readable YAML of kind {inp.kind!r} among {run_dir / inp.pattern} "
                        f"({'; '.join(problems[:3])})")


class Sources:
    """The resolved inputs of one item, read on demand and cached.

    ``table(name)`` -> :class:`sinscli.io.Table`; ``yaml(name)`` -> dict; both raise
    ArtefactError naming the file. ``has(name)`` is False for an absent optional input.
    """

    def __init__(self, run_dir: Path, item: Item, paths: dict[str, Path],
                 absent: dict[str, str] | None = None):
        self.run_dir = Path(run_dir)
        self.item = item
        self.paths = dict(paths)
        self.absent = dict(absent or {})
        self._cache: dict[str, Any] = {}

    def has(self, name: str) -> bool:
        return name in self.paths

    def path(self, name: str) -> Path:
        if name not in self.paths:
            raise ArtefactError(self.absent.get(name, f"input {name!r} not available"))
        return self.paths[name]

    @contextmanager
    def about(self, name: str):
        """Errors raised inside that name no file name the file of input ``name``
        (:meth:`~sinscli.errors.SinsError.located`)."""
        try:
            yield
        except SinsError as exc:
            raise exc.located(self.path(name))

    def table(self, name: str):
        if name not in self._cache:
            from sinscli.io import read_table

            inp = self.item.inputs[name]
            table = read_table(self.path(name), inp.kind)
            if inp.method is not None:
                _check_method(self.path(name), table.meta, inp.method, self.item.name)
            self._cache[name] = table
        return self._cache[name]

    def yaml(self, name: str) -> dict:
        if name not in self._cache:
            from sinscli.io import read_yaml_artefact

            inp = self.item.inputs[name]
            self._cache[name] = read_yaml_artefact(self.path(name), inp.kind)
        return self._cache[name]

    def read_all(self) -> None:
        """Read every available input (so a damaged file is found before plotting). A
        damaged input raises ArtefactError, optional or not: a file that is there but cannot
        be read (cut short, garbled, of another kind or method) is never passed over
        silently — only an absent optional input is (``has`` False)."""
        for name, inp in self.item.inputs.items():
            if name in self.paths:
                try:
                    (self.table if inp.format == "parquet" else self.yaml)(name)
                except ArtefactError as exc:
                    if inp.required:
                        raise
                    raise ArtefactError(f"optional input {name} is damaged: "
                                        f"{str(exc).splitlines()[0]}") from None

    def config(self, name: str) -> dict | None:
        """The config that produced an input: its metadata 'config' or, for an attitude
        table, the config of the IMU record named by its metadata 'source'."""
        inp = self.item.inputs[name]
        meta = self.table(name).meta if inp.format == "parquet" else self.yaml(name)
        if meta.get("config") is not None:
            return meta["config"]
        source = meta.get("source")
        if not source:
            return None
        from sinscli.io import read_table

        here = self.path(name)
        for cand in (Path(source), here.parent / Path(source).name):
            if cand.exists():
                try:
                    src_meta = read_table(cand).meta
                except ArtefactError:
                    continue
                keep = {k: meta[k] for k in ("command", "method", "update_interval_s", "frame")
                        if k in meta}
                return {"source": str(source), "source_config": src_meta.get("config"),
                        **keep}
        return {"source": str(source), "note": "source record not found"}
