"""``pfc.replay``: a rerun recording read back with rerun's own reader (``rerun.chunk.RrdReader``)
holds the flight as the simulation saw it; ``pfc.panel_corners``; ``pfc fly --rerun``."""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from conftest import run_pfc

import pfc
from pfc.replay import DEFAULT_AIRCRAFT, TRAIL_POINTS, TRAIL_STRIDE, Recorder, signal_entity

rr = pytest.importorskip("rerun")
from rerun.chunk import RrdReader  # noqa: E402

EVERY = 4
SECONDS = 10.0


def read_rrd(path: Path) -> dict[str, list[Any]]:
    """Every chunk of the recording, by entity path: ``{path: [record batches]}``."""
    out: dict[str, list[Any]] = {}
    for chunk in RrdReader(path).stream().to_chunks():
        out.setdefault(chunk.entity_path, []).append(chunk)
    return out


def column(chunks: list[Any], name: str, index: str = "step") -> tuple[np.ndarray, list[Any]]:
    """The values of component column ``name`` (a ``Archetype:field`` suffix) and the
    ``index`` timeline of the temporal chunks of one entity, sorted by that timeline."""
    times: list[int] = []
    values: list[Any] = []
    for c in chunks:
        if c.is_static:
            continue
        b = c.to_record_batch()
        col = next(n for n in b.schema.names if n.endswith(name))
        times += b.column(index).cast("int64").to_pylist()
        values += b.column(col).to_pylist()
    order = np.argsort(times, kind="stable")
    return np.asarray(times)[order], [values[k] for k in order]


def series_names(data: dict[str, list[Any]], path: str) -> list[str]:
    """The series names of a signals entity (its static ``SeriesLines``)."""
    return list(static_value(data[path], "names"))


def static_value(chunks: list[Any], name: str) -> Any:
    for c in chunks:
        if c.is_static:
            b = c.to_record_batch()
            col = next(n for n in b.schema.names if n.endswith(name))
            return b.column(col).to_pylist()[-1]
    raise AssertionError(f"no static {name}")


