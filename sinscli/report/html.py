"""The static ``index.html`` of a report: opens from disk, relative links only, no scripts.

Figures are ``<img src>`` of their PNG (linking to the SVG), tables are HTML tables; every
item shows its claim next to our measured values and the config that produced its inputs.
A generic renderer: the page's title and introduction come from the caller.
"""

from __future__ import annotations

import html
import os
from pathlib import Path

from sinscli import __version__
from sinscli.report.format import format_value

_CSS = """
body { font-family: -apple-system, "Segoe UI", Helvetica, Arial, sans-serif; margin: 0 auto;
       max-width: 1080px; padding: 1.2em 1.6em 4em; color: #1b1b1b; line-height: 1.4; }
h1 { font-size: 1.5em; margin-bottom: 0.2em; }
h2 { font-size: 1.2em; margin-top: 2.2em; border-bottom: 1px solid #ccc; padding-bottom: 0.2em; }
.sub { color: #555; font-size: 0.9em; }
table { border-collapse: collapse; font-size: 0.85em; margin: 0.6em 0; }
th, td { border: 1px solid #d0d0d0; padding: 0.25em 0.55em; text-align: right; }
th { background: #f2f2f2; }
td.txt, th.txt { text-align: left; }
.status-built { color: #176b2c; font-weight: 600; }
.status-missing { color: #8a6d00; font-weight: 600; }
.status-damaged, .status-failed { color: #b00020; font-weight: 600; }
.problems { background: #fff5f5; border: 1px solid #f1c0c0; padding: 0.6em 1em; }
.cmp { display: grid; grid-template-columns: 1fr 1fr; gap: 1em; margin: 0.8em 0; }
.cmp > div { background: #f7f9fc; border: 1px solid #dde3ec; padding: 0.5em 0.9em; }
.cmp h3 { font-size: 0.95em; margin: 0.2em 0 0.4em; }
.cmp ul { margin: 0; padding-left: 1.2em; }
img { max-width: 100%; border: 1px solid #e3e3e3; }
.caption { font-size: 0.9em; color: #333; }
.notes { font-size: 0.85em; color: #8a6d00; }
pre { background: #f6f6f6; padding: 0.6em; font-size: 0.8em; overflow-x: auto; }
details { margin: 0.4em 0; }
"""


def _e(text) -> str:
    return html.escape(str(text), quote=True)


def _rel(path: Path, out_dir: Path) -> str:
    return Path(os.path.relpath(Path(path).resolve(), Path(out_dir).resolve())).as_posix()


def html_table(df, formats: dict[str, str] | None = None) -> str:
    """A DataFrame as an HTML table; text columns left-aligned, ``formats`` as in
    :func:`sinscli.report.format.format_value`."""
    formats = formats or {}
    text_cols = {c for c in df.columns if df[c].dtype == object}
    head = "".join(f'<th class="{"txt" if c in text_cols else ""}">{_e(c)}</th>' for c in df.columns)
    body = []
    for row in df.itertuples(index=False):
        cells = "".join(f'<td class="{"txt" if c in text_cols else ""}">'
                        f"{_e(format_value(v, formats.get(c)))}</td>"
                        for c, v in zip(df.columns, row))
        body.append(f"<tr>{cells}</tr>")
    return f"<table><thead><tr>{head}</tr></thead><tbody>{''.join(body)}</tbody></table>"


def _config_block(config) -> str:
    if not config:
        return "<p class='sub'>No config recorded in the artefact metadata.</p>"
    import yaml

    text = yaml.safe_dump(config, sort_keys=False, allow_unicode=True, default_flow_style=None)
    return f"<details><summary>Config that produced the data</summary><pre>{_e(text)}</pre></details>"


