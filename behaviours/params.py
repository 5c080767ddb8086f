"""Speeds and gains of the behaviours [ours: the papers give none].

A Pioneer 2-DX cruises at 0.3-0.5 m/s; the 2008 robot's behaviours are described, not
parameterised, so every number here is a documented choice, declared with
`robot.param_spec.param` and overridable by a scenario's ``behaviour:`` mapping (docs/guides/scenario-files.md). The on-resource width the approach slows down towards is not one of
them: it is the vision's, `robot.on_resource.ON_WIDTH` (45 degrees, Girard et al. 2008).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from robot.param_spec import param
from robot.params import Params


@dataclass(frozen=True)
class BehaviourParams(Params):
    """Wander, approach and avoidance; speeds in m/s, turn rates in rad/s."""

    group = "behaviour"

    cruise_speed: float = param(0.4, gt=0, le=2, source="ours", doc="m/s, wander and approach")
    # Wander: forward at cruise speed, turn rate an Ornstein-Uhlenbeck process
    wander_turn_tau: float = param(2.0, gt=0, le=1000, source="ours", doc="s, correlation time of the turn rate")
    wander_turn_sigma: float = param(
        0.6, gt=0, le=10, source="ours", doc="rad/s, stationary standard deviation of the turn rate"
    )
    wander_turn_max: float = param(1.2, gt=0, le=10, source="ours", doc="rad/s, bound of the turn rate")
    # Approach: visual servoing on the blob bearing
    approach_gain: float = param(2.5, gt=0, le=100, source="ours", doc="rad/s per rad of bearing")
    approach_min_speed_factor: float = param(
        0.25, ge=0, le=1, source="ours", doc="near the resource, slow to this share of cruise"
    )
    approach_slow_width: float = param(
        math.radians(30.0),
        gt=0,
        le=math.pi,
        source="ours",
        doc="rad: start slowing when the blob is this wide (30 degrees)",
    )
    # AvoidObstacle: turn away from the nearer front side
    avoid_turn_rate: float = param(1.2, gt=0, le=10, source="ours", doc="rad/s")
    avoid_speed: float = param(0.1, ge=-2, le=2, source="ours", doc="m/s forward while turning")
    avoid_backoff_distance: float = param(
        0.45, ge=0, le=100, source="ours", doc="m: nearer than this, back off while turning"
    )
    avoid_backoff_speed: float = param(-0.1, ge=-2, le=2, source="ours", doc="m/s while backing off")
