"""The proposal of ``sinscli import --guess``: a mapping's keys with a comment on each,
rendered as YAML (a JSON string is a YAML string, so names are quoted as JSON when they
need quotes at all)."""

from __future__ import annotations

import json
import re
from dataclasses import dataclass, field

#: placeholder of a key the guess cannot fill (the import refuses it naming the key)
FILL_IN = "FILL_IN"
FILL_IN_HZ = "FILL_IN_HZ"


@dataclass
class Proposal:
    """A proposed mapping: its keys (``mapping``, as YAML would give them), a comment per
    key, the header lines, and the keys left as placeholders."""

    mapping: dict = field(default_factory=dict)
    notes: dict = field(default_factory=dict)
    head: list = field(default_factory=list)
    unknown: list = field(default_factory=list)

    def put(self, key: str, value, note: str = "", unknown: bool = False):
        self.mapping[key] = value
        if note:
            self.notes[key] = note
        if unknown:
            self.unknown.append(key)

    def text(self) -> str:
        """The proposal as YAML with comments."""
        out = [f"# {h}" for h in self.head]
        for key, value in self.mapping.items():
            if isinstance(value, dict):
                out.append(f"{key}:")
                for k, v in value.items():
                    out.append(_line(f"  {k}: {_yaml(v)}", self.notes.get(f"{key}.{k}")))
            else:
                out.append(_line(f"{key}: {_yaml(value)}", self.notes.get(key)))
        return "\n".join(out) + "\n"


def _yaml(value) -> str:
    if isinstance(value, str):
        bare = re.fullmatch(r"[A-Za-z_][A-Za-z0-9_./^-]*", value) and value.lower() not in \
            ("true", "false", "yes", "no", "on", "off", "null", "y", "n")
        return value if bare else json.dumps(value, ensure_ascii=False)  # JSON is YAML
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_yaml(v) for v in value) + "]"
    if isinstance(value, bool):
        return "true" if value else "false"
    return str(value)


def _line(text: str, note: str | None) -> str:
    return f"{text}    # {note}" if note else text
