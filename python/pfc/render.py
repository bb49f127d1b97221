"""A chase view of one aircraft as an RGB image, drawn with numpy alone (no GPU, no extra).

:class:`ChaseView` draws what a camera fixed behind and above the aircraft sees: the sky, the
ground with a grid, the runway of the default scene, the aircraft's own panels
(``pfc.panel_corners``) and a target (a heading on the horizon, gates, the runway's aim point).
The gym envs' ``render_mode="rgb_array"`` returns its frames (``docs/rl.md``).

The camera
----------
It rides with the aircraft: at ``(0, up, back)`` in the body frame (``back`` metres behind along
body +Z, ``up`` above along body +Y), looking along the body's -Z (the nose) with the body's +Y
up. So the aircraft stays put in the frame and the world turns around it, as in a cockpit: a
pinhole camera of focal length ``f = (height / 2) / tan(fov / 2)`` pixels.

Two consequences a person can check with a ruler on the image:

- The horizon (where the ground plane y = 0 meets the sky, at infinity) is a straight line that
  rises to the right at the bank angle: banked right by phi, a level direction to the right is
  seen at camera coordinates (cos phi, sin phi), rotated by phi from the image's horizontal.
- With the wings level, the horizon crosses the image's centre column ``f tan(pitch)`` pixels
  below the centre: the nose is ``pitch`` above the horizon.

Neither depends on the camera's offset: the horizon is at infinity.

Drawing
-------
Every pixel's ray is turned into the world frame once per frame (one [H*W, 3] x [3, 3] product);
rays that point down meet the ground at ``t = -camera_y / ray_y``, and the point they meet decides
the colour (grid line, runway, marking, haze with distance). The aircraft's panels and the
targets are convex polygons filled back to front (painter's order), each by half-plane tests over
its bounding box.
"""

from __future__ import annotations

import math
from typing import Any, Sequence

import numpy as np

import pfc

__all__ = ["ChaseView", "quat_matrix", "FRAME_SIZE"]

#: Default frame, pixels (height, width): a 4:3 frame small enough to draw in a few ms.
FRAME_SIZE = (360, 480)
#: Vertical field of view, deg: a wide-ish chase lens.
FOV_DEG = 60.0
#: The camera's offset, in wingspans: behind (body +Z) and above (body +Y) the body origin.
BACK_SPANS = 1.6
UP_SPANS = 0.45
#: Nearest depth drawn, m: anything closer to the camera is left out.
NEAR_M = 0.5
#: Grid spacing on the ground, m, and the grid lines' width there, m.
GRID_M = 100.0
GRID_LINE_M = 1.5
#: Distance over which the ground fades into haze, m (e-folding).
HAZE_M = 6000.0
#: Runway centreline dashes: painted length and period, m (ICAO: 30 m stripes, 20 m gaps).
DASH_M = 30.0
DASH_PERIOD_M = 50.0
#: Painted widths, m: centreline, and the aim-point markings (two bars each side of the line).
CENTRELINE_M = 0.9
AIM_BAR = (6.0, 15.0)
AIM_LENGTH_M = 45.0

SKY_ZENITH = np.array([70, 120, 200], np.float64)
SKY_HORIZON = np.array([200, 220, 240], np.float64)
GROUND = np.array([95, 135, 70], np.float64)
GRID = np.array([140, 165, 110], np.float64)
HAZE = np.array([185, 195, 180], np.float64)
RUNWAY = np.array([78, 78, 74], np.float64)
MARKING = np.array([235, 235, 235], np.float64)
OUTLINE = (30, 30, 30)
TARGET = (255, 215, 0)
TARGET_DIM = (200, 120, 40)
#: Panels by what moves them: fixed, flaps, ailerons, elevator, rudder (pfc.replay uses them too).
PANEL_RGB = {
    "none": (230, 230, 235),
    "flaps": (150, 190, 255),
    "aileron": (255, 140, 60),
    "elevator": (255, 90, 90),
    "rudder": (190, 120, 255),
}


