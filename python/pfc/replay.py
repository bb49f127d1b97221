"""Rerun recordings of a flight: a 3D replay with a timeline anyone can scrub through.

A :class:`Recorder` watches a ``pfc.Sim`` or a ``pfc.Fleet`` and logs, every ``every`` steps, to
a `rerun <https://rerun.io>`_ recording (a ``.rrd`` file, or a viewer it spawns):

==============================  ==================================================================
entity                          what
==============================  ==================================================================
``world``                       the frame: +Y up (``ViewCoordinates.RIGHT_HAND_Y_UP``), m
``world/ground``                the ground, y = 0 (static)
``world/runway``                the default scene's runway, ``pfc.RUNWAY_LENGTH_M`` by
                                ``pfc.RUNWAY_WIDTH_M`` from its threshold at the origin along -Z,
                                and its centreline (static)
``world/aircraft/<i>``          the pose of aircraft ``i``: ``Transform3D`` of
                                ``state["position"]`` (m) and ``state["attitude"]`` (x, y, z, w)
``world/aircraft/<i>/panels``   its shape: a mesh and an outline of its own panels
                                (``pfc.panel_corners``, body frame; static)
``world/trail/<i>``             the trajectory: the last ``TRAIL_POINTS`` recorded positions
``world/track/<i>``             the whole trajectory, written by :meth:`Recorder.close` (static)
``world/forces/<i>``            ``Sim.debug_lines`` as arrows (panel forces, body axes, flight
                                path, net aerodynamic force; a ``Sim`` only, a ``Fleet`` has none)
``world/wind/<i>``              the wind at the aircraft, ``WIND_ARROW_M_PER_MS`` m per m/s
``signals/<i>/<unit>/<name>``   every signal as a scalar time series, grouped by its unit
                                (``SIGNAL_UNITS``; ``km/h``, ``deg``, ``m``, ..., and
                                ``fraction`` for the dimensionless ``"1"``)
==============================  ==================================================================

Two timelines: ``step`` (the simulation's step count, ``Sim.steps``) and ``sim_time`` (its time,
``Sim.time``, s). When the simulation goes back to step 0 (``reset``), the recorder carries on
from where the last episode ended, so both timelines keep increasing.

The values are buffered and sent with ``rerun.send_columns`` every ``FLUSH_RECORDS`` records and
at :meth:`Recorder.close`, so a record costs a copy into numpy arrays, not a dozen log calls.

It needs the ``viz`` extra: ``pip install "pfc[viz]"`` (``rerun-sdk``).

>>> import pfc, tempfile, os
>>> from pfc.replay import Recorder
>>> sim = pfc.Sim("trainer")
>>> path = os.path.join(tempfile.mkdtemp(), "flight.rrd")
>>> with Recorder(sim, path, every=4) as rec:
...     for _ in range(120):
...         sim.step()
...         rec.record()
>>> rec.records
31
"""

from __future__ import annotations

import math
import os
from types import ModuleType
from typing import Any, Sequence

import numpy as np

import pfc

__all__ = [
    "Recorder",
    "VIZ_EXTRA_HINT",
    "DEFAULT_AIRCRAFT",
    "TRAIL_POINTS",
    "FLUSH_RECORDS",
    "WIND_ARROW_M_PER_MS",
    "require_rerun",
    "signal_entity",
]

#: How to get rerun.
VIZ_EXTRA_HINT = 'pip install "pfc[viz]"'
#: Aircraft a recorder follows unless told which: a viewer shows a handful of aircraft
#: legibly, and each one costs a copy of its state and signals at every record (a Fleet of 4096
#: recorded whole would write 4096 meshes and 160 000 series).
DEFAULT_AIRCRAFT = 8
#: Points of the trail logged at each record: 300 records at every 4th step of 1/120 s is 10 s
#: of flight. Each record logs the whole trail (rerun shows the latest value of an entity), so
#: this bounds its size: a trail of the whole flight would grow the file as the square of its
#: length. The whole track is written once, by ``close``.
TRAIL_POINTS = 300
#: Records buffered before they are sent: about 2 s of flight at every 4th step, so a spawned
#: viewer stays nearly live, and few enough calls into rerun to cost little per record.
FLUSH_RECORDS = 64
#: Length of the wind arrow per m/s of wind, m (the debug draw's cyan line, ``WIND_SCALE_M_PER_MS``).
WIND_ARROW_M_PER_MS = 1.0
#: Half the side of the ground square, m: the scripted mission stays within 3 km of the origin.
GROUND_HALF_M = 5000.0
#: The runway sits this far above the ground, m, so that the viewer draws it on top.
RUNWAY_LIFT_M = 0.05

