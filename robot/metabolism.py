"""The artificial metabolism of the minimal survival task (Coninx et al., §2.2).

Two inner variables in [0, 1]: Energy E and Potential Energy Ep.

- E decays at ``e_decay`` (0.007 /s), at ``sleep_decay`` (0.0035 /s) while asleep;
  E = 0 ends the trial.
- ReloadE, on an E resource, transforms Ep into E at ``reload_e_rate`` (0.2 /s). E is
  capped at 1 but Ep is consumed at the full rate even when E is capped: that is why
  dithering at the E resource wastes Ep (Girard et al. 2008, §5.2).
- ReloadEp, on an Ep resource, adds Ep at ``reload_ep_rate`` (0.2 /s), capped at 1.

From E = 1 without reloading the robot lives 1 / 0.007 = 142.857 s (2 min 23 s).
"""

from __future__ import annotations

import enum
from dataclasses import dataclass

from .param_spec import param
from .params import Params


class Activity(enum.Enum):
    """What the body is doing, as far as the metabolism cares."""

    AWAKE = "awake"
    SLEEP = "sleep"
    RELOAD_E = "reload_e"
    RELOAD_EP = "reload_ep"


#: The members `Metabolism.step` compares with, read once (an Enum's attribute access is slow).
_SLEEP, _RELOAD_E, _RELOAD_EP = Activity.SLEEP, Activity.RELOAD_E, Activity.RELOAD_EP


@dataclass(frozen=True)
class MetabolismParams(Params):
    """Rates in units per second (all from the seed paper, §2.2)."""

    group = "metabolism"

    e_decay: float = param(0.007, ge=0, le=1000, source="seed", doc="/s, E's decay while awake")
    sleep_decay: float = param(0.0035, ge=0, le=1000, source="seed", doc="/s, E's decay while asleep")
    reload_e_rate: float = param(0.2, ge=0, le=1000, source="seed", doc="/s, Ep turned into E by ReloadE")
    reload_ep_rate: float = param(0.2, ge=0, le=1000, source="seed", doc="/s, Ep gained by ReloadEp")


class Metabolism:
    """E and Ep, advanced by whole time steps.

    ``step`` returns the Ep consumed during the step (for the C_Ep statistic). When E
    reaches 0 inside a step, ``death_time`` records the exact (interpolated) instant.
    """

    def __init__(self, params: MetabolismParams | None = None, E: float = 1.0, Ep: float = 0.0):
        self.params = params or MetabolismParams()
        if not 0.0 <= E <= 1.0 or not 0.0 <= Ep <= 1.0:
            raise ValueError(f"E and Ep must lie in [0, 1] (got E={E}, Ep={Ep})")
        self.E = float(E)
        self.Ep = float(Ep)
        self.time_s = 0.0
        self.ep_consumed = 0.0
        self.death_time: float | None = None

    @property
    def alive(self) -> bool:
        return self.death_time is None

    def step(self, dt: float, activity: Activity = Activity.AWAKE) -> float:
        """Advance by ``dt`` seconds doing ``activity``; return the Ep consumed."""
        if not self.alive:
            return 0.0
        p = self.params
        decay = p.sleep_decay if activity is _SLEEP else p.e_decay
        used = 0.0
        gain = 0.0
        if activity is _RELOAD_E:
            used = min(self.Ep, p.reload_e_rate * dt)
            gain = used
        elif activity is _RELOAD_EP:
            self.Ep = min(1.0, self.Ep + p.reload_ep_rate * dt)
        E_next = self.E - decay * dt + gain
        if E_next <= 0.0:
            # E crosses 0 inside the step: the net rate is constant over the step.
            net_rate = (self.E - E_next) / dt
            self.death_time = self.time_s + self.E / net_rate
            E_next = 0.0
        self.E = min(1.0, E_next)
        self.Ep -= used
        self.ep_consumed += used
        self.time_s += dt
        return used
