"""The frames of a trial's video, drawn from its recording (matplotlib Agg, blitting).

Each frame shows the overhead view (the arena's walls, its obstacles and resources, the
robot's trail and heading), the E and Ep gauges, the action that took effect and the GPi
output of every channel, at the recording's cycle nearest before the frame's time
(`FrameRenderer`). The arena is read from the scenario file named in the recording's
``meta["scenario_file"]`` when that file exists and loads (a shipped layout's relative path
is also looked up in the installed ``scenarios/layouts``); otherwise the walls are drawn
around the robot's path (`arena_of`). A frame may get the robot's camera image in a strip
below it (`with_camera_strip`). `scenarios.analysis.video` encodes the frames. The module
imports no simulator: a saved recording is all it needs.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.backends.backend_agg import FigureCanvasAgg  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from matplotlib.patches import Circle, Rectangle  # noqa: E402

from robot.errors import ScenarioError  # noqa: E402
from robot.scenario_files import load_scenario  # noqa: E402

from .. import LAYOUTS  # noqa: E402
from ..core.colours import channel_colour  # noqa: E402

#: Frame size in pixels (both multiples of 16, as H.264 encoders want).
FRAME_SIZE = (960, 544)
_DPI = 100
#: Height (px) of the optional camera strip under the frame (frames are then FRAME_SIZE[1] + this high).
CAMERA_STRIP_HEIGHT = 128
_RESOURCE_COLOURS = {"E": "#cb181d", "Ep": "#2171b5"}


def arena_of(rec: Mapping) -> dict:
    """What the overhead view draws: ``half`` (half the arena's side, m), ``obstacles``
    (centre, size, yaw in degrees) and ``resources`` (type, centre). From the scenario file
    named in the meta when it loads, else around the recorded path and the layout."""
    meta = rec.get("meta", {}) if isinstance(rec.get("meta"), Mapping) else {}
    layout = meta.get("layout") if isinstance(meta.get("layout"), Mapping) else {}
    resources = [
        (str(r.get("type")), tuple(map(float, r.get("position", (0.0, 0.0)))))
        for r in layout.get("resources", [])
        if isinstance(r, Mapping)
    ]
    half, obstacles = None, []
    source = meta.get("scenario_file")
    if (
        isinstance(source, str)
        and not Path(source).is_file()
        and Path(source).parent.as_posix().endswith("scenarios/layouts")
    ):
        source = str(LAYOUTS / Path(source).name)  # a shipped layout named relative to another folder
    if isinstance(source, str) and Path(source).is_file():
        try:
            scenario = load_scenario(source)
        except (ScenarioError, OSError, ValueError):
            scenario = None
        if scenario is not None:
            half = scenario.arena.half
            obstacles = [(o.position, o.size, o.yaw_deg) for o in scenario.obstacles]
    if half is None:
        points = [np.abs(np.asarray(rec["pose"])[:, :2]).ravel()] + [np.abs(p) for _, p in resources]
        reach = max((float(np.max(p)) for p in points if len(p)), default=1.0)
        half = reach + 0.5
    return {"half": float(half), "obstacles": obstacles, "resources": resources}


_STAMP_HEIGHT = 30  # px


def _stamp(text: str, fontsize: float, colour: str = "black", **font) -> np.ndarray:
    """``text`` rendered once, dark on white, as an RGB array _STAMP_HEIGHT px high, vertically
    centred and cropped on the right: frames paste it (darkest wins) instead of laying out glyphs
    every frame, which is the costly part of a frame."""
    fig = Figure(figsize=(6.0, _STAMP_HEIGHT / _DPI), dpi=_DPI, facecolor="white")
    canvas = FigureCanvasAgg(fig)
    fig.text(0.0, 0.5, text, fontsize=fontsize, color=colour, va="center", **font)
    canvas.draw()
    img = np.asarray(canvas.buffer_rgba())[:, :, :3]
    ink = np.flatnonzero((img < 250).any(axis=(0, 2)))
    return img[:, : (ink[-1] + 1 if ink.size else 1)].copy()


def _paste(frame: np.ndarray, stamp: np.ndarray, left: int, centre_row: int) -> None:
    """Darken ``frame`` with ``stamp`` whose left edge is at column ``left``, centred on ``centre_row``."""
    top = centre_row - stamp.shape[0] // 2
    h, w = frame.shape[:2]
    r0, c0 = max(top, 0), max(left, 0)
    r1, c1 = min(top + stamp.shape[0], h), min(left + stamp.shape[1], w)
    if r1 > r0 and c1 > c0:
        region = frame[r0:r1, c0:c1]
        np.minimum(region, stamp[r0 - top : r1 - top, c0 - left : c1 - left], out=region)


class _Clock:
    """Renders ``"123.4 s"`` from per-character monospace stamps (fixed advance)."""

    CHARS = "0123456789.-s "

    def __init__(self, fontsize: float):
        one, ten = (_stamp(n * "0", fontsize, family="DejaVu Sans Mono").shape[1] for n in (1, 10))
        self.cell = max(int(round((ten - one) / 9)), 1)
        self.glyphs = {}
        for c in self.CHARS:
            g = (
                _stamp(c, fontsize, family="DejaVu Sans Mono")
                if c != " "
                else np.full((_STAMP_HEIGHT, 1, 3), 255, np.uint8)
            )
            cell = np.full((_STAMP_HEIGHT, self.cell, 3), 255, np.uint8)
            cell[:, : min(self.cell, g.shape[1])] = g[:, : self.cell]
            self.glyphs[c] = cell

    def __call__(self, text: str) -> np.ndarray:
        return np.concatenate([self.glyphs.get(c, self.glyphs[" "]) for c in text], axis=1)


class FrameRenderer:
    """Draws the frames of one recording: the static parts once, then per frame only what moves (blitting)."""

    def __init__(self, rec: Mapping, title: str = ""):
        self.rec = rec
        self.actions = list(rec["actions"])
        self.pose = np.asarray(rec["pose"])
        self.E, self.Ep = np.asarray(rec["E"]), np.asarray(rec["Ep"])
        self.effect = np.asarray(rec["effect"])
        self.gpi = np.asarray(rec["gpi"], dtype=float)
        self.time_s = np.asarray(rec["time_s"])
        self.has_gpi = bool(np.isfinite(self.gpi).any())
        arena = arena_of(rec)
        half = arena["half"]
        w, h = FRAME_SIZE
        fig = plt.figure(figsize=(w / _DPI, h / _DPI), dpi=_DPI)
        self.fig = fig
        top = fig.add_axes((0.02, 0.05, 0.52, 0.88))
        top.set_xlim(-half * 1.03, half * 1.03)
        top.set_ylim(-half * 1.03, half * 1.03)
        top.set_aspect("equal")
        top.set_xticks([])
        top.set_yticks([])
        top.add_patch(Rectangle((-half, -half), 2 * half, 2 * half, fill=False, lw=2.0, color="#333333"))
        for (x, y), (sx, sy), yaw in arena["obstacles"]:
            patch = Rectangle((x - sx / 2, y - sy / 2), sx, sy, color="#777777")
            patch.set_transform(matplotlib.transforms.Affine2D().rotate_deg_around(x, y, yaw) + top.transData)
            top.add_patch(patch)
        for rtype, (x, y) in arena["resources"]:
            top.add_patch(Circle((x, y), 0.25, color=_RESOURCE_COLOURS.get(rtype, "#31a354"), alpha=0.8))
            top.text(x, y, rtype, ha="center", va="center", fontsize=7, color="white")
        top.set_title(title, fontsize=9)
        (self.trail,) = top.plot([], [], lw=0.8, color="#6baed6", animated=True)
        self.body = Circle((0.0, 0.0), max(0.2, half / 40), color="#08306b", animated=True)
        top.add_patch(self.body)
        (self.heading,) = top.plot([], [], lw=2.0, color="#fdae6b", animated=True)
        # static words in the background, only the changing value drawn per frame (glyphs are the costly part)
        top.text(0.02, 0.96, "t =", transform=top.transAxes, va="center", fontsize=9)
        self.clock = _Clock(9)
        x, y = top.transAxes.transform((0.09, 0.96))
        self.clock_at = (int(round(x)), int(round(h - y)))
        self.top, self.half = top, half

        gauges = fig.add_axes((0.64, 0.80, 0.33, 0.12))
        gauges.set_xlim(0, 1)
        gauges.set_yticks([0, 1], ["Ep", "E"])
        gauges.set_xticks([0, 0.5, 1])
        gauges.set_title("inner state", fontsize=9)
        self.gauge_bars = gauges.barh([1, 0], [0, 0], color=["#cb181d", "#2171b5"], animated=True)

        bars = fig.add_axes((0.64, 0.08, 0.33, 0.58))
        n = len(self.actions)
        bars.set_ylim(-0.5, n - 0.5)
        bars.invert_yaxis()
        bars.set_yticks(range(n), self.actions, fontsize=7)
        bars.set_xlabel("GPi output (low: selected)" if self.has_gpi else "selector without GPi", fontsize=8)
        finite = self.gpi[np.isfinite(self.gpi)]
        bars.set_xlim(
            min(0.0, float(finite.min()) if finite.size else 0.0),
            max(0.1, float(finite.max()) * 1.05 if finite.size else 1.0),
        )
        fig.text(0.64, 0.70, "took effect:", fontsize=10, va="center")
        self.effect_at = (int(round(0.75 * w)), int(round(h * (1 - 0.70))))
        self.effect_names = {
            name: _stamp(name, 10, channel_colour(name), fontweight="bold") for name in [*self.actions, "none"]
        }
        self.gpi_bars = bars.barh(range(n), np.zeros(n), color=[channel_colour(a) for a in self.actions], animated=True)
        self.moving = [self.trail, self.body, self.heading, *self.gauge_bars, *self.gpi_bars]
        fig.canvas.draw()
        self.background = fig.canvas.copy_from_bbox(fig.bbox)

    def row_at(self, t: float) -> int:
        """The last recorded cycle at or before trial time ``t`` (the first for t before it)."""
        return max(int(np.searchsorted(self.time_s, t + 1e-9, side="right")) - 1, 0)

    def frame(self, i: int) -> np.ndarray:
        """The RGB image (height x width x 3, uint8) of recorded cycle ``i``."""
        x, y, yaw = self.pose[i]
        self.trail.set_data(self.pose[: i + 1, 0], self.pose[: i + 1, 1])
        self.body.center = (x, y)
        r = self.body.radius * 2.2
        self.heading.set_data([x, x + r * math.cos(yaw)], [y, y + r * math.sin(yaw)])
        self.gauge_bars[0].set_width(float(self.E[i]))
        self.gauge_bars[1].set_width(float(self.Ep[i]))
        k = int(self.effect[i])
        name = self.actions[k] if 0 <= k < len(self.actions) else "none"
        for j, bar in enumerate(self.gpi_bars):
            g = self.gpi[i, j]
            bar.set_width(float(g) if np.isfinite(g) else 0.0)
            bar.set_edgecolor("black" if j == k else "none")
            bar.set_linewidth(1.5 if j == k else 0.0)
        canvas = self.fig.canvas
        canvas.restore_region(self.background)
        for artist in self.moving:
            artist.axes.draw_artist(artist) if artist.axes is not None else self.fig.draw_artist(artist)
        image = np.asarray(canvas.buffer_rgba())[:, :, :3].copy()
        _paste(image, self.clock(f"{self.time_s[i]:.1f} s"), *self.clock_at)
        _paste(image, self.effect_names[name], *self.effect_at)
        return image

    def close(self) -> None:
        plt.close(self.fig)


def with_camera_strip(frame: np.ndarray, camera: np.ndarray | None) -> np.ndarray:
    """``frame`` with a CAMERA_STRIP_HEIGHT px white strip below it holding ``camera`` (an RGB
    image, scaled nearest-neighbour to the strip's height and centred; a blank strip for None)."""
    h, w = frame.shape[:2]
    strip = np.full((CAMERA_STRIP_HEIGHT, w, 3), 255, np.uint8)
    if camera is not None:
        camera = np.asarray(camera)[:, :, :3]
        width = min(w, max(1, int(round(camera.shape[1] * CAMERA_STRIP_HEIGHT / camera.shape[0]))))
        rows = np.arange(CAMERA_STRIP_HEIGHT) * camera.shape[0] // CAMERA_STRIP_HEIGHT
        cols = np.arange(width) * camera.shape[1] // width
        left = (w - width) // 2
        strip[:, left : left + width] = camera[rows][:, cols]
        grey = 150  # a frame around the image: a camera that sees nothing is white too
        strip[[0, -1], max(left - 1, 0) : left + width + 1] = grey
        strip[:, [max(left - 1, 0), min(left + width, w - 1)]] = grey
    return np.concatenate([frame, strip], axis=0)