#: Colours, RGB 0..255.
GROUND_RGB = (86, 125, 70)
RUNWAY_RGB = (70, 70, 74)
MARKING_RGB = (235, 235, 235)
TRAIL_RGB = (255, 200, 40)
WIND_RGB = (0, 255, 255)
#: Panels by what moves them: fixed, flaps, ailerons, elevator, rudder.
PANEL_RGB = {
    "none": (225, 225, 230),
    "flaps": (150, 190, 255),
    "aileron": (255, 140, 60),
    "elevator": (255, 90, 90),
    "rudder": (190, 120, 255),
}
#: The debug lines' colours (``pfc_rapier::debug``) the recorder draws elsewhere: the panel
#: outlines (the mesh is the panels) and the wind (``world/wind/<i>``).
_OUTLINE_RGBA = (1.0, 0.0, 1.0, 1.0)
_WIND_RGBA = (0.0, 1.0, 1.0, 1.0)
#: Entity folder of the dimensionless signals (``SIGNAL_UNITS`` says ``"1"``).
FRACTION_FOLDER = "fraction"


def require_rerun() -> ModuleType:
    """The ``rerun`` module, or ImportError saying how to install it."""
    try:
        import rerun
    except ImportError as e:
        raise ImportError(
            f"pfc.replay needs rerun (the rerun-sdk package): {VIZ_EXTRA_HINT}"
        ) from e
    return rerun


def _argument_error(argument: str, message: str) -> pfc.ArgumentError:
    e = pfc.ArgumentError(f"{argument}: {message}")
    e.argument = argument
    return e


def signal_entity(aircraft: int, name: str, unit: str) -> str:
    """The entity path of one signal: ``signals/<aircraft>/<unit>/<name>``, the unit escaped as
    rerun's paths need (``km/h`` is one folder), ``"1"`` as ``fraction``."""
    rr = require_rerun()
    folder = FRACTION_FOLDER if unit == "1" else unit
    return (
        f"signals/{aircraft}/{rr.escape_entity_path_part(folder)}/"
        f"{rr.escape_entity_path_part(name)}"
    )


def _unit_of(name: str, units: dict[str, str]) -> str:
    """A signal's unit; the per-engine signals (``EngineRPM_2``) by their template (``_n``)."""
    if name in units:
        return units[name]
    head, _, tail = name.rpartition("_")
    if tail.isdigit() and f"{head}_n" in units:
        return units[f"{head}_n"]
    return "1"


def panel_kinds(definition: dict[str, Any]) -> list[str]:
    """What moves each panel (``control_axis``), in the order of ``pfc.panel_corners``: each
    surface, then its mirrored twin when it has one."""
    kinds: list[str] = []
    for s in definition["surfaces"]:
        axis = str(s.get("control_axis", "none"))
        kinds.append(axis)
        if s.get("mirror", True):
            kinds.append(axis)
    return kinds


