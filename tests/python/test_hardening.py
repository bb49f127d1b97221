"""Hardening: every rejected call raises a named ``pfc.PfcError`` and leaves the object unchanged.

One section per defect class: float64 values that do not fit the float32 the core computes in,
Rust panics reaching Python, rejected calls that still changed state, boolean masks, thread
counts, trims under the ground, and definitions given as any ``Mapping``.
"""

from __future__ import annotations

import types

import numpy as np
import pytest

import pfc

BIG = 1e39  # finite in float64, above float32's largest value (about 3.4e38)


def same_state(a: pfc.types.State, b: pfc.types.State) -> bool:  # type: ignore[name-defined]
    return all(np.array_equal(np.asarray(a[k]), np.asarray(b[k])) for k in a)


# 1. Finite in float64 but not in float32 -------------------------------------------------------


def test_dt_that_rounds_to_zero_in_float32_is_refused() -> None:
    with pytest.raises(pfc.ArgumentError, match="^dt: ") as e:
        pfc.Sim(dt=1e-50)
    assert e.value.argument == "dt"
    with pytest.raises(pfc.ArgumentError, match="^dt: "):
        pfc.Fleet(n=2, dt=1e-50)


def test_sim_set_state_out_of_float32_range() -> None:
    sim = pfc.Sim()
    before = sim.state
    with pytest.raises(pfc.ArgumentError, match=r"^position\[0\]: out of range: 1e39 does not fit in float32") as e:
        sim.set_state(position=(BIG, 0.0, 0.0))
    assert e.value.argument == "position[0]"
    with pytest.raises(pfc.ArgumentError, match=r"^velocity\[2\]: out of range"):
        sim.set_state(velocity=(0.0, 0.0, -BIG))
    with pytest.raises(pfc.ArgumentError, match=r"^attitude: a quaternion .* must not be zero"):
        sim.set_state(attitude=(1e-30, 0.0, 0.0, 0.0))
    assert same_state(sim.state, before)


def test_huge_quaternion_is_normalized_not_zeroed() -> None:
    sim = pfc.Sim()
    sim.set_state(attitude=(1e20, 1e20, 1e20, 1e20))
    q = np.asarray(sim.state["attitude"])
    assert np.allclose(q, [0.5, 0.5, 0.5, 0.5], atol=1e-6)


def test_controls_out_of_float32_range() -> None:
    sim = pfc.Sim()
    before = sim.controls
    with pytest.raises(pfc.ArgumentError, match="^pitch: out of range") as e:
        sim.set_controls(pitch=BIG)
    assert e.value.argument == "pitch"
    assert sim.controls == before


def test_free_functions_out_of_float32_range() -> None:
    with pytest.raises(pfc.ArgumentError, match="^speed: out of range"):
        pfc.wind_from(BIG, 0.0)
    with pytest.raises(pfc.ArgumentError, match="^from_deg: out of range"):
        pfc.wind_from(5.0, -BIG)
    with pytest.raises(pfc.ArgumentError, match="^heading_deg: out of range"):
        pfc.attitude(BIG)
    with pytest.raises(pfc.ArgumentError, match="^alpha_deg: out of range"):
        pfc.surface_coefficients("trainer", 0, [0.0, BIG])
    with pytest.raises(pfc.ArgumentError, match="^deflection_deg: out of range"):
        pfc.surface_coefficients("trainer", 0, [0.0], deflection_deg=BIG)


def test_wind_out_of_float32_range() -> None:
    with pytest.raises(pfc.WindError, match="out of range: 1e39 does not fit in float32"):
        pfc.Sim(wind=(BIG, 0.0, 0.0))
    with pytest.raises(pfc.WindError, match="out of range"):
        pfc.Fleet(n=2, wind=(0.0, BIG, 0.0))


def test_fleet_set_state_out_of_float32_range() -> None:
    f = pfc.Fleet(n=2)
    before = f.observations.copy()
    with pytest.raises(pfc.ArgumentError, match=r"^position\[1, 0\]: out of range") as e:
        f.set_state(position=[[0.0, 100.0, 0.0], [BIG, 100.0, 0.0]])
    assert e.value.argument == "position[1, 0]"
    assert np.array_equal(f.observations, before)


def test_trim_out_of_float32_range() -> None:
    sim = pfc.Sim()
    with pytest.raises(pfc.ArgumentError, match="^airspeed: out of range"):
        sim.trim(airspeed=BIG)


# 2. Rust panics reaching Python ----------------------------------------------------------------


