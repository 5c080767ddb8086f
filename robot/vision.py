"""Colour-blob vision: OpenCV HSV thresholding of the camera image (no PyBullet here).

Each resource colour is a hue band with a saturation floor and a value floor (about
100: TinyRenderer draws pure red at about (185, 0, 0), grey walls and the white
background have no saturation). The mask of each colour is projected onto the image
columns and split into runs of consecutive columns: each run is a blob with a bearing
and an angular width computed with the pinhole model of the camera (columns to angles
through ``atan``; the field of view is the camera's, `robot.camera.CameraParams.hfov_deg`),
positive bearings to the robot's left. Resources stand upright on the
floor, so two of them are separate blobs exactly when their column ranges are
separate, which is what OpenCV's connected components would say too at ten times the
cost (about 55 us against 5 us per colour on an 80 x 16 image).

- ``seen``: at least one blob of that colour;
- ``on``: the widest blob spans at least `robot.on_resource.ON_WIDTH_DEG` (45 degrees,
  Girard et al. 2008): the robot faces the resource from close by.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np

from .body_params import CameraParams, VisionParams
from .percept import NOT_SEEN, ResourceView


@dataclass(frozen=True)
class HueBand:
    """OpenCV 8-bit HSV ranges: hue in [0, 180), saturation and value in [0, 255]."""

    hue_ranges: tuple[tuple[int, int], ...]
    min_saturation: int = 120
    min_value: int = 100


# E is red (hue wraps around 0), Ep is blue (hue 120) [Girard et al. 2008].
DEFAULT_BANDS = {
    "E": HueBand(((0, 10), (170, 179))),
    "Ep": HueBand(((110, 130),)),
}


@dataclass(frozen=True)
class Blob:
    bearing: float  # rad, + is left
    width: float  # rad
    pixels: int


@dataclass(frozen=True)
class ColourView:
    blobs: tuple[Blob, ...]
    on: bool

    @property
    def seen(self) -> bool:
        return bool(self.blobs)

    @property
    def widest(self) -> Blob | None:
        return max(self.blobs, key=lambda b: b.width) if self.blobs else None

    def summary(self) -> ResourceView:
        """The Percept's view of this colour: seen, on, the widest blob's bearing and width, the blob count."""
        if not self.blobs:
            return NOT_SEEN  # `on` needs a blob
        widest = self.widest
        return ResourceView(True, self.on, widest.bearing, widest.width, len(self.blobs))


class BlobDetector:
    """Turns an RGB image into one :class:`ColourView` per resource type.

    ``camera``: the camera's parameters (`robot.camera.CameraParams`, or anything with
    ``width`` and ``hfov_deg``), whose image it reads; a bare int is an image width with
    the camera's default field of view.
    """

    def __init__(self, camera, params: VisionParams | None = None, bands: dict[str, HueBand] | None = None):
        if isinstance(camera, int):
            camera = CameraParams(width=camera)
        width, hfov_deg = camera.width, camera.hfov_deg
        self.params = p = params or VisionParams()
        self.bands = bands or DEFAULT_BANDS
        focal = (width / 2.0) / math.tan(math.radians(hfov_deg) / 2.0)
        # Angle of every column *edge* (width + 1 of them), left edge of column 0 first.
        # math.atan, not np.arctan: NumPy's SIMD dispatch would make the angles CPU-dependent.
        self._edge_angle = [math.atan((width / 2.0 - k) / focal) for k in range(width + 1)]
        self._on_width = math.radians(p.on_width_deg)

    def masks(self, rgb: np.ndarray) -> dict[str, np.ndarray]:
        """Binary masks (uint8, 255 = colour present) per resource type."""
        hsv = cv2.cvtColor(rgb, cv2.COLOR_RGB2HSV)
        out = {}
        for name, band in self.bands.items():
            mask = None
            for lo, hi in band.hue_ranges:
                part = cv2.inRange(hsv, (lo, band.min_saturation, band.min_value), (hi, 255, 255))
                mask = part if mask is None else cv2.bitwise_or(mask, part)
            out[name] = mask
        return out

    def empty(self) -> dict[str, ColourView]:
        """What `detect` returns for an image with nothing of any band's colour in it."""
        return {name: ColourView((), False) for name in self.bands}

    def detect(self, rgb: np.ndarray) -> dict[str, ColourView]:
        views = {}
        angles, smallest, n = self._edge_angle, self.params.min_blob_px, len(self._edge_angle) - 1
        for name, mask in self.masks(rgb).items():
            blobs = []
            if cv2.countNonZero(mask):
                # pixels per column, then the runs of columns with any: a plain loop over a list
                # (80 columns) costs less than NumPy's calls on arrays this small
                columns = (cv2.reduce(mask, 0, cv2.REDUCE_SUM, dtype=cv2.CV_32S)[0] // 255).tolist()
                x = 0
                while x < n:
                    if not columns[x]:
                        x += 1
                        continue
                    x0 = x
                    while x < n and columns[x]:
                        x += 1
                    area = sum(columns[x0:x])  # columns x0 .. x - 1
                    if area >= smallest:
                        left, right = angles[x0], angles[x]
                        blobs.append(Blob(bearing=0.5 * (left + right), width=left - right, pixels=area))
            on = any(b.width >= self._on_width for b in blobs)
            views[name] = ColourView(tuple(blobs), on)
        return views
