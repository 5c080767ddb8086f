"""Shared fixtures: small worlds built from in-memory scenarios."""

from __future__ import annotations

import numpy as np
import pytest

from robot.body import Body
from robot.scenario import scenario_from_dict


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
