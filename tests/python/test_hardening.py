"""Hardening: every rejected call raises a named ``pfc.PfcError`` and leaves the object unchanged.

One section per defect class: float64 values that do not fit the float32 the core computes in,
Rust panics reaching Python, rejected calls that still changed state, boolean masks, thread
counts, trims under the ground, definitions given as any ``Mapping``; then arguments that killed
the process (a definition that contains itself or nests 200 000 deep, a sequence that claims 10¹²
items), snapshots of non-finite controls, Ctrl-C during long calls, re-entrant and cross-thread
calls (``BusyError``), and the Fleet's own arrays made read-only or reinterpreted in place.

A reproducer that used to kill the interpreter (a segfault, an abort, a hang) runs in a child
interpreter, so that it fails its test instead of ending the whole session.
"""

from __future__ import annotations

import json
import subprocess
import sys
import textwrap
import types
from typing import Callable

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
        lambda c: c.reshape(4, 7),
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


# 8. Arguments that killed the process ----------------------------------------------------------
#
# Each snippet runs in a child interpreter (a crash there fails the test, not the session), which
# prints the class, the argument (or definition path) and the message of the PfcError it raised.

CHILD_TIMEOUT_S = 60.0  # a hang guard, not a timing assertion

CHILD_PRELUDE = """
import json, os, signal, sys, threading, time
import numpy as np
import pfc
def report(e):
    print(json.dumps([type(e).__name__, getattr(e, "argument", getattr(e, "path", None)), str(e)]))
"""


def run_child(body: str) -> subprocess.CompletedProcess[str]:
    code = CHILD_PRELUDE + textwrap.dedent(body)
    return subprocess.run(
        [sys.executable, "-c", code],
        capture_output=True,
        text=True,
        timeout=CHILD_TIMEOUT_S,
        check=False,
    )


def child_error(snippet: str) -> list[object]:
    """The [class, argument or path, message] of the PfcError ``snippet`` raises in a child."""
    r = run_child(
        f"""
try:
{textwrap.indent(textwrap.dedent(snippet), "    ")}
except pfc.PfcError as e:
    report(e)
else:
    print(json.dumps(None))
"""
    )
    assert r.returncode == 0, f"the child died (exit {r.returncode}): {r.stderr[-2000:]}"
    return json.loads(r.stdout.strip().splitlines()[-1])


DEEP = "x = []\nfor _ in range(200_000):\n    x = [x]\n"
HUGE = "range(10**12)"  # claims 10**12 items; converting it reserved 8 TB and aborted
SPREAD = "np.broadcast_to(0.0, (10**12,))"  # 8 bytes of memory, 10**12 items