def quat_matrix(q: Sequence[float]) -> np.ndarray:
    """The rotation matrix of a unit quaternion ``(x, y, z, w)``, body to world."""
    x, y, z, w = (float(v) for v in q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def panel_kinds(definition: dict[str, Any]) -> list[str]:
    """What moves each panel (``control_axis``), in the order of ``pfc.panel_corners``."""
    kinds: list[str] = []
    for s in definition["surfaces"]:
        axis = str(s.get("control_axis", "none"))
        kinds += [axis, axis] if s.get("mirror", True) else [axis]
    return kinds


def _fill(img: np.ndarray, poly: np.ndarray, colour: Sequence[int]) -> None:
    """Fill the convex polygon ``poly`` ([n, 2] pixel x, y, either winding) in ``img``."""
    h, w = img.shape[:2]
    x0, y0 = np.floor(poly.min(axis=0)).astype(int)
    x1, y1 = np.ceil(poly.max(axis=0)).astype(int)
    x0, y0, x1, y1 = max(x0, 0), max(y0, 0), min(x1, w - 1), min(y1, h - 1)
    if x0 > x1 or y0 > y1:
        return
    ys, xs = np.mgrid[y0 : y1 + 1, x0 : x1 + 1]
    px, py = xs + 0.5, ys + 0.5
    pos = np.ones(px.shape, bool)
    neg = np.ones(px.shape, bool)
    n = len(poly)
    for k in range(n):
        ax, ay = poly[k]
        bx, by = poly[(k + 1) % n]
        cross = (bx - ax) * (py - ay) - (by - ay) * (px - ax)
        pos &= cross >= 0
        neg &= cross <= 0
    inside = pos | neg
    img[y0 : y1 + 1, x0 : x1 + 1][inside] = colour


def _line(
    img: np.ndarray, a: np.ndarray, b: np.ndarray, width: float, colour: Sequence[int]
) -> None:
    """A line ``width`` pixels wide from ``a`` to ``b`` (pixel x, y), as a filled quad."""
    d = b - a
    length = float(np.hypot(*d))
    if length < 1e-9:
        return
    n = np.array([-d[1], d[0]]) / length * (width / 2.0)
    _fill(img, np.array([a + n, b + n, b - n, a - n]), colour)


class ChaseView:
    """Draws frames of one aircraft (``aircraft``: a definition as ``pfc.Sim`` takes, or the
    dict ``Sim.definition()`` returns), ``size`` = (height, width) pixels."""

    def __init__(
        self,
        aircraft: Any = "trainer",
        *,
        size: tuple[int, int] = FRAME_SIZE,
        fov_deg: float = FOV_DEG,
    ) -> None:
        h, w = (int(v) for v in size)
        if h < 8 or w < 8:
            e = pfc.ArgumentError(
                f"size: expected (height, width) of at least 8 pixels, got {size}"
            )
            e.argument = "size"
            raise e
        if not 1.0 <= float(fov_deg) <= 170.0:
            e = pfc.ArgumentError(f"fov_deg: must be in [1, 170] deg, got {fov_deg}")
            e.argument = "fov_deg"
            raise e
        definition = (
            aircraft if isinstance(aircraft, dict) else pfc.aircraft_definition(aircraft)
        )
        self.corners = pfc.panel_corners(definition)
        self.colours = [PANEL_RGB.get(k, PANEL_RGB["none"]) for k in panel_kinds(definition)]
        span = 2.0 * float(np.abs(self.corners[..., 0]).max()) if len(self.corners) else 10.0
        #: The camera in the body frame, m.
        self.camera_body = np.array([0.0, UP_SPANS * span, BACK_SPANS * span])
        self.height, self.width = h, w
        #: Focal length, pixels.
        self.focal = (h / 2.0) / math.tan(math.radians(fov_deg) / 2.0)
        self.cx, self.cy = w / 2.0, h / 2.0
        u = (np.arange(w) + 0.5 - self.cx) / self.focal
        v = (np.arange(h) + 0.5 - self.cy) / self.focal
        uu, vv = np.meshgrid(u, v)
        # Camera-frame rays (x right, y up, z back): one per pixel centre.
        self._rays = np.stack([uu, -vv, -np.ones_like(uu)], axis=-1).reshape(-1, 3)

    def project(
        self, points: np.ndarray, eye: np.ndarray, rot: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """Pixel (x, y) ``[n, 2]`` and depth ``[n]`` (m, in front > 0) of world ``points``."""
        c = (np.asarray(points, np.float64) - eye) @ rot  # rows: rot.T @ (p - eye)
        depth = -c[:, 2]
        safe = np.where(np.abs(depth) < 1e-9, 1e-9, depth)
        px = np.stack(
            [self.cx + self.focal * c[:, 0] / safe, self.cy - self.focal * c[:, 1] / safe], 1
        )
        return px, depth

    def draw(
        self,
        position: Sequence[float],
        attitude: Sequence[float],
        *,
        heading_deg: float | None = None,
        gates: np.ndarray | None = None,
        next_gate: int = 0,
        gate_radius: float = 30.0,
        aim_point_m: float | None = None,
    ) -> np.ndarray:
        """One frame, uint8 ``[height, width, 3]``, of the aircraft at ``position`` (m) and
        ``attitude`` (x, y, z, w): with a ``heading_deg`` marker on the horizon, ``gates``
        (``[G, 3]`` m, world; those before ``next_gate`` are passed and not drawn), or the
        runway's aim point ``aim_point_m`` metres beyond the threshold."""
        rot = quat_matrix(attitude)
        pos = np.asarray(position, np.float64)
        eye = pos + rot @ self.camera_body
        img = self._background(eye, rot, aim_point_m)
        if heading_deg is not None:
            self._heading_marker(img, eye, rot, heading_deg)
        if gates is not None:
            self._gates(img, eye, rot, np.asarray(gates, np.float64), next_gate, gate_radius)
        self._aircraft(img, pos, eye, rot)
        return img

    def _background(self, eye: np.ndarray, rot: np.ndarray, aim: float | None) -> np.ndarray:
        d = self._rays @ rot.T  # world ray directions, one row per pixel
        dy = d[:, 1] / np.linalg.norm(d, axis=1)
        sky = np.clip(dy, 0.0, 1.0)[:, None] ** 0.5
        out = SKY_HORIZON + (SKY_ZENITH - SKY_HORIZON) * sky
        down = d[:, 1] < 0.0
        cam_y = max(float(eye[1]), 0.1)
        t = cam_y / -d[down, 1]
        hx = eye[0] + t * d[down, 0]
        hz = eye[2] + t * d[down, 2]
        # A pixel's footprint on the ground, m (grows with distance): lines stay a pixel or more.
        foot = t * np.linalg.norm(d[down], axis=1) / self.focal
        half = np.maximum(GRID_LINE_M / 2.0, 0.7 * foot)
        gx = np.abs((hx + GRID_M / 2.0) % GRID_M - GRID_M / 2.0)
        gz = np.abs((hz + GRID_M / 2.0) % GRID_M - GRID_M / 2.0)
        ground = np.where(((gx < half) | (gz < half))[:, None], GRID, GROUND)
        w2, length = pfc.RUNWAY_WIDTH_M / 2.0, pfc.RUNWAY_LENGTH_M
        on_runway = (np.abs(hx) < w2) & (hz < 0.0) & (hz > -length)
        ground[on_runway] = RUNWAY
        line = (
            on_runway
            & (np.abs(hx) < np.maximum(CENTRELINE_M / 2.0, 0.7 * foot))
            & ((-hz % DASH_PERIOD_M) < DASH_M)
        )
        if aim is not None:
            line |= (
                on_runway
                & (np.abs(hx) > AIM_BAR[0])
                & (np.abs(hx) < AIM_BAR[1])
                & (np.abs(-hz - aim) < AIM_LENGTH_M / 2.0)
            )
        ground[line] = MARKING
        dist = t * np.linalg.norm(d[down], axis=1)
        haze = (1.0 - np.exp(-dist / HAZE_M))[:, None]
        out[down] = ground + (HAZE - ground) * haze
        return np.clip(out, 0, 255).astype(np.uint8).reshape(self.height, self.width, 3)

    def _heading_marker(
        self, img: np.ndarray, eye: np.ndarray, rot: np.ndarray, heading: float
    ) -> None:
        h = math.radians(heading)
        # A point far along the heading at the camera's height: on the horizon.
        far = eye + 1.0e6 * np.array([math.sin(h), 0.0, -math.cos(h)])
        px, depth = self.project(far[None], eye, rot)
        if depth[0] <= 0.0:
            return
        x, y = px[0]
        s = max(6.0, self.height / 30.0)
        _fill(img, np.array([[x, y], [x - s, y - 1.6 * s], [x + s, y - 1.6 * s]]), TARGET)
        _line(img, np.array([x, y]), np.array([x, y + 2.0 * s]), 2.0, TARGET)

    def _gates(
        self,
        img: np.ndarray,
        eye: np.ndarray,
        rot: np.ndarray,
        gates: np.ndarray,
        nxt: int,
        radius: float,
    ) -> None:
        todo = list(range(max(0, int(nxt)), len(gates)))
        if not todo:
            return
        px, depth = self.project(gates[todo], eye, rot)
        # Far gates first, so the next one is drawn over them.
        for k in np.argsort(-depth):
            if depth[k] < NEAR_M:
                continue
            r = self.focal * radius / depth[k]
            c = px[k]
            colour = TARGET if todo[k] == nxt else TARGET_DIM
            width = max(2.0, r / 8.0)
            sq = c + r * np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]], np.float64)
            for j in range(4):
                _line(img, sq[j], sq[(j + 1) % 4], width, colour)

    def _aircraft(self, img: np.ndarray, pos: np.ndarray, eye: np.ndarray, rot: np.ndarray) -> None:
        if not len(self.corners):
            return
        world = pos + self.corners @ rot.T  # [P, 4, 3]
        px, depth = self.project(world.reshape(-1, 3), eye, rot)
        px, depth = px.reshape(-1, 4, 2), depth.reshape(-1, 4)
        for k in np.argsort(-depth.mean(axis=1)):
            if depth[k].min() < NEAR_M:
                continue
            _fill(img, px[k], self.colours[k])
            for j in range(4):
                _line(img, px[k, j], px[k, (j + 1) % 4], 1.2, OUTLINE)