def _item_section(res, out_dir: Path, claim_heading: str) -> str:
    item = res.item
    parts = [f'<h2 id="{_e(item.name)}">{_e(item.title)}</h2>']
    if res.status != "built":
        parts.append(f'<p><span class="status-{res.status}">{res.status.upper()}</span>: '
                     f"{_e(res.reason)}</p>")
        if item.claim:
            parts.append(f"<p class='sub'>{_e(claim_heading)}: {_e(item.claim)}</p>")
        return "\n".join(parts)
    out = res.output
    files = {p.suffix.lstrip("."): p for p in res.files}
    if item.kind == "figure":
        png, svg = files.get("png"), files.get("svg")
        parts.append(f'<p><a href="{_e(_rel(svg, out_dir))}"><img src="{_e(_rel(png, out_dir))}" '
                     f'alt="{_e(item.title)}"></a></p>')
        parts.append(f'<p class="sub">Files: <a href="{_e(_rel(png, out_dir))}">PNG</a> · '
                     f'<a href="{_e(_rel(svg, out_dir))}">SVG</a></p>')
    else:
        parts.append(html_table(out.table, out.formats))
        links = " · ".join(f'<a href="{_e(_rel(p, out_dir))}">{p.suffix.lstrip(".").upper()}</a>'
                           for p in res.files)
        parts.append(f'<p class="sub">Files: {links}</p>')
    if out.caption:
        parts.append(f'<p class="caption">{_e(out.caption)}</p>')
    measured = "".join(f"<li>{_e(m)}</li>" for m in out.measured) or "<li>—</li>"
    parts.append('<div class="cmp">'
                 f'<div><h3>{_e(claim_heading)}</h3><p>{_e(item.claim or "—")}</p></div>'
                 f'<div><h3>Measured here</h3><ul>{measured}</ul></div></div>')
    if out.notes:
        parts.append('<p class="notes">' + "<br>".join(_e(n) for n in out.notes) + "</p>")
    srcs = " · ".join(f'<a href="{_e(_rel(p, out_dir))}">{_e(_rel(p, out_dir))}</a>'
                      for p in res.sources.values())
    parts.append(f'<p class="sub">Inputs: {srcs}</p>')
    parts.append(_config_block(out.config))
    return "\n".join(parts)


def render_index(run_dir: Path, out_dir: Path, results, artefacts, title: str = "Report",
                 intro: str = "", claim_heading: str = "Claim") -> str:
    """The whole page as a string.

    Parameters
    ----------
    run_dir, out_dir : the run folder and the report folder (links are relative to it).
    results : the :class:`sinscli.report.build.ItemResult` of every item, in page order.
    artefacts : paths of the run folder's artefacts, listed at the end.
    title : the page's heading; intro : one paragraph under it (plain text, escaped).
    claim_heading : the heading of each item's claim, beside "Measured here".
    """
    rows = []
    for r in results:
        rows.append(f'<tr><td class="txt"><a href="#{_e(r.item.name)}">{_e(r.item.title)}</a></td>'
                    f'<td class="txt">{_e(r.item.kind)}</td>'
                    f'<td class="txt status-{r.status}">{_e(r.status)}</td>'
                    f'<td class="txt">{_e(r.reason)}</td></tr>')
    overview = ('<table><thead><tr><th class="txt">item</th><th class="txt">kind</th>'
                '<th class="txt">status</th><th class="txt">reason</th></tr></thead><tbody>'
                + "".join(rows) + "</tbody></table>")
    bad = [r for r in results if r.status != "built"]
    problems = ""
    if bad:
        problems = ('<div class="problems"><strong>Not built:</strong><ul>'
                    + "".join(f"<li><span class='status-{r.status}'>{_e(r.status)}</span> "
                              f"{_e(r.item.name)} — {_e(r.reason)}</li>" for r in bad)
                    + "</ul></div>")
    used = {Path(p).resolve() for r in results for p in r.sources.values()}
    arts = "".join(
        f'<tr><td class="txt"><a href="{_e(_rel(p, out_dir))}">{_e(Path(p).relative_to(run_dir).as_posix())}</a></td>'
        f"<td>{p.stat().st_size:,}</td><td class='txt'>{'yes' if p.resolve() in used else ''}</td></tr>"
        for p in artefacts)
    art_table = ('<table><thead><tr><th class="txt">artefact</th><th>bytes</th>'
                 '<th class="txt">used</th></tr></thead><tbody>' + arts + "</tbody></table>"
                 if artefacts else "<p>No Parquet or YAML artefacts found.</p>")
    sections = "\n".join(_item_section(r, out_dir, claim_heading) for r in results)
    n_built = sum(r.status == "built" for r in results)
    return f"""<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>{_e(title)} — {_e(run_dir)}</title>
<style>{_CSS}</style>
</head>
<body>
<h1>{_e(title)}</h1>
<p class="sub">Run folder <a href="{_e(_rel(run_dir, out_dir))}/">{_e(run_dir)}</a> ·
sinscli {_e(__version__)} · {n_built} of {len(results)} items built.
{_e(intro)}</p>
{problems}
<h2>Contents</h2>
{overview}
{sections}
<h2 id="artefacts">Artefacts in the run folder</h2>
{art_table}
</body>
</html>
"""
