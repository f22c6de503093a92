"""Artefacts: Parquet tables with sinscli metadata, YAML results, atomic writes."""

from sinscli.io.atomic import (AtomicSet, atomic_path, atomic_set, check_output,
                               clean_stale_temporaries)
from sinscli.io.parquet import Table, read_table, write_table
from sinscli.io.schemas import SCHEMAS, Column, Schema, get_schema
from sinscli.io.yaml_io import (YAML_KINDS, YamlKind, read_yaml, read_yaml_artefact,
                                register_yaml_kind, write_yaml_artefact)

__all__ = [
    "AtomicSet", "atomic_path", "atomic_set", "check_output", "clean_stale_temporaries",
    "Table", "read_table", "write_table", "SCHEMAS", "Column", "Schema", "get_schema",
    "YAML_KINDS", "YamlKind", "read_yaml", "read_yaml_artefact", "register_yaml_kind",
    "write_yaml_artefact",
]
