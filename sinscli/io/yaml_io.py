"""YAML artefacts (small results) and YAML config files.

Every artefact has ``kind:`` and ``version:`` at the top; readers check both and, for the
kinds declared in :data:`YAML_KINDS`, every required key: a document that lacks one (cut
short, edited by hand) is refused as damaged, never used with entries silently dropped.
Artefacts end with the key ``end: true`` (announced at the top by ``ends_with: end``), so a
file cut short between two entries is found too.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import yaml

from sinscli import __version__
from sinscli.errors import ArtefactError, ConfigError
from sinscli.io.atomic import atomic_path, require_file
from sinscli.io.parquet import _jsonable

#: the last key of every artefact written by this sinscli, announced by ``ends_with``
END_KEY = "end"


@dataclass(frozen=True)
class YamlKind:
    """What a YAML artefact of one kind must hold.

    Attributes
    ----------
    name : the ``kind:`` value.
    version : the newest version this sinscli reads (and writes).
    required : dotted key paths that must be present; ``*`` stands for every key of a
        mapping or every item of a list (``"fits.*.*.method"``: each entry of each
        method's list has a ``method``).
    one_of : top-level keys of which at least one must be present.
    """

    name: str
    version: int = 1
    required: tuple[str, ...] = ()
    one_of: tuple[str, ...] = ()


#: kind -> declaration, for the kinds sinscli writes (``register_yaml_kind`` adds one)
YAML_KINDS: dict[str, YamlKind] = {}


def register_yaml_kind(kind: YamlKind) -> YamlKind:
    YAML_KINDS[kind.name] = kind
    return kind


# `sinscli sweep-coning`: model fits per method, amplitude and ε (drift.sweep.fit_models)
register_yaml_kind(YamlKind("coning_fits", required=(
    "config", "source", "fits", "fits.*.*.method", "fits.*.*.amplitude", "fits.*.*.epsilon",
    "fits.*.*.fit_range_mu", "fits.*.*.points_used")))
# `sinscli calibrate`: coefficients of a session (calibration.calibrate.calibrate_table)
register_yaml_kind(YamlKind("calibration", required=(
    "method", "schedule", "model", "units", "positions_used", "positions"),
    one_of=("accel", "gyro")))
# `sinscli calibrate --study`: summary of the Monte Carlo study (calibration.study.run_study)
register_yaml_kind(YamlKind("calibration_study", required=(
    "study", "triad", "runs", "units", "cases", "methods", "methods.*.method",
    "methods.*.cases", "methods.*.totals_rms")))
# `sinscli align`: initial attitude on a static window (alignment.artefact)
register_yaml_kind(YamlKind("alignment", required=(
    "dcm", "quaternion", "euler_deg", "frame", "latitude_deg", "window", "gyro_bias_rad_s",
    "accel_mean_m_s2", "heading", "expected_accuracy_deg", "detector", "source")))
# `sinscli align --study`: predicted vs observed alignment errors (alignment.study.run_study)
register_yaml_kind(YamlKind("alignment_study", required=(
    "study", "units", "rows", "rows.*.class", "rows.*.window_s", "rows.*.predicted_rms_deg",
    "rows.*.observed_rms_deg")))
# `sinscli noise`: identified noise terms of a static record (noise.report_body)
register_yaml_kind(YamlKind("noise_terms", required=(
    "record", "sample_interval_s", "confidence", "window", "window.stretches_s", "tau_grid",
    "sensor_config", "curve_file"), one_of=("gyro", "accel")))


def missing_keys(doc, pattern: str) -> list[str]:
    """The concrete key paths matching ``pattern`` that ``doc`` lacks (empty: all there)."""
    out: list[str] = []

    def walk(node, parts: list[str], where: str) -> None:
        if not parts:
            return
        head, rest = parts[0], parts[1:]
        if head == "*":
            if isinstance(node, dict):
                children = [(f"{where}.{k}" if where else str(k), v) for k, v in node.items()]
            elif isinstance(node, list):
                children = [(f"{where}[{i}]", v) for i, v in enumerate(node)]
            else:
                out.append(f"{where}.*" if where else "*")
                return
            for name, child in children:
                walk(child, rest, name)
            return
        name = f"{where}.{head}" if where else head
        if not isinstance(node, dict) or head not in node:
            out.append(name)
            return
        walk(node[head], rest, name)

    walk(doc, pattern.split("."), "")
    return out


def check_artefact(doc: dict, kind: YamlKind, where: Path | str) -> None:
    """Refuse a document of a declared kind that lacks a required key or its end."""
    problem = None
    if doc.get("ends_with") == END_KEY and (not doc or list(doc)[-1] != END_KEY
                                            or doc[END_KEY] is not True):
        problem = f"it does not end with '{END_KEY}: true'"
    for pattern in kind.required:
        gone = missing_keys(doc, pattern)
        if gone and problem is None:
            problem = f"missing key {gone[0]!r}" + (f" (and {len(gone) - 1} more)"
                                                    if len(gone) > 1 else "")
    if kind.one_of and not any(k in doc for k in kind.one_of) and problem is None:
        problem = f"missing key {' or '.join(map(repr, kind.one_of))}"
    if problem is not None:
        raise ArtefactError(f"{where}: damaged {kind.name} artefact: {problem} (cut short or "
                            "edited; rerun the command that wrote it)")


class _UniqueKeyLoader(getattr(yaml, "CSafeLoader", yaml.SafeLoader)):
    """The safe loader, refusing a key given twice in one mapping: YAML says keys are
    unique, PyYAML keeps the last one silently (a budget written twice would be the
    second, unnoticed). On libyaml's parser where PyYAML has it: the report reads a sweep's
    0.6 MB of fits 10× faster than with the pure-Python one (7.7 of its 29 s, measured)."""


def _unique_mapping(loader, node):
    seen = {}
    for key_node, _ in node.value:
        if key_node.tag == "tag:yaml.org,2002:merge":       # "<<": a merge, not a key
            continue
        key = loader.construct_object(key_node, deep=True)
        try:
            first = seen.setdefault(key, key_node.start_mark.line)
        except TypeError:                       # an unhashable key: PyYAML's own error
            break
        if first != key_node.start_mark.line:
            raise yaml.constructor.ConstructorError(
                None, None, f"key {key!r} given twice (first at line {first + 1})",
                key_node.start_mark)
    return loader.construct_mapping(node, deep=True)


_UniqueKeyLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG,
                                 _unique_mapping)


def _binary_kind(path) -> str:
    """``: it is a Parquet file`` (or a PNG, ...) by the file's first bytes, else ""."""
    try:
        with open(path, "rb") as f:
            head = f.read(8)
    except OSError:
        return ""
    for magic, kind in ((b"PAR1", "a Parquet file (`sinscli info` shows what it holds)"),
                        (b"\x89PNG", "a PNG image"), (b"%PDF", "a PDF document"),
                        (b"\x1f\x8b", "a gzip-compressed file"),
                        (b"PK\x03\x04", "a zip archive (an .npz?)")):
        if head.startswith(magic):
            return f": it is {kind}, expected a YAML file"
    return ""


def read_yaml(path: Path | str, error=ConfigError) -> dict:
    """Parse a YAML mapping; any failure raises ``error`` naming the file (and line)."""
    path = require_file(path, "a YAML file", error)
    try:
        text = path.read_text(encoding="utf-8")
        data = yaml.load(text, Loader=_UniqueKeyLoader)  # noqa: S506 - a safe loader
    except UnicodeDecodeError:
        raise error(f"{path}: not a text (UTF-8) file{_binary_kind(path)}") from None
    except OSError as exc:
        raise error(f"{path}: cannot read: {exc.strerror or exc}") from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        problem = getattr(exc, "problem", None) or "invalid YAML"
        raise error(f"{path}: YAML does not parse{where}: {problem}") from None
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise error(f"{path}: expected a YAML mapping at the top, got {type(data).__name__}")
    return data


def write_yaml_artefact(path: Path | str, kind: str, body: dict, version: int | None = None,
                        force: bool = False, meta: dict | None = None) -> Path:
    """Write ``{kind, version, sinscli_version, ends_with, **meta, **body, end}`` atomically.

    A document of a declared kind is checked against its declaration first: a missing key
    is our bug, caught before a file exists.
    """
    declared = YAML_KINDS.get(kind)
    if version is None:
        version = declared.version if declared is not None else 1
    doc = {"kind": kind, "version": version, "sinscli_version": __version__,
           "ends_with": END_KEY, **_jsonable(meta or {}), **_jsonable(body)}
    doc[END_KEY] = True
    if declared is not None:
        check_artefact(doc, declared, path)
    text = yaml.safe_dump(doc, sort_keys=False, allow_unicode=True)
    with atomic_path(path, force) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return Path(path)


def read_yaml_artefact(path: Path | str, kind: str, max_version: int | None = None) -> dict:
    """Read a YAML artefact, checking its ``kind``, ``version`` and (for a declared kind)
    its required keys; the trailing ``end`` marker is not returned."""
    doc = read_yaml(path, error=ArtefactError)
    if doc.get("kind") != kind:
        from sinscli.io.yaml_kinds import refuse_wrong_kind

        refuse_wrong_kind(path, doc, kind, ArtefactError)     # what the file is instead
        if not doc:
            raise ArtefactError(f"{path}: empty (no YAML key in it), expected a {kind} "
                                "artefact with 'kind: " + kind + "'")
        if "kind" not in doc:
            raise ArtefactError(f"{path}: no 'kind' key, expected a {kind} artefact (kind: "
                                f"{kind}); it has keys {', '.join(map(str, list(doc)[:6]))}")
        raise ArtefactError(f"{path}: kind is {doc.get('kind')!r}, expected {kind!r}")
    declared = YAML_KINDS.get(kind)
    if max_version is None:
        max_version = declared.version if declared is not None else 1
    version = doc.get("version")
    if not isinstance(version, int) or isinstance(version, bool) or version > max_version:
        raise ArtefactError(f"{path}: {kind} version {version!r} is not readable "
                            f"(this sinscli reads up to version {max_version})")
    if declared is not None:
        check_artefact(doc, declared, path)
    elif doc.get("ends_with") == END_KEY and list(doc)[-1] != END_KEY:
        raise ArtefactError(f"{path}: damaged {kind} artefact: it does not end with "
                            f"'{END_KEY}: true' (cut short or edited; rerun the command that "
                            "wrote it)")
    if doc.get("ends_with") == END_KEY:
        doc = {k: v for k, v in doc.items() if k not in (END_KEY, "ends_with")}
    return doc


def describe_kind(doc: dict) -> str | None:
    """None for a readable artefact of a known kind and version; else one line saying what
    is unknown about it (for ``sinscli info``)."""
    kind, version = doc.get("kind"), doc.get("version")
    if kind is None:
        return "no 'kind' key: not a sinscli artefact (a config file?)"
    declared = YAML_KINDS.get(kind)
    if declared is None:
        return (f"kind {kind!r} is unknown to this sinscli (known: "
                f"{', '.join(sorted(YAML_KINDS))})")
    if not isinstance(version, int) or isinstance(version, bool):
        return f"version {version!r} of kind {kind!r} is not a version number"
    if version > declared.version:
        return (f"version {version} of kind {kind!r} is unknown: this sinscli reads up to "
                f"version {declared.version}")
    return None
