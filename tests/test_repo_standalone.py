"""The repository stands alone: a fresh clone has every file its configs, tests, Make rules,
code and docs use, and none of them points outside it."""

import re
import shutil
import subprocess
from pathlib import Path

import pytest
import yaml

REPO = Path(__file__).resolve().parents[1]
SCANNED = ["configs", "tests", "mk", "Makefile", "reproduce.mk", "sinscli", "docs", "tools",
           "README.md", "REPRODUCING.md"]
# a folder beside the clone, as the project once had: "..", "/shared", written apart so that
# this file does not match itself
OUTSIDE = re.compile(re.escape("..") + r"/+" + "shared" + r"\b"
                     + r"|\.parent\s*/\s*[\"']" + "shared" + r"[\"']"
                     + r"|/work/" + "shared")
TEXT_SUFFIXES = {"", ".py", ".md", ".mk", ".yaml", ".yml", ".json", ".toml", ".txt", ".cfg",
                 ".ini", ".csv", ".html"}


def tracked_files() -> list[Path]:
    """The files git tracks under SCANNED (every file there when not in a git checkout)."""
    if shutil.which("git") and (REPO / ".git").exists():
        out = subprocess.run(["git", "ls-files", "-z", "--", *SCANNED], cwd=REPO, check=True,
                             capture_output=True).stdout.decode()
        return [REPO / p for p in out.split("\0") if p and (REPO / p).is_file()]
    found = []
    for name in SCANNED:
        path = REPO / name
        found += [p for p in path.rglob("*") if p.is_file()] if path.is_dir() else [path]
    return [p for p in found if p.exists() and "__pycache__" not in p.parts]


def test_nothing_points_outside_the_repository():
    hits = []
    for path in tracked_files():
        if path.suffix not in TEXT_SUFFIXES or path.stat().st_size > 2_000_000:
            continue
        for n, line in enumerate(path.read_text(encoding="utf-8", errors="replace").splitlines(), 1):
            if OUTSIDE.search(line):
                hits.append(f"  {path.relative_to(REPO)}:{n}: {line.strip()}")
    assert not hits, "references to files outside the repository:\n" + "\n".join(hits)


MAPPINGS = sorted((REPO / "configs" / "real").glob("*.yaml"))
FILE_KEYS = ("source", "sections_json", "schedule")


@pytest.mark.parametrize("mapping", MAPPINGS, ids=lambda p: p.name)
def test_mapped_data_are_in_the_repository(mapping):
    body = yaml.safe_load(mapping.read_text(encoding="utf-8"))
    named = [body[k] for k in FILE_KEYS if body.get(k)]
    assert named, f"{mapping.name} names no data file"
    tracked = set(tracked_files())
    for rel in named:
        path = (mapping.parent / rel).resolve()
        assert path.is_relative_to(REPO), f"{mapping.name}: {rel} is outside the repository"
        assert path.is_file(), f"{mapping.name}: {rel} does not exist"
        assert path in tracked, f"{mapping.name}: {rel} is not tracked by git"


def test_real_recordings_are_shipped_with_licence_and_readme():
    real = REPO / "configs" / "real"
    readme = (real / "README.md").read_text(encoding="utf-8")
    for data, licence in [("example_ferraris_session.csv", "LICENSE.imucal"),
                          ("example_ferraris_session_list.json", "LICENSE.imucal"),
                          ("vqf_imu_data.npz", "vqf_imu_data.npz.license")]:
        assert (real / data).is_file() and (real / licence).is_file(), data
        assert data in readme and licence in readme, f"configs/real/README.md omits {data}"
    for fact in ("102.4 Hz", "285.714 Hz", "°/s", "rad/s", "m/s²", "MIT"):
        assert fact in readme, f"configs/real/README.md does not state {fact!r}"


DOCS = ["README.md", "REPRODUCING.md", "docs", "configs"]
REPO_PATH = re.compile(r"`((?:configs|docs|tools|mk|sinscli|tests|benchmarks)/[^`\s]*)`")


def test_paths_named_in_the_docs_exist():
    """Every repository path a document names in backticks exists (globs allowed)."""
    missing = []
    for path in tracked_files() + [REPO / "README.md", REPO / "REPRODUCING.md"]:
        if path.suffix != ".md" or not any(path.is_relative_to(REPO / d) for d in DOCS):
            continue
        for n, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
            for ref in REPO_PATH.findall(line):
                ref = ref.rstrip(".,;:)")
                if "…" in ref or "{" in ref or "<" in ref:
                    continue
                if not (any(REPO.glob(ref)) if "*" in ref else (REPO / ref).exists()):
                    missing.append(f"  {path.relative_to(REPO)}:{n}: {ref}")
    assert not missing, "paths named in the docs that do not exist:\n" + "\n".join(missing)
