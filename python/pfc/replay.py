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
``world/wind/<i>``              the wind at the aircraft (``state["wind"]``),
                                ``WIND_ARROW_M_PER_MS`` m per m/s (a ``Sim`` only: a ``Fleet``
                                does not report the wind at each aircraft)
``signals/<i>/<unit>``          every signal as a scalar time series, one entity per unit
                                (``SIGNAL_UNITS``: ``km/h``, ``deg``, ``m``, ..., and
                                ``fraction`` for the dimensionless ``"1"``), one series per
                                signal, named by the entity's static ``SeriesLines``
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
from pfc._args import argument_error
from pfc._pfc import _record_row
from pfc.render import PANEL_RGB  # panels by what moves them, the same colours as the chase view

__all__ = [
    "Recorder",
    "VIZ_EXTRA_HINT",
    "DEFAULT_AIRCRAFT",
    "TRAIL_POINTS",
    "TRAIL_STRIDE",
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
#: The trail logged at each record: the aircraft's position then, and before it every
#: ``TRAIL_STRIDE``-th recorded position, ``TRAIL_POINTS`` of them: at every 4th step of 1/120 s,
#: 10 s of flight drawn every 0.2 s (10 m apart at 50 m/s). Each record logs its whole trail
#: (rerun shows the latest value of an entity), so these bound its size: a trail of the whole
#: flight would grow the file as the square of its length, and one of every record over 10 s
#: would be the largest part of the recording. The whole track, every record, is written once,
#: by ``close``.
TRAIL_POINTS = 50
TRAIL_STRIDE = 6
#: Records buffered before they are sent: each send costs about 0.1 ms whatever its length, so
#: 512 records make it a fraction of a microsecond per record; the flight runs about 20 times
#: faster than real time, so a spawned viewer still gets new data every second or so.
FLUSH_RECORDS = 512
#: Length of the wind arrow per m/s of wind, m (the debug draw's cyan line,
#: ``WIND_SCALE_M_PER_MS``).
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
#: Values before the signals in a buffered record: position 3, attitude 4, wind 3.
_POSE = 10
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


def signal_entity(aircraft: int, unit: str) -> str:
    """The entity path of the signals in ``unit`` (``SIGNAL_UNITS``): ``signals/<aircraft>/<unit>``,
    the unit escaped as rerun's paths need (``km/h`` is one part), ``"1"`` as ``fraction``. Its
    ``Scalars`` hold one series per signal, named by its static ``SeriesLines``."""
    rr = require_rerun()
    folder = FRACTION_FOLDER if unit == "1" else unit
    return f"signals/{aircraft}/{rr.escape_entity_path_part(folder)}"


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
    """What a recorder reads from the simulation into its buffers: ``grab(slot)`` at each
    record, ``stack(n)`` and ``arrows(n, j)`` at each flush (views of the first ``n`` slots).

    A ``Sim`` is read with ``pfc._pfc._record_row``: its pose, wind, signals and force arrows
    written into the buffers in one call (the same values as ``get_state``, ``get_signals`` and
    ``debug_lines``, without their dicts and lists). A ``Fleet`` is read from its arrays."""

    def __init__(self, sim: Any, rows: list[int]) -> None:
        self.sim = sim
        self.rows = rows
        self.fleet = isinstance(sim, pfc.Fleet)
        k = len(rows)
        if self.fleet:
            self.names = tuple(sim.signal_columns)
            self._rows = np.asarray(rows)
            self.definitions = [sim.definition()] * k
        else:
            self.names = tuple(sim.get_signals(rows[0]))
            self.definitions = [sim.definition(i) for i in rows]
        self._buf = np.empty((FLUSH_RECORDS, k, _POSE + len(self.names)), np.float64)
        panels = max(len(d["surfaces"]) for d in self.definitions) * 2
        #: Per record and aircraft: a force per panel, 3 body axes, flight path, net force.
        self._arrows = np.empty((FLUSH_RECORDS, k, panels + 5, 10), np.float32)
        self._counts = np.zeros((FLUSH_RECORDS, k), np.int64)

    def grab(self, slot: int) -> None:
        sim, buf = self.sim, self._buf[slot]
        if self.fleet:
            obs = sim.observations[self._rows]
            buf[:, 0:3], buf[:, 3:7] = obs[:, 0:3], obs[:, 6:10]
            buf[:, 7:10] = np.nan  # not reported by a Fleet; not sent
            buf[:, _POSE:] = sim.signal_array[self._rows]
            return
        for j, i in enumerate(self.rows):
            self._counts[slot, j] = _record_row(sim, i, buf[j], self._arrows[slot, j])

    def stack(self, n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Positions ``[n, K, 3]``, attitudes ``[n, K, 4]``, winds ``[n, K, 3]`` and signals
        ``[n, K, S]`` of the first ``n`` records."""
        b = self._buf[:n]
        return b[..., 0:3], b[..., 3:7], b[..., 7:10], b[..., _POSE:]

    def arrows(self, n: int, j: int) -> tuple[np.ndarray, np.ndarray]:
        """The force arrows of the ``j``-th aircraft in the first ``n`` records: ``[m, 10]``
        (start, vector, RGBA) and how many each record has."""
        counts = self._counts[:n, j]
        keep = np.arange(self._arrows.shape[2]) < counts[:, None]
        return self._arrows[:n, j][keep], counts


class _ArrowBatch:
    """An arrow array as rerun's ``ComponentBatchLike``."""

    def __init__(self, array: Any) -> None:
        self.array = array

    def as_arrow_array(self) -> Any:
        return self.array


class _Track:
    """One aircraft's recorded positions, float32 ``[n, 3]``, in a buffer that doubles as it
    fills, and where each episode (since a reset) starts."""

    def __init__(self) -> None:
        self.points = np.empty((1024, 3), np.float32)
        self.n = 0
        self.starts = [0]

    def add(self, points: np.ndarray) -> None:
        while self.n + len(points) > len(self.points):
            self.points = np.concatenate([self.points, np.empty_like(self.points)])
        self.points[self.n : self.n + len(points)] = points
        self.n += len(points)

    def new_episode(self) -> None:
        if self.starts[-1] != self.n:
            self.starts.append(self.n)

    def trails(self, first: int, starts: list[int]) -> list[np.ndarray]:
        """The trail at each point ``k`` from ``first`` on: the points of its episode
        (``starts``: where the episode of each began) at multiples of ``TRAIL_STRIDE``, the last
        ``TRAIL_POINTS`` of them before ``k``, then ``k`` itself."""
        out = []
        for k, s in zip(range(first, self.n), starts):
            # The first multiple of the stride in the window, at or after the episode's start.
            lo = max(s, k - TRAIL_POINTS * TRAIL_STRIDE)
            lo += -lo % TRAIL_STRIDE
            hi = k - (k % TRAIL_STRIDE)
            if hi == k:
                hi -= TRAIL_STRIDE  # k itself comes last
            strided = self.points[lo : hi + 1 : TRAIL_STRIDE] if hi >= lo else self.points[:0]
            out.append(np.concatenate([strided, self.points[k : k + 1]]))
        return out

    def episodes(self) -> list[np.ndarray]:
        bounds = self.starts + [self.n]
        return [self.points[a:b] for a, b in zip(bounds, bounds[1:]) if b - a > 1]


class Recorder:
    """Record a ``pfc.Sim`` or ``pfc.Fleet`` to rerun (see the module docs).

    ``path``: a ``.rrd`` file to write. ``spawn=True``: start a rerun viewer and stream to it
    (with a ``path`` too, both). ``recording``: a ``rerun.RecordingStream`` of your own instead.
    ``every``: record at steps that are a multiple of it (``Sim.steps % every == 0``).
    ``aircraft``: the indices to record; the first ``DEFAULT_AIRCRAFT`` by default.
    ``forces``: log ``Sim.debug_lines`` (a ``Sim`` only). ``start``: make the state at the
    recorder's creation the first record.

    Call :meth:`record` after each step (or :meth:`step`, which steps and records).
    :meth:`close` (or the ``with`` block's end) sends what is buffered and writes the whole track.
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
            raise argument_error(
                "sim", f"expected a pfc.Sim or a pfc.Fleet, got {type(sim).__name__}"
            )
        if isinstance(every, bool) or not isinstance(every, (int, np.integer)) or every < 1:
            raise argument_error("every", f"must be a positive integer, got {every!r}")
        self.sim = sim
        self.every = int(every)
        count = int(sim.aircraft_count)
        rows = list(range(min(count, DEFAULT_AIRCRAFT))) if aircraft is None else list(aircraft)
        if not rows:
            raise argument_error("aircraft", "expected at least one aircraft index, got none")
        for i in rows:
            if isinstance(i, bool) or not isinstance(i, (int, np.integer)):
                raise argument_error("aircraft", f"expected integer indices, got {i!r}")
            if not 0 <= int(i) < count:
                e = pfc.AircraftIndexError(
                    f"aircraft: index {i} out of range: the simulation has {count} aircraft"
                )
                e.argument = "aircraft"
                raise e
        if len(set(rows)) != len(rows):
            raise argument_error("aircraft", f"has a repeated index: {rows}")
        self.aircraft = [int(i) for i in rows]
        self._source = _Source(sim, self.aircraft)
        self.forces = bool(forces) and not self._source.fleet
        own = recording is None
        if recording is None:
            if path is None and not spawn:
                raise argument_error(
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
        groups: dict[str, list[int]] = {}
        for k, n in enumerate(self._source.names):
            groups.setdefault(_unit_of(n, units), []).append(k)
        #: The signals by unit: (unit, their columns in the source's names).
        self._groups = [(u, np.asarray(ks)) for u, ks in groups.items()]
        #: Records made so far.
        self.records = 0
        self._last_step = -1
        self._last_time = 0.0
        self._step_offset = 0
        self._time_offset = 0.0
        self._closed = False
        self._tracks = [_Track() for _ in self.aircraft]
        self._episode_start = 0
        self._strips_type: Any = None
        self._strips_descriptor: Any = None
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
            for unit, cols in self._groups:
                rec.log(
                    signal_entity(i, unit),
                    rr.SeriesLines(names=[self._source.names[k] for k in cols]),
                    static=True,
                )

    # -- recording ---------------------------------------------------------------------------

    def _reset_buffers(self) -> None:
        self._steps: list[int] = []
        self._times: list[float] = []
        #: The episode start (in each track) of every buffered record.
        self._starts: list[int] = []

    def record(self, *, force: bool = False) -> bool:
        """Record the simulation as it is now if its step count is a multiple of ``every`` (or
        ``force``) and this step is not recorded yet; True if it recorded."""
        steps = self.sim.steps
        if not force and steps % self.every and steps > self._last_step:
            return False  # the common case, first: most steps are not recorded
        if self._closed:
            raise argument_error("recorder", "is closed")
        if steps < self._last_step:
            # The simulation went back (reset): carry the timelines on from the last episode.
            self._step_offset += self._last_step
            self._time_offset += self._last_time
            self._last_step = -1
            self._episode_start = self.records
        if steps == self._last_step or not (force or steps % self.every == 0):
            return False
        self._last_step = steps
        self._last_time = float(self.sim.time)
        self._source.grab(len(self._steps))
        self._steps.append(steps + self._step_offset)
        self._times.append(self._last_time + self._time_offset)
        self._starts.append(self._episode_start)
        self.records += 1
        if len(self._steps) >= FLUSH_RECORDS:
            self.flush()
        return True

    def step(self, *args: Any, **kwargs: Any) -> bool:
        """``sim.step(*args, **kwargs)``, then :meth:`record`."""
        self.sim.step(*args, **kwargs)
        return self.record()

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
        pos, att, wind, sig = self._source.stack(n)
        pos, att = pos.astype(np.float32), att.astype(np.float32)
        wind = wind.astype(np.float32)
        for j, i in enumerate(self.aircraft):
            rec.send_columns(
                f"world/aircraft/{i}",
                indexes=indexes,
                columns=rr.Transform3D.columns(translation=pos[:, j], quaternion=att[:, j]),
            )
            if not self._source.fleet:
                rec.send_columns(
                    f"world/wind/{i}",
                    indexes=indexes,
                    columns=rr.Arrows3D.columns(
                        origins=pos[:, j], vectors=wind[:, j] * WIND_ARROW_M_PER_MS
                    ),
                )
            track = self._tracks[j]
            first = track.n
            track.add(pos[:, j])
            rec.send_columns(
                f"world/trail/{i}",
                indexes=indexes,
                columns=[self._strips_column(track.trails(first, self._starts))],
            )
            if self.forces:
                self._send_forces(j, i, indexes)
            for unit, cols in self._groups:
                rec.send_columns(
                    signal_entity(i, unit),
                    indexes=indexes,
                    columns=rr.Scalars.columns(scalars=sig[:, j, cols].reshape(-1)).partition(
                        [len(cols)] * n
                    ),
                )
        self._reset_buffers()

    def _strips_column(self, strips: list[np.ndarray]) -> Any:
        """A ``LineStrips3D:strips`` column of one strip per row, built as one arrow array: rerun's
        own conversion converts strip by strip, about 15 µs each."""
        import pyarrow as pa  # type: ignore[import-untyped,unused-ignore]

        rr = self._rr
        if self._strips_type is None:
            probe = rr.LineStrips3D.columns(strips=[np.zeros((2, 3), np.float32)])
            column = list(probe)[0]
            self._strips_descriptor = column.component_descriptor()
            self._strips_type = column.component_batch.as_arrow_array().type
        t = self._strips_type
        lengths = np.fromiter((len(x) for x in strips), np.int32, len(strips))
        offsets = np.concatenate([[0], np.cumsum(lengths)]).astype(np.int32)
        flat = np.concatenate(strips).astype(np.float32).reshape(-1)
        points = pa.FixedSizeListArray.from_arrays(pa.array(flat), type=t.value_type)
        strip_list = pa.ListArray.from_arrays(pa.array(offsets), points, type=t)
        return rr.ComponentColumn(self._strips_descriptor, _ArrowBatch(strip_list))

    def _send_forces(self, j: int, i: int, indexes: list[Any]) -> None:
        """The force arrows of aircraft ``i`` (``j``-th recorded), all buffered records at once."""
        rr = self._rr
        arrows, counts = self._source.arrows(len(self._steps), j)
        self.stream.send_columns(
            f"world/forces/{i}",
            indexes=indexes,
            columns=rr.Arrows3D.columns(
                origins=arrows[:, 0:3], vectors=arrows[:, 3:6], colors=arrows[:, 6:10]
            ).partition(counts),
        )

    def close(self) -> None:
        """Send what is buffered, write each aircraft's whole track, and flush the stream."""
        if self._closed:
            return
        self.flush()
        rr, rec = self._rr, self.stream
        for j, i in enumerate(self.aircraft):
            rec.log(
                f"world/track/{i}",
                rr.LineStrips3D(self._tracks[j].episodes(), colors=[TRAIL_RGB]),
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