def _quad_mesh(corners: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Vertices ``[4P, 3]`` and triangles ``[2P, 3]`` of P quads ``[P, 4, 3]``."""
    p = len(corners)
    base = 4 * np.arange(p, dtype=np.uint32)[:, None]
    tris = np.concatenate([base + [0, 1, 2], base + [0, 2, 3]], axis=0)
    return corners.reshape(-1, 3).astype(np.float32), tris.astype(np.uint32)


class _Source:
    """What a recorder reads from the simulation, one record at a time."""

    def __init__(self, sim: Any, rows: list[int]) -> None:
        self.sim = sim
        self.rows = rows
        self.fleet = isinstance(sim, pfc.Fleet)
        if self.fleet:
            self.names = tuple(sim.signal_columns)
            self._rows = np.asarray(rows)
            self.definitions = [sim.definition()] * len(rows)
        else:
            self.names = tuple(sim.get_signals(rows[0]))
            self.definitions = [sim.definition(i) for i in rows]

    def read(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Positions ``[K, 3]``, attitudes ``[K, 4]``, winds ``[K, 3]`` and signals ``[K, S]``."""
        sim = self.sim
        if self.fleet:
            obs = sim.observations[self._rows]
            wind = sim.aircraft_wind[self._rows]
            sig = sim.signal_array[self._rows]
            return obs[:, 0:3], obs[:, 6:10], wind, sig
        k, s = len(self.rows), len(self.names)
        pos, att = np.empty((k, 3)), np.empty((k, 4))
        wind, sig = np.empty((k, 3)), np.empty((k, s))
        for j, i in enumerate(self.rows):
            st = sim.get_state(i)
            pos[j], att[j], wind[j] = st["position"], st["attitude"], st["wind"]
            values = sim.get_signals(i)
            sig[j] = [values.get(n, math.nan) for n in self.names]
        return pos, att, wind, sig


class Recorder:
    """Record a ``pfc.Sim`` or ``pfc.Fleet`` to rerun (see the module docs).

    ``path``: a ``.rrd`` file to write. ``spawn=True``: start a rerun viewer and stream to it
    (with a ``path`` too, both). ``recording``: a ``rerun.RecordingStream`` of your own instead.
    ``every``: record at steps that are a multiple of it (``Sim.steps % every == 0``).
    ``aircraft``: the indices to record; the first ``DEFAULT_AIRCRAFT`` by default.
    ``forces``: log ``Sim.debug_lines`` (a ``Sim`` only). ``start``: make the state at the
    recorder's creation the first record.

    Call :meth:`record` after each step (or :meth:`step`, which steps and records). :meth:`close` (or the ``with`` block's end)
    sends what is buffered and writes the whole track.
    """

    def __init__(
        self,
        sim: pfc.Sim | pfc.Fleet,
        path: str | os.PathLike[str] | None = None,
        *,
        every: int = 1,
        aircraft: Sequence[int] | None = None,
        spawn: bool = False,
        recording: Any = None,
        forces: bool = True,
        start: bool = True,
        application_id: str = "pfc",
    ) -> None:
        rr = require_rerun()
        self._rr = rr
        if not isinstance(sim, (pfc.Sim, pfc.Fleet)):
            raise _argument_error(
                "sim", f"expected a pfc.Sim or a pfc.Fleet, got {type(sim).__name__}"
            )
        if isinstance(every, bool) or not isinstance(every, (int, np.integer)) or every < 1:
            raise _argument_error("every", f"must be a positive integer, got {every!r}")
        self.sim = sim
        self.every = int(every)
        count = int(sim.aircraft_count)
        rows = list(range(min(count, DEFAULT_AIRCRAFT))) if aircraft is None else list(aircraft)
        if not rows:
            raise _argument_error("aircraft", "expected at least one aircraft index, got none")
        for i in rows:
            if isinstance(i, bool) or not isinstance(i, (int, np.integer)):
                raise _argument_error("aircraft", f"expected integer indices, got {i!r}")
            if not 0 <= int(i) < count:
                e = pfc.AircraftIndexError(
                    f"aircraft: index {i} out of range: the simulation has {count} aircraft"
                )
                e.argument = "aircraft"
                raise e
        if len(set(rows)) != len(rows):
            raise _argument_error("aircraft", f"has a repeated index: {rows}")
        self.aircraft = [int(i) for i in rows]
        self._source = _Source(sim, self.aircraft)
        self.forces = bool(forces) and not self._source.fleet
        own = recording is None
        if recording is None:
            if path is None and not spawn:
                raise _argument_error(
                    "path", "give a .rrd file to write, spawn=True, or a recording of your own"
                )
            recording = rr.RecordingStream(application_id)
            if path is not None:
                recording.save(os.fspath(path))
            if spawn:
                recording.spawn(connect=path is None)
        self.stream = recording
        self._own_stream = own
        units = dict(sim.signal_units)
        self._signal_paths = [
            [signal_entity(i, n, _unit_of(n, units)) for n in self._source.names]
            for i in self.aircraft
        ]
        #: Records made so far.
        self.records = 0
        self._last_step = -1
        self._last_time = 0.0
        self._step_offset = 0
        self._time_offset = 0.0
        self._closed = False
        self._track: list[list[np.ndarray]] = [[] for _ in self.aircraft]
        self._reset_buffers()
        self._log_scene()
        if start:
            self.record(force=True)

    # -- the static scene --------------------------------------------------------------------

    def _log_scene(self) -> None:
        rr, rec = self._rr, self.stream
        rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Y_UP, static=True)
        g = GROUND_HALF_M
        rec.log(
            "world/ground",
            rr.Mesh3D(
                vertex_positions=[[-g, 0, -g], [g, 0, -g], [g, 0, g], [-g, 0, g]],
                triangle_indices=[[0, 2, 1], [0, 3, 2]],
                albedo_factor=GROUND_RGB,
            ),
            static=True,
        )
        w, length, y = pfc.RUNWAY_WIDTH_M / 2.0, pfc.RUNWAY_LENGTH_M, RUNWAY_LIFT_M
        rec.log(
            "world/runway",
            rr.Mesh3D(
                vertex_positions=[[-w, y, 0], [w, y, 0], [w, y, -length], [-w, y, -length]],
                triangle_indices=[[0, 2, 1], [0, 3, 2]],
                albedo_factor=RUNWAY_RGB,
            ),
            static=True,
        )
        rec.log(
            "world/runway/centreline",
            rr.LineStrips3D([[[0, 2 * y, 0], [0, 2 * y, -length]]], colors=[MARKING_RGB]),
            static=True,
        )
        for j, i in enumerate(self.aircraft):
            corners = pfc.panel_corners(self._source.definitions[j])
            kinds = panel_kinds(self._source.definitions[j])
            verts, tris = _quad_mesh(corners)
            colours = np.repeat(
                np.array([PANEL_RGB.get(k, PANEL_RGB["none"]) for k in kinds], np.uint8), 4, 0
            )
            rec.log(
                f"world/aircraft/{i}/panels",
                rr.Mesh3D(vertex_positions=verts, triangle_indices=tris, vertex_colors=colours),
                static=True,
            )
            rec.log(
                f"world/aircraft/{i}/panels/outline",
                rr.LineStrips3D(
                    [np.vstack([c, c[:1]]) for c in corners], colors=[(40, 40, 40)]
                ),
                static=True,
            )

    # -- recording ---------------------------------------------------------------------------

    def _reset_buffers(self) -> None:
        self._steps: list[int] = []
        self._times: list[float] = []
        self._pos: list[np.ndarray] = []
        self._att: list[np.ndarray] = []
        self._wind: list[np.ndarray] = []
        self._sig: list[np.ndarray] = []
        self._trail: list[list[np.ndarray]] = [[] for _ in self.aircraft]
        self._arrows: list[list[tuple[np.ndarray, np.ndarray, np.ndarray]]] = [
            [] for _ in self.aircraft
        ]

    def record(self, *, force: bool = False) -> bool:
        """Record the simulation as it is now if its step count is a multiple of ``every`` (or
        ``force``) and this step is not recorded yet; True if it recorded."""
        if self._closed:
            raise _argument_error("recorder", "is closed")
        steps = int(self.sim.steps)
        if steps < self._last_step or (steps == 0 and self._last_step > 0):
            # The simulation went back (reset): carry the timelines on from the last episode.
            self._step_offset += self._last_step
            self._time_offset += self._last_time
            self._last_step = -1
            for t in self._track:
                t.append(np.full(3, np.nan))
        if steps == self._last_step or not (force or steps % self.every == 0):
            return False
        self._last_step = steps
        self._last_time = float(self.sim.time)
        pos, att, wind, sig = self._source.read()
        self._steps.append(steps + self._step_offset)
        self._times.append(self._last_time + self._time_offset)
        self._pos.append(np.asarray(pos, np.float32))
        self._att.append(np.asarray(att, np.float32))
        self._wind.append(np.asarray(wind, np.float32))
        self._sig.append(np.asarray(sig, np.float64))
        for j, i in enumerate(self.aircraft):
            self._track[j].append(np.asarray(pos[j], np.float32))
            if self.forces:
                seg, col = self.sim.debug_lines(i)
                keep = ~(
                    np.all(col == _OUTLINE_RGBA, axis=1) | np.all(col == _WIND_RGBA, axis=1)
                )
                seg, col = seg[keep], col[keep]
                self._arrows[j].append((seg[:, 0], seg[:, 1] - seg[:, 0], col))
        self.records += 1
        if len(self._steps) >= FLUSH_RECORDS:
            self.flush()
        return True

    def step(self, *args: Any, **kwargs: Any) -> bool:
        """``sim.step(*args, **kwargs)``, then :meth:`record`."""
        self.sim.step(*args, **kwargs)
        return self.record()

    def _trails(self, j: int, n: int) -> list[np.ndarray]:
        """The trail of aircraft ``j`` at each of the last ``n`` records."""
        track = self._track[j]
        end = len(track) - n
        out = []
        for k in range(n):
            pts = np.array(track[max(0, end + k + 1 - TRAIL_POINTS) : end + k + 1])
            finite = np.isfinite(pts).all(axis=1)
            if not finite.all():
                # Only what was flown since the last reset.
                last_gap = int(np.nonzero(~finite)[0][-1])
                pts = pts[last_gap + 1 :]
            out.append(pts)
        return out

    def flush(self) -> None:
        """Send the buffered records to rerun."""
        n = len(self._steps)
        if n == 0:
            return
        rr, rec = self._rr, self.stream
        indexes = [
            rr.TimeColumn("step", sequence=np.asarray(self._steps, np.int64)),
            rr.TimeColumn("sim_time", duration=np.asarray(self._times, np.float64)),
        ]
        pos, att = np.stack(self._pos), np.stack(self._att)
        wind, sig = np.stack(self._wind), np.stack(self._sig)
        for j, i in enumerate(self.aircraft):
            rec.send_columns(
                f"world/aircraft/{i}",
                indexes=indexes,
                columns=rr.Transform3D.columns(translation=pos[:, j], quaternion=att[:, j]),
            )
            rec.send_columns(
                f"world/wind/{i}",
                indexes=indexes,
                columns=rr.Arrows3D.columns(
                    origins=pos[:, j], vectors=wind[:, j] * WIND_ARROW_M_PER_MS
                ),
            )
            trails = self._trails(j, n)
            rec.send_columns(
                f"world/trail/{i}",
                indexes=indexes,
                columns=rr.LineStrips3D.columns(strips=trails).partition([1] * n),
            )
            if self.forces:
                arrows = self._arrows[j]
                rec.send_columns(
                    f"world/forces/{i}",
                    indexes=indexes,
                    columns=rr.Arrows3D.columns(
                        origins=np.concatenate([a[0] for a in arrows]),
                        vectors=np.concatenate([a[1] for a in arrows]),
                        colors=np.concatenate([a[2] for a in arrows]),
                    ).partition([len(a[0]) for a in arrows]),
                )
            for s, path in enumerate(self._signal_paths[j]):
                rec.send_columns(
                    path, indexes=indexes, columns=rr.Scalars.columns(scalars=sig[:, j, s])
                )
        self._reset_buffers()

    def close(self) -> None:
        """Send what is buffered, write each aircraft's whole track, and flush the stream."""
        if self._closed:
            return
        self.flush()
        rr, rec = self._rr, self.stream
        for j, i in enumerate(self.aircraft):
            track = np.array(self._track[j])
            # A reset starts a new strip.
            gaps = np.nonzero(~np.isfinite(track).all(axis=1))[0]
            strips = [s for s in np.split(track, gaps) if len(s)]
            strips = [s[np.isfinite(s).all(axis=1)] for s in strips]
            rec.log(
                f"world/track/{i}",
                rr.LineStrips3D([s for s in strips if len(s) > 1], colors=[TRAIL_RGB]),
                static=True,
            )
        rec.flush()
        if self._own_stream:
            # Ends the file with its footer (the index rerun's reader uses).
            rec.disconnect()
        self._closed = True

    def __enter__(self) -> Recorder:
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()
