"""Each behaviour alone, on hand-made percepts."""

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from behaviours.approach import approach
from behaviours.avoid import Avoid, avoid
from behaviours.command import STOP
from behaviours.params import BehaviourParams
from behaviours.registry import BEHAVIOURS
from behaviours.repertoire import Repertoire
from behaviours.wander import Wander
from robot.percept import Percept, ResourceView
from selection.channels import DEFAULT_CHANNELS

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
    cmd = approach(Percept(views={target: ResourceView(seen=True, bearing=bearing, width=0.1)}), target, P)
    assert cmd.omega == pytest.approx(P.approach_gain * bearing)
    assert 0 < cmd.v <= P.cruise_speed


def test_approach_slows_near_the_resource_and_stops_without_it():
    far = approach(Percept(views={"E": ResourceView(seen=True, width=math.radians(10))}), "E", P)
    near = approach(Percept(views={"E": ResourceView(seen=True, width=math.radians(44))}), "E", P)
    assert far.v == pytest.approx(P.cruise_speed)
    assert near.v < 0.5 * far.v
    assert approach(Percept(views={"E": ResourceView(seen=False)}), "E", P) == STOP
    assert approach(Percept(views={"E": ResourceView(seen=True)}), "Ep", P) == STOP  # the other colour
    assert approach(Percept(views={"E": ResourceView(seen=True)}), "food", P) == STOP  # a type not in view
    with pytest.raises(ValueError, match="resource type"):
        approach(Percept(), None, P)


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
    from selection.channels import BEHAVIOURS as TABLE_BEHAVIOURS

    assert set(BEHAVIOURS) == set(TABLE_BEHAVIOURS)  # every behaviour a table may name is implemented
    rep = Repertoire(np.random.default_rng(0), channels=DEFAULT_CHANNELS)
    assert rep.actions == ACTIONS
    still = [c.name for c in DEFAULT_CHANNELS if c.kind in ("consumptive", "rest")]
    assert still == ["ReloadEp", "ReloadE", "Sleep"]
    for action in still:
        assert rep.command(action, Percept(views={"E": ResourceView(seen=True), "Ep": ResourceView(seen=True)})) == STOP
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
