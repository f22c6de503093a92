"""Build the report: run every registered item whose inputs exist, save its files, write
``index.html``. A failing item never stops the others; the index lists what is missing or
damaged with a one-line reason.

Every file is written through :func:`sinscli.io.atomic_path` (ordinary permissions, never
half-written).
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path

from sinscli.errors import ArtefactError, OutputError
from sinscli.io import atomic_path, atomic_set, check_output
from sinscli.report import thesis
from sinscli.report.format import markdown_table
from sinscli.report.html import render_index
from sinscli.report.registry import Item, Missing, Output, Sources, discover_items, resolve

#: statuses of an item, in the order the summary lists them
BUILT, MISSING, DAMAGED, FAILED = "built", "missing", "damaged", "failed"

PNG_DPI = 150


@dataclass
class ItemResult:
    item: Item
    status: str
    reason: str = ""
    files: list[Path] = field(default_factory=list)
    output: Output | None = None
    sources: dict[str, Path] = field(default_factory=dict)


@dataclass
class ReportSummary:
    run_dir: Path
    out_dir: Path
    index: Path
    results: list[ItemResult]

    def count(self, status: str) -> int:
        return sum(r.status == status for r in self.results)

    def line(self) -> str:
        parts = [f"{self.count(BUILT)} built"]
        parts += [f"{self.count(s)} {s}" for s in (MISSING, DAMAGED, FAILED) if self.count(s)]
        return f"report: {', '.join(parts)} -> {self.index}"

    def problems(self) -> list[str]:
        return [f"{r.item.name}: {r.status}: {r.reason}" for r in self.results if r.status != BUILT]


def _save_figure(fig, out_dir: Path, name: str) -> list[Path]:
    """PNG and SVG, byte-identical from run to run (no dates, fixed SVG id salt)."""
    import matplotlib

    files = []
    for ext, kw in (("png", {"dpi": PNG_DPI, "metadata": {"Software": None}}),
                    ("svg", {"metadata": {"Date": None, "Creator": None}})):
        path = out_dir / f"{name}.{ext}"
        with atomic_path(path, force=True) as tmp, matplotlib.rc_context({"svg.hashsalt": name}):
            fig.savefig(tmp, format=ext, **kw)
        files.append(path)
    return files


def _save_table(out: Output, item: Item, out_dir: Path) -> list[Path]:
    csv = out_dir / f"{item.name}.csv"
    with atomic_path(csv, force=True) as tmp:
        out.table.to_csv(tmp, index=False, float_format="%.10g")
    md = out_dir / f"{item.name}.md"
    text = f"# {item.title}\n\n"
    if item.claim:
        text += f"{thesis.CLAIM_HEADING}: {item.claim}\n\n"
    text += markdown_table(out.table, out.formats)
    if out.caption:
        text += f"\n{out.caption}\n"
    if out.measured:
        text += "\nMeasured:\n\n" + "".join(f"- {m}\n" for m in out.measured)
    with atomic_path(md, force=True) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return [csv, md]


def _remove_stale(item: Item, out_dir: Path, files) -> None:
    """Files of an item that failed this time must not pass for current results; they go
    when the report's set of files is renamed into place, not before."""
    for name in item.output_files():
        if (out_dir / name).exists():
            files.remove(out_dir / name)


def run_item(item: Item, run_dir: Path, out_dir: Path) -> ItemResult:
    paths, absent = {}, {}
    for key, inp in item.inputs.items():
        try:
            paths[key] = resolve(run_dir, inp)
        except Missing as exc:
            if inp.required:
                return ItemResult(item, MISSING, f"needs {exc}", sources=paths)
            absent[key] = str(exc)
        except ArtefactError as exc:
            # a file there but unreadable is damage, whether the input is optional or not
            what = "" if inp.required else f"optional input {key} is damaged: "
            return ItemResult(item, DAMAGED, what + str(exc), sources=paths)
    src = Sources(run_dir, item, paths, absent)
    fig = None
    try:
        src.read_all()
        out = item.func(src)
        if not isinstance(out, Output):
            raise TypeError(f"report item {item.name!r} returned {type(out).__name__}, not Output")
        files = []
        if item.kind == "figure":
            fig = out.figure
            if fig is None:
                raise TypeError(f"figure item {item.name!r} returned no figure")
            files = _save_figure(fig, out_dir, item.name)
        else:
            if out.table is None:
                raise TypeError(f"table item {item.name!r} returned no table")
            files = _save_table(out, item, out_dir)
        for key, msg in src.absent.items():
            out.notes.append(f"optional input {key} not used: {msg}")
        return ItemResult(item, BUILT, "", files, out, paths)
    except OutputError:
        raise                 # a file that cannot be written is not a damaged input
    except ArtefactError as exc:
        return ItemResult(item, DAMAGED, str(exc).splitlines()[0], sources=paths)
    except Exception as exc:  # a bug in one item must not lose the others
        msg = str(exc).splitlines()[0] if str(exc) else ""
        return ItemResult(item, FAILED, f"internal error: {type(exc).__name__}: {msg}",
                          sources=paths)
    finally:
        if fig is not None:
            fig.clear()


