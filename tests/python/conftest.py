"""Shared helpers of the Python tests. They run against the installed ``pfc`` (``pip install .``)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import pfc

REPO = Path(__file__).resolve().parents[2]


@pytest.fixture
def trimmed() -> pfc.Sim:
    """A trainer trimmed at 50 m/s, 1000 m, in calm air."""
    sim = pfc.Sim("trainer")
    sim.trim(airspeed=50.0, altitude=1000.0)
    return sim


def run_pfc(*args: str, cwd: Path, timeout: float = 300.0) -> subprocess.CompletedProcess[str]:
    """Run the installed ``pfc`` console script (next to this interpreter) in ``cwd``."""
    script = Path(sys.executable).with_name("pfc")
    cmd = [str(script), *args] if script.exists() else [sys.executable, "-m", "pfc.cli", *args]
    env = dict(os.environ, MPLBACKEND="Agg")
    return subprocess.run(
        cmd, cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout, check=False
    )


def f32(x: object) -> np.ndarray:
    return np.asarray(x, dtype=np.float32)
