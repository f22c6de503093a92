"""The partial-results store of a split run: ``OUTPUT.parts/`` beside the output.

Layout::

    runs/fig5.parquet.parts/
        manifest.json          what the parts belong to: command, a digest of the
                               resolved config (and schedules), seed, task split, version
        p0000.parquet ...      one small Parquet per finished task, named by its task id,
                               its metadata carrying the manifest's key and the task id

Each part is written atomically (temporary name, then rename) as soon as its task
finishes, so a run killed at any moment leaves only whole parts. ``--resume`` reads the
parts of a store whose manifest matches this run (refused, naming what differs, if the
config, seed or split changed) and runs only the missing tasks. The store exists only
while it holds a finished task of an unfinished run: it is created with its first part,
removed if a run fails before writing any, and removed (:meth:`Parts.discard`) once every
result is in memory, before the command writes its final artefacts as one atomic set —
so the whole-outputs rule is kept: the final artefacts appear all at once at the end.
"""

from __future__ import annotations

import hashlib
import json
import shutil
from pathlib import Path

from sinscli.errors import ArtefactError, OutputError

KIND = "sinscli_parts"
VERSION = 1
MANIFEST = "manifest.json"
#: key of the parts' Parquet metadata
META_KEY = b"sinscli_part"
#: the fields of a store's identity, in the order a mismatch is reported
FIELDS = ("command", "version", "config", "seed", "split")


def parts_path(output: Path | str) -> Path:
    """``runs/fig5.parquet`` -> ``runs/fig5.parquet.parts``."""
    output = Path(output)
    return output.with_name(output.name + ".parts")


def recorded(path: Path | str, field: str):
    """A field of the manifest of the store at ``path`` (None without a readable one),
    e.g. the seed an interrupted study ran with, for ``--resume`` without ``--seed``."""
    try:
        doc = json.loads((Path(path) / MANIFEST).read_text())
    except (OSError, ValueError):
        return None
    return doc.get(field) if isinstance(doc, dict) and doc.get("kind") == KIND else None


def digest(obj) -> str:
    """SHA-256 of ``obj`` as canonical JSON (floats by repr, so exact)."""
    text = json.dumps(obj, sort_keys=True, separators=(",", ":"), default=str, allow_nan=True)
    return hashlib.sha256(text.encode()).hexdigest()


