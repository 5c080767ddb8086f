"""Winner-take-all, the 2008 if-then-else rule, the selector registry and Decision."""

import numpy as np
import pytest

from robot.percept import Percept, ResourceView
from selection import (
    CBG,
    GPR,
    SELECTORS,
    WTA,
    Action,
    Decision,
    IfThenElse,
    IfThenElseParams,
    Selector,
    make_selector,
)


def test_wta_highest_salience_above_threshold_wins():
    wta = WTA(8, threshold=0.05)
    decision = wta.decide([0.1, 0.4, 0.2, 0.0, 0.0, 0.3, 0.0, 0.0], Percept())
    np.testing.assert_array_equal(decision.efficiencies, np.eye(8)[1])
    np.testing.assert_array_equal(decision.active, np.eye(8, dtype=bool)[1])
    assert decision.gpi is None
    np.testing.assert_array_equal(wta.feedback, np.eye(8)[1])


def test_wta_ties_go_to_the_lowest_index_and_nothing_wins_below_threshold():
    wta = WTA(8, threshold=0.05)
    assert wta.winner([0.0, 0.5, 0.0, 0.5, 0.0, 0.0, 0.0, 0.5]) == 1
    decision = wta.decide(np.full(8, 0.05), Percept())
    assert not decision.active.any() and not decision.efficiencies.any()
    wta.reset()
    np.testing.assert_array_equal(wta.feedback, np.zeros(8))
    with pytest.raises(ValueError, match="shape"):
        wta.decide(np.zeros(6), Percept())


def _rule(percept):
    return Action(int(np.argmax(IfThenElse().decide(None, percept).efficiencies)))


@pytest.mark.parametrize(
    "percept, expected",
    [
        (
            Percept(
                E=0.2, Ep=0.5, views={"Ep": ResourceView(on=True, seen=True), "E": ResourceView(on=True, seen=True)}
            ),
            Action.ReloadEp,
        ),
        (
            Percept(
                E=0.2, Ep=1.0, views={"Ep": ResourceView(on=True, seen=True), "E": ResourceView(on=True, seen=True)}
            ),
            Action.ReloadE,
        ),
        (
            Percept(E=0.5, Ep=0.0, views={"E": ResourceView(on=True, seen=True)}),
            Action.WanderEp,
        ),  # no Ep: ReloadE is pointless
        (Percept(E=0.5, Ep=0.5, views={"E": ResourceView(seen=True), "Ep": ResourceView(seen=True)}), Action.ApproachE),
        (
            Percept(E=0.9, Ep=0.5, views={"E": ResourceView(seen=True), "Ep": ResourceView(seen=True)}),
            Action.ApproachEp,
        ),
        (Percept(E=0.8, Ep=0.8, sfl=0.2, sfr=0.2), Action.Sleep),
        (Percept(E=0.5, Ep=0.5, sfl=0.9, sfr=4.0), Action.AvoidObstacle),
        (Percept(E=0.5, Ep=0.5, sfl=1.4, sfr=1.4), Action.AvoidObstacle),
        (Percept(E=0.5, Ep=0.5, sfl=1.4, sfr=1.6), Action.WanderEp),
        (Percept(E=0.2, Ep=0.7), Action.WanderE),  # 1 - Ep = 0.3 < Ep (1 - E) = 0.56
        (Percept(E=1.0, Ep=0.0), Action.WanderEp),
    ],
)
def test_if_then_else_follows_the_2008_rule_table(percept, expected):
    assert _rule(percept) == expected


def test_if_then_else_ignores_saliences_and_has_one_hot_feedback():
    ite = IfThenElse()
    a = ite.decide(np.zeros(8), Percept(E=0.8, Ep=0.8))
    b = ite.decide(np.ones(8), Percept(E=0.8, Ep=0.8))
    np.testing.assert_array_equal(a.efficiencies, b.efficiencies)
    np.testing.assert_array_equal(ite.feedback, np.eye(8)[Action.Sleep])
    assert IfThenElse(sleep_above=0.9).decide(None, Percept(E=0.8, Ep=0.8)).active[Action.WanderEp]
    assert IfThenElse(params=IfThenElseParams(sleep_above=0.9)).params.sleep_above == 0.9
    with pytest.raises(ValueError, match="allowed"):
        IfThenElse(sleep_threshold=0.9)
    with pytest.raises(ValueError, match="Percept"):
        ite.decide(np.zeros(8), None)


def test_registry_makes_every_selector_by_name():
    assert set(SELECTORS) == {"cbg", "gpr", "wta", "ite"}
    for name in SELECTORS:
        selector = make_selector(name)
        assert isinstance(selector, Selector) and selector.n_channels == 8
        decision = selector.decide(np.full(8, 0.2), Percept(E=0.5, Ep=0.5))
        assert isinstance(decision, Decision) and decision.efficiencies.shape == (8,)
        assert selector.feedback.shape == (8,)
        selector.reset()
    assert isinstance(make_selector("cbg", 6, config="reference"), CBG)
    assert make_selector("gpr", steps_per_decision=10).steps_per_decision == 10
    assert make_selector("wta", threshold=0.2).threshold == 0.2


def test_registry_rejects_unknown_names_and_keywords():
    with pytest.raises(ValueError, match=r"allowed: \['cbg', 'gpr', 'ite', 'wta'\]"):
        make_selector("softmax")
    with pytest.raises(ValueError, match="wta"):
        make_selector("wta", gain=3)
    with pytest.raises(ValueError, match="n_channels"):
        make_selector("ite", 6)


def test_bg_decide_runs_steps_per_decision_and_reads_out():
    s = np.array([0.1, 0.6, 0.0, 0.0, 0.3, 0.0, 0.0, 0.0])
    for model in (CBG, GPR):
        selector = model(8, steps_per_decision=40)
        twin = model(8)
        decision = selector.decide(s, Percept())
        twin.step(s, 40)
        np.testing.assert_array_equal(decision.gpi, twin.gpi)
        np.testing.assert_array_equal(decision.efficiencies, twin.efficiencies())
        np.testing.assert_array_equal(decision.active, twin.active())
        np.testing.assert_array_equal(selector.feedback, twin.fc)


def test_decision_is_read_only_and_checked():
    decision = Decision(gpi=np.zeros(3), efficiencies=[0.0, 1.0, 0.5], active=[False, True, True])
    with pytest.raises(ValueError):
        decision.efficiencies[0] = 1.0
    with pytest.raises(AttributeError):
        decision.gpi = None
    with pytest.raises(ValueError, match=r"\[0, 1\]"):
        Decision(gpi=None, efficiencies=[1.5], active=[True])
    with pytest.raises(ValueError, match="same length"):
        Decision(gpi=None, efficiencies=[0.5, 0.5], active=[True])