CRASHES = {
    "definition containing itself": (
        'd = pfc.aircraft_definition("trainer"); d["self"] = d; pfc.Sim(d)',
        ["DefinitionError", "self",
         "self: the definition contains itself: this dict or list is also one of its own "
         "parents, so it has no end"],
    ),
    "surface list containing itself": (
        'd = pfc.aircraft_definition("trainer"); d["surfaces"].append(d["surfaces"]); pfc.Sim(d)',
        ["DefinitionError", "surfaces[4]",
         "surfaces[4]: the definition contains itself: this dict or list is also one of its own "
         "parents, so it has no end"],
    ),
    # The definition, `surfaces` and 14 lists nest 16 deep; the 17th container is refused.
    "lists nested 200 000 deep": (
        DEEP + 'pfc.aircraft_definition({"surfaces": x})',
        ["DefinitionError", "surfaces" + "[0]" * 15,
         "surfaces" + "[0]" * 15 + ": nested too deep: a definition nests at most 16 dicts and "
         "lists (MAX_DEFINITION_DEPTH)"],
    ),
    "a mapping that claims 10**12 entries": (
        "import collections.abc\n"
        "class Huge(collections.abc.Mapping):\n"
        "    def __getitem__(self, k): return 0.0\n"
        "    def __len__(self): return 10**12\n"
        "    def __iter__(self): return iter(str(i) for i in range(10**12))\n"
        'pfc.Sim({"engine": Huge()})',
        ["DefinitionError", "engine",
         "engine: too long: a dict or list of a definition has at most 4096 entries "
         "(MAX_DEFINITION_ITEMS), got 1000000000000"],
    ),
    "an array of 10**12 values in a definition": (
        f'pfc.Sim({{"inertia": {SPREAD}}})',
        ["DefinitionError", "inertia",
         "inertia: too long: a dict or list of a definition has at most 4096 entries "
         "(MAX_DEFINITION_ITEMS), got 1000000000000"],
    ),
    "failed_engines=range(10**12)": (
        f"pfc.Sim().set_health(failed_engines={HUGE})",
        ["ArgumentError", "failed_engines",
         "failed_engines: expected at most 32 integers, got a range of length 1000000000000"],
    ),
    "failed_engines from an endless generator": (
        "pfc.Sim().set_health(failed_engines=(1 for _ in iter(int, 1)))",
        ["ArgumentError", "failed_engines",
         "failed_engines: expected a sequence of at most 32 integers, got generator"],
    ),
    "Sim(wind=range(10**12))": (
        f"pfc.Sim(wind={HUGE})",
        ["WindError", None,
         "wind: expected None, 3 floats (m/s, world frame), a callable (position, time) -> "
         "vector or an object with a wind(position, time) method, got a range of length "
         "1000000000000"],
    ),
    "Fleet(wind=<10**12 values>)": (
        f"pfc.Fleet(n=2, wind={SPREAD})",
        ["WindError", None,
         "wind: expected None, 3 floats (m/s, world frame), a callable (position, time) -> "
         "vector or an object with a wind(position, time) method, got an array of shape "
         "(1000000000000,)"],
    ),
    "a wind callable returning range(10**12)": (
        f"pfc.Sim(wind=lambda p, t: {HUGE}).step()",
        ["WindError", None,
         "wind: the wind callable must return 3 finite floats (m/s, world frame), got a range "
         "of length 1000000000000"],
    ),
    "a wind sequence that claims 3 items and never ends": (
        "import collections.abc\n"
        "class Endless(collections.abc.Sequence):\n"
        "    def __len__(self): return 3\n"
        "    def __getitem__(self, i): return 1.0  # never IndexError: iteration never ends\n"
        "pfc.Sim(wind=Endless())",
        ["WindError", None,
         "wind: expected None, 3 floats (m/s, world frame), a callable (position, time) -> "
         "vector or an object with a wind(position, time) method, got a Endless of length 3"],
    ),
    "Sim.set_state(position=range(10**12))": (
        f"pfc.Sim().set_state(position={HUGE})",
        ["ShapeError", "position",
         "position: expected 3 floats (shape (3,)), got a range of length 1000000000000"],
    ),
    "an argument whose shape claims 10**12 dimensions": (
        "class Fake:\n"
        "    dtype = 'float64'\n"
        "    shape = range(10**12)\n"
        "pfc.Sim().set_state(position=Fake())",
        ["ArgumentError", "position", "position: expected 3 finite floats, got float64 ()"],
    ),
    "Fleet.reset(range(10**12))": (
        f"pfc.Fleet(n=4).reset({HUGE})",
        ["ArgumentError", "indices",
         "indices: expected at most 1048576 indices (MAX_FLEET), got a range of length "
         "1000000000000"],
    ),
    "Fleet.set_state(position=range(10**12))": (
        f"pfc.Fleet(n=4).set_state(position={HUGE})",
        ["ShapeError", "position",
         "position: expected a float array of shape (4, 3), got a range of length 1000000000000"],
    ),
    "surface_coefficients(alpha_deg=<10**12 values>)": (
        f'pfc.surface_coefficients("trainer", 0, {SPREAD})',
        ["ArgumentError", "alpha_deg",
         "alpha_deg: expected at most 1048576 angles (MAX_ANGLES), got float64 (1000000000000,)"],
    ),
}  # fmt: skip


@pytest.mark.parametrize("case", sorted(CRASHES))
def test_arguments_that_killed_the_process_raise_named_errors(case: str) -> None:
    snippet, expected = CRASHES[case]
    assert child_error(snippet) == expected


