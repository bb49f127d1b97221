"""pfc.gym.FixedWingEnv with real gymnasium."""

from __future__ import annotations

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")

import pfc.gym  # noqa: E402  (registers the environment)


def test_passes_gymnasiums_checker() -> None:
    from gymnasium.utils.env_checker import check_env

    check_env(pfc.gym.FixedWingEnv(), skip_render_check=True)


def test_make_reset_step_and_determinism() -> None:
    env = gymnasium.make("pfc/FixedWing-v0")
    assert env.action_space.shape == (4,) and env.observation_space.shape == (12,)
    obs, info = env.reset(seed=3)
    assert obs.dtype == np.float32 and obs.shape == (12,)
    assert abs(obs[1]) < 1.0  # starts at the target altitude
    assert obs[0] == pytest.approx(180.0, abs=1.0)  # 50 m/s
    hold = np.array([0.0, 0.0, 0.0, 0.0], dtype=np.float32)
    total, steps = 0.0, 0
    while True:
        obs, reward, terminated, truncated, info = env.step(hold)
        total += reward
        steps += 1
        if terminated or truncated:
            break
    assert truncated and not terminated and steps == 600
    assert info["time"] == pytest.approx(60.0 + 1 / 120, abs=0.02)
    again = gymnasium.make("pfc/FixedWing-v0")
    first, _ = again.reset(seed=3)
    o1, *_ = again.step(hold)
    env.reset(seed=3)
    o2, *_ = env.step(hold)
    np.testing.assert_array_equal(o1, o2)
    # The module:id form imports pfc.gym itself.
    gymnasium.make("pfc.gym:pfc/FixedWing-v0").reset(seed=0)
