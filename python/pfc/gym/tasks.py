"""The tasks of ``pfc.gym``: what the agent sees, what it is paid, when an episode ends.

A task is one class that works on N aircraft at once. The single env (``FixedWingEnv``, one
``pfc.Sim``) and the vector env (``FixedWingVectorEnv``, one ``pfc.Fleet``) run the same task
code, on arrays of 1 and of N rows. That is what makes sub-env ``i`` of the vector env match the
single env seeded the same, bit for bit: the same draws from the same generator, the same float32
inputs, the same numpy expressions.

A task has four parts:

- **The start**: :meth:`Task.draw` draws the episode's random parameters from one sub-env's
  ``numpy.random.Generator``; :meth:`Task.start_state`, :meth:`Task.start_winds` and
  :meth:`Task.start_trim` turn them into the aircraft's place, its own wind and its trim
  (:meth:`Task.start` puts the three together).
  They run once per starting episode. This is the only place that loops over environments, and
  only over those that start.
- **The observation** (:meth:`Task.observe`): float32 ``[N, D]`` from the signals and states of all
  aircraft.
- **The outcome of a step** (:meth:`Task.evaluate`): rewards, terminations and per-env info arrays.
- **The bounds**: ``observation_names``, ``observation_low`` and ``observation_high``.

Every episode starts trimmed. The aircraft is placed at ``altitude`` m, at a random point within
``START_SPREAD_M`` of the origin, on a random heading (:func:`start_rows`). With
``max_crosswind`` above 0 it gets a steady wind of its own across that heading, uniform in
±``max_crosswind`` m/s (:meth:`Task.start_winds`, on top of the env's constant ``wind``). Then it
is trimmed in level flight at ``airspeed`` m/s there, keeping its heading
(:meth:`Task.start_trim`): the trim's pitch attitude and controls, wings level on a symmetric
aircraft, no rotation, the engine already at the trim RPM, and a ground velocity of the trim's
air velocity plus the whole steady wind. The vector env does it for the sub-envs that start, and
only them, with ``Fleet.reset(indices)``, ``Fleet.set_state``, ``Fleet.set_wind`` and
``Fleet.trim(indices=)``; the single env makes the same calls on its ``Sim``, so the two stay
equal.

An env made with ``start_trimmed=False`` starts the way episodes started before the trim of a
few aircraft existed: at the trim's pitch attitude, moving at ``airspeed`` plus the steady wind
along the heading, with no rotation, but with the engine at rest; it spools up under the agent's
throttle (0 to 50 % throttle takes about 1 s on the trainer). The zero policy then loses height
at first, which leaves a learner more to gain (``examples/python/train_es.py``).

The frames are pfc's: world +Y up, heading 0 along -Z and 90 along +X. Quaternions are
``(x, y, z, w)``, body to world. Body +X is right, +Y up, -Z forward.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

import pfc

#: How far from the origin an episode may start, m (x and z each uniform in ±this).
START_SPREAD_M = 1000.0
#: Largest angle between the start heading and the target heading, deg.
MAX_TURN_DEG = 90.0
#: Bounds of the guards (docs/model.md §7): airspeed 400 m/s = 1440 km/h, speed 600 m/s,
#: rotation 40 rad/s.
MAX_AIRSPEED_KMH = 1440.0
MAX_SPEED_MS = 600.0
MAX_RATE_RADS = 40.0
#: Bound of an altitude or distance column, m.
MAX_DISTANCE_M = 1.0e5
#: Largest ``max_crosswind`` a task takes, m/s (pfc's steady-wind limit, docs/model.md §6).
MAX_CROSSWIND_MS = 400.0

#: The action axes of a task unless it says otherwise: pitch, roll, yaw, throttle.
ACTION_AXES = ("pitch", "roll", "yaw", "throttle")

_COL = {name: k for k, name in enumerate(pfc.OBSERVATION_COLUMNS)}


def _columns(*names: str) -> slice:
    """The slice of ``pfc.OBSERVATION_COLUMNS`` that holds ``names``, in order (a slice is a
    view, where a list of columns would copy)."""
    first = _COL[names[0]]
    assert [_COL[n] for n in names] == list(range(first, first + len(names))), names
    return slice(first, first + len(names))


_POS = _columns("x", "y", "z")
_QUAT = _columns("qx", "qy", "qz", "qw")
_RATE = _columns("wx", "wy", "wz")


@dataclass
class Flight:
    """What a task reads, for N aircraft: the arrays of a ``pfc.Fleet``.

    ``signals`` maps a signal name to float32 ``[N]`` (``Fleet.signals``), and ``observations`` is
    float32 ``[N, 13]`` in ``pfc.OBSERVATION_COLUMNS`` order (``Fleet.observations``).
    """

    signals: Mapping[str, np.ndarray]
    observations: np.ndarray
    #: ``Fleet.contacts`` (arrays ``[N]`` or ``[N, wheels]``), read each step for a task with
    #: ``uses_contacts``; None for the others.
    contacts: Mapping[str, Any] | None = None

    @classmethod
    def of_sim(cls, sim: pfc.Sim, names: tuple[str, ...], contacts: bool = False) -> Flight:
        """The same arrays for the one aircraft of ``sim``, one row each (and its contacts in
        ``Fleet.contacts``'s layout when ``contacts``).

        The Sim reports float32 values as Python floats, so converting them back is exact.
        """
        s = sim.signals
        st = sim.state
        parts = [st["position"], st["velocity"], st["attitude"], st["angular_velocity"]]
        obs = np.concatenate(parts, dtype=np.float32).reshape(1, -1)
        values = np.array([s[k] for k in names], dtype=np.float32)[:, np.newaxis]
        return cls(dict(zip(names, values)), obs, contact_rows(sim) if contacts else None)


def contact_rows(sim: pfc.Sim) -> dict[str, np.ndarray]:
    """``sim.contacts`` as one row of ``Fleet.contacts``'s arrays (NaN touchdown columns before a
    touchdown), so that a task reads a Sim and a Fleet the same way."""
    c = sim.contacts
    td = c["touchdown"]
    nan = float("nan")
    return {
        "wheels": np.array([c["wheels"]], dtype=bool),
        "other": np.array([c["other"]]),
        "weight_on_wheels": np.array([c["weight_on_wheels"]]),
        "on_ground": np.array([c["on_ground"]]),
        "load_factor": np.array([c["load_factor"]], dtype=np.float32),
        "touchdown_sink_rate": np.array([td["sink_rate"] if td else nan], dtype=np.float32),
        "touchdown_ground_speed": np.array([td["ground_speed"] if td else nan], dtype=np.float32),
        "touchdown_time": np.array([td["time"] if td else nan]),
        "crashed": np.array([c["crashed"]]),
    }


@dataclass
class Start:
    """How K episodes start (:meth:`Task.start`): the ``set_state`` arguments, each aircraft's
    own wind (``[K, 3]`` m/s for ``set_wind``, or None) and the keyword arguments of ``trim``
    (``airspeed`` and ``altitude``, each one float or ``[K]``, and a task's ``flight_path_deg``;
    None for a start without a trim)."""

    state: dict[str, np.ndarray]
    winds: np.ndarray | None
    trim: dict[str, Any] | None


def start_rows(
    headings_deg: np.ndarray,
    positions: np.ndarray,
    *,
    pitch_deg: float = 0.0,
    airspeed: float | None = None,
    winds: np.ndarray | None = None,
) -> dict[str, np.ndarray]:
    """The ``set_state`` arguments that place K starting aircraft (see the module docs).

    ``headings_deg`` is ``[K]`` and ``positions`` is ``[K, 3]`` (m). The result holds
    ``position`` and ``attitude`` (the heading, ``pitch_deg``, wings level): all a trimmed start
    needs, as the trim that follows keeps the position (at the trim's altitude) and the heading
    and sets the rest. For a start without a trim, ``airspeed`` (m/s) adds ``velocity``, the
    airspeed along the heading plus ``winds[r]`` (m/s, ``[K, 3]``; calm when None), and
    ``angular_velocity`` (zero). It is computed row by row with ``math`` and ``pfc.attitude``,
    so one row comes out the same whether it is computed alone or with others.
    """
    k = len(headings_deg)
    att = np.empty((k, 4))
    vel = np.empty((k, 3))
    for r in range(k):
        h = float(headings_deg[r])
        att[r] = pfc.attitude(h, pitch_deg, 0.0)
        if airspeed is not None:
            w = winds[r] if winds is not None else (0.0, 0.0, 0.0)
            rad = math.radians(h)
            vel[r] = (airspeed * math.sin(rad) + w[0], w[1], -airspeed * math.cos(rad) + w[2])
    out = {"position": np.asarray(positions, dtype=np.float64).reshape(k, 3), "attitude": att}
    if airspeed is not None:
        out["velocity"] = vel
        out["angular_velocity"] = np.zeros((k, 3))
    return out


def ground_winds(
    wind: tuple[float, float, float] | None, own: np.ndarray | None, k: int
) -> np.ndarray:
    """The steady wind of K starting aircraft, m/s ``[K, 3]``: the env's constant ``wind`` plus
    each one's own (``Task.start_winds``), for the ground velocity of a start without a trim."""
    total = np.tile(np.asarray(wind if wind is not None else (0.0, 0.0, 0.0), float), (k, 1))
    return total if own is None else total + own


def crosswind(heading_deg: float, speed: float) -> tuple[float, float, float]:
    """A horizontal wind of ``speed`` m/s across ``heading_deg``, world frame: toward the
    aircraft's right for a positive speed (from its left), toward its left for a negative one."""
    rad = math.radians(heading_deg)
    # Heading h points along (sin h, 0, -cos h); its right along (cos h, 0, sin h).
    return (speed * math.cos(rad), 0.0, speed * math.sin(rad))


def wrap180(deg: np.ndarray) -> np.ndarray:
    """Angles in degrees brought into [-180, 180)."""
    return np.mod(deg + 180.0, 360.0) - 180.0


def body_frame(vectors: np.ndarray, quats: np.ndarray) -> np.ndarray:
    """World vectors ``[N, 3]`` seen in the body frame of attitudes ``[N, 4]`` (x, y, z, w).

    It rotates by the inverse of the attitude: ``v' = v + w t + u × t`` with ``u = -q_xyz`` and
    ``t = 2 u × v`` (float64).
    """
    u = -quats[:, :3].astype(np.float64)
    w = quats[:, 3:4].astype(np.float64)
    t = 2.0 * cross(u, vectors)
    return vectors + w * t + cross(u, t)


def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The cross products of rows ``[N, 3]`` by rows ``[N, 3]`` (float64): ``np.cross``'s own
    expressions (``a1 b2 - a2 b1``, ...) written out, so the same bits. ``np.cross`` spends
    about 15 µs a call moving axes about, which on the single env's one row was an eighth of a
    Waypoints step; this takes about 5."""
    a0, a1, a2 = a[:, 0], a[:, 1], a[:, 2]
    b0, b1, b2 = b[:, 0], b[:, 1], b[:, 2]
    out = np.empty(a.shape)
    out[:, 0] = a1 * b2 - a2 * b1
    out[:, 1] = a2 * b0 - a0 * b2
    out[:, 2] = a0 * b1 - a1 * b0
    return out


def dot3(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The dot products of rows ``[N, 3]``: ``np.add.reduce``, which is what ``np.sum(a * b,
    axis=1)`` calls (the same bits) without ``np.sum``'s Python wrapper (about 1 µs a call)."""
    out: np.ndarray = np.add.reduce(a * b, axis=1)
    return out


def norm3(v: np.ndarray) -> np.ndarray:
    """The lengths of rows ``[N, 3]``, m: ``sqrt(dot3(v, v))``."""
    out: np.ndarray = np.sqrt(dot3(v, v))
    return out


class Task:
    """A task over N aircraft (see the module docs); one subclass per task."""

    #: The gymnasium id, "pfc/<Name>-v0".
    env_id: ClassVar[str]
    #: Episode length in actions when the registry does not set it (truncation).
    max_episode_steps: ClassVar[int]
    #: The signals the task reads.
    signals: ClassVar[tuple[str, ...]]
    #: The action's axes, in order (``pfc.gym.env.AXIS_RANGE`` has their ranges).
    action_names: ClassVar[tuple[str, ...]] = ACTION_AXES
    #: Whether it reads ``Flight.contacts`` (the envs then fetch them every step).
    uses_contacts: ClassVar[bool] = False
    observation_names: ClassVar[tuple[str, ...]]
    observation_low: ClassVar[np.ndarray]
    observation_high: ClassVar[np.ndarray]

    def __init__(
        self,
        n: int,
        *,
        altitude: float,
        min_altitude: float,
        max_crosswind: float | None = None,
    ) -> None:
        if max_crosswind is None:
            max_crosswind = 0.0
        speed_like = isinstance(max_crosswind, (int, float, np.integer, np.floating))
        if isinstance(max_crosswind, bool) or not (
            speed_like and 0.0 <= float(max_crosswind) <= MAX_CROSSWIND_MS
        ):
            e = pfc.ArgumentError(
                f"max_crosswind: must be a speed in [0, {MAX_CROSSWIND_MS}] m/s, got {max_crosswind!r}"
            )
            e.argument = "max_crosswind"
            raise e
        self.n = n
        self.altitude = altitude
        self.min_altitude = min_altitude
        #: The aircraft's body height over the runway when parked, m (the envs set it).
        self.gear_height = 0.0
        #: Largest crosswind of an episode, m/s (0: none is drawn).
        self.max_crosswind = float(max_crosswind)

    def draw(self, rng: np.random.Generator) -> dict[str, Any]:
        """One episode's parameters, from one sub-env's generator. Always ``heading`` (deg) and
        ``position`` (m, 3); with ``max_crosswind`` above 0 also ``crosswind`` (m/s, positive
        toward the right of the start heading, :func:`crosswind`), drawn last. A task adds its
        own after these."""
        heading = float(rng.uniform(0.0, 360.0))
        x, z = (float(v) for v in rng.uniform(-START_SPREAD_M, START_SPREAD_M, size=2))
        ep: dict[str, Any] = {"heading": heading, "position": (x, self.altitude, z)}
        self.draw_crosswind(rng, ep)
        return ep

    def draw_crosswind(self, rng: np.random.Generator, ep: dict[str, Any]) -> None:
        """With ``max_crosswind`` above 0, draw episode ``ep``'s ``crosswind`` (m/s, uniform in
        ±``max_crosswind``, across its ``heading``) from ``rng``; nothing otherwise."""
        if self.max_crosswind > 0.0:
            ep["crosswind"] = float(rng.uniform(-self.max_crosswind, self.max_crosswind))

    def start_state(
        self,
        episodes: list[dict[str, Any]],
        *,
        pitch_deg: float = 0.0,
        airspeed: float | None = None,
        winds: np.ndarray | None = None,
    ) -> dict[str, np.ndarray]:
        """The ``set_state`` arguments that place the aircraft of ``episodes`` (K of them): each
        one's ``position`` and ``heading``, and for a start without a trim its ``pitch_deg``,
        ``airspeed`` and ``winds`` (:func:`start_rows`). A task that starts another way (on a
        glide path, say) overrides this."""
        return start_rows(
            np.array([ep["heading"] for ep in episodes]),
            np.array([ep["position"] for ep in episodes]),
            pitch_deg=pitch_deg,
            airspeed=airspeed,
            winds=winds,
        )

    def start_winds(self, episodes: list[dict[str, Any]]) -> np.ndarray | None:
        """Each starting aircraft's own steady wind, float64 ``[K, 3]`` m/s (``Fleet.set_wind``),
        or None when the task draws none (``max_crosswind`` 0): the ``crosswind`` across each
        start heading."""
        if self.max_crosswind <= 0.0:
            return None
        return np.array([crosswind(ep["heading"], ep["crosswind"]) for ep in episodes])

    def start_trim(self, episodes: list[dict[str, Any]], airspeed: float) -> dict[str, Any]:
        """The ``trim`` keyword arguments of the starting aircraft: the ``airspeed`` (m/s) and
        ``altitude`` (m) each is trimmed at, one float for all or ``[K]`` (``Fleet.trim``). Level
        flight at the env's ``airspeed`` and the task's ``altitude`` by default."""
        return {"airspeed": airspeed, "altitude": self.altitude}

    def start(
        self,
        episodes: list[dict[str, Any]],
        *,
        trimmed: bool,
        pitch_deg: float,
        airspeed: float,
        wind: tuple[float, float, float] | None,
    ) -> Start:
        """How the episodes ``episodes`` start, for the single env and the vector env alike (see
        the module docs): trimmed, or (``trimmed=False``) at the trim's ``pitch_deg`` moving at
        ``airspeed`` m/s plus the env's ``wind`` and each one's own, engine at rest."""
        winds = self.start_winds(episodes)
        if trimmed:
            return Start(self.start_state(episodes), winds, self.start_trim(episodes, airspeed))
        state = self.start_state(
            episodes,
            pitch_deg=pitch_deg,
            airspeed=airspeed,
            winds=ground_winds(wind, winds, len(episodes)),
        )
        return Start(state, winds, None)

    def begin(self, rows: np.ndarray, episodes: list[dict[str, Any]], flight: Flight) -> None:
        """Start the episodes ``episodes`` in ``rows`` (the aircraft are already placed)."""
        raise NotImplementedError

    def observe(self, flight: Flight, rows: Any = slice(None)) -> np.ndarray:
        """The observations of ``rows`` (all by default), float32 ``[K, D]``."""
        raise NotImplementedError

    def evaluate(
        self, flight: Flight, obs: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, dict[str, np.ndarray]]:
        """After a step of every aircraft: rewards (float64 ``[N]``), terminations (bool
        ``[N]``) and the info arrays (each ``[N]``). ``obs`` is what :meth:`observe` returned."""
        raise NotImplementedError

    def info(self, rows: Any = slice(None)) -> dict[str, np.ndarray]:
        """The info arrays of ``rows`` at the start of their episodes."""
        raise NotImplementedError

    def below_floor(self, flight: Flight) -> np.ndarray:
        """Which aircraft are below ``min_altitude`` m (an ended episode)."""
        return flight.signals["altitude"] < self.min_altitude


def _bounds(high: list[float], nonneg: tuple[int, ...]) -> tuple[np.ndarray, np.ndarray]:
    hi = np.array(high, dtype=np.float32)
    lo = -hi
    lo[list(nonneg)] = 0.0
    return lo, hi


class HeadingHold(Task):
    """``pfc/HeadingHold-v0``: hold the start altitude and turn to a target heading.

    - Start: see the module docs (trimmed, and with a crosswind of up to ``max_crosswind`` m/s
      across the start heading when the env is made with one). The target heading is the start
      heading plus a uniform draw in ±``MAX_TURN_DEG``.
    - Observation: ``observation_names``, float32. The units are the signals' (km/h, m, m/s, deg,
      0..1 for ``RPM``) and rad/s for the world-frame angular velocity ``wx wy wz``.
      ``altitude_error`` is the altitude minus the target (m). ``heading_error`` is the target
      minus the heading, in [-180, 180) deg.
    - Reward per action: ``1 - min(|altitude_error| / 100, 1) - |heading_error| / 180 -
      |bank| / 360``. It is at most 1.
    - Terminated below ``min_altitude``. Truncated after ``max_episode_steps`` actions.
    - Success (``info["success"]``, at every step): |heading error| < 10° and |altitude error|
      < 30 m.
    """

    env_id = "pfc/HeadingHold-v0"
    max_episode_steps = 600
    signals = (
        "airspeed",
        "altitude",
        "climbRate",
        "pitch",
        "bank",
        "heading",
        "angleOfAttack",
        "sideslip",
        "RPM",
    )
    observation_names = (
        "airspeed",
        "altitude_error",
        "climbRate",
        "pitch",
        "bank",
        "heading_error",
        "angleOfAttack",
        "sideslip",
        "RPM",
        "wx",
        "wy",
        "wz",
    )
    observation_low, observation_high = _bounds(
        [MAX_AIRSPEED_KMH, MAX_DISTANCE_M, MAX_SPEED_MS, 90.0, 180.0, 180.0, 180.0, 90.0, 1.0]
        + [MAX_RATE_RADS] * 3,
        nonneg=(0, 8),
    )
    #: What counts as holding the target: |heading error| below this (deg) ...
    SUCCESS_HEADING_DEG = 10.0
    #: ... and |altitude error| below this (m).
    SUCCESS_ALTITUDE_M = 30.0

    def __init__(
        self,
        n: int,
        *,
        altitude: float,
        min_altitude: float,
        max_crosswind: float | None = None,
    ) -> None:
        super().__init__(
            n, altitude=altitude, min_altitude=min_altitude, max_crosswind=max_crosswind
        )
        #: The target heading of each sub-env, deg.
        self.target_heading = np.zeros(n)

    def draw(self, rng: np.random.Generator) -> dict[str, Any]:
        ep = super().draw(rng)
        turn = float(rng.uniform(-MAX_TURN_DEG, MAX_TURN_DEG))
        ep["target_heading"] = (ep["heading"] + turn) % 360.0
        return ep

    def begin(self, rows: np.ndarray, episodes: list[dict[str, Any]], flight: Flight) -> None:
        self.target_heading[rows] = [ep["target_heading"] for ep in episodes]

    def observe(self, flight: Flight, rows: Any = slice(None)) -> np.ndarray:
        s, o = flight.signals, flight.observations
        cols = [
            s["airspeed"][rows],
            s["altitude"][rows].astype(np.float64) - self.altitude,
            s["climbRate"][rows],
            s["pitch"][rows],
            s["bank"][rows],
            wrap180(self.target_heading[rows] - s["heading"][rows]),
            s["angleOfAttack"][rows],
            s["sideslip"][rows],
            s["RPM"][rows],
        ]
        out = np.empty((len(cols[0]), len(self.observation_names)), dtype=np.float32)
        for k, c in enumerate(cols):
            out[:, k] = c
        out[:, len(cols) :] = o[rows][:, _RATE]
        return out

    def evaluate(
        self, flight: Flight, obs: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, dict[str, np.ndarray]]:
        # One float64 copy of the three columns, not three (each numpy call costs ~1 µs, which
        # is most of the single env's one-row work).
        alt, head, bank = np.abs(obs[:, (1, 5, 4)].astype(np.float64)).T
        reward = 1.0 - np.minimum(alt / 100.0, 1.0) - head / 180.0 - bank / 360.0
        info = self.info()
        info["success"] = (head < self.SUCCESS_HEADING_DEG) & (alt < self.SUCCESS_ALTITUDE_M)
        return reward, self.below_floor(flight), info

    def info(self, rows: Any = slice(None)) -> dict[str, np.ndarray]:
        t = self.target_heading[rows]
        return {"target_heading": t.copy(), "success": np.zeros(len(t), dtype=bool)}


class Waypoints(Task):
    """``pfc/Waypoints-v0``: fly through a sequence of ``GATES`` random 3D gates.

    - Start: see the module docs. Gate 1 lies ``LEG_M`` ahead of the start, within
      ±``FIRST_LEG_TURN_DEG`` of the start heading. Each later gate lies ``LEG_M`` beyond the one
      before, turned by up to ±``LEG_TURN_DEG``. Each gate is up to ``LEG_CLIMB_M`` higher or
      lower than the one before, and never below ``min_altitude + GATE_FLOOR_M``.
    - A gate is passed when the straight path flown during one action comes within
      ``GATE_RADIUS_M`` of its centre. The gates must be passed in order.
    - Observation (float32): the next gate in the body frame (``gate_forward``, ``gate_right``,
      ``gate_up``, m) and its distance (m). Then ``airspeed`` (km/h), ``climbRate`` (m/s),
      ``pitch``, ``bank``, ``angleOfAttack``, ``sideslip`` (deg), ``RPM`` (0..1), ``wx wy wz``
      (rad/s, world frame) and ``gates_left`` (count).
    - Reward per action: the progress toward the gate that was next at the start of the action,
      in units of ``PROGRESS_SCALE_M`` (m), plus ``GATE_REWARD`` for each gate passed.
    - Terminated when every gate is passed (``info["success"]`` is then True) or below
      ``min_altitude``. Truncated after ``max_episode_steps`` actions.
    """

    env_id = "pfc/Waypoints-v0"
    max_episode_steps = 900
    GATES = 4
    LEG_M = (300.0, 600.0)
    FIRST_LEG_TURN_DEG = 30.0
    LEG_TURN_DEG = 45.0
    LEG_CLIMB_M = 50.0
    GATE_FLOOR_M = 200.0
    GATE_RADIUS_M = 30.0
    PROGRESS_SCALE_M = 10.0
    GATE_REWARD = 10.0

    signals = ("airspeed", "altitude", "climbRate", "pitch", "bank", "angleOfAttack", "sideslip", "RPM")
    observation_names = (
        "gate_forward",
        "gate_right",
        "gate_up",
        "gate_distance",
        "airspeed",
        "climbRate",
        "pitch",
        "bank",
        "angleOfAttack",
        "sideslip",
        "RPM",
        "wx",
        "wy",
        "wz",
        "gates_left",
    )
    observation_low, observation_high = _bounds(
        [MAX_DISTANCE_M] * 4
        + [MAX_AIRSPEED_KMH, MAX_SPEED_MS, 90.0, 180.0, 180.0, 90.0, 1.0]
        + [MAX_RATE_RADS] * 3
        + [float(GATES)],
        nonneg=(3, 4, 10, 14),
    )

    def __init__(
        self,
        n: int,
        *,
        altitude: float,
        min_altitude: float,
        max_crosswind: float | None = None,
    ) -> None:
        super().__init__(
            n, altitude=altitude, min_altitude=min_altitude, max_crosswind=max_crosswind
        )
        #: Gate centres of each sub-env, m, [N, GATES, 3]; then which is next, and where each
        #: aircraft was at the last decision.
        self.gates = np.zeros((n, self.GATES, 3))
        self.next_gate = np.zeros(n, dtype=np.int64)
        self.last_position = np.zeros((n, 3))

    def draw(self, rng: np.random.Generator) -> dict[str, Any]:
        ep = super().draw(rng)
        x, y, z = ep["position"]
        heading = ep["heading"] + float(rng.uniform(-self.FIRST_LEG_TURN_DEG, self.FIRST_LEG_TURN_DEG))
        floor = self.min_altitude + self.GATE_FLOOR_M
        gates = []
        for g in range(self.GATES):
            if g > 0:
                heading += float(rng.uniform(-self.LEG_TURN_DEG, self.LEG_TURN_DEG))
            leg = float(rng.uniform(*self.LEG_M))
            rad = math.radians(heading)
            x, z = x + leg * math.sin(rad), z - leg * math.cos(rad)
            y = max(y + float(rng.uniform(-self.LEG_CLIMB_M, self.LEG_CLIMB_M)), floor)
            gates.append((x, y, z))
        ep["gates"] = gates
        return ep

    def begin(self, rows: np.ndarray, episodes: list[dict[str, Any]], flight: Flight) -> None:
        self.gates[rows] = [ep["gates"] for ep in episodes]
        self.next_gate[rows] = 0
        self.last_position[rows] = flight.observations[rows][:, _POS]

    def _next_gate_vector(self, flight: Flight, rows: Any) -> np.ndarray:
        """The next gate minus the position, m (world), for ``rows``; the last gate once all
        are passed."""
        idx = np.minimum(self.next_gate[rows], self.GATES - 1)
        gates = self.gates[rows]
        target = gates[np.arange(len(idx)), idx]
        return target - flight.observations[rows][:, _POS].astype(np.float64)

    def observe(self, flight: Flight, rows: Any = slice(None)) -> np.ndarray:
        s, o = flight.signals, flight.observations
        o_rows = o[rows]
        d = self._next_gate_vector(flight, rows)
        b = body_frame(d, o_rows[:, _QUAT])
        out = np.empty((len(d), len(self.observation_names)), dtype=np.float32)
        out[:, 0] = -b[:, 2]
        out[:, 1] = b[:, 0]
        out[:, 2] = b[:, 1]
        out[:, 3] = norm3(d)
        for k, name in enumerate(("airspeed", "climbRate", "pitch", "bank", "angleOfAttack", "sideslip", "RPM")):
            out[:, 4 + k] = s[name][rows]
        out[:, 11:14] = o_rows[:, _RATE]
        out[:, 14] = self.GATES - self.next_gate[rows]
        return out

    def evaluate(
        self, flight: Flight, obs: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, dict[str, np.ndarray]]:
        everyone = np.arange(self.n)
        idx = np.minimum(self.next_gate, self.GATES - 1)
        gate = self.gates[everyone, idx]
        p0 = self.last_position
        p1 = flight.observations[:, _POS].astype(np.float64)
        to_gate = gate - p0
        before = norm3(to_gate)
        after = norm3(gate - p1)
        # The closest approach of the straight path p0 -> p1 to the gate.
        seg = p1 - p0
        length2 = dot3(seg, seg)
        along = np.clip(dot3(to_gate, seg) / np.maximum(length2, 1e-12), 0.0, 1.0)
        closest = p0 + along[:, np.newaxis] * seg
        passed = (norm3(gate - closest) <= self.GATE_RADIUS_M) & (self.next_gate < self.GATES)
        reward = (before - after) / self.PROGRESS_SCALE_M + self.GATE_REWARD * passed
        self.next_gate += passed
        self.last_position = p1
        success = self.next_gate >= self.GATES
        info = self.info()
        return reward, success | self.below_floor(flight), info

    def info(self, rows: Any = slice(None)) -> dict[str, np.ndarray]:
        passed = self.next_gate[rows]
        return {"gates_passed": passed.copy(), "success": passed >= self.GATES}
