"""The ``pfc`` console script, run as a user would: a subprocess in a scratch directory."""

from __future__ import annotations

import csv
import subprocess
import sys
from pathlib import Path

from conftest import run_pfc

import pfc.cli

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def test_fly_prints_a_table_and_writes_plot_and_csv(tmp_path: Path) -> None:
    r = run_pfc(
        "fly", "--seconds", "100", "--wind", "4,270", "--csv", "flight.csv",
        "--plot", "flight.png", cwd=tmp_path,
    )  # fmt: skip
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    header = next(i for i, ln in enumerate(lines) if ln.split()[:2] == ["t", "s"])
    rows = [ln.split() for ln in lines[header + 1 :] if ln.split() and ln.split()[0].isdigit()]
    assert len(rows) == 100  # one row per simulated second
    phases = {row[1] for row in rows}
    assert {"takeoff", "climb", "turn"} <= phases
    assert float(rows[-1][2]) > 250.0  # climbed to about 300 m
    png = (tmp_path / "flight.png").read_bytes()
    assert png.startswith(PNG_MAGIC) and len(png) > 20_000
    with open(tmp_path / "flight.csv", newline="") as fh:
        table = list(csv.DictReader(fh))
    assert list(table[0]) == list(pfc.cli.FLY_COLUMNS)
    assert len(table) == 100 * pfc.cli.SAMPLE_HZ
    assert float(table[-1]["time"]) == 100.0
    assert max(float(t["altitude"]) for t in table) > 250.0
    for t in table[::50]:
        assert abs(float(t["altitude"]) - float(t["y"])) < 1.0  # altitude is the world y


def test_polar_writes_a_plot(tmp_path: Path) -> None:
    r = run_pfc("polar", "--surface", "wing_inner", "--plot", "polar.png", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert "Cl K&N" in r.stdout and "wrote polar.png" in r.stdout
    png = (tmp_path / "polar.png").read_bytes()
    assert png.startswith(PNG_MAGIC) and len(png) > 20_000


def test_errors_are_reported_not_raised(tmp_path: Path) -> None:
    r = run_pfc("fly", "--aircraft", "cessna", "--seconds", "1", "--no-plot", cwd=tmp_path)
    assert r.returncode == 2
    assert "unknown preset 'cessna'" in r.stderr and "Traceback" not in r.stderr


def test_without_matplotlib_fly_still_prints_and_says_how_to_plot(tmp_path: Path) -> None:
    code = (
        "import sys; sys.modules['matplotlib'] = None\n"
        "from pfc.cli import main\n"
        "sys.exit(main(['fly', '--seconds', '3']))\n"
    )
    r = subprocess.run(
        [sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True, check=False
    )
    assert r.returncode == 0, r.stderr
    assert 'pip install "pfc[cli]"' in r.stdout
    assert len([ln for ln in r.stdout.splitlines() if ln.strip().startswith(("1 ", "2 ", "3 "))]) == 3
    assert not (tmp_path / "flight.png").exists()


def test_naca_data_ships_with_the_package() -> None:
    d = pfc.cli.naca0015()
    assert d["alpha_deg"][0] == 0.0 and d["alpha_deg"][-1] == 180.0
    i = list(d["alpha_deg"]).index(10.0)
    assert d["cl"][i] == 0.8322 and d["cd"][i] == 0.0233  # docs/model.md §9
    from importlib import resources

    text = resources.files("pfc").joinpath("data/naca0015_re160k.csv").read_text()
    assert text.startswith("# NACA 0015") and "Sheldahl" in text
