"""The ``arbitration`` section of parameters.yaml: how the active set becomes one wheel command.

The arbitration itself (`scenarios.cycle.arbitration`) follows Girard et al. 2008, §5.1: Sleep acts
only alone, a Reload only when nothing moves, movement commands are combined. Two things it
leaves open are options here [ours: the papers do not say]:

- ``blend``, how the commands of the active movement channels are combined:
  ``sum``, Σ e_i·c_i (each command weighted by its efficiency e_i, Eq. 17);
  ``mean``, the efficiency-weighted mean Σ e_i·c_i / Σ e_i (a lone, barely selected
  channel moves at full speed);
  ``most_disinhibited``, the command of the goal-directed channel (WanderX, ApproachX) of
  highest efficiency alone (ties: the lowest GPi, then the highest salience, since two strong
  inputs both drive the CBG's GPi to 0), weighted by its efficiency, with AvoidObstacle still added as
  e_avoid·c_avoid (two co-selected approaches no longer cancel into a straight line
  between two resources).
- ``idle``, what the robot does when no channel at all is selected: ``stand_still``
  (default) or ``wander`` at ``idle_wander_factor`` × the wander command, as 2008's
  Wander, whose salience was a constant 0.38, kept the robot moving.
"""

from __future__ import annotations

from dataclasses import dataclass

from robot.param_spec import param

from .params_io import SectionParams

#: Allowed values of `ArbitrationParams.blend`.
BLENDS = ("sum", "mean", "most_disinhibited")
#: Allowed values of `ArbitrationParams.idle`.
IDLE_MODES = ("stand_still", "wander")


@dataclass(frozen=True)
class ArbitrationParams(SectionParams):
    """blend: one of `BLENDS`; idle: one of `IDLE_MODES`; idle_wander_factor in [0, 1]."""

    section = "arbitration"

    blend: str = param(choices=BLENDS, source="ours", doc="how the active movement commands are combined")
    idle: str = param(choices=IDLE_MODES, source="ours", doc="what the robot does when no channel is selected")
    idle_wander_factor: float = param(
        ge=0, le=1, source="ours", doc="with idle: wander, the share of the wander command"
    )
