"""``FixedWingVectorEnv``: N sub-envs of one task on one ``pfc.Fleet``, as a gymnasium VectorEnv.

(Or on a ``pfc.ray.RayFleet``, the same fleet spread over a Ray cluster: the ``backend``
argument, docs/scaling.md.)

One ``Fleet.step`` flies every aircraft for ``frame_skip`` steps, in Rust and on every core. The
task then computes the observations, rewards and terminations of all N at once with numpy
(:mod:`pfc.gym.tasks`). Python loops over sub-envs in one place only: drawing the start of the
episodes that begin (a few numbers from each one's generator).

**Seeding.** Sub-env ``i`` of ``reset(seed=s)`` is seeded ``s + i``, as in gymnasium's
``SyncVectorEnv``. Its generator is gymnasium's ``np_random(s + i)``, the one
``FixedWingEnv.reset(seed=s + i)`` makes. Its aircraft gets the gust phase of
``pfc.Sim(seed=s + i)`` (the Fleet's seeding rule). So sub-env ``i`` flies the same episodes as a
``FixedWingEnv`` reset with ``seed=s + i``, bit for bit, through every autoreset
(tests/python/test_vec_env.py). ``reset()`` without a seed goes on with the same generators.
The first reset without any seed picks ``s`` at random.

**Autoreset** (``metadata["autoreset_mode"]``, gymnasium's ``AutoresetMode``):

- ``NEXT_STEP`` (the default): the step after an episode ends resets that sub-env. It returns
  the first observation of the new episode, reward 0, and neither terminated nor truncated;
  its action is ignored.
- ``SAME_STEP``: the step that ends an episode resets that sub-env at once. It returns the new
  episode's first observation, with the last one in ``infos["final_obs"]`` and the last info in
  ``infos["final_info"]``. The SB3 adapter uses this mode.
- ``DISABLED``: the caller resets ended sub-envs with ``reset(options={"reset_mask": mask})``.

Only the sub-envs that start again are reset, through ``Fleet.reset(indices)``,
``Fleet.set_state``, ``Fleet.set_wind`` (when the task draws a wind) and
``Fleet.trim(indices=)``; the others fly on untouched. Each episode starts trimmed, engine at the
trim RPM (:mod:`pfc.gym.tasks`).

**Infos** are a dict of arrays, each with a boolean ``_key`` mask (gymnasium's layout). Every
step has ``time`` (the episode's time, s), ``success`` and the task's own keys.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
from gymnasium import spaces
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

import pfc

from .._args import argument_error, positive_int
from .env import Axes, LevelTrim, controls_of, trim_controls
from .registry import task_class
from .rendering import FRAME_SIZE, RENDER_MODES, Renderer
from .tasks import Flight, HeadingHold, Task

#: Largest seed the Fleet takes: sub-env seeds s .. s + N - 1 must fit in 64 bits.
SEED_LIMIT = 2**64


def _autoreset_mode(value: Any) -> AutoresetMode:
    if isinstance(value, AutoresetMode):
        return value
    for mode in AutoresetMode:
        if value in (mode.value, mode.name):
            return mode
    names = ", ".join(m.name for m in AutoresetMode)
    raise argument_error("autoreset_mode", f"must be one of {names}, got {value!r}")


class FixedWingVectorEnv(VectorEnv[np.ndarray, np.ndarray, np.ndarray]):
    """``num_envs`` aircraft flying ``task`` (see the module docs and :mod:`pfc.gym.tasks`).

    The arguments are those of ``FixedWingEnv`` (``max_crosswind`` and ``start_trimmed``
    included), plus ``max_episode_steps`` (truncation; the task's default when None),
    ``autoreset_mode`` and ``threads`` (the Fleet's). ``render_mode``, ``render_size`` and
    ``rerun_path`` are ``FixedWingEnv``'s, for the sub-envs ``render_envs`` (sub-env 0 by
    default): ``render()`` returns a tuple of their frames (:mod:`pfc.gym.rendering`).

    ``backend`` makes the fleet: ``backend(aircraft, num_envs, threads=threads, wind=wind)``,
    ``pfc.Fleet`` when None. ``functools.partial(pfc.ray.RayFleet, workers=4)`` flies the
    sub-envs on a Ray cluster, bit for bit as the local Fleet does (docs/scaling.md).
    """

    metadata = {
        "render_modes": RENDER_MODES,
        "render_fps": 10,
        "autoreset_mode": AutoresetMode.NEXT_STEP,
    }

    def __init__(
        self,
        num_envs: int = 1024,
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
        max_episode_steps: int | None = None,
        autoreset_mode: AutoresetMode | str = AutoresetMode.NEXT_STEP,
        threads: int | None = None,
        render_mode: str | None = None,
        render_size: tuple[int, int] = FRAME_SIZE,
        rerun_path: str | None = None,
        render_envs: Sequence[int] = (0,),
        backend: Callable[..., Any] | None = None,
    ) -> None:
        n = positive_int("num_envs", num_envs)
        cls = task_class(task)
        self.num_envs = n
        self.frame_skip = positive_int("frame_skip", frame_skip)
        self.max_episode_steps = positive_int(
            "max_episode_steps",
            cls.max_episode_steps if max_episode_steps is None else max_episode_steps,
        )
        self.autoreset_mode = _autoreset_mode(autoreset_mode)
        self.metadata = {
            **self.metadata,
            "autoreset_mode": self.autoreset_mode,
        }
        self.airspeed = airspeed
        self.altitude = altitude
        self.wind = wind
        self.start_trimmed = bool(start_trimmed)
        make = pfc.Fleet if backend is None else backend
        self.fleet = make(aircraft, n, threads=threads, wind=wind)
        self.task = cls(
            n, altitude=altitude, min_altitude=min_altitude, max_crosswind=max_crosswind
        )
        self.trim = LevelTrim.solve(aircraft, airspeed, altitude)
        self.task.gear_height = self.trim.gear_height
        self.axes = Axes.of(self.task.action_names)
        #: The controls action 0 holds, per sub-env: its episode's start trim (``[N, axes]``).
        self.zero = np.tile(trim_controls(self.trim.trim, self.axes), (n, 1))
        self.single_action_space = spaces.Box(
            -1.0, 1.0, shape=(len(self.axes.names),), dtype=np.float32
        )
        self.single_observation_space = spaces.Box(
            cls.observation_low, cls.observation_high, dtype=np.float32
        )
        self.action_space = batch_space(self.single_action_space, n)
        self.observation_space = batch_space(self.single_observation_space, n)
        # The Fleet fills these arrays in place on every call: read them, never copy them.
        self._flight = Flight(self.fleet.signals, self.fleet.observations)
        self._controls = self.fleet.controls
        self._rngs: list[np.random.Generator] | None = None
        self._elapsed = np.zeros(n, dtype=np.int64)
        self._autoreset = np.zeros(n, dtype=bool)
        self._all = np.arange(n)
        rows = list(render_envs)
        bad = [r for r in rows if not (isinstance(r, (int, np.integer)) and 0 <= r < n)]
        if bad or not rows:
            raise argument_error(
                "render_envs", f"expected sub-env indices in [0, {n}), got {rows!r}"
            )
        self._renderer = Renderer(
            render_mode, self.fleet, self.task, size=render_size, rerun_path=rerun_path, rows=rows
        )
        self.render_mode = self._renderer.mode
        #: One frame per action: real time in a video.
        self.metadata["render_fps"] = 1.0 / (self.frame_skip * self.fleet.dt)

    # -- starting episodes -----------------------------------------------------------------

    def _start(self, rows: np.ndarray, *, seed: int | None = None) -> None:
        """Start new episodes in ``rows`` (all of them: a full reset, reseeded when ``seed``)."""
        assert self._rngs is not None
        eps = [self.task.draw(self._rngs[i]) for i in rows]
        start = self.task.start(
            eps,
            trimmed=self.start_trimmed,
            pitch_deg=self.trim.pitch_deg,
            airspeed=self.airspeed,
            wind=self.wind,
        )
        if len(rows) == self.num_envs:
            if seed is None:
                self.fleet.reset()
            else:
                self.fleet.reset(seed=seed)
        else:
            self.fleet.reset(indices=rows)
        self.fleet.set_state(indices=rows, **start.state)
        if start.winds is not None:
            self.fleet.set_wind(start.winds, indices=rows)
        self.zero[rows] = trim_controls(self.trim.trim, self.axes)
        if start.trim is not None:
            kw = start.trim
            t = self.fleet.trim(
                airspeed=kw["airspeed"],
                altitude=kw["altitude"],
                flight_path_deg=kw.get("flight_path_deg", 0.0),
                indices=rows,
            )
            self.zero[rows] = (
                np.array([trim_controls(x, self.axes) for x in t])
                if isinstance(t, list)
                else trim_controls(t, self.axes)
            )
        self._read_contacts()
        self.task.begin(rows, eps, self._flight)
        self._elapsed[rows] = 0
        self._autoreset[rows] = False

    def _read_contacts(self) -> None:
        """Fetch ``Fleet.contacts`` for a task that reads them (new arrays at every access)."""
        if self.task.uses_contacts:
            self._flight.contacts = self.fleet.contacts

    def _seed(self, seed: Any) -> int | None:
        """A checked ``seed``: None, or an int with ``seed + num_envs - 1`` in 64 bits."""
        if seed is None:
            return None
        if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)):
            raise argument_error(
                "seed",
                f"must be one int (sub-env i is seeded seed + i) or None, got {type(seed).__name__}",
            )
        if not 0 <= seed <= SEED_LIMIT - self.num_envs:
            raise argument_error(
                "seed",
                f"must be in [0, 2**64 - num_envs] = [0, {SEED_LIMIT - self.num_envs}] so that "
                f"every sub-env seed fits the Fleet's 64 bits, got {seed}",
            )
        return int(seed)

    def _reset_mask(self, mask: Any) -> np.ndarray:
        if not (isinstance(mask, np.ndarray) and mask.dtype == np.bool_ and mask.shape == (self.num_envs,)):
            got = f"{mask.dtype} {mask.shape}" if isinstance(mask, np.ndarray) else type(mask).__name__
            raise argument_error(
                "options['reset_mask']",
                f"must be a numpy bool array of shape ({self.num_envs},), got {got}",
            )
        rows = np.flatnonzero(mask)
        if len(rows) == 0:
            raise argument_error("options['reset_mask']", "must be True for at least one sub-env")
        return rows

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        s = self._seed(seed)
        mask = (options or {}).get("reset_mask")
        if mask is not None:
            rows = self._reset_mask(mask)
            if s is not None:
                raise argument_error(
                    "seed",
                    "cannot reseed part of the Fleet: its gust phases follow one seed; reset "
                    "every sub-env to reseed",
                )
            if self._rngs is None:
                raise argument_error("options['reset_mask']", "reset every sub-env first")
            self._start(rows)
        else:
            if s is None and self._rngs is None:
                s = int(np.random.SeedSequence().generate_state(1, np.uint32)[0])
            if s is not None:
                super().reset(seed=s)
                self._rngs = [seeding.np_random(s + i)[0] for i in range(self.num_envs)]
            rows = self._all
            self._start(rows, seed=s)
        obs = self.task.observe(self._flight)
        infos = self._infos(self.task.info(), rows)
        self._renderer.after_step()
        return obs, infos

    # -- stepping --------------------------------------------------------------------------

    def _actions(self, actions: Any) -> np.ndarray:
        """Actions as float64 ``[N, axes]`` clipped to [-1, 1], or ``pfc.ArgumentError``."""
        want = (self.num_envs, len(self.axes.names))
        try:
            claimed: int | None = len(actions)
        except TypeError:
            claimed = None
        a = None
        if claimed == self.num_envs:
            try:
                a = np.asarray(actions, dtype=np.float64)
            except (TypeError, ValueError):
                pass
        if a is None or a.shape != want:
            got = f"shape {a.shape}" if a is not None else f"length {claimed} ({type(actions).__name__})"
            raise argument_error(
                "actions",
                f"expected shape {want} ({self.axes.describe()} per sub-env), got {got}",
            )
        bad = np.flatnonzero(~np.isfinite(a).all(axis=1))
        if len(bad):
            raise argument_error(
                "actions", f"must be finite; sub-env {int(bad[0])} has {a[bad[0]].tolist()}"
            )
        return np.clip(a, -1.0, 1.0)

    def step(
        self, actions: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict[str, Any]]:
        if self._rngs is None:
            raise argument_error("step", "call reset() before the first step")
        a = self._actions(actions)
        pending = np.flatnonzero(self._autoreset)
        if self.autoreset_mode == AutoresetMode.DISABLED and len(pending):
            raise argument_error(
                "step",
                f"sub-envs {pending.tolist()[:8]} ended; with autoreset DISABLED, reset them "
                "(reset(options={'reset_mask': mask})) before the next step",
            )
        c = controls_of(a, self.zero, self.axes.low, self.axes.high)
        self._controls[:, self.axes.target] = c[:, self.axes.source]
        self.fleet.step(n=self.frame_skip)
        self._read_contacts()
        self._elapsed += 1
        obs = self.task.observe(self._flight)
        reward, terminated, info = self.task.evaluate(self._flight, obs)
        truncated = self._elapsed >= self.max_episode_steps
        info["time"] = self._time()
        infos: dict[str, Any] = {}
        if self.autoreset_mode == AutoresetMode.NEXT_STEP and len(pending):
            self._restart(pending, obs, info)
            reward[pending] = 0.0
            terminated[pending] = False
            truncated[pending] = False
        done = terminated | truncated
        if self.autoreset_mode == AutoresetMode.SAME_STEP and done.any():
            rows = np.flatnonzero(done)
            final_obs = np.full(self.num_envs, None, dtype=object)
            for r in rows:
                final_obs[r] = obs[r].copy()
            infos["final_obs"], infos["_final_obs"] = final_obs, done.copy()
            infos["final_info"] = self._masked({k: v.copy() for k, v in info.items()}, done)
            infos["_final_info"] = done.copy()
            self._restart(rows, obs, info)
            self._autoreset[:] = False
        else:
            self._autoreset = done
        infos.update(self._masked(info, np.ones(self.num_envs, dtype=bool)))
        self._renderer.after_step()
        return obs, reward, terminated, truncated, infos

    def _restart(self, rows: np.ndarray, obs: np.ndarray, info: dict[str, np.ndarray]) -> None:
        """Start new episodes in ``rows`` and write their first observations and infos."""
        self._start(rows)
        obs[rows] = self.task.observe(self._flight, rows)
        for k, v in self.task.info(rows).items():
            info[k][rows] = v
        info["time"][rows] = 0.0

    def _time(self) -> np.ndarray:
        return self._elapsed * self.frame_skip * self.fleet.dt

    def _infos(self, info: dict[str, np.ndarray], rows: np.ndarray) -> dict[str, Any]:
        mask = np.zeros(self.num_envs, dtype=bool)
        mask[rows] = True
        info["time"] = self._time()
        return self._masked(info, mask)

    @staticmethod
    def _masked(info: dict[str, np.ndarray], mask: np.ndarray) -> dict[str, Any]:
        out: dict[str, Any] = {}
        for k, v in info.items():
            out[k] = v
            out["_" + k] = mask.copy()
        return out

    def render(self) -> tuple[np.ndarray, ...] | None:
        """The chase-view frames of the sub-envs ``render_envs`` (``render_mode="rgb_array"``);
        None otherwise (``"rerun"`` sends what it buffered)."""
        out: tuple[np.ndarray, ...] | None = self._renderer.render()
        return out

    def close_extras(self, **kwargs: Any) -> None:
        """Close the rerun recorder, if any, and a backend with ``close`` (RayFleet); a local
        Fleet frees its worlds when the env is dropped."""
        self._renderer.close()
        close = getattr(self.fleet, "close", None)
        if close is not None:
            close()