def test_bounded_conversions_still_accept_ordinary_values() -> None:
    d = pfc.aircraft_definition("trainer")
    d["inertia"] = np.array(d["inertia"])  # a numpy array is read through tolist
    assert pfc.aircraft_definition(d) == pfc.aircraft_definition("trainer")
    sim = pfc.Sim("twin", wind=np.array([1.0, 0.0, 0.0]))
    sim.set_health(failed_engines=np.array([2]))
    assert sim.get_health()["failed_engines"] == [2]
    sim.set_health(failed_engines=(e for e in [1]))
    assert sim.get_health()["failed_engines"] == [1]
    with pytest.raises(pfc.ArgumentError, match=r"^failed_engines\[0\]: expected an integer") as e:
        sim.set_health(failed_engines=[1.5])  # type: ignore[list-item]
    assert e.value.argument == "failed_engines[0]"
    # A strided view of angles is read element by element (it raised numpy's TypeError).
    cl, _, _ = pfc.surface_coefficients("trainer", 0, np.arange(0.0, 10.0)[::2])
    cl_dense, _, _ = pfc.surface_coefficients("trainer", 0, [0.0, 2.0, 4.0, 6.0, 8.0])
    assert np.array_equal(cl, cl_dense)


# 9. Snapshots of non-finite controls -----------------------------------------------------------


def test_fleet_snapshot_refuses_non_finite_controls_and_saves_finite_ones_exactly() -> None:
    f = pfc.Fleet(n=3)
    f.trim()
    f.controls[0, 0] = np.nan
    with pytest.raises(pfc.SnapshotError, match=r"aircraft 0's pitch \(controls\[0, 0\]\) is nan"):
        f.snapshot()
    f.controls[0, 0] = 0.0
    f.controls[2, 3] = np.inf
    inf_throttle = r"aircraft 2's throttle \(controls\[2, 3\]\) is inf"
    with pytest.raises(pfc.SnapshotError, match=inf_throttle):
        f.snapshot()
    f.controls[2, 3] = 0.7
    saved = f.controls.copy()
    snap = f.snapshot()
    f.step(n=10)
    obs = f.observations.copy()
    f.controls[:] = 0.25
    f.restore(snap)
    assert np.array_equal(f.controls, saved)
    f.step(n=10)
    assert np.array_equal(f.observations, obs)  # the same controls flew the same way


def test_no_non_finite_control_enters_a_sim_and_snapshots_save_them_exactly() -> None:
    sim = pfc.Sim()
    sim.trim()
    before = sim.controls
    for bad in (np.nan, np.inf, -np.inf, BIG):
        for name in ("pitch", "roll", "yaw", "throttle", "flaps", "brake_left", "brake_right"):
            with pytest.raises(pfc.ArgumentError, match=f"^{name}: ") as e:
                sim.set_controls(**{name: bad})  # type: ignore[arg-type]
            assert e.value.argument == name
    assert sim.controls == before
    # The other ways controls change: a trim and the pilot set finite values.
    pilot = pfc.Pilot()
    for _ in range(50):
        c = pilot.fly(sim)
        sim.step()
        assert np.all(np.isfinite(np.array(list(c.values()), dtype=float)))
    sim.set_controls(pitch=0.123456789, roll=-0.3, yaw=0.05, throttle=0.987654321, flaps=0.5)
    saved = sim.controls
    snap = sim.snapshot()
    sim.set_controls(pitch=0.0, roll=0.0, yaw=0.0, throttle=0.0, flaps=0.0)
    sim.restore(snap)
    assert sim.controls == saved


# 10. Ctrl-C during long calls ------------------------------------------------------------------
#
# The child starts the long call on its main thread; a timer thread sends it SIGINT after about a
# second. The call must raise KeyboardInterrupt at a step boundary, leaving the object consistent:
# the child prints what it found.

INTERRUPT = """
def interrupt_soon():
    time.sleep(1.0)
    os.kill(os.getpid(), signal.SIGINT)
threading.Thread(target=interrupt_soon, daemon=True).start()
"""


def interrupted(setup: str, call: str, check: str) -> dict[str, object]:
    r = run_child(
        setup
        + INTERRUPT
        + f"""
try:
    {call}
except KeyboardInterrupt:
{textwrap.indent(textwrap.dedent(check), "    ")}
else:
    print(json.dumps("the call returned"))
"""
    )
    assert r.returncode == 0, f"the child died (exit {r.returncode}): {r.stderr[-2000:]}"
    return json.loads(r.stdout.strip().splitlines()[-1])


