"""``Sb3VecEnv``: stable-baselines3's ``VecEnv`` over one ``FixedWingVectorEnv``.

SB3 trains on its own vector interface, not gymnasium's. It wants ``reset() -> obs``,
``step_async``/``step_wait``, a list of one info dict per sub-env, done = terminated or truncated,
the last observation of an ended episode in ``info["terminal_observation"]`` and
``info["TimeLimit.truncated"]`` for a time-out. The adapter gives it that from the vector env in
gymnasium's ``SAME_STEP`` autoreset mode, so the whole population still steps in one
``Fleet.step``::

    from stable_baselines3 import PPO
    from pfc.gym.sb3 import Sb3VecEnv

    env = Sb3VecEnv("pfc/HeadingHold-v0", num_envs=64)
    PPO("MlpPolicy", env).learn(20_000)

stable-baselines3 (and torch) are imported only when ``Sb3VecEnv`` is first used, so
``import pfc.gym.sb3`` works without them. ``Sb3Adapter`` is the same class without SB3's base:
it holds all the logic and is tested without torch. The sub-envs share one Fleet, so
``get_attr``, ``set_attr`` and ``env_method`` act on the vector env once. ``get_attr`` repeats
the value for each index asked, and a ``set_attr`` or ``env_method`` must cover every sub-env.
Needs the ``rl`` extra: ``pip install "pfc[rl]"``.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Any

import gymnasium
import numpy as np
from gymnasium.vector import AutoresetMode

import pfc

from .._args import argument_error
from .vector import FixedWingVectorEnv


def make_vector_env(
    env: str | FixedWingVectorEnv = "pfc/HeadingHold-v0", num_envs: int = 64, **kwargs: Any
) -> FixedWingVectorEnv:
    """The vector env an adapter drives: ``env`` itself (in SAME_STEP mode), or a new one
    made by ``gymnasium.make_vec(env, num_envs, vectorization_mode="vector_entry_point")``."""
    if isinstance(env, FixedWingVectorEnv):
        if env.autoreset_mode != AutoresetMode.SAME_STEP:
            raise argument_error(
                "env",
                f"SB3 resets an ended episode in the same step: make the vector env with "
                f"autoreset_mode=AutoresetMode.SAME_STEP, not {env.autoreset_mode.name}",
            )
        return env
    venv = gymnasium.make_vec(
        env,
        num_envs=num_envs,
        vectorization_mode="vector_entry_point",
        autoreset_mode=AutoresetMode.SAME_STEP,
        **kwargs,
    )
    if not isinstance(venv, FixedWingVectorEnv):
        raise argument_error("env", f"{env!r} is not one of pfc.gym's environments")
    return venv


class Sb3Adapter:
    """The logic of ``Sb3VecEnv`` (see the module docs), without stable-baselines3's base class."""

    def __init__(
        self, env: str | FixedWingVectorEnv = "pfc/HeadingHold-v0", num_envs: int = 64, **kwargs: Any
    ) -> None:
        self.venv = make_vector_env(env, num_envs, **kwargs)
        self.num_envs = self.venv.num_envs
        self.observation_space = self.venv.single_observation_space
        self.action_space = self.venv.single_action_space
        self.render_mode = None
        self.reset_infos: list[dict[str, Any]] = [{} for _ in range(self.num_envs)]
        self._seeds: list[int | None] = [None] * self.num_envs
        self._options: list[dict[str, Any]] = [{} for _ in range(self.num_envs)]
        self._actions: np.ndarray | None = None

    def seed(self, seed: int | None = None) -> Sequence[int | None]:
        """Seeds for the next ``reset``: sub-env i gets ``seed + i`` (SB3's rule and the vector
        env's); a random one when None."""
        if seed is None:
            seed = int(np.random.randint(0, np.iinfo(np.uint32).max, dtype=np.uint32))
        self._seeds = [seed + i for i in range(self.num_envs)]
        return self._seeds

    def reset(self) -> np.ndarray:
        seed = self._seeds[0]
        obs, _ = self.venv.reset(seed=seed)
        self._seeds = [None] * self.num_envs
        self._options = [{} for _ in range(self.num_envs)]
        self.reset_infos = [{} for _ in range(self.num_envs)]
        return obs

    def step_async(self, actions: np.ndarray) -> None:
        self._actions = actions

    def step_wait(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[dict[str, Any]]]:
        if self._actions is None:
            raise argument_error("step_wait", "call step_async(actions) first")
        obs, reward, terminated, truncated, infos = self.venv.step(self._actions)
        self._actions = None
        dones = terminated | truncated
        out: list[dict[str, Any]] = [{} for _ in range(self.num_envs)]
        if dones.any():
            final_obs, final_info = infos["final_obs"], infos["final_info"]
            for i in np.flatnonzero(dones):
                out[i] = {
                    "terminal_observation": final_obs[i],
                    "TimeLimit.truncated": bool(truncated[i] and not terminated[i]),
                    "is_success": bool(final_info["success"][i]),
                }
        return obs, reward.astype(np.float32), dones, out

    def step(self, actions: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[dict[str, Any]]]:
        self.step_async(actions)
        return self.step_wait()

    def close(self) -> None:
        self.venv.close()

    def _indices(self, indices: None | int | Iterable[int]) -> list[int]:
        if indices is None:
            return list(range(self.num_envs))
        if isinstance(indices, (int, np.integer)):
            return [int(indices)]
        return [int(i) for i in indices]

    def _all(self, what: str, indices: None | int | Iterable[int]) -> list[int]:
        idx = self._indices(indices)
        if sorted(idx) != list(range(self.num_envs)):
            raise argument_error(
                "indices",
                f"the sub-envs share one Fleet, so {what} applies to all {self.num_envs} of them; "
                f"got {len(idx)} indices",
            )
        return idx

    def get_attr(self, attr_name: str, indices: None | int | Iterable[int] = None) -> list[Any]:
        value = getattr(self.venv, attr_name)
        return [value for _ in self._indices(indices)]

    def set_attr(self, attr_name: str, value: Any, indices: None | int | Iterable[int] = None) -> None:
        self._all("set_attr", indices)
        setattr(self.venv, attr_name, value)

    def env_method(
        self, method_name: str, *method_args: Any, indices: None | int | Iterable[int] = None, **method_kwargs: Any
    ) -> list[Any]:
        idx = self._all("env_method", indices)
        result = getattr(self.venv, method_name)(*method_args, **method_kwargs)
        return [result for _ in idx]

    def env_is_wrapped(self, wrapper_class: type, indices: None | int | Iterable[int] = None) -> list[bool]:
        return [False for _ in self._indices(indices)]

    def get_images(self) -> Sequence[np.ndarray | None]:
        return [None for _ in range(self.num_envs)]


