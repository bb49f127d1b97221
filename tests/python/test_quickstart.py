"""The README's "Python quick start" runs as written (docs/python.md's until the README has one)."""

from __future__ import annotations

import re
from pathlib import Path

from conftest import REPO

HEADING = "Python quick start"


def quick_start() -> tuple[Path, str]:
    for doc in (REPO / "README.md", REPO / "docs" / "python.md"):
        if not doc.exists():
            continue
        text = doc.read_text()
        m = re.search(rf"^#+ {HEADING}\s*$(.*?)^```python\n(.*?)^```", text, re.M | re.S)
        if m:
            return doc, m.group(2)
    raise AssertionError(f"no ```python block under a '{HEADING}' heading")


def test_quick_start_runs(tmp_path, monkeypatch) -> None:
    doc, code = quick_start()
    monkeypatch.chdir(tmp_path)
    exec(compile(code, f"{doc.name}: {HEADING}", "exec"), {"__name__": "__quickstart__"})
