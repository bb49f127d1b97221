"""Every ```python block of README.md and docs/*.md runs as written.

The blocks of one file run in order, in one namespace, in a temporary directory, so a later block
may use the names an earlier one defined (as a reader following the page would). A block that
cannot run here (it needs a display, a network, ...) is marked in the markdown by an HTML comment
on the line directly above its fence::

    <!-- no-run: it opens a window -->

Such marks must be rare and say why. The Rust blocks of the same files run as doctests of the
``pfc`` crate (``src/lib.rs``, ``cargo test -p pfc --doc``).
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import pytest

from conftest import REPO

#: At most this many blocks may be marked not runnable, across every file.
MAX_NO_RUN = 2
NO_RUN = re.compile(r"^<!--\s*no-run:(?P<reason>.*?)-->\s*$")
FENCE = re.compile(r"^(?P<indent> *)```(?P<lang>[\w+-]*)\s*$")


@dataclass
class Block:
    doc: Path
    line: int  # 1-based line of the opening fence
    lang: str
    code: str
    no_run: str | None  # the reason, when the block is marked not runnable


def doc_files() -> list[Path]:
    return [REPO / "README.md", *sorted((REPO / "docs").glob("*.md"))]


def blocks(doc: Path) -> list[Block]:
    """The fenced blocks of ``doc``, with the no-run mark directly above each (if any)."""
    lines = doc.read_text().splitlines()
    out: list[Block] = []
    i = 0
    while i < len(lines):
        m = FENCE.match(lines[i])
        if not m or not m.group("lang"):
            i += 1
            continue
        start, indent = i, m.group("indent")
        i += 1
        body: list[str] = []
        while i < len(lines) and lines[i].strip() != "```":
            body.append(lines[i][len(indent) :])
            i += 1
        mark = NO_RUN.match(lines[start - 1]) if start > 0 else None
        out.append(
            Block(
                doc,
                start + 1,
                m.group("lang"),
                "\n".join(body) + "\n",
                mark.group("reason").strip() if mark else None,
            )
        )
        i += 1
    return out


def python_blocks(doc: Path) -> list[Block]:
    return [b for b in blocks(doc) if b.lang == "python"]


DOCS_WITH_PYTHON = [d for d in doc_files() if python_blocks(d)]


def test_the_docs_have_python_blocks() -> None:
    names = {d.name for d in DOCS_WITH_PYTHON}
    assert {"README.md", "python.md"} <= names


@pytest.mark.parametrize("doc", DOCS_WITH_PYTHON, ids=lambda d: d.name)
def test_python_blocks_run(doc: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("MPLBACKEND", "Agg")
    namespace: dict[str, object] = {"__name__": f"__docs_{doc.stem}__"}
    ran = 0
    for b in python_blocks(doc):
        if b.no_run is not None:
            continue
        # Padding with blank lines makes a traceback's line number the markdown's.
        code = "\n" * b.line + b.code
        exec(compile(code, str(b.doc.relative_to(REPO)), "exec"), namespace)
        ran += 1
    assert ran > 0


def test_no_run_marks_are_rare_and_say_why() -> None:
    marked: list[Block] = []
    for doc in doc_files():
        lines = doc.read_text().splitlines()
        fenced = {b.line - 1 for b in blocks(doc)}  # 1-based lines of the marks above fences
        for n, line in enumerate(lines, start=1):
            if "no-run" in line:
                # A mark sits directly above a fence, or it marks nothing.
                assert NO_RUN.match(line) and n in fenced, f"{doc.name}:{n}: stray no-run mark"
        for b in python_blocks(doc):
            if b.no_run is not None:
                assert len(b.no_run) >= 10, f"{doc.name}:{b.line}: a no-run mark needs a reason"
                marked.append(b)
    assert len(marked) <= MAX_NO_RUN, [f"{b.doc.name}:{b.line}" for b in marked]


def test_the_block_parser() -> None:
    doc = REPO / "docs" / "python.md"
    found = python_blocks(doc)
    assert found and all(b.code.strip() for b in found)
    assert all(doc.read_text().splitlines()[b.line - 1].startswith("```python") for b in found)
