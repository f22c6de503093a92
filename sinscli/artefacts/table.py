"""What the table artefacts (:class:`~sinscli.artefacts.Record`,
:class:`~sinscli.artefacts.Attitude`) share: a Parquet file of one schema read with the file
named in its errors, and the metadata written back without the keys the writer adds."""

from __future__ import annotations

from pathlib import Path

from sinscli.errors import SinsError

#: metadata keys the Parquet writer sets itself (not carried over on save)
WRITER_KEYS = ("units", "schema", "schema_version", "package_version")


def read(path: Path | str, schema: str):
    """The validated :class:`sinscli.io.Table` at ``path`` (errors located at it)."""
    from sinscli.io import read_table

    try:
        return read_table(path, schema)
    except SinsError as exc:
        raise exc.located(path)


def file_meta(meta: dict) -> dict:
    """``meta`` less :data:`WRITER_KEYS`."""
    return {k: v for k, v in meta.items() if k not in WRITER_KEYS}