_CLASS: type | None = None


def _sb3_class() -> type:
    """``Sb3VecEnv``: ``Sb3Adapter`` on stable-baselines3's ``VecEnv``, built on first use."""
    global _CLASS
    if _CLASS is None:
        try:
            from stable_baselines3.common.vec_env import VecEnv  # type: ignore[import-not-found, unused-ignore]
        except ImportError as e:
            raise ImportError(
                f"pfc.gym.sb3.Sb3VecEnv needs stable-baselines3 (and torch): pip install "
                f"'pfc[rl]' ({e})"
            ) from e

        def __init__(
            self: Any,
            env: str | FixedWingVectorEnv = "pfc/HeadingHold-v0",
            num_envs: int = 64,
            **kwargs: Any,
        ) -> None:
            Sb3Adapter.__init__(self, env, num_envs, **kwargs)
            VecEnv.__init__(self, self.num_envs, self.observation_space, self.action_space)

        # Made with type() rather than a class statement inside this function: the class exists
        # only once stable-baselines3 is imported, and type checkers see no half-defined class.
        Sb3VecEnv = type(
            "Sb3VecEnv",
            (Sb3Adapter, VecEnv),
            {
                "__init__": __init__,
                "__module__": __name__,
                "__qualname__": "Sb3VecEnv",
                "__doc__": "stable-baselines3's ``VecEnv`` over a ``FixedWingVectorEnv`` "
                "(see ``pfc.gym.sb3``).",
            },
        )
        _CLASS = Sb3VecEnv
    return _CLASS


def __getattr__(name: str) -> Any:
    if name == "Sb3VecEnv":
        return _sb3_class()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
