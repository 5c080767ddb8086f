"""Off-screen frame dumps: the robot's camera view and an overhead map of the arena.

The overhead view is drawn with OpenCV from the world's geometry (walls, obstacles,
resources, robot and heading, the camera's field of view and an optional trail), so it
is exact, cheap and independent of the renderer. The camera frame is the sensor image
itself, enlarged without interpolation so every pixel the vision used stays visible,
or a larger render from the same pose for figures.

Files are written whole (to a unique temporary name in the same folder, then renamed),
so an interrupted dump never leaves a truncated PNG, a failed one leaves nothing, and two
processes writing the same frame do not collide.
"""

from __future__ import annotations

import math
import os
import tempfile
from collections.abc import Iterable, Sequence
from pathlib import Path

import cv2
import numpy as np

from .camera import CameraParams
from .scenario import Layout, Scenario

# BGR colours for OpenCV drawing
_BGR = {
    "E": (40, 40, 230),
    "Ep": (230, 60, 40),
    "wall": (110, 110, 110),
    "obstacle": (80, 100, 120),
    "floor": (245, 245, 245),
    "robot": (40, 40, 40),
    "trail": (170, 170, 60),
    "fov": (200, 200, 200),
}


def overhead_image(
    scenario: Scenario,
    layout: Layout,
    pose: tuple[float, float, float],
    trail: Sequence[tuple[float, float]] | None = None,
    px_per_m: float = 40.0,
    hfov_deg: float | None = None,
) -> np.ndarray:
    """A top-down RGB image of the arena with the robot at ``pose`` = (x, y, yaw); the cone
    drawn is ``hfov_deg`` wide (default: the camera's, `robot.camera.CameraParams`)."""
    if hfov_deg is None:
        hfov_deg = CameraParams.hfov_deg
    a = scenario.arena
    margin = a.wall_thickness + 0.2
    extent = a.half + margin
    n = int(round(2 * extent * px_per_m))
    img = np.full((n, n, 3), _BGR["floor"], dtype=np.uint8)

    def px(x: float, y: float) -> tuple[int, int]:
        return int(round((x + extent) * px_per_m)), int(round((extent - y) * px_per_m))

    t = a.wall_thickness
    cv2.rectangle(img, px(-a.half - t, a.half + t), px(a.half + t, -a.half - t), _BGR["wall"], -1)
    cv2.rectangle(img, px(-a.half, a.half), px(a.half, -a.half), _BGR["floor"], -1)
    for o in scenario.obstacles:
        c, s = math.cos(math.radians(o.yaw_deg)), math.sin(math.radians(o.yaw_deg))
        hx, hy = o.size[0] / 2, o.size[1] / 2
        corners = [
            (o.position[0] + c * dx - s * dy, o.position[1] + s * dx + c * dy)
            for dx, dy in ((-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy))
        ]
        cv2.fillPoly(img, [np.array([px(*p) for p in corners], dtype=np.int32)], _BGR["obstacle"])
    half = scenario.resources.size / 2
    for r in layout.resources:
        x, y = r.position
        cv2.rectangle(img, px(x - half, y + half), px(x + half, y - half), _BGR[r.type], -1)
    x, y, yaw = pose
    fov = math.radians(hfov_deg) / 2
    reach = 2.0
    cone = [
        px(x, y),
        px(x + reach * math.cos(yaw + fov), y + reach * math.sin(yaw + fov)),
        px(x + reach * math.cos(yaw - fov), y + reach * math.sin(yaw - fov)),
    ]
    cv2.polylines(img, [np.array(cone, dtype=np.int32)], True, _BGR["fov"], 1, cv2.LINE_AA)
    if trail is not None and len(trail) > 1:
        cv2.polylines(img, [np.array([px(*p) for p in trail], dtype=np.int32)], False, _BGR["trail"], 1, cv2.LINE_AA)
    radius = max(2, int(round(0.25 * px_per_m)))
    cv2.circle(img, px(x, y), radius, _BGR["robot"], -1, cv2.LINE_AA)
    nose = px(x + 0.45 * math.cos(yaw), y + 0.45 * math.sin(yaw))
    cv2.line(img, px(x, y), nose, (255, 255, 255), max(1, radius // 3), cv2.LINE_AA)
    return cv2.cvtColor(img, cv2.COLOR_BGR2RGB)


def enlarge(rgb: np.ndarray, factor: int = 8) -> np.ndarray:
    """Nearest-neighbour enlargement: each sensor pixel becomes a ``factor`` square."""
    return cv2.resize(rgb, None, fx=factor, fy=factor, interpolation=cv2.INTER_NEAREST)


_UMASK = os.umask(0o022)
os.umask(_UMASK)


def write_png(path: str | Path, rgb: np.ndarray) -> Path:
    """Write an RGB image as PNG atomically: to a unique temporary ``.<name>.<random>.tmp.png``
    beside it (the suffix tells OpenCV the format), then renamed; removed on any failure."""
    path = Path(path)
    fd, name = tempfile.mkstemp(prefix=f".{path.stem}.", suffix=".tmp.png", dir=path.parent)
    try:
        os.close(fd)
        if not cv2.imwrite(name, cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR)):
            raise OSError(f"could not write {path}")
        os.chmod(name, 0o666 & ~_UMASK)
        os.replace(name, path)
    finally:
        if os.path.exists(name):
            os.unlink(name)
    return path


class FrameWriter:
    """Numbered camera and overhead frames in one folder, for figures and videos.

    ``ffmpeg -i DIR/overhead_%05d.png video.mp4`` turns a dump into a video.
    """

    def __init__(
        self,
        out_dir: str | Path,
        scenario: Scenario,
        layout: Layout,
        enlarge_by: int = 8,
        px_per_m: float = 40.0,
        hfov_deg: float | None = None,
    ):
        self.out_dir = Path(out_dir)
        self.out_dir.mkdir(parents=True, exist_ok=True)
        self.scenario, self.layout = scenario, layout
        self.enlarge_by, self.px_per_m = enlarge_by, px_per_m
        self.hfov_deg = hfov_deg  # the camera's field of view, for the overhead cone
        self.index = 0
        self.trail: list[tuple[float, float]] = []

    def write(
        self, camera_rgb: np.ndarray, pose: tuple[float, float, float], extra: Iterable[tuple[str, np.ndarray]] = ()
    ) -> list[Path]:
        self.trail.append((pose[0], pose[1]))
        i = self.index
        paths = [
            write_png(self.out_dir / f"camera_{i:05d}.png", enlarge(camera_rgb, self.enlarge_by)),
            write_png(
                self.out_dir / f"overhead_{i:05d}.png",
                overhead_image(self.scenario, self.layout, pose, self.trail, self.px_per_m, self.hfov_deg),
            ),
        ]
        paths += [write_png(self.out_dir / f"{name}_{i:05d}.png", rgb) for name, rgb in extra]
        self.index += 1
        return paths
