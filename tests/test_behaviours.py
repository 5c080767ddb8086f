"""Each behaviour alone, on hand-made percepts."""

import math

import numpy as np
import pytest
from hypothesis import given, strategies as st

from behaviours.approach import approach
from behaviours.avoid import Avoid, avoid
from behaviours.command import STOP
from behaviours.params import BehaviourParams
from behaviours.repertoire import MOVEMENT, STILL, Repertoire
from behaviours.wander import Wander
from robot.percept import Percept

P = BehaviourParams()


def test_wander_is_random_but_reproducible():
    def run(seed):
        w = Wander(np.random.default_rng(seed), P)
        return [w(Percept(time_s=0.1 * i)) for i in range(300)]
    a, b, c = run(1), run(1), run(2)
    assert a == b and a != c
    omegas = np.array([cmd.omega for cmd in a])
    assert all(cmd.v == P.cruise_speed for cmd in a)
    assert np.abs(omegas).max() <= P.wander_turn_max
    assert omegas.std() > 0.2  # it does explore
    assert np.corrcoef(omegas[:-1], omegas[1:])[0, 1] > 0.8  # smoothly (tau = 2 s >> 0.1 s)


def test_wander_steps_once_per_cycle_even_if_two_channels_ask():
    w = Wander(np.random.default_rng(0), P)
    first = w(Percept(time_s=0.1))
    assert w(Percept(time_s=0.1)) == first
    assert w(Percept(time_s=0.2)) != first


@pytest.mark.parametrize("target", ["E", "Ep"])
@pytest.mark.parametrize("bearing", [-0.4, -0.1, 0.0, 0.2, 0.5])
def test_approach_turns_towards_the_blob(target, bearing):
    kw = {"see_e": True, "bearing_e": bearing, "width_e": 0.1} if target == "E" else \
         {"see_ep": True, "bearing_ep": bearing, "width_ep": 0.1}
    cmd = approach(Percept(**kw), target, P)
    assert cmd.omega == pytest.approx(P.approach_gain * bearing)
    assert 0 < cmd.v <= P.cruise_speed


def test_approach_slows_near_the_resource_and_stops_without_it():
    far = approach(Percept(see_e=True, width_e=math.radians(10)), "E", P)
    near = approach(Percept(see_e=True, width_e=math.radians(44)), "E", P)
    assert far.v == pytest.approx(P.cruise_speed)
    assert near.v < 0.5 * far.v
    assert approach(Percept(see_e=False), "E", P) == STOP
    assert approach(Percept(see_e=True), "Ep", P) == STOP  # the other colour
    with pytest.raises(ValueError, match="'E' or 'Ep'"):
        approach(Percept(), "food", P)


@given(st.floats(0.05, 5.0), st.floats(0.05, 5.0))
def test_avoid_turns_away_from_the_nearer_side(sfl, sfr):
    cmd = avoid(Percept(sfl=sfl, sfr=sfr), P)
    if sfl < sfr:
        assert cmd.omega < 0  # obstacle on the left: turn right
    elif sfr < sfl:
        assert cmd.omega > 0
    assert (cmd.v < 0) == (min(sfl, sfr) < P.avoid_backoff_distance)


def test_repertoire_covers_the_eight_actions_of_the_selection():
    from selection import ACTIONS
    rep = Repertoire(np.random.default_rng(0))
    assert set(rep.actions) == set(ACTIONS) == set(MOVEMENT) | set(STILL)
    for action in STILL:
        assert rep.command(action, Percept(see_e=True, see_ep=True)) == STOP
    assert rep.command("WanderE", Percept(time_s=1.0)) == rep.command("WanderEp", Percept(time_s=1.0))
    with pytest.raises(ValueError, match="unknown action"):
        rep.command("Dance", Percept())


def test_behaviour_params_refuse_impossible_values():
    with pytest.raises(ValueError, match="cruise_speed"):
        BehaviourParams(cruise_speed=0)


def test_avoid_keeps_its_turn_for_the_whole_bout_so_it_cannot_dither_in_a_corner():
    a = Avoid(P)
    first = a(Percept(sfl=0.5, sfr=0.6, time_s=1.0))
    assert first.omega < 0
    # the readings swap sides during the turn, the turn does not
    for k in range(1, 10):
        assert a(Percept(sfl=0.6, sfr=0.5, time_s=1.0 + 0.1 * k)).omega == first.omega
    # a new bout (a gap of more than one cycle) chooses afresh
    assert a(Percept(sfl=0.6, sfr=0.5, time_s=5.0)).omega > 0


def test_avoid_head_on_turns_towards_the_freer_half_of_the_ring():
    ranges = tuple([1.0] * 8 + [4.0] * 8)  # left half blocked, right half free
    assert avoid(Percept(sfl=0.4, sfr=0.4, ranges=ranges), P).omega < 0
    ranges = tuple([4.0] * 8 + [1.0] * 8)
    assert avoid(Percept(sfl=0.4, sfr=0.4, ranges=ranges), P).omega > 0