def test_fleet_too_large_is_refused_up_front() -> None:
    with pytest.raises(pfc.ArgumentError, match=r"^n: must be <= 1048576 aircraft") as e:
        pfc.Fleet(n=2**40)
    assert e.value.argument == "n"


@pytest.mark.parametrize(
    "alias",
    [
        lambda c: c[:],
        lambda c: c.view(),
        lambda c: c.reshape(4, 5),
        lambda c: c,
    ],
)
def test_step_with_a_view_of_the_fleets_own_controls(alias) -> None:  # type: ignore[no-untyped-def]
    f = pfc.Fleet(n=4)
    f.controls[:, 3] = 0.5  # throttle
    f.step(alias(f.controls))
    assert np.all(f.controls[:, 3] == 0.5)
    assert f.steps == 1


def test_step_with_a_view_rejected_leaves_controls() -> None:
    f = pfc.Fleet(n=4)
    with pytest.raises(pfc.ShapeError):
        f.step(f.controls[:2])
    assert np.all(f.controls == 0.0) and f.steps == 0


# 3. A rejected call still changes state --------------------------------------------------------


def test_fleet_set_state_bad_row_moves_nothing() -> None:
    f = pfc.Fleet(n=3)
    before = f.observations.copy()
    att = np.array([[0.0, 0.0, 0.0, 1.0], [0.0, 0.0, 0.0, 1.0], [0.0, 0.0, 0.0, 0.0]])
    with pytest.raises(pfc.ArgumentError, match=r"^attitude\[2\]: a quaternion") as e:
        f.set_state(position=[[0.0, 500.0, 0.0]] * 3, attitude=att)
    assert e.value.argument == "attitude[2]"
    assert np.array_equal(f.observations, before)


# 4. Boolean masks ------------------------------------------------------------------------------


def test_reset_with_a_boolean_mask() -> None:
    f = pfc.Fleet(n=4)
    f.set_state(position=[[0.0, 500.0, 0.0]] * 4)
    f.reset(np.array([False, False, True, True]))
    y = f.observations[:, 1]
    assert y[0] == 500.0 and y[1] == 500.0
    assert y[2] < 10.0 and y[3] < 10.0


def test_set_state_with_a_boolean_mask() -> None:
    f = pfc.Fleet(n=4)
    f.set_state(position=[[0.0, 300.0, 0.0]] * 2, indices=[False, True, False, True])
    y = f.observations[:, 1]
    assert y[1] == 300.0 and y[3] == 300.0
    assert y[0] < 10.0 and y[2] < 10.0


def test_boolean_mask_of_wrong_length_is_refused() -> None:
    f = pfc.Fleet(n=4)
    f.set_state(position=[[0.0, 500.0, 0.0]] * 4)
    before = f.observations.copy()
    with pytest.raises(pfc.ArgumentError, match="^indices: a boolean mask must have one entry") as e:
        f.reset(np.array([True, False, True]))
    assert e.value.argument == "indices"
    with pytest.raises(pfc.ArgumentError, match="^indices: "):
        f.set_state(position=[[0.0, 1.0, 0.0]], indices=[True])
    assert np.array_equal(f.observations, before)


# 5. Threads ------------------------------------------------------------------------------------


def test_threads_are_capped() -> None:
    with pytest.raises(pfc.ArgumentError, match=r"^threads: must be in 1\.\.=256") as e:
        pfc.Fleet(n=4, threads=100000)
    assert e.value.argument == "threads"
    assert pfc.Fleet(n=4, threads=2).threads == 2


# 6. Trim under the ground ----------------------------------------------------------------------


def test_trim_under_the_ground_is_refused() -> None:
    sim = pfc.Sim()
    before = sim.state
    with pytest.raises(pfc.ArgumentError, match="^altitude: must be above the ground") as e:
        sim.trim(altitude=-100.0)
    assert e.value.argument == "altitude"
    assert same_state(sim.state, before)
    f = pfc.Fleet(n=2)
    obs = f.observations.copy()
    with pytest.raises(pfc.ArgumentError, match="^altitude: must be above the ground"):
        f.trim(altitude=-100.0)
    assert np.array_equal(f.observations, obs)


# 7. Any Mapping --------------------------------------------------------------------------------


def test_definition_as_any_mapping() -> None:
    d = pfc.aircraft_definition("trainer")
    proxy = types.MappingProxyType(d)
    sim = pfc.Sim(proxy)
    assert sim.definition() == pfc.Sim(d).definition()
    surfaces = [types.MappingProxyType(s) for s in d["surfaces"]]
    nested = types.MappingProxyType({**d, "surfaces": surfaces})
    assert pfc.aircraft_definition(nested) == pfc.aircraft_definition(d)