@pytest.fixture(scope="module")
def flight(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    """10 s of trimmed flight rolling into a right bank (the stick right for 1 s, then back to
    the trim), recorded every 4th step, with the state and signals the Sim reported at every
    recorded step."""
    sim = pfc.Sim("trainer")
    trim = sim.trim(airspeed=50.0, altitude=1000.0)
    sim.set_controls(roll=0.3)
    path = tmp_path_factory.mktemp("replay") / "flight.rrd"
    seen: dict[int, tuple[Any, dict[str, float], float]] = {}
    with Recorder(sim, path, every=EVERY) as rec:
        seen[0] = (sim.state, sim.signals, sim.time)
        for k in range(round(SECONDS / sim.dt)):
            if k == round(1.0 / sim.dt):
                sim.set_controls(roll=trim["roll"])
            sim.step()
            if rec.record():
                seen[sim.steps] = (sim.state, sim.signals, sim.time)
    return {"path": path, "seen": seen, "sim": sim, "rec": rec, "data": read_rrd(path)}


def test_the_recording_has_the_scene_the_aircraft_and_its_signals(flight: dict[str, Any]) -> None:
    data, sim = flight["data"], flight["sim"]
    expected = {
        "/world",
        "/world/ground",
        "/world/runway",
        "/world/runway/centreline",
        "/world/aircraft/0",
        "/world/aircraft/0/panels",
        "/world/aircraft/0/panels/outline",
        "/world/trail/0",
        "/world/track/0",
        "/world/forces/0",
        "/world/wind/0",
    }
    assert expected <= set(data)
    # Every signal, under its unit: km/h is one escaped path part, "1" is "fraction".
    assert "airspeed" in series_names(data, "/signals/0/km\\/h")
    assert "bank" in series_names(data, "/signals/0/deg")
    assert "throttle" in series_names(data, "/signals/0/fraction")
    units = sim.signal_units
    for name in sim.signals:
        unit = units.get(name) or units[name.rsplit("_", 1)[0] + "_n"]
        assert name in series_names(data, "/" + signal_entity(0, unit)), name
    for path in ("/world/aircraft/0", "/world/trail/0", "/signals/0/deg"):
        temporal = [c for c in data[path] if not c.is_static]
        assert temporal and all({"step", "sim_time"} <= set(c.timeline_names) for c in temporal)


def test_poses_equal_the_sim_state_at_every_recorded_step(flight: dict[str, Any]) -> None:
    seen = flight["seen"]
    n = round(SECONDS / flight["sim"].dt)
    assert sorted(seen) == list(range(0, n + 1, EVERY))  # 0, 4, ..., 1200: 301 records
    assert flight["rec"].records == n // EVERY + 1
    steps, translation = column(flight["data"]["/world/aircraft/0"], "translation")
    _, quaternion = column(flight["data"]["/world/aircraft/0"], "quaternion")
    assert steps.tolist() == sorted(seen)
    for k, step in enumerate(steps):
        state = seen[int(step)][0]
        # rerun stores float32; pfc's state is float32 widened to float64: equal bit for bit.
        # One transform per row.
        np.testing.assert_array_equal(np.float32(translation[k]), [state["position"]])
        np.testing.assert_array_equal(np.float32(quaternion[k]), [state["attitude"]])
    # The flight did something: it banked more than 15 deg to the right.
    assert max(s[1]["bank"] for s in seen.values()) > 15.0
    # sim_time is the Sim's time, s, as a duration in whole ns (rerun's conversion may truncate).
    times, _ = column(flight["data"]["/world/aircraft/0"], "translation", index="sim_time")
    expected = np.array([seen[s][2] * 1e9 for s in sorted(seen)])
    assert np.all(np.abs(times - expected) <= 1.0)
    assert times[-1] == pytest.approx(10e9, rel=1e-6)


def test_signal_values_equal_sim_signals(flight: dict[str, Any]) -> None:
    seen, data, sim = flight["seen"], flight["data"], flight["sim"]
    units = sim.signal_units
    checked = 0
    for unit in set(units.values()):
        path = "/" + signal_entity(0, unit)
        if path not in data:
            continue  # a template unit of no signal of this aircraft
        names = series_names(data, path)
        steps, values = column(data[path], "scalars")
        assert steps.tolist() == sorted(seen)
        for step, v in zip(steps, values):
            signals = seen[int(step)][1]
            # float32 signals widened to float64 both ways: equal, not close.
            assert v == [signals[n] for n in names], (path, step)
        checked += len(names)
    assert checked == len(sim.signals)


def test_the_mesh_is_the_panels_and_the_wind_and_trail_follow(flight: dict[str, Any]) -> None:
    data, seen = flight["data"], flight["seen"]
    verts = np.array(static_value(data["/world/aircraft/0/panels"], "vertex_positions"))
    corners = pfc.panel_corners("trainer")
    np.testing.assert_array_equal(verts, corners.reshape(-1, 3).astype(np.float32))
    # Two triangles per panel.
    tris = static_value(data["/world/aircraft/0/panels"], "triangle_indices")
    assert len(tris) == 2 * len(corners)
    # The trail at the last record (record 300, step 1200): every TRAIL_STRIDE-th record of the
    # TRAIL_POINTS * TRAIL_STRIDE = 300 before it (records 0, 6, ..., 294: steps 0, 24, ...,
    # 1176), then the aircraft's position.
    assert TRAIL_POINTS * TRAIL_STRIDE == 300
    steps, strips = column(data["/world/trail/0"], "strips")
    last = np.array(strips[-1][0])
    assert last.shape == (TRAIL_POINTS + 1, 3)
    for point, step in zip(last, [*range(0, 1177, 4 * TRAIL_STRIDE), 1200], strict=True):
        np.testing.assert_array_equal(point, np.float32(seen[step][0]["position"]))
    # Calm air: the wind arrows are zero.
    _, vectors = column(data["/world/wind/0"], "vectors")
    assert np.all(np.array(vectors) == 0.0)
    # The force arrows: the debug lines less the panel outlines (magenta) and the wind (cyan).
    _, origins = column(data["/world/forces/0"], "origins")
    assert all(len(o) > 0 for o in origins)


def test_panel_corners_of_a_flat_panel_by_hand() -> None:
    # One unrotated mirrored panel at x = 4 m, chord 1.5 m, span 5.5 m: chord along -Z (forward),
    # span along +X, so its corners are 4 ± 2.75 across and ± 0.75 fore and aft, and its twin's
    # the same at x = -4.
    d = pfc.aircraft_definition("trainer")
    d["surfaces"] = [
        {"name": "w", "position": [4.0, 0.0, 0.0], "chord": 1.5, "span": 5.5, "mirror": True}
    ]
    c = pfc.panel_corners(d)
    assert c.shape == (2, 4, 3) and c.dtype == np.float64
    np.testing.assert_allclose(
        c[0], [[6.75, 0, -0.75], [1.25, 0, -0.75], [1.25, 0, 0.75], [6.75, 0, 0.75]], atol=1e-6
    )
    assert sorted(map(tuple, np.round(c[1], 6))) == sorted(
        map(tuple, np.round(c[0] * [-1, 1, 1], 6))
    )


def test_panel_corners_posed_are_the_debug_outlines() -> None:
    # The debug draw outlines each panel at the pose the last tick started from: the state
    # before the step. position + R @ corner must land on the magenta lines' start points.
    sim = pfc.Sim("trainer")
    sim.trim(airspeed=50.0, altitude=1000.0)
    sim.set_state(attitude=pfc.attitude(30.0, 5.0, 20.0))
    before = sim.state
    sim.step()
    seg, col = sim.debug_lines(0)
    outline = seg[np.all(col == [1.0, 0.0, 1.0, 1.0], axis=1)]
    corners = pfc.panel_corners("trainer")
    assert len(outline) == 4 * len(corners)
    x, y, z, w = before["attitude"]
    r = np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )
    posed = before["position"] + corners.reshape(-1, 3) @ r.T
    np.testing.assert_allclose(outline[:, 0], posed, atol=2e-3)  # float32 at 1000 m


