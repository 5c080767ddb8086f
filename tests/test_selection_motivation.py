"""Adaptive motivation: availabilities from sightings and the linear ρ laws."""

import json
from dataclasses import replace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from robot.percept import Percept, ResourceView
from selection import Action, AdaptiveMotivation, MotivationParams, ParameterError
from selection.rho_laws import rho_laws

DT = 0.1
PERIOD_CYCLES = 250  # 25 s of 100 ms cycles
FIXED = [Action.ReloadE, Action.ReloadEp, Action.AvoidObstacle]


def _period(appearances_e, appearances_ep, cycles=PERIOD_CYCLES):
    """Percepts of one period in which each colour appears that many times (one blob, 5 frames each)."""
    frames = []
    for t in range(cycles):
        n_e = int(t // 10 < appearances_e and t % 10 < 5)
        n_ep = int(t // 10 < appearances_ep and t % 10 < 5)
        frames.append(
            Percept(views={"E": ResourceView(count=n_e, seen=n_e > 0), "Ep": ResourceView(count=n_ep, seen=n_ep > 0)})
        )
    return frames


def _expose(m, appearances_e, appearances_ep, periods):
    for _ in range(periods):
        for percept in _period(appearances_e, appearances_ep):
            m.observe(percept, DT)


def _params(**changes):
    return MotivationParams.default().override({"a_ref_E": 3.0, "a_ref_Ep": 3.0, **changes})


def test_availability_is_the_reference_until_a_period_completes():
    m = AdaptiveMotivation(_params())
    for percept in _period(6, 1)[:-1]:
        m.observe(percept, DT)
    assert m.availability == (3.0, 3.0) and m.periods_completed == 0
    m.observe(Percept(), DT)
    assert m.availability == (6.0, 1.0) and m.periods_completed == 1


def test_availability_is_the_moving_average_of_the_last_k_periods():
    m = AdaptiveMotivation(_params(window_periods=3))
    for count in (9, 1, 2, 3):
        _expose(m, count, 0, 1)
    assert m.availability == (pytest.approx(2.0), 0.0)


def test_appearances_count_rising_edges_and_frames_count_cycles_seen():
    seen_twice = (
        [Percept(views={"E": ResourceView(count=1, seen=True)})] * 20
        + [Percept()] * 10
        + [Percept(views={"E": ResourceView(count=2, seen=True)})] * 20
    )
    seen_twice += [Percept()] * (PERIOD_CYCLES - len(seen_twice))
    appearances = AdaptiveMotivation(_params(count="appearances"))
    frames = AdaptiveMotivation(_params(count="frames"))
    for percept in seen_twice:
        appearances.observe(percept, DT)
        frames.observe(percept, DT)
    assert appearances.availability[0] == 3.0  # 0 -> 1, then 0 -> 2
    assert frames.availability[0] == 40.0


def test_a_rarer_resource_raises_its_appetitive_rho():
    m = AdaptiveMotivation(_params())
    _expose(m, 1, 3, 4)  # E rarer than its reference, Ep at its reference
    rho, rho0 = m.rho, np.array(m.params.rho0)
    assert rho[Action.WanderE] > rho0[Action.WanderE] and rho[Action.ApproachE] > rho0[Action.ApproachE]
    assert rho[Action.WanderEp] == rho0[Action.WanderEp] and rho[Action.ApproachEp] == rho0[Action.ApproachEp]


def test_a_more_abundant_resource_lowers_its_appetitive_rho():
    m = AdaptiveMotivation(_params())
    _expose(m, 3, 9, 4)
    rho0 = m.params.rho0
    assert m.rho[Action.WanderEp] < rho0[Action.WanderEp]
    # WanderEp and ApproachEp follow the same law: the same shift from their own rho0
    assert rho0[Action.ApproachEp] - m.rho[Action.ApproachEp] == pytest.approx(
        rho0[Action.WanderEp] - m.rho[Action.WanderEp]
    )


def test_more_resources_raise_rho_sleep():
    rich, poor = AdaptiveMotivation(_params()), AdaptiveMotivation(_params())
    _expose(rich, 9, 6, 4)
    _expose(poor, 1, 1, 4)
    rho0 = rich.params.rho0[Action.Sleep]
    assert rich.rho[Action.Sleep] > rho0 > poor.rho[Action.Sleep]


def test_the_laws_are_linear_with_the_documented_form():
    p = _params(k_appetitive=0.1, k_sleep=0.05, law="linear")  # the other forms: test_issue9_options
    rho = rho_laws(p, 4.5, 1.5)  # r_E = +0.5, r_Ep = -0.5
    assert rho[Action.WanderE] == pytest.approx(p.rho0[Action.WanderE] - 0.05)
    assert rho[Action.ApproachEp] == pytest.approx(p.rho0[Action.ApproachEp] + 0.05)
    assert rho[Action.Sleep] == pytest.approx(p.rho0[Action.Sleep])
    np.testing.assert_array_equal(rho_laws(p, 3.0, 3.0), p.rho0)


sightings = st.lists(st.tuples(st.integers(0, 3), st.integers(0, 3)), min_size=1, max_size=1500)


@settings(max_examples=40, deadline=None)
@given(sightings, st.sampled_from(["appearances", "frames"]))
def test_reload_and_avoid_never_move_and_bounds_hold(sequence, count):
    p = _params(count=count, period_s=5.0, k_appetitive=0.3, k_sleep=0.3)
    m = AdaptiveMotivation(p)
    for n_e, n_ep in sequence:
        m.observe(
            Percept(views={"E": ResourceView(count=n_e, seen=n_e > 0), "Ep": ResourceView(count=n_ep, seen=n_ep > 0)}),
            DT,
        )
        rho = m.rho
        np.testing.assert_array_equal(rho[FIXED], np.array(p.rho0)[FIXED])
        assert np.all((rho >= p.rho_min) & (rho <= p.rho_max))


@settings(max_examples=25, deadline=None)
@given(sightings)
def test_frozen_mode_never_moves_but_still_measures(sequence):
    p = _params(period_s=5.0)
    frozen, adaptive = AdaptiveMotivation(p, adaptive=False), AdaptiveMotivation(p)
    for n_e, n_ep in sequence:
        percept = Percept(
            views={"E": ResourceView(count=n_e, seen=n_e > 0), "Ep": ResourceView(count=n_ep, seen=n_ep > 0)}
        )
        frozen.observe(percept, DT)
        adaptive.observe(percept, DT)
        np.testing.assert_array_equal(frozen.rho, p.rho0)
    assert frozen.availability == adaptive.availability
    assert frozen.periods_completed == adaptive.periods_completed == int(len(sequence) * DT / 5.0 + 1e-9)


def test_set_rho_freezes_and_reset_restores():
    m = AdaptiveMotivation(_params())
    chosen = np.array([0.3, 0.3, 0.5, 0.7, 0.7, 0.5, 0.75, 0.6])
    m.set_rho(chosen)
    assert not m.adaptive
    _expose(m, 9, 0, 3)
    np.testing.assert_array_equal(m.rho, chosen)
    m.reset()
    assert m.adaptive
    np.testing.assert_array_equal(m.rho, m.params.rho0)
    with pytest.raises(ValueError, match="rho"):
        m.set_rho(np.ones(8))


def test_state_export_import_round_trips_through_json():
    p = _params(window_periods=3)
    whole = AdaptiveMotivation(p)
    first = AdaptiveMotivation(p)
    frames = [f for period in (_period(5, 1), _period(2, 4), _period(7, 0), _period(1, 1)) for f in period]
    for percept in frames[:600]:
        whole.observe(percept, DT)
        first.observe(percept, DT)
    resumed = AdaptiveMotivation(p)
    resumed.import_state(json.loads(json.dumps(first.export_state())))
    for percept in frames[600:]:
        whole.observe(percept, DT)
        resumed.observe(percept, DT)
    assert resumed.export_state() == whole.export_state()
    np.testing.assert_array_equal(resumed.rho, whole.rho)
    with pytest.raises(ValueError, match="keys"):
        resumed.import_state({"rho": [0.5] * 8})


def test_motivation_is_deterministic():
    runs = []
    for _ in range(2):
        m = AdaptiveMotivation(_params())
        _expose(m, 4, 2, 3)
        runs.append(m.export_state())
    assert runs[0] == runs[1]


def test_bad_parameters_and_inputs_raise():
    with pytest.raises(ParameterError, match="count"):
        _params(count="blobs")
    with pytest.raises(ParameterError, match="rho_min"):
        _params(rho_min=0.6, rho_max=0.5)
    with pytest.raises(ParameterError, match=r"rho0.Sleep: must lie within \[rho_min_sleep, rho_max_sleep\]"):
        _params(rho0={"Sleep": 0.95})
    with pytest.raises(ParameterError, match="a_ref"):
        _params(a_ref_E=0.0)
    with pytest.raises(ParameterError, match="window_periods"):
        _params(window_periods=0)
    with pytest.raises(ValueError, match="dt"):
        AdaptiveMotivation(_params()).observe(Percept(), dt=0.0)


def test_rho0_must_name_every_channel_once():
    with pytest.raises(ParameterError, match="rho0: must hold 8 numbers, one per channel"):
        replace(MotivationParams.default(), rho0=(0.5,) * 9)
