"""What a scenario file may say: its keys, their types and bounds, validated into a `Scenario`.

Keys not listed here are errors; so are wrong types, positions outside the arena or
overlapping, unknown resource types and impossible values. Every error is a
:class:`~robot.errors.ScenarioError` naming the file, the dotted key and what is allowed
(`robot.scenario_reader.Reader`). Sizes are bounded too (walls, obstacles, resource counts,
the duration at most :data:`MAX_DURATION_S`), so that no value can make a trial allocate or
spin without end. Example (see ``scenarios/layouts/`` for the shipped ones)::

    name: 4E1Ep
    arena: {size: 15.0}
    resources:
      random: {E: 4, Ep: 1}
    robot: {position: random, yaw_deg: random, E: 1.0, Ep: 0.0}
    duration_s: 1800

Files are read by `robot.scenario_files.load_scenario`; :func:`scenario_from_dict` validates
the mapping such a file holds.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from .body_params import BodyParams
from .errors import ScenarioError, quote
from .metabolism import MetabolismParams
from .param_values import is_real
from .scenario import (
    MAX_RESOURCES,
    RESOURCE_TYPES,
    ROBOT_RADIUS,
    Arena,
    Obstacle,
    Resource,
    ResourceSpec,
    RobotStart,
    Scenario,
    box_circle_overlap,
)
from .scenario_layers import SETTING_GROUPS
from .scenario_reader import Reader, kind_of

#: Longest trial a scenario may ask for, s (24 h). CLIs may import it to bound ``--duration``.
MAX_DURATION_S = 86_400.0
#: Most obstacles in one scenario (resources: `robot.scenario.MAX_RESOURCES`).
MAX_OBSTACLES = 1000
#: Highest wall, obstacle or resource, m.
MAX_HEIGHT_M = 10.0

TOP_KEYS = (
    "name",
    "arena",
    "obstacles",
    "resources",
    "robot",
    "duration_s",
    "metabolism",
    "selection",
    "selector",
    "selectors",
    "body",
    "behaviour",
    "channels",
)


def scenario_from_dict(data: Any, source: str = "<scenario>", default_name: str = "scenario") -> Scenario:
    """Validate a plain mapping (as ``yaml.safe_load`` gives) into a :class:`Scenario`.

    Besides types and keys, every size is bounded: ``arena.wall_thickness`` <= size / 2,
    heights <= :data:`MAX_HEIGHT_M`, obstacle sides and heights <= the arena size, at most
    :data:`MAX_OBSTACLES` obstacles and :data:`MAX_RESOURCES` resources, ``duration_s`` in
    (0, :data:`MAX_DURATION_S`].
    """
    top = Reader(source, data, "", TOP_KEYS)
    name = top.text("name", default_name)

    a = Reader(source, top.mapping("arena"), "arena", ("size", "wall_height", "wall_thickness"))
    arena_size = a.number("size", _default(Arena, "size"), lo=2.0, hi=100.0)
    arena = Arena(
        size=arena_size,
        wall_height=a.number("wall_height", _default(Arena, "wall_height"), lo=0.0, hi=MAX_HEIGHT_M, lo_open=True),
        wall_thickness=a.number(
            "wall_thickness", _default(Arena, "wall_thickness"), lo=0.0, hi=arena_size / 2.0, lo_open=True
        ),
    )
    half = arena.half

    obstacles = []
    raw_obstacles = top.items("obstacles", "obstacles", "obstacles", MAX_OBSTACLES)
    for i, raw in enumerate(raw_obstacles):
        o = Reader(source, raw, f"obstacles[{i}]", ("position", "size", "height", "yaw_deg"))
        pos = o.pair("position")
        size = o.pair("size")
        if min(size) <= 0 or max(size) > arena.size:
            raise o.fail(
                "size", f"both sides must be > 0 m and at most the arena size {arena.size:g} m, got {quote(list(size))}"
            )
        _inside(source, o.key("position"), pos, half, 0.0)
        obstacles.append(
            Obstacle(
                pos,
                size,
                o.number(
                    "height", _default(Obstacle, "height"), lo=0.0, hi=min(arena.size, MAX_HEIGHT_M), lo_open=True
                ),
                o.number("yaw_deg", _default(Obstacle, "yaw_deg")),
            )
        )

    r = Reader(
        source,
        top.mapping("resources"),
        "resources",
        ("placed", "random", "wall_clearance", "min_separation", "size", "height"),
    )
    size = r.number("size", _default(ResourceSpec, "size"), lo=0.05, hi=5.0)
    clearance = r.number("wall_clearance", _default(ResourceSpec, "wall_clearance"), lo=size / 2.0)
    separation = r.number("min_separation", _default(ResourceSpec, "min_separation"), lo=0.0, hi=arena.size)
    placed = []
    raw_placed = r.items("placed", "{type, position}", "resources", MAX_RESOURCES)
    for i, raw in enumerate(raw_placed):
        p = Reader(source, raw, f"resources.placed[{i}]", ("type", "position"))
        rtype = p.data.get("type")
        if rtype not in RESOURCE_TYPES:
            raise p.fail("type", f"unknown resource type {quote(rtype)}; allowed types are {', '.join(RESOURCE_TYPES)}")
        pos = p.pair("position")
        _inside(source, p.key("position"), pos, half, size / 2.0)
        for j, other in enumerate(placed):
            if math.dist(pos, other.position) < size:
                raise p.fail(
                    "position",
                    f"overlaps resources.placed[{j}] at {list(other.position)} "
                    f"(centres must be at least the resource size {size:g} m apart)",
                )
        for k, obstacle in enumerate(obstacles):
            if box_circle_overlap(obstacle, pos, size / 2.0):
                raise p.fail("position", f"overlaps obstacles[{k}]; a resource must be reachable")
        placed.append(Resource(rtype, pos))
    rnd = Reader(source, r.mapping("random"), "resources.random", RESOURCE_TYPES)
    counts = {t: rnd.integer(t, 0, hi=MAX_RESOURCES) for t in RESOURCE_TYPES}
    if len(placed) + sum(counts.values()) > MAX_RESOURCES:
        raise r.fail(
            "random",
            f"at most {MAX_RESOURCES} resources are allowed, placed and random together "
            f", got {len(placed)} placed + {sum(counts.values())} random",
        )
    if not placed and not any(counts.values()):
        raise r.fail("placed", "the scenario has no resources; give resources.placed or resources.random")
    if any(counts.values()) and 2 * clearance >= arena.size:
        raise r.fail("wall_clearance", f"must be < {arena.size / 2:g} m so random resources fit in the arena")
    resources = ResourceSpec(
        tuple(placed),
        counts,
        clearance,
        separation,
        size,
        r.number("height", _default(ResourceSpec, "height"), lo=0.0, hi=MAX_HEIGHT_M, lo_open=True),
    )

    b = Reader(source, top.mapping("robot"), "robot", ("position", "yaw_deg", "E", "Ep", "clearance"))
    position = None
    if b.data.get("position", "random") != "random":
        position = b.pair("position")
        _inside(source, b.key("position"), position, half, ROBOT_RADIUS)
        for k, obstacle in enumerate(obstacles):
            if box_circle_overlap(obstacle, position, ROBOT_RADIUS):
                raise b.fail("position", f"the robot would start inside obstacles[{k}]")
    yaw = None if b.data.get("yaw_deg", "random") == "random" else b.number("yaw_deg", 0.0)
    start = RobotStart(
        position,
        yaw,
        b.number("E", _default(RobotStart, "E"), lo=0.0, hi=1.0),
        b.number("Ep", _default(RobotStart, "Ep"), lo=0.0, hi=1.0),
        b.number("clearance", _default(RobotStart, "clearance"), lo=ROBOT_RADIUS, hi=half - 0.1),
    )

    metabolism = top.group("metabolism", MetabolismParams)
    if metabolism.e_decay == 0.0:
        raise top.fail("metabolism.e_decay", "must be > 0, or no trial could ever end before its duration")
    body = top.group("body", BodyParams)
    behaviour = top.mapping("behaviour") or {}
    if not isinstance(behaviour, dict):
        raise top.fail("behaviour", f"must be a mapping of the behaviours' settings, got {kind_of(behaviour)}")

    selection = top.mapping("selection") or {}
    if not isinstance(selection, dict):
        raise top.fail("selection", f"must be a mapping of selection-parameter overrides , got {kind_of(selection)}")

    selector = top.text("selector", "cbg") if "selector" in top.data else None
    selectors = top.mapping("selectors") if "selectors" in top.data else None
    if selectors is not None and not isinstance(selectors, dict):
        raise top.fail("selectors", f"must map selector names to their parameters, got {kind_of(selectors)}")
    channels = top.data.get("channels")
    if channels is not None and not isinstance(channels, (str, list, dict)):
        raise top.fail(
            "channels",
            f"must be a channel table (a list of rows, or a mapping with channels:) or the "
            f"path of a table file, got {quote(channels)}",
        )
    if isinstance(channels, str):  # a table file, relative to the scenario's folder
        channels = str(Path(source).parent / channels) if not Path(channels).is_absolute() else channels
    duration = top.data.get("duration_s", _default(Scenario, "duration_s"))
    if not is_real(duration) or not math.isfinite(duration) or not 0.0 < duration <= MAX_DURATION_S:
        raise top.fail(
            "duration_s",
            f"must be a number of seconds > 0 and at most {MAX_DURATION_S:g} (24 h), got {quote(duration)}",
        )
    return Scenario(
        name=name,
        arena=arena,
        obstacles=tuple(obstacles),
        resources=resources,
        robot=start,
        duration_s=float(duration),
        metabolism=metabolism,
        selection=selection,
        selector=selector,
        body=body,
        behaviour=behaviour,
        channels=channels,
        selectors=selectors or None,
        source=source,
        given={name: top.data.get(name) or {} for name in SETTING_GROUPS},
    )


def _inside(source: str, key: str, xy: tuple[float, float], half: float, margin: float) -> None:
    limit = half - margin
    if abs(xy[0]) > limit or abs(xy[1]) > limit:
        raise ScenarioError(
            source, key, f"{list(xy)} is outside the arena: x and y must lie in [{-limit:g}, {limit:g}] m"
        )


def _default(cls: type, name: str) -> Any:
    """The dataclass default of ``cls.name``: the reader states no default of its own."""
    return cls.__dataclass_fields__[name].default
