"""The spec's arbitration: Sleep only alone, Reload only when still, movement blended."""

import numpy as np
import pytest

from behaviours.command import STOP
from behaviours.repertoire import Repertoire
from robot.metabolism import Activity
from robot.percept import Percept, ResourceView
from scenarios.cycle.arbitration import NONE, arbitrate
from selection import ACTIONS, Decision
from selection.channels import DEFAULT_CHANNELS

IDX = {a: i for i, a in enumerate(ACTIONS)}


def decision(**eff):
    e = np.zeros(len(ACTIONS))
    for name, value in eff.items():
        e[IDX[name]] = value
    return Decision(None, e, e > 0)


@pytest.fixture
def rep():
    return Repertoire(np.random.default_rng(0), channels=DEFAULT_CHANNELS)


def test_sleep_takes_effect_only_alone(rep):
    out = arbitrate(decision(Sleep=1.0), Percept(), rep)
    assert out.effect == IDX["Sleep"] and out.activity is Activity.SLEEP and out.command == STOP
    out = arbitrate(decision(Sleep=1.0, WanderE=0.5), Percept(time_s=1.0), rep)
    assert out.effect == IDX["WanderE"] and out.activity is Activity.AWAKE and out.command != STOP


def test_reload_only_when_no_movement_is_active(rep):
    on_e = Percept(E=0.5, Ep=0.5, views={"E": ResourceView(on=True, seen=True)})
    out = arbitrate(decision(ReloadE=1.0), on_e, rep)
    assert out.effect == IDX["ReloadE"] and out.activity is Activity.RELOAD_E and out.command == STOP
    out = arbitrate(decision(ReloadE=1.0, AvoidObstacle=0.3), on_e, rep)
    assert out.activity is Activity.AWAKE and out.effect == IDX["AvoidObstacle"]
    # Sleep beside a Reload: not alone, so the Reload acts
    out = arbitrate(decision(ReloadE=0.4, Sleep=1.0), on_e, rep)
    assert out.activity is Activity.RELOAD_E


def test_reload_needs_the_resource_under_the_robot(rep):
    out = arbitrate(decision(ReloadEp=1.0), Percept(views={"Ep": ResourceView(on=False)}), rep)
    assert out.effect == IDX["ReloadEp"] and out.activity is Activity.AWAKE and out.command == STOP
    both = Percept(views={"E": ResourceView(on=True), "Ep": ResourceView(on=True)})
    assert arbitrate(decision(ReloadE=0.4, ReloadEp=0.9), both, rep).activity is Activity.RELOAD_EP
    assert arbitrate(decision(ReloadE=0.9, ReloadEp=0.4), both, rep).activity is Activity.RELOAD_E


def test_movement_commands_are_blended_by_efficiency(rep):
    p = Percept(views={"E": ResourceView(seen=True, bearing=0.2, width=0.1)}, sfl=0.8, sfr=2.0, time_s=3.0)
    approach = rep.command("ApproachE", p)
    avoid = rep.command("AvoidObstacle", p)
    out = arbitrate(decision(ApproachE=0.6, AvoidObstacle=0.3), p, rep)
    assert out.command.v == pytest.approx(0.6 * approach.v + 0.3 * avoid.v)
    assert out.command.omega == pytest.approx(0.6 * approach.omega + 0.3 * avoid.omega)
    assert out.effect == IDX["ApproachE"]


def test_nothing_active_stops(rep):
    out = arbitrate(decision(), Percept(), rep)
    assert out.effect == NONE and out.command == STOP and out.activity is Activity.AWAKE
