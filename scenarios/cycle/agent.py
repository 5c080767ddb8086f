"""The mind of one robot: from a Percept to what the body does, once per decision cycle.

    rho      = motivation.rho
    s        = saliences(percept, rho, selector.feedback)    Eq. 1 with g(s, rho) (Coninx et al. §2.1)
    decision = selector.decide(s, percept)                   CBG: 100 Euler steps of 1 ms (robot.clocks)
    outcome  = arbitrate(decision, percept, repertoire)      Sleep alone, Reload still, movements blended

and, once the body has lived through the cycle, ``observe``: the motivation counts the
sightings of the percept (a_E, a_Ep -> rho at the end of each 25-s period).

Every per-channel thing follows the channel table in use (`selection.channels`: the packaged
eight channels, or a scenario's ``channels:``). Disabled channels (``disabled``, e.g. for a
lesion study) get salience 0 and are never active. `Agent.act` keeps the cycle's saliences, decision and rho (``last_*``; rho read-only) for
the recorder. The mind knows nothing of PyBullet: it is built from the selection parameters,
the selector's name, the clocks and a random stream for the behaviours' noise.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from behaviours.params import BehaviourParams
from behaviours.repertoire import Repertoire
from robot.clocks import Clocks
from robot.metabolism import Activity
from robot.percept import Percept
from selection import SELECTORS, AdaptiveMotivation, Decision, make_selector
from selection.basal_ganglia import BasalGangliaModel
from selection.channel_table import ChannelTable
from selection.channels import DEFAULT_CHANNELS
from selection.parameters import SelectionParameters
from selection.plugins import CheckedSelector, is_plugin
from selection.saliences import check_percept, saliences_trusted
from selection.transfer import g_exponent

from .arbitration import Arbiter, Outcome
from .settings import Settings


def check_disabled(disabled: Sequence[str], channels: ChannelTable) -> None:
    """ValueError unless every channel of ``disabled`` is one of the table's."""
    unknown = [a for a in disabled if a not in channels.names]
    if unknown:
        raise ValueError(f"cannot disable {unknown[0]!r}; actions are {', '.join(channels.names)}")


def build_selector(name: str, clocks: Clocks, channels: ChannelTable = DEFAULT_CHANNELS, **settings):
    """The selector ``name`` for the loop's clocks and one channel per row of ``channels``: a
    model with dynamics (CBG, GPR) runs ``clocks.cbg_steps_per_decision`` Euler steps of
    ``clocks.cbg_dt`` per decision, i.e. exactly one decision period; the others (wta, ite)
    have no clock to set; the if-then-else rule finds its channels in the table.
    ``settings``: the selector's own parameters (`scenarios.cycle.settings.selector_overrides`). A plug-in
    (``package.module:Class``) is built as ``Class(n_channels, **settings)`` and checked on
    every call (`selection.plugins.CheckedSelector`)."""
    if is_plugin(name):
        return CheckedSelector(name, len(channels), **settings)
    if issubclass(SELECTORS[name], BasalGangliaModel):
        return make_selector(
            name, len(channels), dt=clocks.cbg_dt, steps_per_decision=clocks.cbg_steps_per_decision, **settings
        )
    if name == "ite":
        return make_selector(name, len(channels), channels=channels, **settings)
    return make_selector(name, len(channels), **settings)


