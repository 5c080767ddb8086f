"""The three declared clocks of a simulation, checked at construction.

- physics step (``physics_dt``): Bullet's fixed time step;
- decision cycle (``decision_dt`` = 100 ms, Girard et al. 2008 §5.1): new senses, new
  saliences, one selection, new wheel commands;
- CBG step (``cbg_dt`` = 1 ms, cbg.md): the Euler step of the selection model.

Both ratios must be whole numbers; a clock set that is not is refused here, not
discovered as drift an hour into a trial.
"""

from __future__ import annotations

from dataclasses import dataclass

from .param_spec import param
from .param_values import ParameterError
from .params import Params


@dataclass(frozen=True)
class Clocks(Params):
    """The three time steps (s); decision_dt must be a whole number of each of the others."""

    group = "clocks"

    physics_dt: float = param(
        0.02,
        gt=0,
        le=0.1,
        source="measured",
        doc="Bullet's fixed step: 50 Hz, the coarsest rate at which the drive fidelity "
        "tests still hold (tests/test_robot_drive.py; docs/speed.md)",
    )
    decision_dt: float = param(0.1, gt=0, le=10, source="2008", doc="the decision cycle, 100 ms (2008 §5.1)")
    cbg_dt: float = param(0.001, gt=0, le=0.1, source="2008", doc="the Euler step of the selection model (cbg.md)")

    def _check(self) -> None:
        for num, den, what in (
            (self.decision_dt, self.physics_dt, "physics steps"),
            (self.decision_dt, self.cbg_dt, "CBG steps"),
        ):
            ratio = num / den
            if abs(ratio - round(ratio)) > 1e-9 or round(ratio) < 1:
                raise ParameterError(
                    f"must be a whole number of {what} (decision_dt / {what[:-6]}dt = {num:g} / {den:g} = {ratio:g})",
                    "decision_dt",
                )

    @property
    def physics_steps_per_decision(self) -> int:
        return round(self.decision_dt / self.physics_dt)

    @property
    def cbg_steps_per_decision(self) -> int:
        return round(self.decision_dt / self.cbg_dt)
