"""A scenario: the description of one world, and its layout resolved from a seed.

A scenario describes an arena (a walled square centred on the origin), optional static
box obstacles, the resources (placed at given positions, or a count of each type placed
at random from a seed), the robot's start pose and inner state, the trial duration and the
groups of settings a file may give (metabolism, body, behaviour, selection, selector,
channels). :class:`Scenario` and its parts are frozen dataclasses; a file becomes one
through `robot.scenario_files.load_scenario` (validated by `robot.scenario_schema`).

A random layout is resolved by :meth:`Scenario.layout` from a ``numpy.random.Generator``
(placement by rejection sampling: centres at least ``wall_clearance`` from the walls
[Girard et al. 2008] and ``min_separation`` apart [ours]); counts that cannot fit
(:func:`max_random_resources`) are refused before any sampling. :func:`mirrored` reflects a
placed scenario through the robot's x axis (the choice maps' mirror image).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from .body_params import BodyParams
from .errors import ScenarioError
from .metabolism import MetabolismParams

RESOURCE_TYPES = ("E", "Ep")
RESOURCE_COLOURS = {"E": (1.0, 0.0, 0.0, 1.0), "Ep": (0.0, 0.0, 1.0, 1.0)}  # 2008: E red, Ep blue
ROBOT_RADIUS = 0.3  # m, a circle around the Pioneer-like body, for start-pose checks
MAX_PLACEMENT_TRIES = 10_000
#: Most resources (placed and random together) in one scenario.
MAX_RESOURCES = 1000


def max_random_resources(arena_size: float, wall_clearance: float, min_separation: float, resource_size: float) -> int:
    """How many resources random placement may be asked for in such an arena.

    A packing bound: the free square of side ``arena_size - 2 * wall_clearance`` (where
    centres may fall) divided by the disc of diameter ``max(min_separation, resource_size)``
    that each resource keeps free; at least 1 when the free square is not empty, and never
    more than :data:`MAX_RESOURCES`. Obstacles and placed resources are not subtracted: the
    rejection sampler still reports a layout it cannot complete, but only after a bounded
    number of tries per resource.
    """
    side = arena_size - 2.0 * wall_clearance
    if side <= 0.0:
        return 0
    disc = math.pi * max(min_separation, resource_size) ** 2 / 4.0
    return int(min(MAX_RESOURCES, max(1, math.floor(side * side / disc))))


@dataclass(frozen=True)
class Arena:
    size: float = 15.0  # side of the square, m [seed]
    wall_height: float = 0.5
    wall_thickness: float = 0.1

    @property
    def half(self) -> float:
        return self.size / 2.0


@dataclass(frozen=True)
class Obstacle:
    position: tuple[float, float]
    size: tuple[float, float]
    height: float = 0.5
    yaw_deg: float = 0.0


@dataclass(frozen=True)
class Resource:
    type: str
    position: tuple[float, float]


@dataclass(frozen=True)
class ResourceSpec:
    placed: tuple[Resource, ...] = ()
    random_counts: Mapping[str, int] = field(default_factory=dict)
    wall_clearance: float = 1.0  # m [2008]
    min_separation: float = 1.0  # m, centre to centre [ours]
    size: float = 0.5  # m, side of the square resource [2008]
    height: float = 0.5  # m, visual height


@dataclass(frozen=True)
class RobotStart:
    position: tuple[float, float] | None = None  # None: random
    yaw_deg: float | None = None  # None: random
    E: float = 1.0
    Ep: float = 0.0
    clearance: float = 1.0  # m from walls and resources when placed at random


@dataclass(frozen=True)
class Layout:
    """A fully resolved world: every position concrete."""

    resources: tuple[Resource, ...]
    robot_position: tuple[float, float]
    robot_yaw: float  # rad

    def count(self, rtype: str) -> int:
        return sum(r.type == rtype for r in self.resources)


@dataclass(frozen=True)
class Scenario:
    name: str
    arena: Arena = Arena()
    obstacles: tuple[Obstacle, ...] = ()
    resources: ResourceSpec = ResourceSpec()
    robot: RobotStart = RobotStart()
    duration_s: float = 1800.0
    metabolism: MetabolismParams = MetabolismParams()
    selection: Mapping[str, Any] = field(default_factory=dict)  # overrides, checked by selection
    body: BodyParams = BodyParams()  # the file's ``body:`` over the defaults
    #: The file's ``behaviour:`` mapping, as given: the behaviours' speeds and gains, read by the mind's side
    #: (`scenarios.core.parameter_sets.behaviour_of`), as ``selection:`` is by the selection's.
    behaviour: Mapping[str, Any] = field(default_factory=dict)
    selector: str | None = None  # a selector name (selection.SELECTORS), checked by the loop
    channels: Any = None  # a channel table (rows, or a table file's path), checked by selection.channels
    selectors: Mapping[str, Any] | None = None  # per selector, its parameters; checked by selection.registry
    source: str = "<scenario>"
    #: The file's own ``body:`` keys, as given (`robot.scenario_layers.under_settings` lays them over a
    #: parameter set's).
    given: Mapping[str, Any] = field(default_factory=dict, compare=False, repr=False)

    # -- resolution -------------------------------------------------------------------------
    def layout(self, rng: np.random.Generator) -> Layout:
        """Resolve random placements with ``rng``; the same generator state gives the same layout."""
        res = self.resources
        wanted = sum(res.random_counts.get(t, 0) for t in RESOURCE_TYPES)
        if wanted:
            most = max_random_resources(self.arena.size, res.wall_clearance, res.min_separation, res.size)
            if wanted > most:
                raise ScenarioError(
                    self.source,
                    "resources.random",
                    f"cannot place {wanted} random resources: at most {most} fit in this arena "
                    f"(free square {self.arena.size - 2 * res.wall_clearance:g} m wide, each "
                    f"resource keeping {max(res.min_separation, res.size):g} m free); lower the "
                    "counts, min_separation or wall_clearance",
                )
        placed = list(res.placed)
        lo, hi = -self.arena.half + res.wall_clearance, self.arena.half - res.wall_clearance
        for rtype in RESOURCE_TYPES:
            for _ in range(res.random_counts.get(rtype, 0)):
                for _try in range(MAX_PLACEMENT_TRIES):
                    xy = (float(rng.uniform(lo, hi)), float(rng.uniform(lo, hi)))
                    if self._free_for_resource(xy, placed):
                        placed.append(Resource(rtype, xy))
                        break
                else:
                    raise ScenarioError(
                        self.source,
                        "resources.random",
                        "cannot place that many resources without overlap; lower the counts or min_separation",
                    )
        start = self.robot
        if start.position is None:
            lo_r = -self.arena.half + start.clearance
            for _try in range(MAX_PLACEMENT_TRIES):
                xy = (float(rng.uniform(lo_r, -lo_r)), float(rng.uniform(lo_r, -lo_r)))
                if all(math.dist(xy, r.position) >= start.clearance for r in placed) and not self._hits_obstacle(
                    xy, ROBOT_RADIUS
                ):
                    break
            else:
                raise ScenarioError(self.source, "robot.position", "no free start position found")
        else:
            xy = start.position
        yaw = float(rng.uniform(-math.pi, math.pi)) if start.yaw_deg is None else math.radians(start.yaw_deg)
        return Layout(tuple(placed), xy, yaw)

    def _free_for_resource(self, xy, placed) -> bool:
        res = self.resources
        return all(
            math.dist(xy, r.position) >= max(res.min_separation, res.size) for r in placed
        ) and not self._hits_obstacle(xy, res.size / 2.0)

    def _hits_obstacle(self, xy, radius: float) -> bool:
        return any(box_circle_overlap(o, xy, radius) for o in self.obstacles)


def box_circle_overlap(o: Obstacle, xy, radius: float) -> bool:
    """Does a circle of ``radius`` at ``xy`` touch the (rotated) obstacle box?"""
    c, s = math.cos(math.radians(o.yaw_deg)), math.sin(math.radians(o.yaw_deg))
    dx, dy = xy[0] - o.position[0], xy[1] - o.position[1]
    lx, ly = c * dx + s * dy, -s * dx + c * dy
    qx = max(abs(lx) - o.size[0] / 2.0, 0.0)
    qy = max(abs(ly) - o.size[1] / 2.0, 0.0)
    return math.hypot(qx, qy) < radius


def mirrored(scenario: Scenario) -> Scenario:
    """``scenario`` reflected through the robot's x axis (y -> -y): the placed resources,
    the obstacles (and their yaw), the robot's start position and yaw. A scenario with
    random resources or a random robot pose is refused (`ScenarioError`): its reflection
    is not defined by the file. Nothing else is checked or changed."""
    if any(n for n in scenario.resources.random_counts.values()):
        raise ScenarioError(scenario.source, "resources.random", "cannot mirror a scenario with random resources")
    start = scenario.robot
    if start.position is None or start.yaw_deg is None:
        raise ScenarioError(scenario.source, "robot", "cannot mirror a scenario with a random robot position or yaw")
    return replace(
        scenario,
        obstacles=tuple(
            replace(o, position=(o.position[0], -o.position[1]), yaw_deg=-o.yaw_deg) for o in scenario.obstacles
        ),
        resources=replace(
            scenario.resources,
            placed=tuple(replace(r, position=(r.position[0], -r.position[1])) for r in scenario.resources.placed),
        ),
        robot=replace(start, position=(start.position[0], -start.position[1]), yaw_deg=-start.yaw_deg),
    )
