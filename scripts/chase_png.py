#!/usr/bin/env python3
"""docs/chase.png: one chase-view frame of ``pfc/Landing-v0`` (``render_mode="rgb_array"``).

The trainer on its approach, banked 15 deg toward the runway's centreline 800 m before the
threshold; the aim-point markings 300 m beyond it. Run by ``make pictures`` from the installed
wheel::

    python scripts/chase_png.py docs/chase.png
"""

from __future__ import annotations

import sys

import numpy as np

import pfc
from pfc.gym.env import FixedWingEnv


def main(path: str) -> None:
    env = FixedWingEnv(task="Landing", render_mode="rgb_array", render_size=(480, 640))
    env.reset(seed=7)
    for _ in range(30):  # 3 s of the zero policy: the trim holds the glide path
        env.step(np.zeros(env.action_space.shape, np.float32))
    s = env.sim.state
    # 30 m right of the centreline, 45 m up, 800 m out, banked 15 deg left toward it.
    env.sim.set_state(
        position=[30.0, 45.0, 800.0], attitude=pfc.attitude(0.0, 2.0, -15.0),
        velocity=s["velocity"],
    )  # fmt: skip
    import matplotlib.image

    matplotlib.image.imsave(path, env.render())
    print(f"wrote {path}")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "docs/chase.png")
