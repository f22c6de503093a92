"""Artefacts: Parquet tables with sinscli metadata, YAML results, atomic writes.

The names are loaded from their modules on first use (PEP 562), so that a command that
reads a table does not import the YAML parser, nor the reverse (start-up: issue 21).
"""

from importlib import import_module

# full module names, which tools/import_graph.py reads as this package's (lazy) imports
_WHERE = {
    **dict.fromkeys(("AtomicSet", "atomic_path", "atomic_set", "check_output",
                     "clean_stale_temporaries"), "sinscli.io.atomic"),
    **dict.fromkeys(("Table", "read_table", "write_table"), "sinscli.io.parquet"),
    **dict.fromkeys(("SCHEMAS", "Column", "Schema", "get_schema"), "sinscli.io.schemas"),
    **dict.fromkeys(("YAML_KINDS", "YamlKind", "read_yaml", "read_yaml_artefact",
                     "register_yaml_kind", "write_yaml_artefact"), "sinscli.io.yaml_io"),
}

__all__ = list(_WHERE)


def __getattr__(name: str):
    module = _WHERE.get(name)
    if module is None:
        raise AttributeError(f"module 'sinscli.io' has no attribute {name!r}")
    value = getattr(import_module(module), name)
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(_WHERE))
