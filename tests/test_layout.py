"""The README's Layout section is the one tools/layout.py generates from the package
docstrings, and every package and top-level module has a docstring to generate it from."""

import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "tools"))

import layout  # noqa: E402


def test_readme_layout_is_generated_from_the_docstrings():
    text = (REPO / "README.md").read_text(encoding="utf-8")
    held = layout.readme_block(text)
    assert held is not None, f"README.md has no {layout.START!r} ... {layout.END!r} block"
    assert held.strip("\n") == layout.block(REPO).strip("\n"), (
        "README.md's Layout is stale: run `python tools/layout.py --write`")


def test_every_package_and_module_is_listed_with_a_sentence():
    found = layout.entries(REPO)
    listed = {path for _, path, _ in found}
    pkg = REPO / "sinscli"
    for path in pkg.iterdir():
        if path.is_dir() and (path / "__init__.py").exists():
            assert f"sinscli/{path.name}/" in listed
        elif path.suffix == ".py" and path.name != "__init__.py":
            assert f"sinscli/{path.name}" in listed
    empty = [path for _, path, text in found if not text.strip()]
    assert not empty, f"no docstring to describe: {empty}"


def test_first_sentence(tmp_path):
    p = tmp_path / "m.py"
    p.write_text('"""Tables of things.\n\nMore.\n"""\n')
    assert layout.first_sentence(p) == "Tables of things."
    p.write_text('"""One line, wrapped\nover two.  Then more."""\n')
    assert layout.first_sentence(p) == "One line, wrapped over two."
