"""The forward camera: an off-screen TinyRenderer image from the robot's camera mount.

60 degrees of horizontal field of view (Girard et al. 2008). The 2008 robot used a
200 x 40 image; ours defaults to 80 x 16 (the same 5:1 shape, 0.75 degree per column),
which resolves a 50 cm resource out to the far corner of a 15 m arena (about 1.9
columns at 21 m) for a tenth of a millisecond (see benchmarks/bench_world.py).
"""

from __future__ import annotations

import numpy as np

from .body_params import CameraParams
from .bullet import pb


class Camera:
    """Renders RGB images (H x W x 3, uint8) for a given camera pose."""

    def __init__(self, client: int, params: CameraParams | None = None):
        self.client = client
        self.params = p = params or CameraParams()
        self._projection = pb.computeProjectionMatrixFOV(
            p.vfov_deg, p.width / p.height, p.near, p.far, physicsClientId=client
        )

    def render(self, position, orientation, width: int | None = None, height: int | None = None) -> np.ndarray:
        """Image seen from ``position`` looking along the +x axis of ``orientation``.

        ``width``/``height`` override the sensor size (e.g. a large still for a figure);
        the horizontal field of view stays the same.
        """
        p = self.params
        w, h = width or p.width, height or p.height
        rot = pb.getMatrixFromQuaternion(orientation, physicsClientId=self.client)
        forward = (rot[0], rot[3], rot[6])
        up = (rot[2], rot[5], rot[8])
        target = (position[0] + forward[0], position[1] + forward[1], position[2] + forward[2])
        view = pb.computeViewMatrix(position, target, up, physicsClientId=self.client)
        projection = self._projection
        if (w, h) != (p.width, p.height):
            shape = CameraParams(w, h, p.hfov_deg, p.near, p.far)
            projection = pb.computeProjectionMatrixFOV(
                shape.vfov_deg, w / h, p.near, p.far, physicsClientId=self.client
            )
        _, _, rgba, _, _ = pb.getCameraImage(
            w,
            h,
            view,
            projection,
            shadow=0,
            renderer=pb.ER_TINY_RENDERER,
            flags=pb.ER_NO_SEGMENTATION_MASK,
            physicsClientId=self.client,
        )
        return np.asarray(rgba, dtype=np.uint8).reshape(h, w, 4)[:, :, :3]
