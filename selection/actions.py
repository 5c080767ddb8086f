"""The eight action channels, in the one order used everywhere.

Coninx, Guillot & Girard, "Adaptive motivation in a biomimetic action selection
mechanism", §2.2: WanderEp, ApproachEp, ReloadEp, WanderE, ApproachE, ReloadE,
AvoidObstacle, Sleep. Every per-channel array in this package (saliences, GPi, FC,
efficiencies, ρ) is indexed in this order; `Action.ReloadE` is the index of that channel.
"""

from __future__ import annotations

from enum import IntEnum


class Action(IntEnum):
    """Channel index of each action (seed §2.2 order)."""

    WanderEp = 0
    ApproachEp = 1
    ReloadEp = 2
    WanderE = 3
    ApproachE = 4
    ReloadE = 5
    AvoidObstacle = 6
    Sleep = 7


#: Channel names in channel order.
ACTIONS: tuple[str, ...] = tuple(a.name for a in Action)

#: Number of action channels of the survival task.
N_ACTIONS: int = len(ACTIONS)
