"""The hand-written stub matches the native module (mypy.stubtest)."""

from __future__ import annotations

import subprocess
import sys

import pytest

pytest.importorskip("mypy")


def test_stubtest_is_clean() -> None:
    r = subprocess.run(
        [sys.executable, "-m", "mypy.stubtest", "pfc"],
        capture_output=True, text=True, check=False, timeout=600,
    )  # fmt: skip
    assert r.returncode == 0, r.stdout + r.stderr
    assert "Success" in r.stdout


def test_public_names() -> None:
    import pfc
    import pfc._pfc

    assert sorted(pfc.__all__) == sorted(n for n in pfc._pfc.__all__)
    for name in pfc.__all__:
        assert getattr(pfc, name) is getattr(pfc._pfc, name)
