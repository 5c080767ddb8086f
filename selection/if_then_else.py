"""The 2008 if-then-else rule (Girard et al. 2008, Appendix A) as a selector over Percepts.

The first rule whose condition holds wins (survival-task.md, "Baseline selectors"):

1. Ep < 1 and onEp                                   -> ReloadEp
2. E < 1 and Ep > 0 and onE                          -> ReloadE
3. E < 0.8 and Ep > 0 and seeE                       -> ApproachE
4. Ep < 0.8 and seeEp                                -> ApproachEp
5. E > 0.7 and Ep > 0.7                              -> Sleep
6. SFL < 1 or SFR < 1 or (SFL < 1.5 and SFR < 1.5)   -> AvoidObstacle
7. otherwise                                         -> WanderEp or WanderE

The Wander split is ours: WanderEp when (1 − Ep) >= Ep · (1 − E), else WanderE. These are
the needs of the WanderEp and WanderE saliences (`selection.saliences`) with nothing in
sight, so the rule and the basal ganglia models look for the same resource and differ only
in how they arbitrate. Ep comes first on a tie, since Ep must be gathered before E can be
made. The rule ignores the saliences.

The channels come from the channel table (`selection.channels`), by role (kind, resource,
behaviour and input): the reload, approach and need-driven wander channels of E and Ep, the
sleep channel and the avoidance channel; a
table without exactly one channel in each role cannot run the rule (ValueError naming the
role). Channels outside these roles (a ninth channel) are never picked.
"""

from __future__ import annotations

from dataclasses import dataclass, fields, replace

import numpy as np

from robot.param_spec import param
from robot.params import Params
from robot.percept import Percept

from .channel_table import ChannelTable
from .channels import DEFAULT_CHANNELS
from .decision import Decision


@dataclass(frozen=True)
class IfThenElseParams(Params):
    """Thresholds of the rule (2008 values); names say which rule uses them."""

    group = "ite"

    reload_below: float = param(1.0, ge=0, le=1, source="2008", doc="rules 1-2: reload while the reserve is below this")
    approach_e_below: float = param(0.8, ge=0, le=1, source="2008", doc="rule 3: E below this")
    approach_ep_below: float = param(0.8, ge=0, le=1, source="2008", doc="rule 4: Ep below this")
    ep_needed_above: float = param(0.0, ge=0, le=1, source="2008", doc="rules 2-3: Ep above this to make E")
    sleep_above: float = param(0.7, ge=0, le=1, source="2008", doc="rule 5: E and Ep both above this")
    avoid_near_m: float = param(1.0, ge=0, le=100, source="2008", doc="rule 6: either front reading below this")
    avoid_both_m: float = param(1.5, ge=0, le=100, source="2008", doc="rule 6: or both front readings below this")


@dataclass(frozen=True)
class Roles:
    """The channel index of each role of the rule in a table."""

    reload_ep: int
    reload_e: int
    approach_e: int
    approach_ep: int
    sleep: int
    avoid: int
    wander_ep: int
    wander_e: int

    @classmethod
    def of(cls, table: ChannelTable) -> Roles:
        return cls(
            reload_ep=table.find("consumptive", "Ep", input="reload"),
            reload_e=table.find("consumptive", "E", input="reload"),
            approach_e=table.find("appetitive", "E", "approach", "approach"),
            approach_ep=table.find("appetitive", "Ep", "approach", "approach"),
            sleep=table.find("rest", input="sleep"),
            avoid=table.find("avoidance", input="avoid"),
            **cls._wander_roles(table),
        )

    @staticmethod
    def _wander_roles(table: ChannelTable) -> dict[str, int]:
        """The need-driven wander channels of Ep and E, or (2008's table) the one wander
        channel serving no resource for both."""
        needs = table.mask("appetitive", behaviour="wander", input="need_wander")
        if needs.any():
            return {
                "wander_ep": table.find("appetitive", "Ep", "wander", "need_wander"),
                "wander_e": table.find("appetitive", "E", "wander", "need_wander"),
            }
        one = [
            i for i, c in enumerate(table) if c.kind == "appetitive" and c.behaviour == "wander" and c.resource is None
        ]
        if len(one) != 1:
            raise ValueError(
                "the channel table has neither need-driven wander channels of E and Ep nor one wander "
                f"channel serving no resource (channels: {', '.join(table.names)})"
            )
        return {"wander_ep": one[0], "wander_e": one[0]}


DEFAULT_ROLES = Roles.of(DEFAULT_CHANNELS)


def if_then_else_action(percept: Percept, p: IfThenElseParams, roles: Roles = DEFAULT_ROLES) -> int:
    """The channel index the 2008 rule picks for this percept (``roles`` of the packaged table by default)."""
    E, Ep = percept.E, percept.Ep
    if Ep < p.reload_below and percept.on("Ep"):
        return roles.reload_ep
    if E < p.reload_below and Ep > p.ep_needed_above and percept.on("E"):
        return roles.reload_e
    if E < p.approach_e_below and Ep > p.ep_needed_above and percept.see("E"):
        return roles.approach_e
    if Ep < p.approach_ep_below and percept.see("Ep"):
        return roles.approach_ep
    if E > p.sleep_above and Ep > p.sleep_above:
        return roles.sleep
    sfl, sfr = percept.sfl, percept.sfr
    if sfl < p.avoid_near_m or sfr < p.avoid_near_m or (sfl < p.avoid_both_m and sfr < p.avoid_both_m):
        return roles.avoid
    return roles.wander_ep if (1.0 - Ep) >= Ep * (1.0 - E) else roles.wander_e


class IfThenElse:
    """``IfThenElse(n_channels=8, params=None, channels=None, **thresholds)`` with the common
    selector interface; ``channels`` is the channel table (the packaged one by default), whose
    length ``n_channels`` must be.

    `feedback` is the previous decision's efficiencies (one-hot), as for `WTA`.
    """

    name = "ite"

    def __init__(
        self,
        n_channels: int | None = None,
        params: IfThenElseParams | None = None,
        channels: ChannelTable | None = None,
        **thresholds,
    ) -> None:
        table = DEFAULT_CHANNELS if channels is None else channels
        if n_channels is not None and n_channels != len(table):
            raise ValueError(
                f"the if-then-else rule drives the {len(table)} channels of its table, got n_channels={n_channels}"
            )
        self.n_channels = len(table)
        self.roles = Roles.of(table)
        base = IfThenElseParams() if params is None else params
        allowed = [f.name for f in fields(IfThenElseParams)]
        unknown = sorted(set(thresholds) - set(allowed))
        if unknown:
            raise ValueError(f"unknown if-then-else thresholds {unknown}; allowed: {allowed}")
        self.params = replace(base, **thresholds)
        self.reset()

    def reset(self) -> None:
        self._efficiencies = np.zeros(self.n_channels)

    def decide(self, saliences=None, percept: Percept | None = None, fc_input=None) -> Decision:
        """One-hot decision of the rule on the percept (saliences and fc_input are ignored)."""
        if percept is None:
            raise ValueError("the if-then-else rule decides from a Percept; got percept=None")
        efficiencies = np.zeros(self.n_channels)
        efficiencies[if_then_else_action(percept, self.params, self.roles)] = 1.0
        self._efficiencies = efficiencies
        return Decision(gpi=None, efficiencies=efficiencies, active=efficiencies > 0)

    @property
    def feedback(self) -> np.ndarray:
        """The previous decision's efficiencies (zeros after reset)."""
        return self._efficiencies.copy()
