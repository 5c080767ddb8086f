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


@dataclass(frozen=True)
class Clocks:
    # 50 Hz physics: the coarsest rate at which the drive fidelity tests still hold
    # (tests/test_robot_drive.py); see the README's "Speed" section.
    physics_dt: float = 0.02
    decision_dt: float = 0.1
    cbg_dt: float = 0.001

    def __post_init__(self) -> None:
        for name in ("physics_dt", "decision_dt", "cbg_dt"):
            if not getattr(self, name) > 0:
                raise ValueError(f"clocks.{name} must be > 0 (got {getattr(self, name)!r})")
        for num, den, what in ((self.decision_dt, self.physics_dt, "physics steps"),
                               (self.decision_dt, self.cbg_dt, "CBG steps")):
            ratio = num / den
            if abs(ratio - round(ratio)) > 1e-9 or round(ratio) < 1:
                raise ValueError(f"clocks: decision_dt / {what[:-6]}dt must be a whole number of {what} "
                                 f"(got {num:g} / {den:g} = {ratio:g})")

    @property
    def physics_steps_per_decision(self) -> int:
        return round(self.decision_dt / self.physics_dt)

    @property
    def cbg_steps_per_decision(self) -> int:
        return round(self.decision_dt / self.cbg_dt)
