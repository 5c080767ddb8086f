"""Shared fixtures: small worlds built from in-memory scenarios."""

from __future__ import annotations

import numpy as np
import pytest

from robot.body import Body
from robot.scenario_schema import scenario_from_dict


def make_body(resources=(), position=(0.0, 0.0), yaw_deg=0.0, obstacles=(), E=1.0, Ep=0.0, size=15.0):
    data = {
        "name": "test",
        "arena": {"size": size},
        "resources": {"placed": [{"type": t, "position": list(p)} for t, p in resources]}
        if resources
        else {"random": {"E": 1}},
        "robot": {"position": list(position), "yaw_deg": yaw_deg, "E": E, "Ep": Ep},
        "obstacles": [dict(o) for o in obstacles],
    }
    scenario = scenario_from_dict(data, source="test.yaml")
    return Body(scenario, scenario.layout(np.random.default_rng(0)))


@pytest.fixture
def body_factory():
    made = []

    def factory(**kw):
        body = make_body(**kw)
        made.append(body)
        return body

    yield factory
    for body in made:
        body.close()


#: A parameter set of a whole robot: body, behaviour and a selection section (tests of the layers).
ROBOT_SET = """\
body: {senses: {camera: {far: 12.0}}, drive: {model: kinematic}}
behaviour: {cruise_speed: 0.3, avoid_turn_rate: 0.7}
saliences: {weights: {Sleep: 0.6}}
"""


@pytest.fixture
def robot_set(tmp_path):
    """The path of `ROBOT_SET` written to a file."""
    path = tmp_path / "robot.yaml"
    path.write_text(ROBOT_SET)
    return str(path)