def list_artefacts(run_dir: Path, out_dir: Path) -> list[Path]:
    """Parquet and YAML files of the run folder (not those of the report itself)."""
    found = []
    out_res = out_dir.resolve()
    for root, dirs, files in os.walk(run_dir):
        dirs[:] = sorted(d for d in dirs if not d.startswith(".")
                         and (Path(root) / d).resolve() != out_res)
        for f in sorted(files):
            if f.endswith((".parquet", ".yaml", ".yml")) and not f.startswith("."):
                found.append(Path(root) / f)
    return found


def build_report(run_dir: Path | str, out_dir: Path | str, force: bool = False,
                 items: list[str] | None = None, progress=None) -> ReportSummary:
    """Every registered figure and table of ``run_dir`` into ``out_dir`` with an index.

    Parameters
    ----------
    run_dir : the run folder (e.g. runs/thesis) holding fig4/, fig5/, ... artefacts.
    out_dir : report folder (created if absent); refused if it already holds files and
        not ``force`` (a report overwrites its own item files).
    items : names of the items to build (default: all registered).
    progress : optional callable wrapping the iterable of items (a progress bar).

    Every file of the report is written all or none (one :func:`sinscli.io.atomic_set`,
    joined with the caller's if there is one).

    Returns a :class:`ReportSummary`; items whose inputs are missing or damaged are
    listed there and in the index, never raised.
    """
    run_dir, out_dir = Path(run_dir), Path(out_dir)
    registry = discover_items()
    if items:
        unknown = [n for n in items if n not in registry]
        if unknown:
            raise ArtefactError(f"unknown report item(s) {unknown}; known: {sorted(registry)}")
    if not run_dir.exists():
        raise ArtefactError(f"{run_dir}: no such run folder")
    if not run_dir.is_dir():
        raise ArtefactError(f"{run_dir}: is a file, expected a run folder")
    if out_dir.exists() and not out_dir.is_dir():
        raise ArtefactError(f"{out_dir}: is a file, expected a report folder")
    index = out_dir / "index.html"
    if index.exists() and not force:
        raise ArtefactError(f"{index}: output exists (use <<force>> to overwrite)")
    if out_dir.is_dir() and any(out_dir.iterdir()) and not force:
        raise ArtefactError(f"{out_dir}: folder is not empty (use <<force>> to write the "
                            "report into it)")
    try:
        out_dir.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ArtefactError(f"{out_dir}: cannot create the report folder: {exc.strerror}") from None
    check_output(index, force=True)

    chosen = sorted((registry[n] for n in (items or registry)), key=lambda it: (it.order, it.name))
    results = []
    with atomic_set(force=True) as files:
        for item in (chosen if progress is None else progress(chosen)):
            res = run_item(item, run_dir, out_dir)
            if res.status != BUILT:
                _remove_stale(item, out_dir, files)
            results.append(res)
        artefacts = list_artefacts(run_dir, out_dir)
        html = render_index(run_dir, out_dir, results, artefacts, title=thesis.REPORT_TITLE,
                            intro=thesis.REPORT_INTRO, claim_heading=thesis.CLAIM_HEADING)
        with atomic_path(index, force=True) as tmp:
            tmp.write_text(html, encoding="utf-8")
    return ReportSummary(run_dir, out_dir, index, results)