SIM_CHECK = """
state = sim.state
replay = pfc.Sim(); replay.trim(); replay.step(sim.steps)  # the same steps, uninterrupted
print(json.dumps({
    "steps": sim.steps,
    "time_is_steps_times_dt": sim.time == sim.steps * sim.dt,
    "finite": bool(all(np.all(np.isfinite(v)) for v in state.values())),
    "replay_identical": all(np.array_equal(state[k], replay.state[k]) for k in state)
                        and sim.signals == replay.signals,
}))
"""


@pytest.mark.parametrize("call", ["sim.step(2**40)", "sim.run(1e300)"])
def test_ctrl_c_stops_a_long_sim_call_at_a_step_boundary(call: str) -> None:
    out = interrupted("sim = pfc.Sim(); sim.trim()\n", call, SIM_CHECK)
    assert out == {
        "steps": out["steps"],
        "time_is_steps_times_dt": True,
        "finite": True,
        "replay_identical": True,
    }
    assert isinstance(out["steps"], int) and 0 < out["steps"] < 2**40


def test_ctrl_c_stops_a_sim_with_a_python_wind() -> None:
    check = """
sim.step()  # usable afterwards: no call is left running
print(json.dumps({
    "time_is_steps_times_dt": sim.time == sim.steps * sim.dt,
    "finite": bool(np.all(np.isfinite(sim.state["position"]))),
    "stepped": 0 < sim.steps < 2**40,
}))
"""
    out = interrupted(
        "sim = pfc.Sim(wind=lambda p, t: (3.0, 0.0, 0.0)); sim.trim()\n", "sim.step(2**40)", check
    )
    assert out == {"time_is_steps_times_dt": True, "finite": True, "stepped": True}


def test_ctrl_c_stops_every_world_of_a_fleet_at_the_same_step() -> None:
    check = """
replay = pfc.Fleet(n=96); replay.trim(); replay.step(n=f.steps)
print(json.dumps({
    "steps": f.steps,
    "time_is_steps_times_dt": f.time == f.steps * f.dt,
    "observations_of_that_step": bool(np.array_equal(f.observations, replay.observations)),
    "signals_of_that_step": bool(np.array_equal(f.signal_array, replay.signal_array)),
}))
"""
    # 96 aircraft: two worlds per thread on two cores, more than one world in any case.
    out = interrupted("f = pfc.Fleet(n=96); f.trim()\n", "f.step(n=2**40)", check)
    assert out == {
        "steps": out["steps"],
        "time_is_steps_times_dt": True,
        "observations_of_that_step": True,
        "signals_of_that_step": True,
    }
    assert isinstance(out["steps"], int) and 0 < out["steps"] < 2**40


# 11. Re-entrant and cross-thread calls ---------------------------------------------------------

BUSY = "is busy: it was called while one of its own calls runs"


def sim_calls(sim: pfc.Sim, snap: pfc.Snapshot) -> dict[str, Callable[[], object]]:
    """One call of every public attribute of a Sim (and of Pilot.fly on it)."""
    return {
        "add_aircraft": lambda: sim.add_aircraft(),
        "aircraft_count": lambda: sim.aircraft_count,
        "ccd": lambda: sim.ccd,
        "contacts": lambda: sim.contacts,
        "controls": lambda: sim.controls,
        "debug_lines": lambda: sim.debug_lines(),
        "definition": lambda: sim.definition(),
        "dt": lambda: sim.dt,
        "get_contacts": lambda: sim.get_contacts(),
        "get_controls": lambda: sim.get_controls(),
        "get_health": lambda: sim.get_health(),
        "get_signals": lambda: sim.get_signals(),
        "get_state": lambda: sim.get_state(),
        "get_surfaces": lambda: sim.get_surfaces(),
        "reset": lambda: sim.reset(),
        "restore": lambda: sim.restore(snap),
        "run": lambda: sim.run(1.0),
        "seed": lambda: sim.seed,
        "set_controls": lambda: sim.set_controls(pitch=0.1),
        "set_health": lambda: sim.set_health(hull=0.5),
        "set_state": lambda: sim.set_state(position=(0.0, 500.0, 0.0)),
        "set_wind": lambda: sim.set_wind((1.0, 0.0, 0.0)),
        "signal_units": lambda: sim.signal_units,
        "signals": lambda: sim.signals,
        "snapshot": lambda: sim.snapshot(),
        "state": lambda: sim.state,
        "step": lambda: sim.step(),
        "steps": lambda: sim.steps,
        "surfaces": lambda: sim.surfaces,
        "time": lambda: sim.time,
        "trim": lambda: sim.trim(),
        "__repr__": lambda: repr(sim),
        "Pilot.fly": lambda: pfc.Pilot().fly(sim),
    }


