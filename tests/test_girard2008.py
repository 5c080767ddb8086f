"""The survival task of Girard et al. 2008 as a preset (scenarios/layouts/girard2008.yaml):
it loads and validates, a 7-channel trial runs and is deterministic, its saliences are
Appendix B's, and the if-then-else rule on its table follows Appendix A row by row."""

from __future__ import annotations

import math

import numpy as np
import pytest

from robot.percept import NOT_SEEN, Percept, ResourceView
from robot.scenario_files import load_scenario
from scenarios import LAYOUTS
from scenarios.cycle.settings import scenario_channels, selection_parameters, validate_scenario
from scenarios.cycle.trial import TrialConfig, run_trial
from scenarios.store.results import without_wall_fields
from selection.if_then_else import IfThenElse
from selection.saliences import compute_saliences

PRESET = LAYOUTS / "girard2008.yaml"
CHANNELS = ("ReloadOnE", "ReloadOnEp", "Wander", "Rest", "AvoidObstacle", "ApproachE", "ApproachEp")


def f(x):
    """Appendix B's sigmoid, as printed."""
    return 2.0 / (1.0 + math.exp(-4.0 * x)) - 1.0


@pytest.fixture(scope="module")
def scenario():
    return load_scenario(PRESET)


def test_the_preset_loads_and_validates_with_the_2008_world(scenario):
    validate_scenario(scenario)
    table = scenario_channels(scenario)
    assert table.names == CHANNELS and table.resources == ("E", "Ep")
    assert scenario.arena.size == 10.0 and scenario.duration_s == 900.0
    assert (scenario.robot.E, scenario.robot.Ep) == (1.0, 0.0)
    m = scenario.metabolism
    assert (m.e_decay, m.sleep_decay, m.reload_e_rate, m.reload_ep_rate) == (0.01, 0.005, 0.2, 0.2)
    layout = scenario.layout(np.random.default_rng(3))
    assert sorted(r.type for r in layout.resources) == ["E", "Ep"]
    assert all(abs(c) <= 5.0 - 1.0 + 1e-9 for r in layout.resources for c in r.position)  # >= 1 m from the walls


def _percept(E=0.5, Ep=0.5, seeE=False, onE=False, seeEp=False, onEp=False, sfl=5.0, sfr=5.0):
    views = {
        "E": ResourceView(seen=seeE or onE, on=onE, count=int(seeE or onE)),
        "Ep": ResourceView(seen=seeEp or onEp, on=onEp, count=int(seeEp or onEp)),
    }
    return Percept(E=E, Ep=Ep, views={k: (v if v.seen else NOT_SEEN) for k, v in views.items()}, sfl=sfl, sfr=sfr)


@pytest.mark.parametrize(
    "state",
    [
        dict(E=0.3, Ep=0.8, onE=True),
        dict(E=0.9, Ep=0.2, onEp=True),
        dict(E=0.6, Ep=0.9, seeE=True),
        dict(E=0.9, Ep=0.1, seeEp=True, sfl=0.7, sfr=1.2),
        dict(E=0.95, Ep=0.9),
    ],
)
def test_the_saliences_are_those_of_appendix_b(scenario, state):
    params = selection_parameters(scenario).saliences
    p = _percept(**state)
    E, Ep = p.E, p.Ep
    onE, onEp, seeE, seeEp = (float(x) for x in (p.on("E"), p.on("Ep"), p.see("E"), p.see("Ep")))
    fc = np.array([0.1, 0.2, 0.0, 0.0, 0.3, 0.4, 0.5])
    full, _ = compute_saliences(p, np.full(7, 0.5), fc, params)
    expected = [
        0.95 * f(4 * onE * Ep * (1 - E)) + 0.6 * fc[0],
        0.75 * f(4 * onEp * (1 - Ep)) + 0.2 * fc[1],
        0.38,
        0.55 * f(2 * max(E * Ep - 0.5, 0.0)),
        0.95 * f(2 * (max(1.5 - p.sfl, 0.0) + max(1.5 - p.sfr, 0.0))) + 0.2 * fc[4],
        0.75 * f(seeE * Ep * (1 - E) * (1 - onE)) + 0.2 * fc[5],
        0.75 * f(seeEp * (1 - Ep) * (1 - onEp)) + 0.2 * fc[6],
    ]
    np.testing.assert_allclose(full, expected, rtol=0, atol=1e-12)