class Agent:
    """Saliences, selector, motivation, disabled channels, arbitration and repertoire of one robot."""

    def __init__(
        self,
        params: SelectionParameters,
        selector,
        motivation: AdaptiveMotivation,
        repertoire: Repertoire,
        disabled: Sequence[str] = (),
    ):
        self.channels = table = params.channels
        check_disabled(disabled, table)
        self.params, self.selector, self.motivation, self.repertoire = params, selector, motivation, repertoire
        self.disabled = tuple(disabled)
        if selector.n_channels != len(table):
            raise ValueError(f"the selector has {selector.n_channels} channels, the table {len(table)}")
        self._off = np.array([a in self.disabled for a in table.names])
        self._any_off = bool(self._off.any())
        self._saliences, self._arbitration = params.saliences, params.arbitration
        # The cycle's fast paths (see `act`), resolved once.
        self._arbiter = Arbiter(repertoire, params.arbitration)
        self._decide_trusted = getattr(selector, "decide_trusted", None)
        self._feedback_view = getattr(selector, "feedback_view", None)  # FC without a copy (BG models)
        self._rho_seen: np.ndarray | None = None  # the motivation's rho_array that _exponent was computed from
        self._exponent: np.ndarray | None = None
        self.last_saliences: np.ndarray | None = None
        self.last_decision: Decision | None = None
        self.last_rho: np.ndarray | None = None

    @classmethod
    def build(
        cls,
        params: SelectionParameters,
        selector: str,
        clocks: Clocks,
        rng: np.random.Generator,
        behaviour: BehaviourParams,
        adaptive: bool = False,
        rho: Mapping[str, float] | None = None,
        disabled: Sequence[str] = (),
        selector_settings: dict | None = None,
    ) -> Agent:
        """The mind of a trial: model A (``adaptive``) or NA; ``rho`` ({channel name: value}) freezes rho at
        those values (e.g. after an exposure, for the choice test); ``rng`` feeds the behaviours' noise;
        ``selector_settings``: the selector's own parameters (`Settings.selector_settings`)."""
        motivation = AdaptiveMotivation(params.motivation, adaptive=adaptive)
        if rho is not None:
            motivation.set_rho(rho, freeze=True)
        channels = params.channels
        return cls(
            params,
            build_selector(selector, clocks, channels, **(selector_settings or {})),
            motivation,
            Repertoire(rng, behaviour, clocks.decision_dt, channels=channels),
            disabled,
        )

    @classmethod
    def of(
        cls,
        settings: Settings,
        rng: np.random.Generator,
        adaptive: bool = False,
        rho: Mapping[str, float] | None = None,
        disabled: Sequence[str] = (),
    ) -> Agent:
        """The mind `build` makes from a condition's resolved ``settings``."""
        return cls.build(
            settings.selection,
            settings.selector,
            settings.body.clocks,
            rng,
            settings.behaviour,
            adaptive,
            rho,
            disabled,
            dict(settings.selector_settings),
        )

    def act(self, percept: Percept) -> Outcome:
        """One decision: saliences, selection, arbitration (module docstring).

        The percept is checked (`selection.saliences.check_percept`); what the agent makes
        itself goes through the trusted fast paths, which skip only checks that hold by
        construction and compute the same bits as the checked public functions
        (`selection.compute_saliences`, ``selector.decide``, `scenarios.cycle.arbitration.arbitrate`;
        tests/test_fast_paths.py): ρ is the motivation's, always in (0, 1), and tan(ρπ/2) is
        recomputed only when ρ changes (a new `AdaptiveMotivation.rho_array`); the feedback is
        the selector's own FC (finite, one per channel, checked on construction); the
        saliences handed to the selector are the fresh float64 vectors just computed."""
        full, to_fc = self.saliences(percept)
        decision = self.select(full, to_fc, percept)
        return self._arbiter(decision, percept, full)

    def saliences(self, percept: Percept) -> tuple[np.ndarray, np.ndarray]:
        """The first third of `act`: the percept checked, the saliences (the selector's input)
        and the ones its frontal cortex sees, disabled channels at 0."""
        rho = self.motivation.rho_array
        if rho is not self._rho_seen:
            self._rho_seen, self._exponent = rho, g_exponent(rho)
        check_percept(percept)
        feedback = self._feedback_view() if self._feedback_view is not None else self.selector.feedback
        full, to_fc = saliences_trusted(percept, self._exponent, feedback, self._saliences)
        if self._any_off:
            off = self._off
            full[off] = 0.0
            to_fc[off] = 0.0
        self.last_rho = rho
        return full, to_fc

    def select(self, full: np.ndarray, to_fc: np.ndarray, percept: Percept) -> Decision:
        """The second third of `act`: the selector's decision on saliences ``full`` (its
        frontal cortex fed ``to_fc``), disabled channels never active; kept in ``last_*``."""
        decide = self._decide_trusted
        decision = decide(full, to_fc) if decide is not None else self.selector.decide(full, percept, fc_input=to_fc)
        if self._any_off:
            off = self._off
            decision = Decision(decision.gpi, np.where(off, 0.0, decision.efficiencies), decision.active & ~off)
        self.last_saliences, self.last_decision = full, decision
        return decision

    def take(self, decision: Decision, percept: Percept, saliences: np.ndarray) -> Outcome:
        """What takes effect of a decision made outside the selector (e.g. by a Gymnasium agent,
        `scenarios.cycle.gym_survival`), through the same arbitration as `act`; kept in ``last_*``."""
        self.last_saliences, self.last_decision = saliences, decision
        return self._arbiter(decision, percept, saliences)

    def observe(self, percept: Percept, outcome: Outcome, dt: float) -> None:
        """After the cycle: the motivation counts the percept's sightings over ``dt`` of waking
        (or sleeping) time."""
        self.motivation.observe(percept, dt, awake=outcome.activity is not Activity.SLEEP)