def test_panel_corners_refuses_a_bad_aircraft() -> None:
    with pytest.raises(pfc.PresetError, match="cessna"):
        pfc.panel_corners("cessna")


def test_a_fleet_records_the_first_aircraft_by_default(tmp_path: Path) -> None:
    fleet = pfc.Fleet("trainer", 12)
    fleet.trim(airspeed=50.0, altitude=1000.0)
    path = tmp_path / "fleet.rrd"
    with Recorder(fleet, path, every=2) as rec:
        for _ in range(6):
            fleet.step()
            rec.record()
    assert rec.aircraft == list(range(DEFAULT_AIRCRAFT))
    data = read_rrd(path)
    assert {f"/world/aircraft/{i}" for i in range(DEFAULT_AIRCRAFT)} <= set(data)
    assert "/world/aircraft/8" not in data
    assert "/world/forces/0" not in data and "/world/wind/0" not in data  # a Sim's only
    steps, translation = column(data["/world/aircraft/7"], "translation")
    assert steps.tolist() == [0, 2, 4, 6]
    np.testing.assert_array_equal(np.float32(translation[-1]), [fleet.observations[7, 0:3]])
    names = series_names(data, "/signals/7/deg")
    _, deg = column(data["/signals/7/deg"], "scalars")
    assert deg[-1][names.index("bank")] == float(fleet.signals["bank"][7])
    with Recorder(fleet, tmp_path / "two.rrd", aircraft=[3, 11]) as two:
        pass
    assert two.aircraft == [3, 11]


def test_bad_arguments_name_the_argument(tmp_path: Path) -> None:
    sim = pfc.Sim()
    with pytest.raises(pfc.ArgumentError, match="every: must be a positive integer, got 0"):
        Recorder(sim, tmp_path / "a.rrd", every=0)
    with pytest.raises(pfc.AircraftIndexError, match="aircraft: index 1 out of range"):
        Recorder(sim, tmp_path / "a.rrd", aircraft=[1])
    with pytest.raises(pfc.ArgumentError, match="path: give a .rrd file"):
        Recorder(sim)
    with pytest.raises(pfc.ArgumentError, match="sim: expected a pfc.Sim or a pfc.Fleet"):
        Recorder("trainer", tmp_path / "a.rrd")  # type: ignore[arg-type]


def test_pfc_fly_rerun_writes_a_recording(tmp_path: Path) -> None:
    r = run_pfc("fly", "--seconds", "2", "--no-plot", "--rerun", "f.rrd", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert "wrote f.rrd (every 4 steps)" in r.stdout
    steps, _ = column(read_rrd(tmp_path / "f.rrd")["/world/aircraft/0"], "translation")
    assert steps.tolist() == list(range(0, 241, 4))
    r = run_pfc("fly", "--seconds", "1", "--no-plot", "--rerun", "f.txt", cwd=tmp_path)
    assert r.returncode == 2 and "must end in .rrd" in r.stderr


def test_pfc_fly_rerun_without_rerun_says_how_to_get_it(tmp_path: Path) -> None:
    # The real CLI in a real interpreter in which `import rerun` fails, as it does without the
    # extra: a meta-path finder refuses the rerun packages before the installed ones are found.
    code = textwrap.dedent(
        """
        import sys
        class NoRerun:
            def find_spec(self, name, path=None, target=None):
                if name.split(".")[0] in ("rerun", "rerun_bindings", "rerun_sdk"):
                    raise ImportError(f"No module named {name!r}")
                return None
        sys.meta_path.insert(0, NoRerun())
        import pfc.cli
        sys.exit(pfc.cli.main(["fly", "--seconds", "1", "--no-plot", "--rerun", "f.rrd"]))
        """
    )
    r = subprocess.run(
        [sys.executable, "-c", code],
        cwd=tmp_path,
        env=dict(os.environ, MPLBACKEND="Agg"),
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert r.returncode == 2, r.stderr
    assert "pip install \"pfc[viz]\"" in r.stderr and "Traceback" not in r.stderr
    assert not (tmp_path / "f.rrd").exists()
