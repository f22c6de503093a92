"""What the bad-input catalogue (tests/test_bad_input_catalogue.py) and the campaign
(tests/test_bad_input_campaign.py) share: the writers that make a case's bad input
(``make(case_dir, out_dir, inputs_dir)``) and the snapshot of a folder that shows a
refusal wrote, removed and changed nothing."""

from __future__ import annotations

import hashlib
from pathlib import Path

import yaml


def text(name: str, content: str | bytes):
    """{case}/``name`` holding ``content`` (bytes as they are, text as UTF-8)."""
    def make(case, out, inp):
        p = case / name
        (p.write_bytes if isinstance(content, bytes) else p.write_text)(content)
    return make


def previous(name: str, content: bytes = b"precious"):
    """A previous output in the output folder (must stay as it is)."""
    def make(case, out, inp):
        (out / name).write_bytes(content)
    return make


def both(*makers):
    """The makers in turn (None ones skipped)."""
    def make(case, out, inp):
        for m in makers:
            if m is not None:
                m(case, out, inp)
    return make


def yaml_edit(src: str, name: str, edit):
    """A YAML of the shared inputs, parsed, ``edit(doc)``, dumped to {case}/``name``."""
    def make(case, out, inp):
        doc = yaml.safe_load((inp / src).read_text())
        edit(doc)
        (case / name).write_text(yaml.safe_dump(doc, sort_keys=False))
    return make


def snapshot(folder: Path) -> dict:
    """Every file below ``folder`` -> its SHA-256 ("dir" for a folder)."""
    out = {}
    for p in sorted(folder.rglob("*")):
        rel = str(p.relative_to(folder))
        out[rel] = "dir" if p.is_dir() else hashlib.sha256(p.read_bytes()).hexdigest()
    return out
