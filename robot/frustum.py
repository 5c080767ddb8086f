"""Can any resource appear in the camera image? A conservative view-frustum test.

The camera (`robot.camera`) sees what lies inside its view frustum: the pyramid of its
horizontal and vertical fields of view between the near and the far plane. A resource
is an upright box (`robot.world`), so it cannot cover a single pixel when all eight of
its corners lie outside one of the frustum's six planes. When that holds for every
resource, the image has nothing coloured in it and the blob vision would return nothing:
`robot.senses` then skips the render and the vision and returns that empty result.

The test is conservative on purpose: a box straddling a frustum corner is reported as
possibly visible although it may not be (the render then decides, as before), and
everything is widened by a margin so that rounding in the renderer cannot draw a pixel
the test ruled out: every box grows by :data:`MARGIN_M` on each side, every half field
of view by :data:`MARGIN_DEG`, the far plane moves out by :data:`MARGIN_M` and the near
plane in by the same (to the camera's own plane with the default camera). Only
resources count: walls, obstacles, the robot and the background are grey or brown
without the saturation any hue band of `robot.vision` requires (tests/test_frustum.py
renders them from many poses and finds no blob).

No PyBullet here: the camera pose is the (position, quaternion (x, y, z, w)) pair that
`robot.drive.DifferentialDrive.camera_pose` returns, with the optical axis along the
frame's +x and the image's up along its +z, as `robot.camera.Camera.render` uses it.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

#: metres added to every side of each resource box, and to the near and far distances
MARGIN_M = 0.05
#: degrees added to each half field of view (a column of the default camera is 0.75 degree)
MARGIN_DEG = 1.5


@dataclass(frozen=True)
class Boxes:
    """Axis-aligned boxes of one size: ``centres`` ((x, y, z) each) and ``half`` extents."""

    centres: tuple[tuple[float, float, float], ...]
    half: tuple[float, float, float]


def resource_boxes(
    centres: Sequence[tuple[float, float]], size: float, height: float, margin: float = MARGIN_M
) -> Boxes:
    """The upright square boxes of side ``size`` standing on the floor (z from 0 to
    ``height``) at ``centres`` (as `robot.world` builds the resources, unrotated), each
    grown by ``margin`` on every side."""
    return Boxes(
        tuple((float(x), float(y), height / 2.0) for x, y in centres),
        (size / 2.0 + margin, size / 2.0 + margin, height / 2.0 + margin),
    )


class ViewFrustum:
    """The frustum of a camera (`robot.camera.CameraParams`: ``hfov_deg``, ``vfov_deg``,
    ``near``, ``far``), widened by the margins, as six outward planes in the camera frame."""

    def __init__(self, camera, margin_m: float = MARGIN_M, margin_deg: float = MARGIN_DEG):
        a = math.radians(camera.hfov_deg / 2.0 + margin_deg)
        v = math.radians(camera.vfov_deg / 2.0 + margin_deg)
        if not (a < math.pi / 2 and v < math.pi / 2):
            raise ValueError(
                f"frustum: a half field of view plus the margin must stay below 90 degrees "
                f"(got {math.degrees(a):g} and {math.degrees(v):g})"
            )
        self._sin_h, self._cos_h, self._sin_v, self._cos_v = math.sin(a), math.cos(a), math.sin(v), math.cos(v)
        self._near = camera.near - margin_m  # a point is outside when it is nearer than this ...
        self._far = camera.far + margin_m  # ... or farther along the optical axis than this

    def planes(self, position: Sequence[float], orientation: Sequence[float]) -> list[tuple[float, ...]]:
        """The six planes (nx, ny, nz, d) in the world frame, normals pointing out: a point
        p is outside a plane when n . p + d > 0. Left, right, near, far, top, bottom."""
        x, y, z, w = orientation  # rotation matrix columns: f (optical axis), l (left), u (up)
        fx, fy, fz = 1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y + z * w), 2.0 * (x * z - y * w)
        lx, ly, lz = 2.0 * (x * y - z * w), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z + x * w)
        ux, uy, uz = 2.0 * (x * z + y * w), 2.0 * (y * z - x * w), 1.0 - 2.0 * (x * x + y * y)
        px, py, pz = position
        sh, ch, sv, cv = self._sin_h, self._cos_h, self._sin_v, self._cos_v
        fp = fx * px + fy * py + fz * pz
        lp = lx * px + ly * py + lz * pz
        up = ux * px + uy * py + uz * pz
        return [
            (-sh * fx + ch * lx, -sh * fy + ch * ly, -sh * fz + ch * lz, sh * fp - ch * lp),  # left
            (-sh * fx - ch * lx, -sh * fy - ch * ly, -sh * fz - ch * lz, sh * fp + ch * lp),  # right
            (-fx, -fy, -fz, fp + self._near),  # near: f . (p' - p) < near
            (fx, fy, fz, -fp - self._far),  # far: f . (p' - p) > far
            (-sv * fx + cv * ux, -sv * fy + cv * uy, -sv * fz + cv * uz, sv * fp - cv * up),  # top
            (-sv * fx - cv * ux, -sv * fy - cv * uy, -sv * fz - cv * uz, sv * fp + cv * up),
        ]  # bottom

    def outside(self, position: Sequence[float], orientation: Sequence[float], boxes: Boxes) -> list[bool]:
        """Per box: True when the whole box lies outside one plane of the frustum of a
        camera at ``position`` with ``orientation`` (so no pixel can show it)."""
        planes = self._box_planes(position, orientation, boxes.half)
        return [any(nx * cx + ny * cy + nz * cz + d > 0.0 for nx, ny, nz, d in planes) for cx, cy, cz in boxes.centres]

    def may_see(self, position: Sequence[float], orientation: Sequence[float], boxes: Boxes) -> bool:
        """False only when no box can cover a pixel of the image."""
        planes = self._box_planes(position, orientation, boxes.half)
        for cx, cy, cz in boxes.centres:
            for nx, ny, nz, d in planes:
                if nx * cx + ny * cy + nz * cz + d > 0.0:
                    break  # this box is outside this plane
            else:
                return True
        return False

    def _box_planes(self, position, orientation, half) -> list[tuple[float, float, float, float]]:
        """The planes with ``d`` lowered by each normal's reach over a box of ``half``
        extents: a box centred at c lies outside when n . c + d > 0 (all its corners do)."""
        hx, hy, hz = half
        return [
            (nx, ny, nz, d - (abs(nx) * hx + abs(ny) * hy + abs(nz) * hz))
            for nx, ny, nz, d in self.planes(position, orientation)
        ]


def body_out_of_view(
    frustum: ViewFrustum,
    position: Sequence[float],
    orientation: Sequence[float],
    links: Sequence[tuple[Sequence[float], Sequence[float]]],
    margin: float = 0.01,
) -> bool:
    """Whether no link of the camera's own robot can cover a pixel: each link's box (``links``:
    (lower, upper) corners in the world, grown by ``margin``) lies outside one plane of the
    frustum of the camera at ``position`` and ``orientation``. The camera is fixed to the
    robot, so what holds at one pose holds at every pose (`robot.senses` then keeps the robot
    out of TinyRenderer's work: the same image, 40 us less a frame)."""
    for lo, hi in links:
        centre = tuple((a + b) / 2.0 for a, b in zip(lo, hi))
        half = tuple((b - a) / 2.0 + margin for a, b in zip(lo, hi))
        if not frustum.outside(position, orientation, Boxes((centre,), half))[0]:
            return False
    return True
