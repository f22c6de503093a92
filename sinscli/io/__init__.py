"""Artefacts: Parquet tables with sinscli metadata, YAML results, atomic writes."""

from sinscli.io.atomic import atomic_path, check_output
from sinscli.io.parquet import Table, read_table, write_table
from sinscli.io.schemas import SCHEMAS, Column, Schema, get_schema
from sinscli.io.yaml_io import read_yaml, read_yaml_artefact, write_yaml_artefact

__all__ = [
    "atomic_path", "check_output", "Table", "read_table", "write_table", "SCHEMAS", "Column",
    "Schema", "get_schema", "read_yaml", "read_yaml_artefact", "write_yaml_artefact",
]