# Appendix A, first match wins: one test per row, each state making that row the first to hold.
ROWS = [
    ("Ep < 1 and onEp -> ReloadOnEp", dict(E=0.2, Ep=0.5, onEp=True, onE=True), "ReloadOnEp"),
    ("E < 1 and Ep > 0 and onE -> ReloadOnE", dict(E=0.5, Ep=0.3, onE=True, seeEp=True), "ReloadOnE"),
    ("E < 0.8 and Ep > 0 and seeE -> ApproachE", dict(E=0.7, Ep=0.3, seeE=True, seeEp=True), "ApproachE"),
    ("Ep < 0.8 and seeEp -> ApproachEp", dict(E=0.9, Ep=0.7, seeEp=True, sfl=0.5), "ApproachEp"),
    ("E > 0.7 and Ep > 0.7 -> Rest", dict(E=0.75, Ep=0.85, sfl=0.5, sfr=0.5), "Rest"),
    (
        "SFL < 1 or SFR < 1 or (SFL < 1.5 and SFR < 1.5) -> AvoidObstacle",
        dict(E=0.5, Ep=0.5, sfl=1.4, sfr=1.4),
        "AvoidObstacle",
    ),
    ("otherwise -> Wander", dict(E=0.9, Ep=0.0, seeE=True, sfl=1.6, sfr=1.0001), "Wander"),
]


@pytest.mark.parametrize("row, state, action", ROWS, ids=[r[0] for r in ROWS])
def test_the_rule_follows_appendix_a_row_by_row(scenario, row, state, action):
    rule = IfThenElse(channels=scenario_channels(scenario))
    decision = rule.decide(np.zeros(7), _percept(**state))
    assert [CHANNELS[i] for i in np.flatnonzero(decision.active)] == [action], row


def test_the_next_row_takes_over_when_a_condition_fails(scenario):
    rule = IfThenElse(channels=scenario_channels(scenario))
    picks = lambda **s: CHANNELS[int(np.flatnonzero(rule.decide(np.zeros(7), _percept(**s)).active)[0])]  # noqa: E731
    assert picks(E=0.5, Ep=1.0, onEp=True) == "Wander"  # Ep = 1: no ReloadOnEp, nothing else holds
    assert picks(E=1.0, Ep=0.5, onE=True) == "Wander"  # E = 1: no ReloadOnE
    assert picks(E=0.5, Ep=0.0, onE=True, seeE=True) == "Wander"  # Ep = 0: neither ReloadOnE nor ApproachE
    assert picks(E=0.8, Ep=0.5, seeE=True) == "Wander"  # E = 0.8 is not < 0.8
    assert picks(E=0.7, Ep=0.9) == "Wander"  # E = 0.7 is not > 0.7
    assert picks(E=0.5, Ep=0.5, sfl=1.5, sfr=1.0) == "Wander"  # neither < 1, and SFL = 1.5 is not < 1.5


@pytest.mark.parametrize("selector", ["cbg", "ite"])
def test_a_seven_channel_trial_runs_and_is_deterministic(scenario, selector):
    cfg = TrialConfig(scenario, seed=4, selector=selector, duration_s=120.0)
    a, b = run_trial(cfg).to_record(), run_trial(cfg).to_record()
    assert without_wall_fields(a) == without_wall_fields(b)
    assert list(a["action_share"]) == [*CHANNELS, "none"] and a["cycles"] == 1200 or not a["survived"]
    assert a["final"]["rho"] == {name: 0.5 for name in CHANNELS}  # no adaptation in the 2008 task
    assert a["selection_stats"]["consumptive_bouts"] >= 0
