"""Saliences from hand-made Percepts, and the winner they make the CBG select."""

import timeit
from dataclasses import replace

import numpy as np
import pytest

from robot.percept import Percept, ResourceView
from selection import CBG, Action, SalienceParams, compute_saliences
from selection.saliences import salience_inputs

RHO = np.full(8, 0.5)
NO_FEEDBACK = np.zeros(8)


def _winner_after_cbg(percept, cycles=10):
    """Run the loop (saliences -> CBG -> FC feedback) for `cycles` decisions; the most efficient channel."""
    bg = CBG(8)
    for _ in range(cycles):
        full, to_fc = compute_saliences(percept, RHO, bg.feedback)
        decision = bg.decide(full, percept, fc_input=to_fc)
    assert decision.active[np.argmax(decision.efficiencies)]
    return Action(int(np.argmax(decision.efficiencies)))


def test_hungry_on_e_with_ep_makes_reload_e_win():
    percept = Percept(E=0.3, Ep=0.8, views={"E": ResourceView(seen=True, on=True, count=1)})
    full, _ = compute_saliences(percept, RHO, NO_FEEDBACK)
    assert Action(int(np.argmax(full))) == Action.ReloadE
    assert _winner_after_cbg(percept) == Action.ReloadE


def test_sated_and_rested_makes_sleep_win():
    percept = Percept(E=1.0, Ep=1.0)
    full, _ = compute_saliences(percept, RHO, NO_FEEDBACK)
    assert Action(int(np.argmax(full))) == Action.Sleep
    assert _winner_after_cbg(percept) == Action.Sleep


def test_wall_ahead_makes_avoid_obstacle_win():
    percept = Percept(E=0.7, Ep=0.3, sfl=0.3, sfr=0.3)
    full, _ = compute_saliences(percept, RHO, NO_FEEDBACK)
    assert Action(int(np.argmax(full))) == Action.AvoidObstacle
    assert _winner_after_cbg(percept) == Action.AvoidObstacle


def test_the_salience_inputs_follow_the_documented_forms():
    p = SalienceParams.default().override(sleep_input="thresholded")  # the 2008 form; "product" in test_issue9_options
    s = salience_inputs(
        Percept(
            E=0.4,
            Ep=0.5,
            views={"E": ResourceView(seen=True, on=False), "Ep": ResourceView(seen=False)},
            sfl=1.2,
            sfr=3.0,
        ),
        p,
    )
    expected = {
        Action.WanderEp: 0.5,
        Action.ApproachEp: 0.0,
        Action.ReloadEp: 0.0,
        Action.WanderE: 0.0,
        Action.ApproachE: 0.5 * 0.6,
        Action.ReloadE: 0.0,
        Action.AvoidObstacle: 0.3 / 3.0,
        Action.Sleep: 0.0,
    }
    for action, value in expected.items():
        assert s[action] == pytest.approx(value), action.name
    s = salience_inputs(Percept(E=0.9, Ep=0.9, views={"Ep": ResourceView(on=True, seen=True)}), p)
    assert s[Action.ReloadEp] == pytest.approx(0.1) and s[Action.ApproachEp] == 0.0
    assert s[Action.Sleep] == pytest.approx((0.81 - 0.5) / 0.5)
    assert s[Action.WanderE] == pytest.approx(0.9 * 0.1)
    s = salience_inputs(Percept(sfl=0.0, sfr=0.0), p)
    assert s[Action.AvoidObstacle] == 1.0


def test_persistence_and_rho_enter_as_in_eq_1():
    p = SalienceParams.default()
    percept = Percept(E=0.3, Ep=0.8, views={"E": ResourceView(seen=True, on=True)})
    feedback = np.linspace(0.0, 0.7, 8)
    rho = np.full(8, 0.7)
    full, to_fc = compute_saliences(percept, rho, feedback, p)
    s = salience_inputs(percept, p)
    raw = p.weight_array * (1 - (1 - s) ** np.tan(rho * np.pi / 2))
    np.testing.assert_allclose(to_fc, raw)
    np.testing.assert_allclose(full, raw + p.persistence_array * feedback)
    assert full[Action.ReloadE] - to_fc[Action.ReloadE] == pytest.approx(0.6 * feedback[Action.ReloadE])


def test_fc_input_option_full_sends_the_full_salience():
    p = SalienceParams.default().override(fc_input="full")
    full, to_fc = compute_saliences(Percept(E=0.3, Ep=0.8, views={"E": ResourceView(on=True)}), RHO, np.full(8, 0.5), p)
    np.testing.assert_array_equal(full, to_fc)
    assert to_fc is not full


def test_higher_rho_raises_the_salience_of_that_channel_only():
    percept = Percept(E=0.5, Ep=0.5)
    low, _ = compute_saliences(percept, RHO, NO_FEEDBACK)
    rho = RHO.copy()
    rho[Action.WanderEp] = 0.8
    high, _ = compute_saliences(percept, rho, NO_FEEDBACK)
    assert high[Action.WanderEp] > low[Action.WanderEp]
    others = [a for a in range(8) if a != Action.WanderEp]
    np.testing.assert_array_equal(high[others], low[others])


@pytest.mark.parametrize(
    "percept, rho, feedback, message",
    [
        (Percept(E=1.2), RHO, NO_FEEDBACK, "E and Ep"),
        (Percept(Ep=-0.1), RHO, NO_FEEDBACK, "E and Ep"),
        (Percept(sfl=-1.0), RHO, NO_FEEDBACK, "sfl"),
        (Percept(), np.full(7, 0.5), NO_FEEDBACK, "shape"),
        (Percept(), np.full(8, 1.0), NO_FEEDBACK, "rho"),
        (Percept(), RHO, np.full(8, np.nan), "feedback"),
    ],
)
def test_bad_inputs_raise(percept, rho, feedback, message):
    with pytest.raises(ValueError, match=message):
        compute_saliences(percept, rho, feedback)


def test_salience_params_validate():
    with pytest.raises(ValueError, match="fc_input"):
        SalienceParams.default().override(fc_input="half")
    with pytest.raises(ValueError, match="avoid_distance_m"):
        replace(SalienceParams.default(), avoid_distance_m=0.0)


def test_compute_saliences_is_fast():
    """Timed against a fixed pure-Python workload in the same run (sorting 200 integers), so that
    the bound holds on a slow or shared machine and still catches a regression: the saliences
    cost about 15 of those (45 us against 3 us on this project's 2-core machine today; the
    saliences took 20 us on a quieter day), bounded at twice that."""
    p = SalienceParams.default()
    percept = Percept(E=0.3, Ep=0.8, views={"E": ResourceView(seen=True, on=True)})
    reference = list(range(200, 0, -1))
    best = ref = float("inf")
    for _ in range(5):  # interleaved, so that a burst of load hits both
        best = min(best, timeit.timeit(lambda: compute_saliences(percept, RHO, NO_FEEDBACK, p), number=2000))
        ref = min(ref, timeit.timeit(lambda: sorted(reference), number=2000))
    assert best / ref < 30.0, (best / 2000, ref / 2000)
