"""``FixedWingEnv``: one aircraft on one ``pfc.Sim``, any task of :mod:`pfc.gym.tasks`.

The agent flies at 10 Hz: ``frame_skip`` = 12 steps of 1/120 s per action.

Action (float32, [-1, 1]^4): pitch, roll, yaw and throttle, as offsets from the trim of steady
level flight at the start airspeed and altitude (:func:`controls_of`). Action 0 holds the trim's
controls (its elevator, its aileron and rudder against the propeller's torque and swirl, its
throttle), so a zero policy flies about straight and level; +1 and -1 are the ends of each
control's range (-1..1, the throttle 0..1), so no authority is lost. The flaps and brakes stay
at 0.

Each episode starts trimmed in level flight, engine at the trim RPM (:mod:`pfc.gym.tasks`): the
env places the aircraft with ``Sim.set_state``, gives it the episode's own wind with
``Sim.set_wind`` when the task draws one, and trims it with ``Sim.trim``.

Seeding: ``reset(seed=s)`` seeds the env's generator (gymnasium's ``np_random(s)``), which draws
each episode's start. It also gives the aircraft the gust phase of ``pfc.Sim(seed=s)``; gusts
only blow when there is a wind. A reset without a seed goes on with the same generator and gust
phase.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import gymnasium
import numpy as np
from gymnasium import spaces

import pfc

from .registry import task_class
from .rendering import FRAME_SIZE, RENDER_MODES, Renderer
from .tasks import ACTION_AXES, Flight, HeadingHold, Task

#: The action axes of HeadingHold and Waypoints: pitch, roll, yaw, throttle (a task's
#: ``action_names``; Landing adds ``brakes``).
ACTION_NAMES = ACTION_AXES
#: The range of each action axis's control: pitch, roll, yaw -1..1, throttle and brakes 0..1.
AXIS_RANGE = {
    "pitch": (-1.0, 1.0),
    "roll": (-1.0, 1.0),
    "yaw": (-1.0, 1.0),
    "throttle": (0.0, 1.0),
    "brakes": (0.0, 1.0),
}
#: The ``pfc.CONTROL_COLUMNS`` an axis drives: ``brakes`` is both toe brakes, the others their own.
AXIS_COLUMNS = {"brakes": ("brake_left", "brake_right")}


@dataclass(frozen=True)
class Axes:
    """A task's action axes: their names, each control's range, and the ``pfc.CONTROL_COLUMNS``
    positions they write (``source[k]`` of the action goes to column ``target[k]``)."""

    names: tuple[str, ...]
    low: np.ndarray
    high: np.ndarray
    source: np.ndarray
    target: np.ndarray

    @classmethod
    def of(cls, names: tuple[str, ...]) -> Axes:
        cols = {name: k for k, name in enumerate(pfc.CONTROL_COLUMNS)}
        pairs = [(k, cols[c]) for k, n in enumerate(names) for c in AXIS_COLUMNS.get(n, (n,))]
        return cls(
            names,
            np.array([AXIS_RANGE[n][0] for n in names]),
            np.array([AXIS_RANGE[n][1] for n in names]),
            np.array([p[0] for p in pairs]),
            np.array([p[1] for p in pairs]),
        )

    def describe(self) -> str:
        """The axes for an error message: ``pitch, roll, yaw, throttle in [-1, 1]``."""
        return f"{', '.join(self.names)} in [-1, 1]"


def _action(action: Any, axes: Axes) -> np.ndarray:
    """An action as one float64 per axis clipped to [-1, 1], or ``pfc.ArgumentError`` naming
    ``action``.

    The length the action claims is checked before numpy reads it, so a sequence that claims
    10**12 items is refused instead of converted."""
    n = len(axes.names)
    try:
        claimed: int | None = len(action)
    except TypeError:
        claimed = None
    a = None
    if claimed in (None, n):
        try:
            a = np.asarray(action, dtype=np.float64)
        except (TypeError, ValueError):
            pass
    if a is None or a.shape != (n,):
        shape = a.shape if a is not None else getattr(action, "shape", None)
        kind = type(action).__name__
        got = f"shape {shape}" if shape is not None else f"a {kind} of length {claimed}"
        e = pfc.ArgumentError(f"action: expected {n} floats ({axes.describe()}), got {got}")
        e.argument = "action"
        raise e
    return np.clip(a, -1.0, 1.0)


#: The range of the four flight axes' controls: pitch, roll, yaw (-1..1) and throttle (0..1).
CONTROL_LOW = np.array([-1.0, -1.0, -1.0, 0.0])
CONTROL_HIGH = np.array([1.0, 1.0, 1.0, 1.0])


@dataclass(frozen=True)
class LevelTrim:
    """Steady level flight at the start: its pitch attitude (deg) and the four controls that hold
    it (pitch, roll, yaw, throttle: ``Trim``'s ``pitch``, ``roll``, ``yaw``, ``throttle``)."""

    pitch_deg: float
    controls: np.ndarray
    #: The aircraft's body height over the runway when parked, m (the tasks' ``gear_height``).
    gear_height: float = 0.0
    #: The ``Trim`` itself.
    trim: Any = None

    @classmethod
    def solve(cls, aircraft: Any, airspeed: float, altitude: float) -> LevelTrim:
        """The trim at ``airspeed`` m/s and ``altitude`` m, solved on a throwaway ``Sim`` (the
        solver a Fleet's ``trim`` uses)."""
        sim = pfc.Sim(aircraft)
        parked = float(sim.state["position"][1])
        t = sim.trim(airspeed=airspeed, altitude=altitude)
        return cls(float(t["pitch_deg"]), trim_controls(t), parked, t)


def trim_controls(t: Any, axes: Axes | None = None) -> np.ndarray:
    """The controls of a ``Trim`` on the action axes (pitch, roll, yaw, throttle by default),
    float64, within each control's range: what action 0 holds. A trim has its brakes off."""
    names = axes.names if axes is not None else ACTION_NAMES
    c = np.array([t[n] if n != "brakes" else 0.0 for n in names], dtype=np.float64)
    return np.clip(c, [AXIS_RANGE[n][0] for n in names], [AXIS_RANGE[n][1] for n in names])


def controls_of(
    a: np.ndarray, trim: np.ndarray, low: np.ndarray = CONTROL_LOW, high: np.ndarray = CONTROL_HIGH
) -> np.ndarray:
    """The controls (float64, ``[..., 4]``) of actions ``a`` (``[..., 4]`` in [-1, 1]) about the
    ``trim`` controls (``[4]``, or one row per action): ``trim + a (high - trim)`` for ``a >= 0`` and ``trim + a (trim -
    low)`` below, with ``low``/``high`` each control's range (``CONTROL_LOW``, ``CONTROL_HIGH``
    for the four flight axes; a task with other axes passes its ``Axes``' ranges).
    Action 0 is the trim, +1 the top of the range and -1 the bottom. Element by element, so one
    row comes out the same alone or among others."""
    span = np.where(a >= 0.0, high - trim, trim - low)
    out: np.ndarray = trim + a * span
    return out


def _first(v: float | np.ndarray) -> float:
    """One float, or the first of ``[K]`` (the one row of a single env)."""
    return float(np.asarray(v, dtype=np.float64).reshape(-1)[0])


def scalar_info(info: dict[str, np.ndarray], time: float) -> dict[str, Any]:
    """Row 0 of a task's info arrays as Python values, with the episode ``time`` (s)."""
    out: dict[str, Any] = {k: v[0].item() for k, v in info.items()}
    out["time"] = time
    return out


class FixedWingEnv(gymnasium.Env[np.ndarray, np.ndarray]):
    """One aircraft flying ``task`` (``"HeadingHold"`` by default; see :mod:`pfc.gym.tasks`).

    ``airspeed`` (m/s) and ``altitude`` (m) are the start. ``min_altitude`` (m) ends an episode.
    ``wind`` is a constant vector (m/s, world frame). ``max_crosswind`` (m/s, 0 by default) gives
    each episode a random crosswind of up to that speed across its start heading, on top of
    ``wind``. ``start_trimmed=False`` starts each episode with the engine at rest instead of
    trimmed (:mod:`pfc.gym.tasks`). The episode length is set by the registry's
    ``max_episode_steps`` (gymnasium's ``TimeLimit``).

    ``render_mode``: None, ``"rgb_array"`` (``render()`` returns a chase-view frame of
    ``render_size`` = (height, width) pixels) or ``"rerun"`` (every reset and step recorded to
    ``rerun_path``, or to a spawned viewer); see :mod:`pfc.gym.rendering`.
    """

    metadata = {"render_modes": RENDER_MODES, "render_fps": 10}

    def __init__(
        self,
        aircraft: str = "trainer",
        *,
        task: str | type[Task] = HeadingHold,
        airspeed: float = 50.0,
        altitude: float = 1000.0,
        frame_skip: int = 12,
        min_altitude: float = 100.0,
        wind: tuple[float, float, float] | None = None,
        max_crosswind: float | None = None,
        start_trimmed: bool = True,
        render_mode: str | None = None,
        render_size: tuple[int, int] = FRAME_SIZE,
        rerun_path: str | None = None,
    ) -> None:
        super().__init__()
        self.sim = pfc.Sim(aircraft, wind=wind)
        self.task = task_class(task)(
            1, altitude=altitude, min_altitude=min_altitude, max_crosswind=max_crosswind
        )
        self.airspeed = airspeed
        self.altitude = altitude
        self.frame_skip = frame_skip
        self.min_altitude = min_altitude
        self.wind = wind
        self.start_trimmed = bool(start_trimmed)
        self.trim = LevelTrim.solve(aircraft, airspeed, altitude)
        self.task.gear_height = self.trim.gear_height
        #: The controls action 0 holds this episode: its start trim's (or the level trim's).
        self.steps = 0
        self.axes = Axes.of(self.task.action_names)
        self._shape = (len(self.axes.names),)
        self._low, self._high = self.axes.low.tolist(), self.axes.high.tolist()
        self.zero = trim_controls(self.trim.trim, self.axes)
        self.action_space = spaces.Box(-1.0, 1.0, shape=(len(self.axes.names),), dtype=np.float32)
        self.observation_space = spaces.Box(
            self.task.observation_low, self.task.observation_high, dtype=np.float32
        )
        #: One frame per action: real time in a video.
        self.metadata = {**self.metadata, "render_fps": 1.0 / (frame_skip * self.sim.dt)}
        self._renderer = Renderer(
            render_mode, self.sim, self.task, size=render_size, rerun_path=rerun_path
        )
        self.render_mode = self._renderer.mode

    @property
    def target_heading(self) -> float:
        """The HeadingHold target, deg (0 for the other tasks)."""
        t = getattr(self.task, "target_heading", None)
        return float(t[0]) if t is not None else 0.0

    def _flight(self) -> Flight:
        return Flight.of_sim(self.sim, self.task.signals, self.task.uses_contacts)

    def _controls(self, action: Any) -> list[float]:
        """The controls of ``action`` on the action axes (:func:`controls_of`), as Python floats.

        One row of float64 arithmetic in Python gives the same bits as numpy's (each ``+`` and
        ``*`` rounds once in both), and costs about 1 µs where ``_action`` and ``controls_of``
        on a one-row array cost about 6. Anything but a float array of the right shape goes
        through ``_action``, which checks it and names what is wrong."""
        if not (
            isinstance(action, np.ndarray) and action.shape == self._shape and action.dtype.kind == "f"
        ):
            action = _action(action, self.axes)
        out = []
        for a, t, lo, hi in zip(action.tolist(), self.zero.tolist(), self._low, self._high):
            a = min(max(a, -1.0), 1.0)  # np.clip's result, NaN kept: max(nan, -1.0) is nan
            out.append(t + a * ((hi - t) if a >= 0.0 else (t - lo)))
        return out

    def _time(self) -> float:
        return self.steps * self.frame_skip * self.sim.dt

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        if seed is not None:
            self.sim.reset(seed=seed)
        else:
            self.sim.reset()
        ep = self.task.draw(self.np_random)
        start = self.task.start(
            [ep],
            trimmed=self.start_trimmed,
            pitch_deg=self.trim.pitch_deg,
            airspeed=self.airspeed,
            wind=self.wind,
        )
        self.sim.set_state(**{k: v[0] for k, v in start.state.items()})
        if start.winds is not None:
            self.sim.set_wind(start.winds[0])
        self.zero = trim_controls(self.trim.trim, self.axes)
        if start.trim is not None:
            kw = start.trim
            t = self.sim.trim(
                airspeed=_first(kw["airspeed"]),
                altitude=_first(kw["altitude"]),
                flight_path_deg=_first(kw.get("flight_path_deg", 0.0)),
            )
            self.zero = trim_controls(t, self.axes)
        flight = self._flight()
        self.task.begin(np.array([0]), [ep], flight)
        self.steps = 0
        self._renderer.after_step()
        return self.task.observe(flight)[0], scalar_info(self.task.info(), 0.0)

    def step(
        self, action: np.ndarray
    ) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        v = dict(zip(self.axes.names, self._controls(action)))
        self.sim.set_controls(
            pitch=v["pitch"],
            roll=v["roll"],
            yaw=v["yaw"],
            throttle=v["throttle"],
            brakes=v.get("brakes"),
        )
        self.sim.step(self.frame_skip)
        self.steps += 1
        flight = self._flight()
        obs = self.task.observe(flight)
        reward, terminated, info = self.task.evaluate(flight, obs)
        self._renderer.after_step()
        return obs[0], float(reward[0]), bool(terminated[0]), False, scalar_info(info, self._time())

    def render(self) -> Any:
        """The chase-view frame (``render_mode="rgb_array"``), uint8 ``[H, W, 3]``; None
        otherwise (``"rerun"`` sends what it buffered)."""
        return self._renderer.render()

    def close(self) -> None:
        self._renderer.close()
        super().close()