def public(cls: type) -> set[str]:
    return {n for n in dir(cls) if not n.startswith("_")} | {"__repr__"}


def test_every_sim_call_from_its_own_wind_callback_raises_busy_error() -> None:
    results: dict[str, str] = {}
    holder: dict[str, pfc.Sim] = {}

    def wind(position: np.ndarray, time: float) -> tuple[float, float, float]:
        if not results:
            for name, call in sim_calls(holder["sim"], snap).items():
                try:
                    call()
                    results[name] = "returned"
                except pfc.BusyError as e:
                    results[name] = str(e)
        return (0.0, 0.0, 0.0)

    sim = pfc.Sim(wind=wind)
    holder["sim"] = sim
    snap = sim.snapshot()
    sim.step()  # the callback swallowed the errors: the step completes
    assert set(results) == public(pfc.Sim) | {"Pilot.fly"}
    message = (
        "Sim is busy: it was called while one of its own calls runs (from its wind callback, a "
        "signal handler, or another thread while it steps); a Sim runs one call at a time, so "
        "wait for that call to return"
    )
    assert results == {name: message for name in results}
    assert sim.steps == 1 and sim.aircraft_count == 1 and sim.get_health()["hull"] == 1.0


def test_a_busy_error_from_the_wind_callback_stops_the_step_and_leaves_the_sim_usable() -> None:
    holder: dict[str, pfc.Sim] = {}

    def wind(position: np.ndarray, time: float) -> tuple[float, float, float]:
        holder["sim"].step()
        return (0.0, 0.0, 0.0)

    sim = pfc.Sim(wind=wind)
    holder["sim"] = sim
    with pytest.raises(pfc.BusyError, match="^Sim is busy: ") as e:
        sim.step(5)
    assert isinstance(e.value, RuntimeError) and isinstance(e.value, pfc.PfcError)
    assert sim.steps == 1  # the step the callback ran in completed (with no wind), then it raised
    assert sim.state["position"].shape == (3,)


FLEET_PROBES = """
f = pfc.Fleet(n=8)
snap = f.snapshot()
calls = {
    "aircraft_count": lambda: f.aircraft_count, "ccd": lambda: f.ccd,
    "controls": lambda: f.controls, "definition": lambda: f.definition(), "dt": lambda: f.dt,
    "n": lambda: f.n, "observations": lambda: f.observations, "reset": lambda: f.reset(),
    "restore": lambda: f.restore(snap), "seed": lambda: f.seed,
    "set_state": lambda: f.set_state(position=[[0.0, 500.0, 0.0]] * 8),
    "set_wind": lambda: f.set_wind((1.0, 0.0, 0.0)),
    "aircraft_wind": lambda: f.aircraft_wind,
    "signal_array": lambda: f.signal_array, "signal_columns": lambda: f.signal_columns,
    "signal_units": lambda: f.signal_units, "signals": lambda: f.signals,
    "snapshot": lambda: f.snapshot(), "spawn_positions": lambda: f.spawn_positions,
    "step": lambda: f.step(), "steps": lambda: f.steps, "threads": lambda: f.threads,
    "time": lambda: f.time, "trim": lambda: f.trim(), "__repr__": lambda: repr(f),
    "__len__": lambda: len(f), "first_index": lambda: f.first_index,
    "fleet_size": lambda: f.fleet_size, "world_sizes": lambda: f.world_sizes,
}
calls["contacts"] = lambda: f.contacts
obj, long_call = f, lambda: f.step(n=2**40)
"""

