"""pfc.gym.FixedWingVectorEnv: gymnasium's vector API on one Fleet, against the single env.

The vector env and the single env run the same task code (pfc.gym.tasks) on float32 arrays the
Fleet and the Sim fill with the same bits (a Fleet's aircraft flies exactly as the Sim's in
flight). Sub-env i seeded s + i therefore matches FixedWingEnv seeded s + i bit for bit, and the
comparisons below are exact (assert_array_equal), not within a tolerance.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")

import pfc  # noqa: E402
import pfc.gym  # noqa: E402
from gymnasium.vector import AutoresetMode, SyncVectorEnv  # noqa: E402

N = 4
#: Short episodes, and a floor just under the start, so that truncations and terminations
#: (at different steps in different sub-envs) both happen within a few dozen steps.
SHORT = dict(max_episode_steps=12, min_altitude=995.0)


def make_vec(env_id: str = "pfc/HeadingHold-v0", n: int = N, **kwargs: Any) -> Any:
    return gymnasium.make_vec(
        env_id, num_envs=n, vectorization_mode="vector_entry_point", **kwargs
    )


def test_make_vec_returns_the_native_vector_env_with_batched_spaces() -> None:
    envs = make_vec(n=1024)
    assert isinstance(envs, pfc.gym.FixedWingVectorEnv)
    assert envs.num_envs == 1024 and envs.fleet.n == 1024
    assert envs.single_observation_space.shape == (12,)
    assert envs.single_action_space.shape == (4,)
    assert envs.observation_space.shape == (1024, 12)
    assert envs.action_space.shape == (1024, 4)
    assert envs.metadata["autoreset_mode"] == AutoresetMode.NEXT_STEP
    assert envs.max_episode_steps == 600  # from the registry
    w = make_vec("pfc/Waypoints-v0", n=2)
    assert w.single_observation_space.shape == (15,) and w.max_episode_steps == 900
    obs, infos = envs.reset(seed=0)
    assert obs.shape == (1024, 12) and obs.dtype == np.float32
    assert obs in envs.observation_space
    assert set(infos) == {"target_heading", "_target_heading", "success", "_success", "time", "_time"}
    assert infos["_target_heading"].all() and infos["time"].tolist() == [0.0] * 1024


@pytest.mark.parametrize("env_id", ["pfc/HeadingHold-v0", "pfc/Waypoints-v0", "pfc/Landing-v0"])
@pytest.mark.parametrize("mode", [AutoresetMode.NEXT_STEP, AutoresetMode.SAME_STEP])
def test_vector_env_equals_single_envs_with_the_same_seeds(env_id: str, mode: AutoresetMode) -> None:
    vec = make_vec(env_id, autoreset_mode=mode, **SHORT)
    ref = SyncVectorEnv(
        [lambda: gymnasium.make(env_id, **SHORT) for _ in range(N)], autoreset_mode=mode
    )
    o1, i1 = vec.reset(seed=11)
    o2, i2 = ref.reset(seed=11)
    np.testing.assert_array_equal(o1, o2)
    rng = np.random.default_rng(5)
    ended = 0
    for _ in range(40):
        a = rng.uniform(-1.0, 1.0, vec.action_space.shape).astype(np.float32)
        r1, r2 = vec.step(a), ref.step(a)
        for x, y in zip(r1[:4], r2[:4]):
            np.testing.assert_array_equal(x, y)
        for key, value in r2[4].items():
            if key in ("final_obs", "final_info"):
                continue
            np.testing.assert_array_equal(r1[4][key], value, err_msg=key)
        if mode == AutoresetMode.SAME_STEP and "final_obs" in r2[4]:
            np.testing.assert_array_equal(r1[4]["_final_obs"], r2[4]["_final_obs"])
            np.testing.assert_array_equal(r1[4]["_final_info"], r2[4]["_final_info"])
            for k in np.flatnonzero(r2[4]["_final_obs"]):
                np.testing.assert_array_equal(r1[4]["final_obs"][k], r2[4]["final_obs"][k])
                for key, value in r2[4]["final_info"].items():
                    assert r1[4]["final_info"][key][k] == value[k], key
        ended += int((r1[2] | r1[3]).sum())
    assert ended >= 2 * N  # every sub-env was reset at least twice on the way


def test_in_wind_sub_env_i_has_the_gusts_of_the_single_env_seeded_s_plus_i() -> None:
    # Gusts scale with the steady wind, so only in wind does the gust phase (seed + i) matter.
    wind = dict(wind=(6.0, 0.0, 2.0), **SHORT)
    vec = make_vec(**wind)
    ref = SyncVectorEnv([lambda: gymnasium.make("pfc/HeadingHold-v0", **wind) for _ in range(N)])
    np.testing.assert_array_equal(vec.reset(seed=3)[0], ref.reset(seed=3)[0])
    a = np.full((N, 4), 0.1, dtype=np.float32)
    for _ in range(30):
        for x, y in zip(vec.step(a)[:4], ref.step(a)[:4]):
            np.testing.assert_array_equal(x, y)
    # The sub-envs flew the same actions from different starts and gust phases: they differ.
    assert len({float(v) for v in vec.fleet.signals["airspeed"]}) == N


def test_next_step_autoreset_resets_only_the_ended_sub_envs() -> None:
    envs = make_vec(max_episode_steps=3)
    envs.reset(seed=1)
    hold = np.zeros((N, 4), dtype=np.float32)
    for _ in range(3):
        obs, reward, terminated, truncated, infos = envs.step(hold)
    assert truncated.all() and not terminated.any()
    assert infos["time"].tolist() == [3 * 12 * envs.fleet.dt] * N
    # The next step starts new episodes: reward 0, neither flag, time 0, the start altitude.
    obs, reward, terminated, truncated, infos = envs.step(hold)
    assert reward.tolist() == [0.0] * N and not (terminated | truncated).any()
    assert infos["time"].tolist() == [0.0] * N
    assert np.abs(obs[:, 1]).max() < 1.0


def test_a_partial_reset_leaves_the_other_aircraft_alone() -> None:
    envs = make_vec(autoreset_mode=AutoresetMode.DISABLED)
    envs.reset(seed=2)
    a = np.full((N, 4), 0.2, dtype=np.float32)
    for _ in range(5):
        envs.step(a)
    before = envs.fleet.observations.copy()
    mask = np.array([False, True, False, False])
    obs, infos = envs.reset(options={"reset_mask": mask})
    after = envs.fleet.observations
    np.testing.assert_array_equal(after[~mask], before[~mask])
    assert not np.array_equal(after[1], before[1])
    assert infos["_target_heading"].tolist() == mask.tolist()
    assert infos["time"][1] == 0.0 and infos["time"][0] == 5 * 12 * envs.fleet.dt


def test_disabled_autoreset_refuses_to_step_an_ended_sub_env() -> None:
    envs = make_vec(autoreset_mode="DISABLED", max_episode_steps=1)
    envs.reset(seed=0)
    envs.step(np.zeros((N, 4), dtype=np.float32))
    steps = envs.fleet.steps
    with pytest.raises(pfc.ArgumentError) as e:
        envs.step(np.zeros((N, 4), dtype=np.float32))
    assert e.value.argument == "step" and "sub-envs [0, 1, 2, 3] ended" in str(e.value)
    assert envs.fleet.steps == steps


def test_seeding_is_reproducible_and_checked() -> None:
    envs = make_vec()
    o1, i1 = envs.reset(seed=123)
    o2, i2 = envs.reset(seed=123)
    o3, _ = envs.reset(seed=124)
    np.testing.assert_array_equal(o1, o2)
    np.testing.assert_array_equal(i1["target_heading"], i2["target_heading"])
    # Seed 124's sub-env 0 is seed 123's sub-env 1.
    np.testing.assert_array_equal(o3[0], o1[1])
    assert envs.fleet.seed == 124
    for seed, needle in [
        (-1, "must be in [0, 2**64 - num_envs]"),
        (2**64 - 2, "must be in [0, 2**64 - num_envs]"),
        ([1, 2, 3, 4], "must be one int (sub-env i is seeded seed + i) or None, got list"),
    ]:
        with pytest.raises(pfc.ArgumentError) as e:
            envs.reset(seed=seed)  # type: ignore[arg-type]
        assert e.value.argument == "seed" and needle in str(e.value)
    with pytest.raises(pfc.ArgumentError) as e:
        envs.reset(options={"reset_mask": [True] * N})
    assert str(e.value) == (
        "options['reset_mask']: must be a numpy bool array of shape (4,), got list"
    )
    with pytest.raises(pfc.ArgumentError) as e:
        envs.reset(options={"reset_mask": np.zeros(N, dtype=bool)})
    assert str(e.value) == "options['reset_mask']: must be True for at least one sub-env"


def test_bad_actions_are_refused_by_name_and_change_nothing() -> None:
    envs = make_vec()
    envs.reset(seed=0)
    controls = envs.fleet.controls.copy()
    steps = envs.fleet.steps
    for actions, got in [
        (np.zeros((N, 3)), "shape (4, 3)"),
        (np.zeros((N + 1, 4)), "length 5 (ndarray)"),
        (range(10**12), "length 1000000000000 (range)"),
    ]:
        with pytest.raises(pfc.ArgumentError) as e:
            envs.step(actions)  # type: ignore[arg-type]
        assert str(e.value) == (
            "actions: expected shape (4, 4) (pitch, roll, yaw, throttle in [-1, 1] per "
            f"sub-env), got {got}"
        )
    nan = np.zeros((N, 4))
    nan[2, 1] = np.nan
    with pytest.raises(pfc.ArgumentError) as e:
        envs.step(nan)
    assert str(e.value) == "actions: must be finite; sub-env 2 has [0.0, nan, 0.0, 0.0]"
    np.testing.assert_array_equal(envs.fleet.controls, controls)
    assert envs.fleet.steps == steps


def test_constructor_arguments_are_checked_by_name() -> None:
    for kwargs, argument in [
        ({"num_envs": 0}, "num_envs"),
        ({"frame_skip": 0}, "frame_skip"),
        ({"max_episode_steps": -3}, "max_episode_steps"),
        ({"autoreset_mode": "Sometimes"}, "autoreset_mode"),
        ({"task": "Aerobatics"}, "task"),
    ]:
        with pytest.raises(pfc.ArgumentError) as e:
            pfc.gym.FixedWingVectorEnv(**{"num_envs": 2, **kwargs})
        assert e.value.argument == argument
    with pytest.raises(pfc.ArgumentError) as e:
        pfc.gym.FixedWingVectorEnv(2, task="Aerobatics")
    assert str(e.value) == (
        "task: unknown task 'Aerobatics'; the tasks are: HeadingHold, Waypoints, Landing"
    )


def test_actions_go_to_the_control_columns_by_name() -> None:
    envs = make_vec()
    envs.reset(seed=0)
    a = np.array([[0.5, -0.25, 0.125, 0.0]] * N, dtype=np.float32)
    envs.step(a)
    cols = {name: k for k, name in enumerate(pfc.CONTROL_COLUMNS)}
    c = envs.fleet.controls
    t = pfc.Sim("trainer").trim(airspeed=50.0, altitude=1000.0)
    # An action is an offset from the trim: trim + a (1 - trim) up, trim + a (trim - low) down.
    expect = {
        "pitch": t["pitch"] + 0.5 * (1.0 - t["pitch"]),
        "roll": t["roll"] - 0.25 * (t["roll"] + 1.0),
        "yaw": t["yaw"] + 0.125 * (1.0 - t["yaw"]),
        "throttle": t["throttle"],  # action 0 is the trim's throttle
    }
    for name, value in expect.items():
        assert c[:, cols[name]].tolist() == [float(np.float32(value))] * N, name
    assert c[:, cols["flaps"]].tolist() == [0.0] * N


def test_action_zero_is_the_trim_and_the_ends_are_the_ranges() -> None:
    envs = make_vec()
    envs.reset(seed=0)
    t = pfc.Sim("trainer").trim(airspeed=50.0, altitude=1000.0)
    cols = [pfc.CONTROL_COLUMNS.index(name) for name in pfc.gym.ACTION_NAMES]
    trim = [float(np.float32(t[name])) for name in pfc.gym.ACTION_NAMES]
    for action, want in [(0.0, trim), (1.0, [1.0, 1.0, 1.0, 1.0]), (-1.0, [-1.0, -1.0, -1.0, 0.0])]:
        envs.step(np.full((N, 4), action))
        assert envs.fleet.controls[:, cols].tolist() == [want] * N, action


@pytest.mark.parametrize("env_id", ["pfc/HeadingHold-v0", "pfc/Landing-v0"])
def test_out_of_range_and_other_typed_actions_fly_as_in_the_vector_env(env_id: str) -> None:
    # The single env turns a float array into controls with Python floats, and anything else
    # through np.asarray and np.clip first; the vector env always uses numpy. Actions up to 3
    # times the range (about two thirds of them beyond it), as float32, float64, a list and a
    # tuple, must fly as the vector env's float32 rows, bit for bit. (A control beyond its
    # range would be clamped by the Sim as well, so this checks the arithmetic on each side of
    # the trim rather than the clip itself.)
    single = gymnasium.make(env_id, **SHORT)
    vec = make_vec(env_id, n=1, **SHORT)
    o1, _ = single.reset(seed=3)
    o2, _ = vec.reset(seed=3)
    np.testing.assert_array_equal(o1, o2[0])
    rng = np.random.default_rng(9)
    width = single.action_space.shape[0]
    kinds = [lambda a: a, lambda a: a.astype(np.float64), lambda a: a.tolist(), tuple]
    clipped = 0
    for k in range(8):
        a = rng.uniform(-3.0, 3.0, width).astype(np.float32)
        clipped += int((np.abs(a) > 1.0).sum())
        r1 = single.step(kinds[k % len(kinds)](a))
        r2 = vec.step(a[np.newaxis, :])
        np.testing.assert_array_equal(r1[0], r2[0][0])
        assert (r1[1], r1[2], r1[3]) == (r2[1][0], r2[2][0], r2[3][0])
        if r1[2] or r1[3]:
            break
    assert clipped >= 4
