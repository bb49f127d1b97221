"""surface_coefficients: the core's aero::coefficients against docs/model.md §2's numbers."""

from __future__ import annotations

import math

import numpy as np
import pytest

import pfc

#: docs/model.md §2's default panel (chord 4.5 m, span 8 m, AR 8/4.5, E = 0).
DEFAULT_PANEL = {"surfaces": [{"name": "plate"}]}


def test_reference_values_of_the_spec_model() -> None:
    cl, cd, cm = pfc.surface_coefficients(DEFAULT_PANEL, "plate", [0.0, 15.0, 30.0, 45.0, 90.0])
    assert cl[0] == pytest.approx(0.0, abs=1e-6) and cd[0] == pytest.approx(0.02, abs=1e-6)
    assert cl[1] == pytest.approx(1.4399, abs=1e-4) and cd[1] == pytest.approx(0.4902, abs=2e-4)
    assert cl[2] == pytest.approx(math.sin(math.radians(60.0)), abs=1e-5)
    assert cl[3] == pytest.approx(1.0, abs=1e-5)
    assert cd[4] == pytest.approx(0.52, abs=1e-5)
    assert np.all(cm == 0.0)


def test_both_models_over_the_full_circle() -> None:
    alpha = np.arange(-180.0, 180.5, 0.5)
    for model in ("spec", "khan_nahon"):
        cl, cd, cm = pfc.surface_coefficients("trainer", 0, alpha, model=model)
        assert cl.shape == cd.shape == cm.shape == alpha.shape
        assert cl.dtype == np.float64
        assert np.all(np.isfinite(cl)) and np.all(cd >= 0.0)
    _, cd_kn, cm_kn = pfc.surface_coefficients(DEFAULT_PANEL, 0, [90.0], model="khan_nahon")
    assert 1.0 < cd_kn[0] < 1.5  # a finite plate, docs/model.md §9
    assert cm_kn[0] < 0.0


def test_deflection_adds_lift() -> None:
    cl0, _, _ = pfc.surface_coefficients("trainer", "elevator", [0.0])
    cl1, _, _ = pfc.surface_coefficients("trainer", "elevator", [0.0], deflection_deg=10.0)
    assert cl1[0] > cl0[0]


def test_aircraft_definition_round_trips() -> None:
    d = pfc.aircraft_definition("trainer")
    assert d["name"] == "trainer" and d["mass"] == 1043.0
    assert d["surfaces"][0]["name"] == "wing_inner"
    assert pfc.aircraft_definition(d) == d
