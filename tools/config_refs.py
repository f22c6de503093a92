"""Files that a config names, read without a YAML parser (stdlib only).

A config may name other files: a calibration study its schedules
(``- {schedule: ../calibration/spatial.yaml}``), a CSV mapping its recording, section list
and schedule. Paths in sinscli configs are relative to the file that holds them. We take
every token of a line's value part (comments dropped) that ends in ``.yaml``, ``.yml``,
``.csv``, ``.json`` or ``.npz`` and names an existing file relative to the config's
folder, then follow the named YAML files in turn. Tokens that name no file (an example
command in a string, a file the run writes) are ignored: the result only ever lists files
that exist, so it is safe as a list of Make prerequisites.

    python tools/config_refs.py configs/thesis/calibration_gyro_rl28.yaml
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TOKEN = re.compile(r"[\w.\-/]+\.(?:ya?ml|csv|json|npz)\b")
COMMENT = re.compile(r"(^|\s)#.*$")


def direct_refs(config: Path) -> list[Path]:
    """Existing files named by ``config`` (resolved, in order of appearance)."""
    found: list[Path] = []
    for line in config.read_text(encoding="utf-8").splitlines():
        line = COMMENT.sub("", line)
        for token in TOKEN.findall(line):
            path = (config.parent / token).resolve()
            if path.is_file() and path != config.resolve() and path not in found:
                found.append(path)
    return found


def refs(config: Path | str, root: Path = ROOT) -> list[str]:
    """Every file ``config`` names, directly or through the YAML files it names; paths
    relative to ``root``, sorted, the config itself excluded."""
    start = Path(config).resolve()
    seen: set[Path] = set()
    todo = [start]
    while todo:
        path = todo.pop()
        for ref in direct_refs(path):
            if ref not in seen and ref != start:
                seen.add(ref)
                if ref.suffix in (".yaml", ".yml"):
                    todo.append(ref)
    return sorted(str(p.relative_to(root)) for p in seen if p.is_relative_to(root))


if __name__ == "__main__":
    for name in sys.argv[1:]:
        print(f"{name}: {' '.join(refs(name))}")
