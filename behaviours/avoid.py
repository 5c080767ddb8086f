"""AvoidObstacle: turn away from the nearer front side (Girard et al. 2008, SFL / SFR).

If the front-left reading is the nearer one the robot turns right (clockwise), and
conversely; it creeps forward while turning, or backs off when the nearer reading is
under ``avoid_backoff_distance``.
"""

from __future__ import annotations

from robot.percept import Percept

from .command import Command
from .params import BehaviourParams


def avoid(percept: Percept, params: BehaviourParams) -> Command:
    p = params
    nearest = min(percept.sfl, percept.sfr)
    turn = -p.avoid_turn_rate if percept.sfl <= percept.sfr else p.avoid_turn_rate
    v = p.avoid_backoff_speed if nearest < p.avoid_backoff_distance else p.avoid_speed
    return Command(v, turn)