SIM_PROBES = """
sim = pfc.Sim()
snap = sim.snapshot()
calls = {name: getattr(sim, name) for name in ()}
""" + "\n".join(
    f"calls[{name!r}] = lambda: {expr}"
    for name, expr in {
        "add_aircraft": "sim.add_aircraft()", "aircraft_count": "sim.aircraft_count",
        "ccd": "sim.ccd", "controls": "sim.controls", "debug_lines": "sim.debug_lines()",
        "definition": "sim.definition()", "dt": "sim.dt", "get_controls": "sim.get_controls()",
        "get_health": "sim.get_health()", "get_signals": "sim.get_signals()",
        "get_state": "sim.get_state()", "get_surfaces": "sim.get_surfaces()",
        "reset": "sim.reset()", "restore": "sim.restore(snap)", "run": "sim.run(1.0)",
        "seed": "sim.seed", "set_controls": "sim.set_controls(pitch=0.1)",
        "set_health": "sim.set_health(hull=0.5)",
        "set_state": "sim.set_state(position=(0.0, 500.0, 0.0))",
        "set_wind": "sim.set_wind((1.0, 0.0, 0.0))",
        "signal_units": "sim.signal_units", "signals": "sim.signals",
        "snapshot": "sim.snapshot()", "state": "sim.state", "step": "sim.step()",
        "steps": "sim.steps", "surfaces": "sim.surfaces", "time": "sim.time",
        "trim": "sim.trim()", "__repr__": "repr(sim)", "Pilot.fly": "pfc.Pilot().fly(sim)",
        "contacts": "sim.contacts", "get_contacts": "sim.get_contacts()",
    }.items()
) + """
obj, long_call = sim, lambda: sim.step(2**40)
"""

# Another thread waits until the long call runs (a read raises BusyError), calls everything, then
# ends the long call with SIGINT; the main thread reports what the other thread saw.
FROM_ANOTHER_THREAD = """
seen = {}
def probe():
    while True:
        try:
            obj.steps
        except pfc.BusyError:
            break
    for name, call in calls.items():
        try:
            call()
            seen[name] = "returned"
        except pfc.BusyError as e:
            seen[name] = str(e)
    os.kill(os.getpid(), signal.SIGINT)
threading.Thread(target=probe, daemon=True).start()
try:
    long_call()
except KeyboardInterrupt:
    obj.steps  # usable again
    print(json.dumps(seen))
"""


@pytest.mark.parametrize("kind", ["Sim", "Fleet"])
def test_every_call_from_another_thread_during_a_step_raises_busy_error(kind: str) -> None:
    probes = SIM_PROBES if kind == "Sim" else FLEET_PROBES
    r = run_child(probes + FROM_ANOTHER_THREAD)
    assert r.returncode == 0, r.stderr[-2000:]
    seen = json.loads(r.stdout.strip().splitlines()[-1])
    cls = pfc.Sim if kind == "Sim" else pfc.Fleet
    extra = {"Pilot.fly"} if kind == "Sim" else {"__len__"}
    assert set(seen) == public(cls) | extra
    message = (
        f"{kind} is busy: it was called while one of its own calls runs (from its wind callback, "
        f"a signal handler, or another thread while it steps); a {kind} runs one call at a time, "
        "so wait for that call to return"
    )
    assert seen == {name: message for name in seen}


# 12. The Fleet's own arrays, made read-only or reinterpreted in place ---------------------------


def fleet_calls(f: pfc.Fleet, snap: pfc.Snapshot) -> dict[str, Callable[[], object]]:
    return {
        "step": lambda: f.step(),
        "step(controls)": lambda: f.step(np.zeros((4, 7), np.float32)),
        "trim": lambda: f.trim(),
        "reset": lambda: f.reset(),
        "reset(indices)": lambda: f.reset([1]),
        "restore": lambda: f.restore(snap),
        "set_state": lambda: f.set_state(position=[[0.0, 500.0, 0.0]] * 4),
    }