class Parts:
    """The store of one run (see the module docstring).

    Parameters
    ----------
    path : the store folder (:func:`parts_path` of the output).
    identity : ``{"command", "version", "config", "seed", "split"}``; ``config`` is hashed
        (:func:`digest`), the others are kept as they are and named in a mismatch.
    resume : ``--resume``: read the finished parts of a matching store.
    force : ``--force``: without ``resume``, an existing store is replaced.
    """

    def __init__(self, path: Path | str, identity: dict, resume: bool = False,
                 force: bool = False):
        self.path = Path(path)
        #: the output the store belongs to (named first in a write error)
        self.output = self.path.with_name(self.path.name.removesuffix(".parts"))
        self.identity = {k: identity.get(k) for k in FIELDS}
        self.identity["config"] = digest(identity.get("config"))
        self.key = digest(self.identity)
        self.resume, self.force = resume, force
        self._begun = False
        self._replace = False
        self.written = 0

    # ----------------------------------------------------------------- before any work
    def check(self) -> None:
        """Refuse a store this run may not use; cheap, changes nothing.

        Raises
        ------
        OutputError
            Without ``--resume`` when the store holds finished tasks (unless ``--force``).
        ArtefactError
            With ``--resume`` when the store belongs to another run (config, seed, split,
            command or version differ: the message names which) or is damaged.
        """
        if not self.path.exists() and not self.path.is_symlink():
            return
        if not self.path.is_dir():
            raise OutputError(f"{self.path}: exists and is not a partial-results folder "
                              "(remove it)")
        if not self.resume:
            if not self.force:
                raise OutputError(f"{self.path}: holds {len(self._part_files())} finished "
                                  "task(s) of an interrupted run: add <<resume>> to continue "
                                  "it, or <<force>> to start over")
            self._replace = True
            return
        stored = self._manifest()
        for field in FIELDS:
            if stored.get(field) != self.identity[field]:
                raise ArtefactError(_mismatch(self.path, field, stored.get(field),
                                              self.identity[field]), option="resume",
                                    file=self.path)
        self._begun = True

    def _manifest(self) -> dict:
        path = self.path / MANIFEST
        try:
            doc = json.loads(path.read_text())
        except FileNotFoundError:
            raise ArtefactError(f"{path}: missing (not a partial-results folder of sinscli; "
                                "rerun without <<resume>> and with <<force>>)") from None
        except (OSError, ValueError) as exc:
            raise ArtefactError(f"{path}: damaged ({exc}); rerun without <<resume>> and "
                                "with <<force>>") from None
        if not isinstance(doc, dict) or doc.get("kind") != KIND:
            raise ArtefactError(f"{path}: not a sinscli partial-results manifest")
        return doc

    # ----------------------------------------------------------------- during the run
    def finished(self, ids) -> dict:
        """``task id -> pyarrow.Table`` of the parts on disk (``--resume``); a part that
        cannot be read or belongs to another key is ignored (its task runs again)."""
        if not (self.resume and self._begun):
            return {}
        import pyarrow.parquet as pq

        from sinscli.io.atomic import clean_stale_temporaries

        clean_stale_temporaries(self.path)          # parts a killed run was writing

        out = {}
        for tid in ids:
            path = self.path / f"{tid}.parquet"
            if not path.is_file():
                continue
            try:
                table = pq.read_table(path, page_checksum_verification=True)
                meta = json.loads((table.schema.metadata or {}).get(META_KEY, b"{}"))
            except Exception:                      # damaged: recomputed and rewritten
                continue
            if meta.get("key") == self.key and meta.get("task") == tid:
                rest = {k: v for k, v in table.schema.metadata.items() if k != META_KEY}
                out[tid] = table.replace_schema_metadata(rest or None)
        return out

    def write(self, tid: str, table) -> None:
        """Write one finished task's table, creating the store if needed.

        Temporary name then rename, without the fsync of the final artefacts (a few ms a
        part): a part that a power cut damages fails its page checksums when read back
        and its task runs again.
        """
        import os

        import pyarrow.parquet as pq

        from sinscli.io.temporaries import create_temporary, unlink

        if not self._begun:
            self._begin()
        meta = dict(table.schema.metadata or {})
        meta[META_KEY] = json.dumps({"key": self.key, "task": tid}).encode()
        path = self.path / f"{tid}.parquet"
        tmp = create_temporary(path)
        try:
            pq.write_table(table.replace_schema_metadata(meta), tmp, write_page_checksum=True)
            os.replace(tmp, path)
        except OSError as exc:
            unlink(tmp)
            raise OutputError(f"{self.output}: cannot write: {exc.strerror or exc} (keeping "
                              f"finished task {tid} in {self.path})") from None
        except BaseException:
            unlink(tmp)
            raise
        self.written += 1

    def _begin(self) -> None:
        from sinscli.io.atomic import atomic_path, clean_stale_temporaries

        if self._replace:
            shutil.rmtree(self.path, ignore_errors=True)
            self._replace = False
        self.path.mkdir(exist_ok=True)
        clean_stale_temporaries(self.path)          # parts a killed run was writing
        doc = {"kind": KIND, "key": self.key, **self.identity,
               "note": "finished tasks of a sinscli run; continue it with --resume"}
        with atomic_path(self.path / MANIFEST, force=True) as tmp:
            Path(tmp).write_text(json.dumps(doc, indent=1, default=str) + "\n")
        self._begun = True

    # ----------------------------------------------------------------- at the end
    def count(self) -> int:
        """Finished parts now on disk."""
        return len(self._part_files()) if self.path.is_dir() else 0

    def abandon(self) -> None:
        """After a failed run: keep the store if it holds a finished task, else remove it
        (a run that failed before finishing any leaves nothing behind; a store that
        ``--force`` was to replace stays as it was until this run writes a part)."""
        if self._begun and self.path.is_dir() and not self._part_files():
            shutil.rmtree(self.path, ignore_errors=True)

    def discard(self) -> None:
        """Every result is in memory: remove the store (before the final write)."""
        if (self._begun or self._replace) and self.path.is_dir():
            shutil.rmtree(self.path, ignore_errors=True)

    def _part_files(self) -> list[Path]:
        from sinscli.io.atomic import is_temporary

        return [p for p in self.path.glob("*.parquet") if not is_temporary(p.name)]


def _mismatch(path: Path, field: str, stored, now) -> str:
    what = {"command": lambda v: f"by `sinscli {v}`",
            "version": lambda v: f"by sinscli {v}",
            "config": lambda v: f"for config digest {str(v)[:12]}",
            "seed": lambda v: f"with <<seed>> {v}",
            "split": lambda v: f"with the task split {v}"}[field]
    hint = {"config": "the config (or a schedule it names) changed",
            "seed": "give the seed it was written with, or drop <<seed>>",
            "split": "give the same <<batch>>"}.get(field, "it belongs to another run")
    return (f"{path} was written {what(stored)}, not {what(now)} ({hint}); rerun "
            "without <<resume>> and with <<force>> to start over")
