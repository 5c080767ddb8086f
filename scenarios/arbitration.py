"""From the selector's active set to what the body does (Girard et al. 2008, §5.1).

- Sleep takes effect only when it is the only active action.
- ReloadE / ReloadEp take effect only when the robot does not move, i.e. when no movement
  action is active; if both are active, the more disinhibited one (ties: ReloadE, whose
  weight is higher). Their effect on the metabolism also needs the robot to be on that
  resource (``percept.on_x``).
- Movement actions (WanderX, ApproachX, AvoidObstacle) may be active together; their wheel
  commands are combined as ``arbitration.blend`` says (`selection.arbitration_params`):
  summed, each weighted by its efficiency e_i (Eq. 17; default, 2008: "blended by
  efficiency"), their efficiency-weighted mean, or the most disinhibited goal-directed
  command alone with the avoidance still added.
- Nothing active: stop, or wander slowly (``arbitration.idle``). Sleep sharing the set with
  a Reload action that cannot act: stop.

The action that took effect is recorded once per cycle: Sleep or ReloadX as above, or the
movement action of highest efficiency, or ``NONE`` (-1). Efficiencies tie when several
channels are fully disinhibited (e = 1); the tie goes to the lower GPi (the more
disinhibited channel), and where the GPi ties too (both at 0, which the CBG reaches for two
strong inputs) to the higher salience: never to the channel order. The
``most_disinhibited`` blend picks its command by the same rule.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from behaviours.command import STOP, Command
from behaviours.repertoire import MOVEMENT, Repertoire
from robot.metabolism import Activity
from robot.percept import Percept
from selection import ACTIONS, Decision
from selection.arbitration_params import ArbitrationParams

NONE = -1
_INDEX = {name: i for i, name in enumerate(ACTIONS)}
_MOVEMENT = np.array([_INDEX[a] for a in MOVEMENT])
_SLEEP, _RELOAD_E, _RELOAD_EP = _INDEX["Sleep"], _INDEX["ReloadE"], _INDEX["ReloadEp"]
_AVOID = _INDEX["AvoidObstacle"]
_IDLE_BEHAVIOUR = "WanderE"  # WanderE and WanderEp drive the same wander behaviour


@dataclass(frozen=True)
class Outcome:
    command: Command
    effect: int  # index in ACTIONS of the action that took effect, or NONE
    activity: Activity  # what the metabolism sees


def most_disinhibited(channels: np.ndarray, decision: Decision, saliences: np.ndarray | None = None) -> np.ndarray:
    """The channels among ``channels`` (indices) of highest efficiency, ties split by the
    lowest GPi, then by the highest salience; more than one only if all three tie exactly."""
    e = decision.efficiencies[channels]
    best = channels[e == e.max()]
    if best.size > 1 and decision.gpi is not None:
        gpi = decision.gpi[best]
        best = best[gpi == gpi.min()]
    if best.size > 1 and saliences is not None:
        s = saliences[best]
        best = best[s == s.max()]
    return best


def _blend(moving: np.ndarray, decision: Decision, percept: Percept, repertoire: Repertoire, rule: str,
           saliences: np.ndarray | None) -> Command:
    e = decision.efficiencies
    if rule == "most_disinhibited":
        goal = moving[moving != _AVOID]
        parts = list(moving[moving == _AVOID])
        if goal.size:
            winners = most_disinhibited(goal, decision, saliences)
            parts += list(winners)
            weights = {int(i): float(e[i]) / (winners.size if i in winners else 1) for i in parts}
        else:
            weights = {int(i): float(e[i]) for i in parts}
    else:
        weights = {int(i): float(e[i]) for i in moving}
        if rule == "mean":
            total = sum(weights.values())
            weights = {i: w / total for i, w in weights.items()} if total > 0 else weights
    command = STOP
    for i, w in weights.items():
        command = command + repertoire.command(ACTIONS[i], percept).scaled(w)
    return command


def arbitrate(decision: Decision, percept: Percept, repertoire: Repertoire,
              params: ArbitrationParams | None = None, saliences: np.ndarray | None = None) -> Outcome:
    """The outcome of one cycle; ``saliences`` (the selector's input) settles exact ties."""
    p = ArbitrationParams.default() if params is None else params
    active = decision.active
    moving = _MOVEMENT[active[_MOVEMENT]]
    if moving.size:
        command = _blend(moving, decision, percept, repertoire, p.blend, saliences)
        return Outcome(command, int(most_disinhibited(moving, decision, saliences)[0]), Activity.AWAKE)
    if active[_RELOAD_E] or active[_RELOAD_EP]:
        e = decision.efficiencies
        use_e = active[_RELOAD_E] and (not active[_RELOAD_EP] or e[_RELOAD_E] >= e[_RELOAD_EP])
        if use_e:
            return Outcome(STOP, _RELOAD_E, Activity.RELOAD_E if percept.on_e else Activity.AWAKE)
        return Outcome(STOP, _RELOAD_EP, Activity.RELOAD_EP if percept.on_ep else Activity.AWAKE)
    if active[_SLEEP] and active.sum() == 1:
        return Outcome(STOP, _SLEEP, Activity.SLEEP)
    if p.idle == "wander" and not active.any():
        return Outcome(repertoire.command(_IDLE_BEHAVIOUR, percept).scaled(p.idle_wander_factor), NONE, Activity.AWAKE)
    return Outcome(STOP, NONE, Activity.AWAKE)
