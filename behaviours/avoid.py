"""AvoidObstacle: turn away from the nearer side (Girard et al. 2008, SFL / SFR).

On the first cycle of an avoidance bout the robot picks its turn: away from the nearer
front reading (SFL < SFR: turn right, clockwise), or, when the two are equal (a corner,
a wall met head on), towards the side whose half of the ray ring sees more free space.
It then keeps that turn for as long as the bout lasts (consecutive cycles), so it cannot
dither between left and right in a corner. It creeps forward while turning, or backs
off when the nearer front reading is under ``avoid_backoff_distance``.
"""

from __future__ import annotations

from robot.percept import Percept

from .command import Command
from .params import BehaviourParams


class Avoid:
    def __init__(self, params: BehaviourParams | None = None, dt: float = 0.1):
        self.params = params or BehaviourParams()
        self.dt = dt
        self._last_time: float | None = None
        self._turn = 0.0

    def choose_turn(self, percept: Percept) -> float:
        rate = self.params.avoid_turn_rate
        if percept.sfl != percept.sfr:
            return -rate if percept.sfl < percept.sfr else rate
        n = len(percept.ranges)
        left = sum(percept.ranges[: n // 2])  # rays 0 .. n/2-1 point to the left half
        right = sum(percept.ranges[n // 2 :])
        return -rate if left < right else rate

    def __call__(self, percept: Percept) -> Command:
        p = self.params
        ongoing = self._last_time is not None and 0.0 <= percept.time_s - self._last_time <= 1.5 * self.dt
        if not ongoing and percept.time_s != self._last_time:
            self._turn = self.choose_turn(percept)
        self._last_time = percept.time_s
        v = p.avoid_backoff_speed if min(percept.sfl, percept.sfr) < p.avoid_backoff_distance else p.avoid_speed
        return Command(v, self._turn)


def avoid(percept: Percept, params: BehaviourParams) -> Command:
    """One stateless decision (the first cycle of a bout)."""
    return Avoid(params)(percept)
