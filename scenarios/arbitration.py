"""From the selector's active set to what the body does (Girard et al. 2008, §5.1).

- Sleep takes effect only when it is the only active action.
- ReloadE / ReloadEp take effect only when the robot does not move, i.e. when no movement
  action is active; if both are active, the more disinhibited one (ties: ReloadE, whose
  weight is higher). Their effect on the metabolism also needs the robot to be on that
  resource (``percept.on_x``).
- Movement actions (WanderX, ApproachX, AvoidObstacle) may be active together: their
  wheel commands are summed, each weighted by its efficiency e_i (Eq. 17), so a partly
  disinhibited channel moves the robot partly [ours: 2008 says "blended by efficiency"].
- Nothing active (or Sleep sharing the set with a Reload action that cannot act): stop.

The action that took effect is recorded once per cycle: Sleep or ReloadX as above, or the
movement action of highest efficiency, or ``NONE`` (-1).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from behaviours.command import STOP, Command
from behaviours.repertoire import MOVEMENT, Repertoire
from robot.metabolism import Activity
from robot.percept import Percept
from selection import ACTIONS, Decision

NONE = -1
_INDEX = {name: i for i, name in enumerate(ACTIONS)}
_MOVEMENT = np.array([_INDEX[a] for a in MOVEMENT])
_SLEEP, _RELOAD_E, _RELOAD_EP = _INDEX["Sleep"], _INDEX["ReloadE"], _INDEX["ReloadEp"]


@dataclass(frozen=True)
class Outcome:
    command: Command
    effect: int  # index in ACTIONS of the action that took effect, or NONE
    activity: Activity  # what the metabolism sees


def arbitrate(decision: Decision, percept: Percept, repertoire: Repertoire) -> Outcome:
    active, e = decision.active, decision.efficiencies
    moving = _MOVEMENT[active[_MOVEMENT]]
    if moving.size:
        command = STOP
        for i in moving:
            command = command + repertoire.command(ACTIONS[i], percept).scaled(float(e[i]))
        return Outcome(command, int(moving[np.argmax(e[moving])]), Activity.AWAKE)
    if active[_RELOAD_E] or active[_RELOAD_EP]:
        use_e = active[_RELOAD_E] and (not active[_RELOAD_EP] or e[_RELOAD_E] >= e[_RELOAD_EP])
        if use_e:
            return Outcome(STOP, _RELOAD_E, Activity.RELOAD_E if percept.on_e else Activity.AWAKE)
        return Outcome(STOP, _RELOAD_EP, Activity.RELOAD_EP if percept.on_ep else Activity.AWAKE)
    if active[_SLEEP] and active.sum() == 1:
        return Outcome(STOP, _SLEEP, Activity.SLEEP)
    return Outcome(STOP, NONE, Activity.AWAKE)
