"""The render modes of the envs of ``pfc.gym``: ``"rgb_array"`` and ``"rerun"``.

- ``"rgb_array"``: ``render()`` returns a chase-view frame, uint8 ``[H, W, 3]``
  (:class:`pfc.render.ChaseView`): the aircraft from its own panels, the horizon, the ground
  grid, the runway and the task's target: the target heading on the horizon (HeadingHold), the
  gates still to fly (Waypoints, the next one bright), the runway's aim-point markings (Landing).
  Frames come at ``metadata["render_fps"]``, one per action (10 per simulated second at the
  default ``frame_skip``), so ``gymnasium.wrappers.RecordVideo`` writes real-time videos.
- ``"rerun"``: every ``reset`` and ``step`` is recorded by a :class:`pfc.replay.Recorder`, to
  the ``.rrd`` file ``rerun_path`` or, without one, to a rerun viewer it spawns; ``render()``
  sends what is buffered and returns None. It needs the ``viz`` extra.

The vector env renders the sub-envs ``render_envs`` (sub-env 0 by default): ``render()``
returns a tuple of their frames, as gymnasium's vector envs do.
"""

from __future__ import annotations

from typing import Any, Sequence

import numpy as np

import pfc
from pfc.render import FRAME_SIZE, ChaseView

#: The render modes every env of ``pfc.gym`` takes.
RENDER_MODES = ["rgb_array", "rerun"]


def check_render_mode(mode: Any) -> str | None:
    """``mode`` if it is None or one of ``RENDER_MODES``, else ``pfc.ArgumentError``."""
    if mode is None or mode in RENDER_MODES:
        return mode  # type: ignore[no-any-return]
    e = pfc.ArgumentError(f"render_mode: expected None or one of {RENDER_MODES}, got {mode!r}")
    e.argument = "render_mode"
    raise e


def task_targets(task: Any, row: int) -> dict[str, Any]:
    """The target of sub-env ``row`` of ``task`` as the keywords of ``ChaseView.draw``."""
    gates = getattr(task, "gates", None)
    if gates is not None:
        return {
            "gates": gates[row],
            "next_gate": int(task.next_gate[row]),
            "gate_radius": float(task.GATE_RADIUS_M),
        }
    heading = getattr(task, "target_heading", None)
    if heading is not None:
        return {"heading_deg": float(heading[row])}
    aim = getattr(task, "AIM_POINT_M", None)
    if aim is not None:
        return {"aim_point_m": float(aim)}
    return {}


class Renderer:
    """What an env needs to render: its mode, a chase view, and in rerun mode a recorder."""

    def __init__(
        self,
        mode: Any,
        sim: pfc.Sim | pfc.Fleet,
        task: Any,
        *,
        size: tuple[int, int] = FRAME_SIZE,
        rerun_path: str | None = None,
        rows: Sequence[int] = (0,),
    ) -> None:
        self.mode = check_render_mode(mode)
        self.sim, self.task = sim, task
        self.rows = [int(r) for r in rows]
        self.view: ChaseView | None = None
        self.recorder: Any = None
        if self.mode == "rgb_array":
            self.view = ChaseView(sim.definition(), size=size)
        elif self.mode == "rerun":
            from pfc.replay import Recorder

            self.recorder = Recorder(
                sim, rerun_path, spawn=rerun_path is None, aircraft=self.rows, start=False
            )

    def frame(self, row: int = 0) -> np.ndarray:
        """The chase view of sub-env ``row``."""
        assert self.view is not None
        if isinstance(self.sim, pfc.Fleet):
            obs = self.sim.observations[row]
            pos, att = obs[0:3], obs[6:10]
        else:
            st = self.sim.state
            pos, att = st["position"], st["attitude"]
        return self.view.draw(pos, att, **task_targets(self.task, row))

    def after_step(self) -> None:
        """Record the step (rerun mode)."""
        if self.recorder is not None:
            self.recorder.record(force=True)

    def render(self) -> Any:
        """The frame(s), or None (rerun mode: flushes; no mode: nothing)."""
        if self.mode == "rgb_array":
            if isinstance(self.sim, pfc.Fleet):
                return tuple(self.frame(r) for r in self.rows)
            return self.frame(0)
        if self.recorder is not None:
            self.recorder.flush()
        return None

    def close(self) -> None:
        if self.recorder is not None:
            self.recorder.close()
            self.recorder = None
