"""`sinscli info`: what an artefact holds."""

from __future__ import annotations

import click

from sinscli.cli.options import input_argument

#: a metadata value longer than this is summarised (its keys or length), never cut
_WIDTH = 200


@click.command(name="info")
@input_argument("artefact")
@click.option("--show-config", "show_config", is_flag=True,
              help="Show the whole resolved config the artefact was made with, one "
                   "key per line.")
@click.option("--json", "as_json", is_flag=True,
              help="The same as one JSON object: schema (or kind), version, rows, columns "
                   "with their units, and the whole metadata (or document).")
def info(artefact, show_config, as_json):
    """Show an artefact's schema, metadata and columns (Parquet) or kind, version and keys
    (YAML); say when a YAML artefact's kind or version is unknown to this sinscli. Numbers
    are shown in full (the shortest form that reads back the same value).

    \b
    Example:
      sinscli info runs/fig4_imu.parquet
      sinscli info --show-config runs/fig4_imu.parquet
      sinscli info --json runs/fig4_imu.parquet
    """
    from sinscli.cli.main import json_report

    report = json_report()
    if report is not None:               # sinscli --json: the data as JSON, nothing else
        as_json, report["done"] = True, True
    if artefact.suffix.lower() in (".yaml", ".yml"):
        _yaml(artefact, show_config, as_json)
        return
    from sinscli.stream.source import checked_table

    table = checked_table(artefact)
    meta = dict(table.meta)
    if as_json:
        units = meta.pop("units", {})
        click.echo(_dumps({"path": str(artefact), "schema": meta.pop("schema", None),
                           "version": meta.pop("schema_version", None),
                           "rows": table.rows,
                           "columns": {c: units.get(c) for c in table.columns},
                           "metadata": meta}))
        return
    if show_config:
        _print_config(artefact, meta)
        return
    units = meta.pop("units")
    click.echo(f"{artefact}: schema {meta.pop('schema')} v{meta.pop('schema_version')}, "
               f"{table.rows} rows")
    for col in table.columns:
        click.echo(f"  {col:<14} [{units.get(col, '?')}]")
    for key, value in meta.items():
        click.echo(f"{key}: {_summary(key, value)}")


def _dumps(obj) -> str:
    """JSON with numbers in full (floats by repr), numpy values as Python's, NaN and
    infinities as null."""
    import json

    import numpy as np

    def plain(v):
        if isinstance(v, np.generic):
            return v.item()
        if isinstance(v, np.ndarray):
            return v.tolist()
        return str(v)
    def finite(v):                     # JSON has no NaN or infinity: null
        if isinstance(v, float) and not np.isfinite(v):
            return None
        if isinstance(v, dict):
            return {k: finite(x) for k, x in v.items()}
        if isinstance(v, (list, tuple)):
            return [finite(x) for x in v]
        return v
    return json.dumps(finite(json.loads(json.dumps(obj, default=plain))), allow_nan=False)


def _yaml(artefact, show_config, as_json=False):
    from sinscli.errors import ArtefactError
    from sinscli.io import read_yaml
    from sinscli.io.yaml_io import END_KEY, YAML_KINDS, check_artefact, describe_kind

    doc = read_yaml(artefact, error=ArtefactError)
    if not doc:
        raise ArtefactError(f"{artefact}: empty (no YAML key in it): not a sinscli artefact")
    unknown = describe_kind(doc)
    if unknown is None:
        check_artefact(doc, YAML_KINDS[doc["kind"]], artefact)   # damaged: one line, exit 1
    if doc.get("ends_with") == END_KEY:
        doc = {k: v for k, v in doc.items() if k not in ("ends_with", END_KEY)}
    if as_json:
        click.echo(_dumps({"path": str(artefact), "kind": doc.get("kind"),
                           "version": doc.get("version"), "note": unknown,
                           "document": {k: v for k, v in doc.items()
                                        if k not in ("kind", "version")}}))
        return
    if show_config:
        _print_config(artefact, doc)
        return
    click.echo(f"{artefact}: kind {doc.get('kind')!r}, version {doc.get('version')!r}")
    if unknown is not None:
        click.echo(f"note: {unknown}")
    for key, value in doc.items():
        if key not in ("kind", "version"):
            click.echo(f"{key}: {_summary(key, value)}")


def _config_of(meta: dict):
    if isinstance(meta.get("config"), dict):
        return "config", meta["config"]
    session = meta.get("calibration_session")
    if isinstance(session, dict) and isinstance(session.get("schedule"), dict):
        return "calibration_session.schedule", session["schedule"]
    return None, None


def _print_config(artefact, meta: dict) -> None:
    from sinscli.errors import ArtefactError

    where, config = _config_of(meta)
    if config is None:
        raise ArtefactError(f"{artefact}: no resolved config in its metadata (keys: "
                            f"{', '.join(map(str, meta))})")
    for key, value in _flatten(config, where):
        click.echo(f"{key}: {_show(value)}")


def _flatten(value, prefix: str):
    if isinstance(value, dict) and value:
        for k, v in value.items():
            yield from _flatten(v, f"{prefix}.{k}")
    elif isinstance(value, list) and any(isinstance(v, (dict, list)) for v in value):
        for i, v in enumerate(value):
            yield from _flatten(v, f"{prefix}[{i}]")
    else:
        yield prefix, value


def _show(value) -> str:
    """A value as text, floats in their shortest round-trip form (repr)."""
    if isinstance(value, bool) or value is None:
        return {True: "true", False: "false", None: "null"}[value]
    if isinstance(value, float):
        return repr(value)
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_show(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{k}: {_show(v)}" for k, v in value.items()) + "}"
    return str(value)


def _summary(key: str, value) -> str:
    text = _show(value)
    if len(text) <= _WIDTH:
        return text
    hint = " (sinscli info --show-config shows it)" if key == "config" else ""
    if isinstance(value, dict):
        names = ", ".join(map(str, value))
        if len(names) > _WIDTH:
            names = ", ".join(map(str, list(value)[:8])) + ", ..."
        return f"{{{len(value)} keys: {names}}}{hint}"
    if isinstance(value, (list, tuple)):
        return f"[{len(value)} items]"
    return text
