"""The eight actions of the survival task mapped onto the behaviour kinds.

Action names are those of ``selection.ACTIONS`` (this package does not import the
selection package: the names are plain strings, checked against each other in
tests). Movement actions produce wheel commands that the arbitration blends; the
consumptive actions and Sleep stop the robot.
"""

from __future__ import annotations

from typing import Callable

import numpy as np

from robot.percept import Percept

from .approach import approach
from .avoid import Avoid
from .command import Command
from .params import BehaviourParams
from .stop import stop
from .wander import Wander

MOVEMENT = ("WanderEp", "ApproachEp", "WanderE", "ApproachE", "AvoidObstacle")
STILL = ("ReloadEp", "ReloadE", "Sleep")


class Repertoire:
    """One wander state shared by WanderE and WanderEp, and the stateless behaviours."""

    def __init__(self, rng: np.random.Generator, params: BehaviourParams | None = None, dt: float = 0.1):
        self.params = p = params or BehaviourParams()
        self.wander = Wander(rng, p, dt)
        self.avoid = Avoid(p, dt)
        self._by_action: dict[str, Callable[[Percept], Command]] = {
            "WanderEp": self.wander,
            "WanderE": self.wander,
            "ApproachEp": lambda q: approach(q, "Ep", p),
            "ApproachE": lambda q: approach(q, "E", p),
            "AvoidObstacle": self.avoid,
            "ReloadEp": stop,
            "ReloadE": stop,
            "Sleep": stop,
        }

    @property
    def actions(self) -> tuple[str, ...]:
        return tuple(self._by_action)

    def command(self, action: str, percept: Percept) -> Command:
        try:
            behaviour = self._by_action[action]
        except KeyError:
            raise ValueError(f"unknown action {action!r}; allowed: {', '.join(self._by_action)}") from None
        return behaviour(percept)
