"""Speeds and gains of the behaviours [ours: the papers give none].

A Pioneer 2-DX cruises at 0.3-0.5 m/s; the 2008 robot's behaviours are described, not
parameterised, so every number here is a documented choice, overridable as data. The
on-resource width the approach slows down towards is not one of them: it is the
vision's, `robot.on_resource.ON_WIDTH` (45 degrees, Girard et al. 2008).
"""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class BehaviourParams:
    cruise_speed: float = 0.4  # m/s, wander and approach
    # Wander: forward at cruise speed, turn rate an Ornstein-Uhlenbeck process
    wander_turn_tau: float = 2.0  # s, correlation time of the turn rate
    wander_turn_sigma: float = 0.6  # rad/s, stationary standard deviation of the turn rate
    wander_turn_max: float = 1.2  # rad/s
    # Approach: visual servoing on the blob bearing
    approach_gain: float = 2.5  # rad/s per rad of bearing
    approach_min_speed_factor: float = 0.25  # near the resource, slow to this share of cruise
    approach_slow_width: float = math.radians(30.0)  # start slowing when the blob is this wide
    # AvoidObstacle: turn away from the nearer front side
    avoid_turn_rate: float = 1.2  # rad/s
    avoid_speed: float = 0.1  # m/s forward while turning
    avoid_backoff_distance: float = 0.45  # m: nearer than this, back off while turning
    avoid_backoff_speed: float = -0.1  # m/s

    def __post_init__(self) -> None:
        for name in ("cruise_speed", "wander_turn_tau", "wander_turn_sigma", "wander_turn_max",
                     "approach_gain", "avoid_turn_rate"):
            if not getattr(self, name) > 0:
                raise ValueError(f"behaviours.{name} must be > 0 (got {getattr(self, name)!r})")
