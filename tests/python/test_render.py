"""Chase-view frames (``pfc.render``) and the gym envs' render modes.

The camera rides with the aircraft looking along its nose (module docs of ``pfc.render``), so
the horizon is a straight line that rises to the right at the bank angle and, wings level,
crosses the centre column ``f tan(pitch)`` pixels below the centre, ``f = (H/2)/tan(fov/2)``.
Both are measured here on the image: each column's first pixel from the top that is not sky
(sky is the only colour with more blue than green).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import gymnasium
import numpy as np
import pytest

import pfc
from pfc.gym import register
from pfc.gym.env import FixedWingEnv
from pfc.gym.vector import FixedWingVectorEnv
from pfc.render import BACK_SPANS, FOV_DEG, FRAME_SIZE, UP_SPANS, ChaseView

H, W = FRAME_SIZE
FOCAL = (H / 2.0) / math.tan(math.radians(FOV_DEG) / 2.0)
#: Columns clear of the aircraft (its wings span the middle ~40 % of the frame).
SIDE_COLUMNS = np.r_[0 : int(0.25 * W), int(0.75 * W) : W]

register()


def horizon(img: np.ndarray, columns: np.ndarray = SIDE_COLUMNS) -> tuple[float, float]:
    """The horizon's angle (deg, rising to the right positive) and its row at the centre column
    (pixels from the top), fitted to each column's first non-sky row; outliers (a target
    drawn across the horizon) more than 3 px off a first fit are dropped."""
    sky = img[..., 2].astype(int) > img[..., 1].astype(int)
    rows = np.argmin(sky[:, columns], axis=0).astype(float)
    u = columns + 0.5
    fit = np.polyfit(u, rows, 1)
    keep = np.abs(np.polyval(fit, u) - rows) < 3.0
    slope, icpt = np.polyfit(u[keep], rows[keep], 1)
    return math.degrees(math.atan(-slope)), slope * (W / 2.0) + icpt


def frame(view: ChaseView, heading: float, pitch: float, bank: float) -> np.ndarray:
    return view.draw([0.0, 1000.0, 0.0], pfc.attitude(heading, pitch, bank))


@pytest.mark.parametrize("bank", [0.0, 20.0, -35.0, 30.0])
def test_the_horizon_rises_to_the_right_at_the_bank_angle(bank: float) -> None:
    img = frame(ChaseView("trainer"), 30.0, 0.0, bank)
    assert img.shape == (H, W, 3) and img.dtype == np.uint8
    angle, centre = horizon(img)
    assert abs(angle - bank) < 0.5, (angle, bank)
    # Pitch 0: through the image's centre whatever the bank (a rotation about the centre).
    assert abs(centre - H / 2.0) < 1.5


@pytest.mark.parametrize("pitch", [10.0, -8.0])
def test_the_horizon_is_f_tan_pitch_below_the_centre(pitch: float) -> None:
    # f = 180 / tan 30 deg = 311.8 px: 10 deg nose up puts it 55.0 px below the centre.
    angle, centre = horizon(frame(ChaseView("trainer"), 0.0, pitch, 0.0))
    assert abs(angle) < 0.3
    assert abs(centre - (H / 2.0 + FOCAL * math.tan(math.radians(pitch)))) < 1.5


def test_the_aircraft_is_drawn_from_its_panels_and_rides_with_the_camera() -> None:
    view, bare = ChaseView("trainer"), ChaseView("trainer")
    bare.corners = bare.corners[:0]  # the same scene without the aircraft

    def plane(bank: float) -> np.ndarray:
        return np.any(frame(view, 0.0, 0.0, bank) != frame(bare, 0.0, 0.0, bank), axis=-1)

    level, banked = plane(0.0), plane(40.0)
    assert level.sum() > 300
    ys, xs = np.nonzero(level)
    # Centred across; below the centre by f up/back, the camera being 0.45 spans above and
    # 1.6 spans behind the body origin: 311.8 * 0.45 / 1.6 = 87.7 px.
    assert abs(xs.mean() - W / 2.0) < 2.0
    assert abs(ys.mean() - (H / 2.0 + FOCAL * UP_SPANS / BACK_SPANS)) < 10.0
    # Banked, the world turns and the aircraft stays put.
    assert np.array_equal(level, banked)
    assert not np.array_equal(frame(view, 0.0, 0.0, 0.0), frame(view, 0.0, 0.0, 40.0))


def test_a_bad_size_names_the_argument() -> None:
    with pytest.raises(pfc.ArgumentError, match="size: expected"):
        ChaseView("trainer", size=(4, 4))
    with pytest.raises(pfc.ArgumentError, match="render_mode: expected None or one of"):
        FixedWingEnv(render_mode="human")


def _set_bank(sim: pfc.Sim, bank: float) -> None:
    s = sim.state
    from pfc.gym.tasks import wrap180  # noqa: F401  (the env's own frames)

    heading = float(sim.signals["heading"])
    sim.set_state(position=s["position"], attitude=pfc.attitude(heading, 0.0, bank))


@pytest.mark.parametrize("env_id", ["pfc/HeadingHold-v0", "pfc/Waypoints-v0", "pfc/Landing-v0"])
def test_every_task_renders_rgb_frames_whose_horizon_follows_the_bank(env_id: str) -> None:
    env = gymnasium.make(env_id, render_mode="rgb_array")
    env.reset(seed=3)
    f0 = env.render()
    assert isinstance(f0, np.ndarray) and f0.shape == (H, W, 3) and f0.dtype == np.uint8
    sim = env.unwrapped.sim  # type: ignore[attr-defined]
    _set_bank(sim, 25.0)
    angle, _ = horizon(env.render())
    assert abs(angle - 25.0) < 0.5
    env.close()


def test_the_targets_are_drawn() -> None:
    target = np.array([255, 215, 0], np.uint8)

    def count(img: np.ndarray) -> int:
        return int(np.all(img == target, axis=-1).sum())

    env = FixedWingEnv(render_mode="rgb_array")
    env.reset(seed=1)
    # The target heading straight ahead: its marker on the horizon, in the centre column.
    env.task.target_heading[0] = float(env.sim.signals["heading"])
    img = env.render()
    ys, xs = np.nonzero(np.all(img == target, axis=-1))
    assert len(xs) > 20 and abs(xs.mean() - W / 2.0) < 3.0
    # Facing away from it: no marker.
    env.task.target_heading[0] = (env.task.target_heading[0] + 180.0) % 360.0
    assert count(env.render()) == 0

    wp = FixedWingEnv(task="Waypoints", render_mode="rgb_array")
    wp.reset(seed=1)
    gate = wp.task.gates[0, 0]
    # Put the aircraft 500 m before the first gate, facing it: a square of 2 f r / d = 37 px.
    p = gate + [0.0, 0.0, 500.0]
    wp.sim.set_state(position=p, attitude=pfc.attitude(0.0, 0.0, 0.0))
    ys, xs = np.nonzero(np.all(wp.render() == target, axis=-1))
    side = 2.0 * FOCAL * wp.task.GATE_RADIUS_M / (500.0 + 1.6 * 11.0)  # camera 1.6 spans back
    assert abs((xs.max() - xs.min()) - side) < 6.0


@pytest.mark.filterwarnings("ignore:.*alternative render modes")
def test_check_env_passes_with_the_render_check() -> None:
    from gymnasium.utils.env_checker import check_env

    check_env(FixedWingEnv(render_mode="rgb_array"))


def test_record_video_gets_one_frame_per_action() -> None:
    # RecordVideo calls render() after reset and after every step and writes the frames at
    # metadata["render_fps"]; RenderCollection collects the same frames (without moviepy).
    env = gymnasium.wrappers.RenderCollection(
        gymnasium.make("pfc/HeadingHold-v0", render_mode="rgb_array")
    )
    assert env.metadata["render_fps"] == pytest.approx(10.0)  # 12 steps of 1/120 s
    env.reset(seed=0)
    for _ in range(5):
        env.step(np.zeros(4, np.float32))
    frames = env.render()
    assert len(frames) == 6 and all(f.shape == (H, W, 3) for f in frames)
    assert not np.array_equal(frames[0], frames[-1])  # 0.5 s of flight moved the grid
    env.close()


def test_the_vector_env_renders_its_chosen_sub_envs() -> None:
    env = FixedWingVectorEnv(4, render_mode="rgb_array", render_envs=(0, 2))
    env.reset(seed=0)
    frames = env.render()
    assert isinstance(frames, tuple) and len(frames) == 2
    assert frames[0].shape == (H, W, 3) and not np.array_equal(frames[0], frames[1])
    with pytest.raises(pfc.ArgumentError, match="render_envs"):
        FixedWingVectorEnv(2, render_envs=(5,))


def test_render_mode_rerun_records_every_action(tmp_path: Path) -> None:
    pytest.importorskip("rerun")
    from rerun.chunk import RrdReader

    path = tmp_path / "env.rrd"
    env = FixedWingEnv(render_mode="rerun", rerun_path=str(path))
    env.reset(seed=0)
    for _ in range(3):
        env.step(np.zeros(4, np.float32))
    assert env.render() is None
    env.close()
    steps: list[Any] = []
    for c in RrdReader(path).stream().to_chunks():
        if c.entity_path == "/world/aircraft/0" and not c.is_static:
            steps += c.to_record_batch().column("step").to_pylist()
    assert sorted(steps) == [0, 12, 24, 36]


def test_the_vector_env_records_its_render_envs_to_rerun(tmp_path: Path) -> None:
    pytest.importorskip("rerun")
    from rerun.chunk import RrdReader

    path = tmp_path / "vec.rrd"
    env = FixedWingVectorEnv(3, render_mode="rerun", rerun_path=str(path), render_envs=(1, 2))
    env.reset(seed=0)
    for _ in range(2):
        env.step(np.zeros((3, 4), np.float32))
    env.close()
    steps: dict[str, list[Any]] = {}
    for c in RrdReader(path).stream().to_chunks():
        if c.entity_path.startswith("/world/aircraft/") and not c.is_static:
            steps.setdefault(c.entity_path, []).extend(c.to_record_batch().column("step").to_pylist())
    assert {k: sorted(v) for k, v in steps.items()} == {
        "/world/aircraft/1": [0, 12, 24],
        "/world/aircraft/2": [0, 12, 24],
    }
