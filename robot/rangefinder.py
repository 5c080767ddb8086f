"""The ring of range sensors: 16 horizontal rays of 5 m in one batched ray test.

Girard et al. 2008 used a ring of 16 sonars with a 5 m range. Ray k points at
``2*pi*(k + 0.5)/16`` from straight ahead, counter-clockwise: rays 0 and 15 straddle the
heading at +/-11.25 degrees. Readings are distances from the robot's centre (rays start
inside the robot's own body, which Bullet's ray test does not report), ``max_range``
when nothing is hit. Resources have no collision shape, so rays pass through them.

``SFL`` / ``SFR`` (2008, front-left / front-right) are the nearest readings of the two
rays on each side of the heading (+11.25 and +33.75 degrees; -11.25 and -33.75 degrees),
which together cover the robot's width ahead of it.
"""

from __future__ import annotations

import math

import numpy as np

from .body_params import RangeParams
from .bullet import pb


class RangeRing:
    def __init__(self, client: int, params: RangeParams | None = None):
        self.client = client
        self.params = p = params or RangeParams()
        self._angle_list = p.angles.tolist()
        quarter = p.n_rays // 8  # rays per side within 45 degrees of the heading
        self.left_front = tuple(range(quarter))
        self.right_front = tuple(range(p.n_rays - quarter, p.n_rays))

    def read(self, x: float, y: float, yaw: float) -> np.ndarray:
        """Distances (m) of the ``n_rays`` rays from (x, y) with heading ``yaw``."""
        p = self.params
        # Scalar math.cos/sin, not NumPy's: its SIMD dispatch would make the rays CPU-dependent.
        r, h, cos, sin = p.max_range, p.height, math.cos, math.sin
        ends = [(x + r * cos(yaw + a), y + r * sin(yaw + a), h) for a in self._angle_list]
        hits = pb.rayTestBatch([(x, y, h)] * p.n_rays, ends, physicsClientId=self.client)
        fractions = np.fromiter((hit[2] if hit[0] >= 0 else 1.0 for hit in hits), float, p.n_rays)
        return fractions * p.max_range

    def front(self, ranges: np.ndarray) -> tuple[float, float]:
        """(SFL, SFR) from a reading of the ring."""
        q = len(self.left_front)
        return float(ranges[:q].min()), float(ranges[-q:].min())
