"""The loop's trusted fast paths compute the same bits as the checked public functions, and the
public functions still refuse bad input (issue 10, item 4: a cheaper cycle, same results)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from behaviours.command import STOP, Command
from behaviours.repertoire import Repertoire
from robot.metabolism import Activity
from robot.percept import Percept, ResourceView
from scenarios.cycle.agent import Agent
from scenarios.cycle.arbitration import NONE, Arbiter, Classes, Outcome, arbitrate
from selection import CBG, GPR, AdaptiveMotivation, Decision, SalienceParams, compute_saliences, load_parameters
from selection.arbitration_params import BLENDS, IDLE_MODES, ArbitrationParams
from selection.channels import DEFAULT_CHANNELS
from selection.saliences import saliences_trusted
from selection.transfer import g_exponent, g_unchecked

N = len(DEFAULT_CHANNELS)
unit = st.floats(0.0, 1.0, allow_nan=False)
open_unit = st.floats(1e-6, 1.0 - 1e-6, allow_nan=False)
views = st.builds(
    ResourceView, st.booleans(), st.booleans(), st.floats(-0.6, 0.6), st.floats(0.0, 1.0), st.integers(0, 3)
)
percepts = st.builds(
    Percept,
    E=unit,
    Ep=unit,
    views=st.fixed_dictionaries({"E": views, "Ep": views}),
    sfl=st.floats(0.0, 5.0),
    sfr=st.floats(0.0, 5.0),
    time_s=st.floats(0.0, 100.0),
)
vectors = st.lists(unit, min_size=N, max_size=N)


def same_bits(a, b) -> bool:
    a, b = np.asarray(a), np.asarray(b)
    return a.dtype == b.dtype and a.shape == b.shape and a.tobytes() == b.tobytes()


@settings(max_examples=200, deadline=None)
@given(percepts, st.lists(open_unit, min_size=N, max_size=N), vectors, st.sampled_from(("raw", "full")))
def test_saliences_trusted_gives_the_bits_of_compute_saliences(percept, rho, feedback, fc_input):
    params = dataclasses.replace(SalienceParams.default(), fc_input=fc_input)
    full, to_fc = compute_saliences(percept, rho, feedback, params)
    rho_array = np.array(rho)
    fast_full, fast_to_fc = saliences_trusted(percept, g_exponent(rho_array), np.array(feedback), params)
    assert same_bits(fast_full, full) and same_bits(fast_to_fc, to_fc)
    assert (fast_to_fc is fast_full) is False  # "full" hands the frontal cortex its own copy


@settings(max_examples=100, deadline=None)
@given(st.lists(unit, min_size=1, max_size=16), st.lists(st.floats(0.01, 50.0), min_size=1, max_size=16))
def test_g_unchecked_is_one_minus_the_power_as_written(s, exponent):
    """The bits of libm's scalar pow, element by element. Not numpy's power, which is dispatched
    by the CPU (on AVX-512 it differs in the last bit: s = 0.2335502279356832, exponent 0.25),
    which is why the model does not use it; it agrees to rounding."""
    k = min(len(s), len(exponent))
    s, exponent = np.array(s[:k]), np.array(exponent[:k])
    written = np.array([1.0 - math.pow(1.0 - si, e) for si, e in zip(s.tolist(), exponent.tolist())])
    assert same_bits(g_unchecked(s, exponent), written)
    np.testing.assert_allclose(g_unchecked(s, exponent), 1.0 - np.power(1.0 - s, exponent), rtol=1e-14, atol=1e-15)


@pytest.mark.parametrize(
    "bad",
    [
        dict(rho=[0.5] * (N - 1)),
        dict(rho=[0.0] + [0.5] * (N - 1)),
        dict(rho=[np.nan] * N),
        dict(feedback=[np.inf] + [0.0] * (N - 1)),
        dict(feedback=[0.0] * (N + 1)),
        dict(percept=Percept(E=1.5)),
        dict(percept=Percept(Ep=np.nan)),
        dict(percept=Percept(sfl=-1.0)),
    ],
)
def test_compute_saliences_still_refuses_bad_input(bad):
    args = {"percept": Percept(), "rho": [0.5] * N, "feedback": [0.0] * N, **bad}
    with pytest.raises(ValueError):
        compute_saliences(args["percept"], args["rho"], args["feedback"])


@pytest.mark.parametrize("model", [CBG, GPR])
@settings(max_examples=25, deadline=None)
@given(cycles=st.lists(st.tuples(vectors, vectors), min_size=1, max_size=6))
def test_decide_trusted_gives_the_bits_of_decide(model, cycles):
    checked, trusted = model(N, steps_per_decision=20), model(N, steps_per_decision=20)
    for s_bg, s_fc in cycles:
        want = checked.decide(s_bg, Percept(), fc_input=s_fc)
        got = trusted.decide_trusted(np.array(s_bg), np.array(s_fc))
        for field in ("gpi", "efficiencies", "active"):
            assert same_bits(getattr(got, field), getattr(want, field)), field
            assert not getattr(got, field).flags.writeable
        assert same_bits(trusted.feedback, checked.feedback)


@pytest.mark.parametrize("bad", [[0.1] * (N - 1), [np.nan] + [0.1] * (N - 1), [np.inf] * N, "abc"])
def test_decide_still_refuses_bad_saliences(bad):
    with pytest.raises(ValueError, match="saliences"):
        CBG(N).decide(bad)
    with pytest.raises(ValueError, match="fc_input"):
        CBG(N).decide([0.1] * N, fc_input=bad)


# -- arbitration: the Arbiter against the rules as first written (NumPy, one call each) ------------------------


def _most_disinhibited_reference(channels, decision, saliences):
    e = decision.efficiencies[channels]
    best = channels[e == e.max()]
    if best.size > 1 and decision.gpi is not None:
        gpi = decision.gpi[best]
        best = best[gpi == gpi.min()]
    if best.size > 1 and saliences is not None:
        s = saliences[best]
        best = best[s == s.max()]
    return best


def _arbitrate_reference(decision, percept, repertoire, p, saliences):
    classes = Classes.of(repertoire.channels)
    active, e = decision.active, decision.efficiencies
    moving = classes.movement[active[classes.movement]]
    if moving.size:
        if p.blend == "most_disinhibited":
            avoid = classes.avoidance[moving]
            goal = moving[~avoid]
            parts = list(moving[avoid])
            if goal.size:
                winners = _most_disinhibited_reference(goal, decision, saliences)
                parts += list(winners)
                weights = {int(i): float(e[i]) / (winners.size if i in winners else 1) for i in parts}
            else:
                weights = {int(i): float(e[i]) for i in parts}
        else:
            weights = {int(i): float(e[i]) for i in moving}
            if p.blend == "mean":
                total = sum(weights.values())
                weights = {i: w / total for i, w in weights.items()} if total > 0 else weights
        command = STOP
        for i, w in weights.items():
            command = command + repertoire.by_index[i](percept).scaled(w)
        return Outcome(command, int(_most_disinhibited_reference(moving, decision, saliences)[0]), Activity.AWAKE)
    best = None
    for i, activity in classes.consumptive:
        if active[i] and (best is None or e[i] > e[best[0]]):
            best = (i, activity)
    if best is not None:
        i, activity = best
        return Outcome(STOP, i, activity if percept.on(repertoire.channels[i].resource) else Activity.AWAKE)
    if active.sum() == 1 and int(np.flatnonzero(active)[0]) in classes.rest:
        return Outcome(STOP, int(np.flatnonzero(active)[0]), Activity.SLEEP)
    if p.idle == "wander" and not active.any():
        return Outcome(repertoire.wander(percept).scaled(p.idle_wander_factor), NONE, Activity.AWAKE)
    return Outcome(STOP, NONE, Activity.AWAKE)


# Few distinct values, so that efficiencies, GPi and saliences tie often.
levels = st.sampled_from([0.0, 0.25, 0.5, 1.0])
MOVEMENT = Classes.of(DEFAULT_CHANNELS).movement


def _decision(e, gpi, on, with_gpi, still):
    on = np.array(on)
    if still:  # no movement channel active: the consumptive, rest and idle rules decide
        on[MOVEMENT] = False
    return Decision(np.array(gpi) if with_gpi else None, np.array(e), on)


decisions = st.builds(
    _decision,
    st.lists(levels, min_size=N, max_size=N),
    st.lists(levels, min_size=N, max_size=N),
    st.lists(st.booleans(), min_size=N, max_size=N),
    st.booleans(),
    st.booleans(),
)


@settings(max_examples=300, deadline=None)
@given(
    decisions,
    percepts,
    st.one_of(st.none(), st.lists(levels, min_size=N, max_size=N)),
    st.sampled_from(BLENDS),
    st.sampled_from(IDLE_MODES),
    st.integers(0, 2**32 - 1),
)
def test_the_arbiter_follows_the_rules_as_first_written(decision, percept, saliences, blend, idle, seed):
    params = ArbitrationParams(blend=blend, idle=idle, idle_wander_factor=0.5)
    s = None if saliences is None else np.array(saliences)
    fast_rep = Repertoire(np.random.default_rng(seed), channels=DEFAULT_CHANNELS)
    reference_rep = Repertoire(np.random.default_rng(seed), channels=DEFAULT_CHANNELS)
    got = Arbiter(fast_rep, params)(decision, percept, s)
    want = _arbitrate_reference(decision, percept, reference_rep, params, s)
    assert (got.effect, got.activity) == (want.effect, want.activity)
    assert same_bits([got.command.v, got.command.omega], [want.command.v, want.command.omega])
    assert isinstance(got.command, Command)
    assert fast_rep.wander.omega == reference_rep.wander.omega  # the behaviours were called alike
    public = arbitrate(
        decision, percept, Repertoire(np.random.default_rng(seed), channels=DEFAULT_CHANNELS), params, saliences
    )
    assert (public.effect, public.activity, public.command) == (got.effect, got.activity, got.command)


# -- motivation and agent ----------------------------------------------------------------------------------------


@settings(max_examples=40, deadline=None)
@given(
    st.lists(st.tuples(st.integers(0, 3), st.integers(0, 3), st.booleans()), min_size=1, max_size=600),
    st.sampled_from(("period", "waking_time")),
)
def test_cached_availability_and_rho_array_follow_the_history(steps, normalise):
    params = dataclasses.replace(load_parameters().motivation, period_s=2.0, window_periods=3, normalise=normalise)
    m = AdaptiveMotivation(params, adaptive=True)
    seen = m.rho_array
    for n_e, n_ep, awake in steps:
        m.observe(
            Percept(views={"E": ResourceView(n_e > 0, count=n_e), "Ep": ResourceView(n_ep > 0, count=n_ep)}), 0.1, awake
        )
        fresh = tuple(
            sum(m._history[r]) / len(m._history[r]) if m._history[r] else params.reference(r) for r in m.resources
        )
        assert m.availability == fresh
        assert not m.rho_array.flags.writeable and same_bits(m.rho_array, m.rho)
        if not same_bits(m.rho_array, seen):
            assert m.rho_array is not seen  # a change of rho is a new object: caches keyed on it stay right
        seen = m.rho_array
    state = m.export_state()
    m.reset()
    m.import_state(state)
    assert m.availability == fresh


def test_set_rho_gives_a_new_read_only_array():
    m = AdaptiveMotivation()
    before = m.rho_array
    m.set_rho([0.4] * N)
    assert m.rho_array is not before and not m.rho_array.flags.writeable
    with pytest.raises(ValueError):
        m.rho_array[0] = 0.9


def test_agent_act_still_refuses_a_bad_percept():
    from behaviours.params import BehaviourParams
    from robot.clocks import Clocks

    agent = Agent.build(load_parameters(), "cbg", Clocks(), np.random.default_rng(0), BehaviourParams())
    agent.act(Percept())
    with pytest.raises(ValueError, match="E and Ep"):
        agent.act(Percept(E=1.2))
    with pytest.raises(ValueError, match="sfl"):
        agent.act(Percept(sfl=float("nan")))


def test_the_feedback_view_is_the_feedback_without_a_copy_and_read_only():
    from selection import make_selector

    for name in ("cbg", "gpr"):
        model = make_selector(name, 8)
        model.decide(np.linspace(0.1, 0.8, 8))
        view = model.feedback_view()
        np.testing.assert_array_equal(view, model.feedback)
        assert not view.flags.writeable
        with pytest.raises(ValueError):
            view[0] = 1.0
