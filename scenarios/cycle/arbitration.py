"""From the selector's active set to what the body does (Girard et al. 2008, §5.1).

The classes come from the kinds of the channel table (the repertoire's ``channels``):

- A rest channel (Sleep) takes effect only when it is the only active action.
- Consumptive channels (ReloadE / ReloadEp) take effect only when the robot does not move, i.e.
  when no movement action is active; if several are active, the most disinhibited one (ties:
  the one listed last in the table, ReloadE in the paper's, whose weight is higher). Their
  effect on the metabolism also needs the robot to be on that channel's resource
  (``percept.on(resource)``).
- Movement actions (appetitive and avoidance channels: WanderX, ApproachX, AvoidObstacle) may
  be active together; their wheel
  commands are combined as ``arbitration.blend`` says (`selection.arbitration_params`):
  summed, each weighted by its efficiency e_i (Eq. 17; default, 2008: "blended by
  efficiency"), their efficiency-weighted mean, or the most disinhibited goal-directed
  command alone with the avoidance channels' commands still added.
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

from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from behaviours.command import STOP, Command
from behaviours.repertoire import Repertoire
from robot.metabolism import Activity
from robot.percept import Percept
from selection import Decision
from selection.arbitration_params import ArbitrationParams
from selection.channel_table import ChannelTable

NONE = -1
#: What a consumptive channel of each resource does to the metabolism when on it.
RELOAD_ACTIVITY = {"E": Activity.RELOAD_E, "Ep": Activity.RELOAD_EP}


@dataclass(frozen=True)
class Classes:
    """The arbitration's channel classes of one table (indices in channel order)."""

    movement: np.ndarray  # appetitive and avoidance channels
    avoidance: np.ndarray  # bool per channel: added on top by the most_disinhibited blend
    consumptive: tuple[tuple[int, Activity], ...]  # (index, activity on its resource), in reverse table order
    rest: frozenset

    @staticmethod
    @lru_cache(maxsize=16)
    def of(table: ChannelTable) -> Classes:
        unknown = [c.resource for c in table if c.kind == "consumptive" and c.resource not in RELOAD_ACTIVITY]
        if unknown:
            raise ValueError(
                f"no metabolism effect for consuming resource {unknown[0]!r}; known: {', '.join(RELOAD_ACTIVITY)}"
            )
        return Classes(
            movement=table.of_kind("appetitive", "avoidance"),
            avoidance=table.mask("avoidance"),
            consumptive=tuple((int(i), RELOAD_ACTIVITY[table[i].resource]) for i in table.of_kind("consumptive")[::-1]),
            rest=frozenset(int(i) for i in table.of_kind("rest")),
        )


@dataclass(frozen=True)
class Outcome:
    command: Command
    effect: int  # channel index of the action that took effect, or NONE
    activity: Activity  # what the metabolism sees


def most_disinhibited(
    channels: Sequence[int],
    decision: Decision,
    saliences: np.ndarray | None = None,
    efficiencies: Sequence[float] | None = None,
) -> list[int]:
    """The channels among ``channels`` (indices, in channel order) of highest efficiency, ties
    split by the lowest GPi, then by the highest salience; more than one only if all three tie
    exactly. ``efficiencies``: ``decision.efficiencies`` as a list, if the caller holds it."""
    e = decision.efficiencies.tolist() if efficiencies is None else efficiencies
    best: list[int] = []
    top = None
    for i in channels:  # one pass: the channels of the highest e, in channel order
        if top is None or e[i] > top:
            top, best = e[i], [i]
        elif e[i] == top:
            best.append(i)
    if len(best) > 1 and decision.gpi is not None:
        gpi = decision.gpi
        low = min(gpi[i] for i in best)
        best = [i for i in best if gpi[i] == low]
    if len(best) > 1 and saliences is not None:
        high = max(saliences[i] for i in best)
        best = [i for i in best if saliences[i] == high]
    return best


