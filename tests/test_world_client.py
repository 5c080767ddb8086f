"""A world built in a client it is given (robot.world's ``client``): the same world as in a client
of its own, and the client is left open for its owner."""

from __future__ import annotations

import numpy as np

from robot.body import Body
from robot.bullet import pb
from robot.scenario_files import load_scenario
from robot.world import open_client
from scenarios import LAYOUTS
from scenarios.core.seeding import streams


def _drive(body: Body, cycles: int) -> list:
    """Percepts (ray ranges, image, pose) of ``cycles`` decision periods turning on the spot."""
    seen = []
    for k in range(cycles):
        body.drive(0.2, 1.5 if k % 20 < 10 else -1.0)
        body.live("wander")
        p = body.perceive()
        seen.append((np.asarray(p.ranges).copy(), body.image.copy(), body.pose))
    return seen


def test_a_world_in_a_used_client_is_the_world_in_a_new_one():
    scenario = load_scenario(LAYOUTS / "4E1Ep.yaml")
    layout = scenario.layout(streams(3).layout)
    with Body(scenario, layout) as body:
        alone = _drive(body, 60)
    client = open_client()
    try:
        with Body(scenario, scenario.layout(streams(8).layout), client=client) as earlier:
            _drive(earlier, 30)  # another world first, left behind in the client
        assert pb.getConnectionInfo(physicsClientId=client)["isConnected"] == 1  # not the world's to close
        with Body(scenario, layout, client=client) as body:
            again = _drive(body, 60)
    finally:
        pb.disconnect(physicsClientId=client)
    for (r1, i1, p1), (r2, i2, p2) in zip(alone, again, strict=True):
        assert np.array_equal(r1, r2) and np.array_equal(i1, i2) and p1 == p2