@pytest.mark.parametrize(
    ("array", "make_read_only", "callers"),
    [
        ("controls", lambda f: f.controls, ["step", "step(controls)", "trim", "reset",
                                            "reset(indices)", "restore"]),
        ("observations", lambda f: f.observations.base, None),
        ("signal_array", lambda f: f.signal_array.base, None),
    ],
)  # fmt: skip
def test_a_read_only_fleet_array_is_refused_by_name_and_nothing_changes(
    array: str, make_read_only: object, callers: list[str] | None
) -> None:
    f = pfc.Fleet(n=4)
    f.step(n=3)
    snap = f.snapshot()
    f.step(n=2)
    obs, sig, ctrl = f.observations.copy(), f.signal_array.copy(), f.controls.copy()
    make_read_only(f).flags.writeable = False  # type: ignore[operator]
    calls = fleet_calls(f, snap)
    for name in callers or list(calls):
        with pytest.raises(pfc.ArgumentError, match=f"^{array}: the Fleet cannot write") as e:
            calls[name]()
        assert e.value.argument == array, name
        assert f.steps == 5 and np.array_equal(f.observations, obs), name
        assert np.array_equal(f.signal_array, sig) and np.array_equal(f.controls, ctrl), name
    if array == "controls":  # set_state leaves the controls alone, so it still works
        f.set_state(position=[[0.0, 500.0, 0.0]] * 4)
        assert np.all(f.observations[:, 1] == 500.0)
    make_read_only(f).flags.writeable = True  # type: ignore[operator]
    f.step()
    assert f.steps == 6


def test_a_read_only_controls_argument_is_read() -> None:
    f = pfc.Fleet(n=4)
    c = np.full((4, 7), 0.5, np.float32)
    c.flags.writeable = False
    f.step(c)
    assert np.all(f.controls == 0.5) and f.steps == 1
    view = f.controls.view()
    view.flags.writeable = False
    f.step(view)  # a read-only view of the Fleet's own array
    assert np.all(f.controls == 0.5) and f.steps == 2


def test_a_controls_array_reinterpreted_in_place_is_refused() -> None:
    f = pfc.Fleet(n=4)
    c = f.controls
    # The same 112 bytes as float16 (4, 14): reading them as 56 float32 overran the buffer.
    c.dtype = np.float16  # type: ignore[misc,assignment]
    changed = r"^controls: the Fleet's controls array was changed in place \(now float16 \(4, 14\)"
    with pytest.raises(pfc.ArgumentError, match=changed):
        f.step()
    with pytest.raises(pfc.ArgumentError, match="^controls: .* changed in place"):
        f.snapshot()
    c.dtype = np.float32  # type: ignore[misc,assignment]
    c.shape = (28,)
    must_stay = r"\(now float32 \(28,\)\); it must stay a C-contiguous float32 array of shape"
    with pytest.raises(pfc.ArgumentError, match=must_stay):
        f.trim()
    assert f.steps == 0
    c.shape = (4, 7)
    f.step()
    assert f.steps == 1


# 13. The gym environment's action --------------------------------------------------------------


def test_gym_action_of_the_wrong_shape_is_refused_by_name() -> None:
    pytest.importorskip("gymnasium")
    import pfc.gym

    env = pfc.gym.FixedWingEnv()
    env.reset(seed=0)
    t = env.sim.time
    for action, got in [
        (range(10**12), "a range of length 1000000000000"),
        ([0.0, 0.0, 0.0], "a list of length 3"),
        (np.zeros((2, 2)), "shape (2, 2)"),
    ]:
        with pytest.raises(pfc.ArgumentError) as e:
            env.step(action)  # type: ignore[arg-type]
        assert str(e.value) == (
            f"action: expected 4 floats (pitch, roll, yaw, throttle in [-1, 1]), got {got}"
        )
        assert e.value.argument == "action"
    assert env.sim.time == t


# 14. An endless or huge aircraft file ----------------------------------------------------------


def test_an_endless_aircraft_file_is_refused_after_the_cap() -> None:
    # /dev/zero never ends: the read stops one byte past 4 MiB instead of filling memory.
    with pytest.raises(pfc.AircraftFileError) as e:
        pfc.Sim("/dev/zero")
    assert str(e.value) == (
        "aircraft: cannot read '/dev/zero': longer than 4194304 bytes "
        "(MAX_DEFINITION_FILE_BYTES), not an aircraft file"
    )
    assert e.value.file == "/dev/zero"