class Arbiter:
    """The arbitration of one repertoire under one set of arbitration parameters (module
    docstring): ``arbiter(decision, percept, saliences) -> Outcome``. The channel classes, the
    behaviours and the rules' options are resolved once, on construction, so that a cycle
    works on plain Python lists of the decision's values (an agent builds one; `arbitrate`
    one per call). The blended command is computed as ``STOP + c_1.scaled(w_1) + ...`` would
    compute it, in the same order: v = (0.0 + v_1·w_1) + v_2·w_2 ..., likewise omega."""

    def __init__(self, repertoire: Repertoire, params: ArbitrationParams | None = None):
        p = ArbitrationParams.default() if params is None else params
        table = repertoire.channels
        classes = Classes.of(table)
        self.repertoire, self.params = repertoire, p
        self._behaviours = repertoire.by_index
        self._movement = tuple(int(i) for i in classes.movement)  # in channel order
        self._avoidance = frozenset(int(i) for i in np.flatnonzero(classes.avoidance))
        #: (index, activity on its resource, resource), in reverse table order
        self._consumptive = tuple((i, activity, table[i].resource) for i, activity in classes.consumptive)
        self._rest = classes.rest
        self._rule = p.blend

    def __call__(self, decision: Decision, percept: Percept, saliences: np.ndarray | None = None) -> Outcome:
        """The outcome of one cycle; ``saliences`` (the selector's input) settles exact ties."""
        flags = decision.active.tolist()
        e = decision.efficiencies.tolist()
        moving = [i for i in self._movement if flags[i]]
        if moving:
            command = self._blend(moving, e, decision, percept, saliences)
            return Outcome(command, most_disinhibited(moving, decision, saliences, e)[0], Activity.AWAKE)
        best = None  # the most disinhibited active consumptive channel; ties to the one listed last
        for i, activity, resource in self._consumptive:
            if flags[i] and (best is None or e[i] > e[best[0]]):
                best = (i, activity, resource)
        if best is not None:
            i, activity, resource = best
            return Outcome(STOP, i, activity if percept.on(resource) else Activity.AWAKE)
        active = [i for i, on in enumerate(flags) if on]
        if len(active) == 1 and active[0] in self._rest:
            return Outcome(STOP, active[0], Activity.SLEEP)
        if self.params.idle == "wander" and not active:
            return Outcome(self.repertoire.wander(percept).scaled(self.params.idle_wander_factor), NONE, Activity.AWAKE)
        return Outcome(STOP, NONE, Activity.AWAKE)

    def _blend(
        self, moving: list[int], e: list[float], decision: Decision, percept: Percept, saliences: np.ndarray | None
    ) -> Command:
        """The movement command: (channel, weight) pairs as ``arbitration.blend`` says, each
        channel's behaviour called once, in that order."""
        rule = self._rule
        if rule == "most_disinhibited":
            weights = [(i, e[i]) for i in moving if i in self._avoidance]
            goal = [i for i in moving if i not in self._avoidance]
            if goal:
                winners = most_disinhibited(goal, decision, saliences, e)
                weights += [(i, e[i] / len(winners)) for i in winners]
        else:
            weights = [(i, e[i]) for i in moving]
            if rule == "mean":
                total = sum(w for _, w in weights)
                if total > 0:
                    weights = [(i, w / total) for i, w in weights]
        v, omega = STOP.v, STOP.omega
        behaviours = self._behaviours
        for i, w in weights:
            command = behaviours[i](percept)
            v = v + command.v * w
            omega = omega + command.omega * w
        return Command(v, omega)


def arbitrate(
    decision: Decision,
    percept: Percept,
    repertoire: Repertoire,
    params: ArbitrationParams | None = None,
    saliences: np.ndarray | None = None,
) -> Outcome:
    """The outcome of one cycle; ``saliences`` (the selector's input) settles exact ties.
    Builds an `Arbiter` for the call (a loop keeps one)."""
    return Arbiter(repertoire, params)(decision, percept, None if saliences is None else np.asarray(saliences))
