"""Wander: random exploration, shared by the WanderE and WanderEp channels (Coninx et al. §2.2).

Forward at cruise speed with a turn rate that follows an Ornstein-Uhlenbeck process
(correlation time ``wander_turn_tau``, stationary deviation ``wander_turn_sigma``),
discretised exactly at the decision period:
``omega <- a * omega + sigma * sqrt(1 - a^2) * N(0, 1)``, ``a = exp(-dt / tau)``.
Every draw comes from the injected generator, so a seed fixes the trajectory.
"""

from __future__ import annotations

import math

import numpy as np

from robot.percept import Percept

from .command import Command
from .params import BehaviourParams


class Wander:
    def __init__(self, rng: np.random.Generator, params: BehaviourParams | None = None, dt: float = 0.1):
        self.rng = rng
        self.params = p = params or BehaviourParams()
        self._a = math.exp(-dt / p.wander_turn_tau)
        self._noise = p.wander_turn_sigma * math.sqrt(1.0 - self._a**2)
        self.omega = 0.0
        self._last_time: float | None = None

    def __call__(self, percept: Percept) -> Command:
        """One step of the process per decision cycle: WanderE and WanderEp active in the
        same cycle (same ``percept.time_s``) get the same command, not two draws."""
        p = self.params
        if percept.time_s != self._last_time:
            omega = self._a * self.omega + self._noise * float(self.rng.standard_normal())
            self.omega = max(-p.wander_turn_max, min(p.wander_turn_max, omega))
            self._last_time = percept.time_s
        return Command(p.cruise_speed, self.omega)
