"""Scenario files: the YAML description of one world, loaded safely and validated.

A scenario describes an arena (a walled square centred on the origin), optional static
box obstacles, the resources (placed at given positions, or a count of each type placed
at random from a seed), the robot's start pose and inner state, and the trial duration.
Keys not listed here are errors; so are wrong types, positions outside the arena or
overlapping, unknown resource types and impossible values. Every error is a
:class:`~robot.errors.ScenarioError` naming the file, the dotted key and what is allowed.

The file is read with :class:`robot.strict_yaml.StrictLoader`, a ``yaml.SafeLoader``: a
scenario can never construct objects or run code, and anchors/aliases (alias bombs),
duplicate keys, nesting deeper than 20 levels and files over 1 MB are refused before
anything is built. Sizes are bounded too (walls, obstacles, resource counts, the duration
at most :data:`MAX_DURATION_S`), so that no value can make a trial allocate or spin without
end. Example (see ``scenarios/layouts/`` for the shipped ones)::

    name: 4E1Ep
    arena: {size: 15.0}
    resources:
      random: {E: 4, Ep: 1}
    robot: {position: random, yaw_deg: random, E: 1.0, Ep: 0.0}
    duration_s: 1800

A random layout is resolved by :meth:`Scenario.layout` from a ``numpy.random.Generator``
(placement by rejection sampling: centres at least ``wall_clearance`` from the walls
[Girard et al. 2008] and ``min_separation`` apart [ours]); counts that cannot fit
(:func:`max_random_resources`) are refused before any sampling.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from . import strict_yaml
from .body_params import BodyParams
from .errors import ScenarioError, quote
from .metabolism import MetabolismParams
from .params import ParameterError, Params, is_real

RESOURCE_TYPES = ("E", "Ep")
RESOURCE_COLOURS = {"E": (1.0, 0.0, 0.0, 1.0), "Ep": (0.0, 0.0, 1.0, 1.0)}  # 2008: E red, Ep blue
ROBOT_RADIUS = 0.3  # m, a circle around the Pioneer-like body, for start-pose checks
MAX_PLACEMENT_TRIES = 10_000
#: Longest trial a scenario may ask for, s (24 h). CLIs may import it to bound ``--duration``.
MAX_DURATION_S = 86_400.0
#: Most resources (placed and random together) and most obstacles in one scenario.
MAX_RESOURCES = 1000
MAX_OBSTACLES = 1000
#: Highest wall, obstacle or resource, m.
MAX_HEIGHT_M = 10.0
#: Longest scenario name, characters.
MAX_NAME_LENGTH = 100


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
    #: The file's own ``body:`` keys, as given (`under_settings` lays them over a parameter set's).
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
        return any(_box_circle_overlap(o, xy, radius) for o in self.obstacles)


def _box_circle_overlap(o: Obstacle, xy, radius: float) -> bool:
    """Does a circle of ``radius`` at ``xy`` touch the (rotated) obstacle box?"""
    c, s = math.cos(math.radians(o.yaw_deg)), math.sin(math.radians(o.yaw_deg))
    dx, dy = xy[0] - o.position[0], xy[1] - o.position[1]
    lx, ly = c * dx + s * dy, -s * dx + c * dy
    qx = max(abs(lx) - o.size[0] / 2.0, 0.0)
    qy = max(abs(ly) - o.size[1] / 2.0, 0.0)
    return math.hypot(qx, qy) < radius


# ---------------------------------------------------------------------------------------------
# Loading and validation
# ---------------------------------------------------------------------------------------------


class _Reader:
    """Typed access to one mapping of a scenario, with errors naming file and key."""

    def __init__(self, source: str, data: Any, prefix: str, allowed: tuple[str, ...]):
        self.source, self.prefix = source, prefix
        if data is None:
            data = {}
        if not isinstance(data, dict):
            raise ScenarioError(
                source, prefix or "(top level)", f"must be a mapping with keys {', '.join(allowed)}, got {_kind(data)}"
            )
        unknown = [k for k in data if k not in allowed]
        if unknown:
            raise ScenarioError(
                source, self.key(quote(unknown[0], 40, plain=True)), f"unknown key; allowed: {', '.join(allowed)}"
            )
        self.data = data

    def key(self, name: str) -> str:
        return f"{self.prefix}.{name}" if self.prefix else name

    def fail(self, name: str, message: str) -> ScenarioError:
        return ScenarioError(self.source, self.key(name), message)

    def number(
        self, name: str, default: float, lo: float | None = None, hi: float | None = None, lo_open: bool = False
    ) -> float:
        value = self.data.get(name, default)
        if (
            not is_real(value)
            or not math.isfinite(value)
            or (lo is not None and (value < lo or (lo_open and value == lo)))
            or (hi is not None and value > hi)
        ):
            allowed = _range_text(lo, hi, lo_open)
            raise self.fail(
                name, f"must be {'a number ' + allowed if allowed else 'a finite number'}, got {quote(value)}"
            )
        return float(value)

    def integer(self, name: str, default: int, lo: int = 0, hi: int | None = None) -> int:
        value = self.data.get(name, default)
        if not is_real(value) or not isinstance(value, int) or value < lo or (hi is not None and value > hi):
            upper = f" and <= {hi}" if hi is not None else ""
            raise self.fail(name, f"must be an integer >= {lo}{upper}, got {quote(value)}")
        return value

    def text(self, name: str, default: str) -> str:
        value = self.data.get(name, default)
        if not isinstance(value, str) or not value or len(value) > MAX_NAME_LENGTH or not value.isprintable():
            raise self.fail(
                name,
                f"must be a non-empty string of at most {MAX_NAME_LENGTH} printable "
                f"characters on one line, got {quote(value)}",
            )
        return value

    def pair(self, name: str, key: str | None = None) -> tuple[float, float]:
        value = self.data.get(name)
        if (
            not isinstance(value, (list, tuple))
            or len(value) != 2
            or any(not is_real(v) or not math.isfinite(v) for v in value)
        ):
            raise ScenarioError(
                self.source,
                key or self.key(name),
                f"must be a list of two numbers [x, y] in metres, got {quote(value)}",
            )
        return float(value[0]), float(value[1])

    def items(self, name: str, what: str, noun: str, maximum: int) -> list:
        """The list under ``name`` (empty if absent), of at most ``maximum`` entries of ``what``."""
        value = self.data.get(name) or []
        if not isinstance(value, list):
            raise self.fail(name, f"must be a list of {what}, got {_kind(value)}")
        if len(value) > maximum:
            raise self.fail(name, f"at most {maximum} {noun} are allowed, got {len(value)}")
        return value

    def mapping(self, name: str) -> Any:
        return self.data.get(name)

    def group(self, name: str, cls: type[Params]):
        """The parameter group under ``name`` over its declared defaults (`robot.params`), errors naming the file."""
        try:
            return cls.from_mapping(self.data.get(name), root=self.key(name))
        except ParameterError as err:
            raise ScenarioError(self.source, err.path, err.detail) from None


def _default(cls: type, name: str) -> Any:
    """The dataclass default of ``cls.name``: the reader states no default of its own."""
    return cls.__dataclass_fields__[name].default


def _kind(value: Any) -> str:
    return {dict: "a mapping", list: "a list", str: "a string", type(None): "nothing"}.get(
        type(value), type(value).__name__
    )


def _range_text(lo, hi, lo_open) -> str:
    if lo is not None and hi is not None:
        return f"in {'(' if lo_open else '['}{lo:g}, {hi:g}]"
    if lo is not None:
        return f"{'>' if lo_open else '>='} {lo:g}"
    return ""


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


def with_drive(scenario: Scenario, model: str | None) -> Scenario:
    """``scenario`` with the drive model ``model`` (`robot.body_params.DRIVE_MODELS`; None: as it is).

    The model counts as the scenario's own key: a parameter set's drive (`under_settings`) does not replace it."""
    if model is None:
        return scenario
    body = scenario.body
    given = merged(dict(scenario.given), {"body": {"drive": {"model": model}}})
    return replace(scenario, body=replace(body, drive=replace(body.drive, model=model)), given=given)


#: The group of the body's settings a parameter set may give (`under_settings`); its ``behaviour:`` is
#: laid under the scenario's by the mind's side (`scenarios.core.parameter_sets`).
SETTING_GROUPS = {"body": BodyParams}


def under_settings(scenario: Scenario, settings: Mapping[str, Any], source: str) -> Scenario:
    """``scenario`` with its ``body:`` laid over that of ``settings`` (a parameter set's
    groups, read from the file ``source``), over the declared defaults.

    The layers are those of the selection parameters: the defaults, then the parameter set,
    then the scenario's own keys (and a ``--body`` flag, `with_drive`). A key of ``settings``
    outside `SETTING_GROUPS`, or a bad value in them, raises ScenarioError naming ``source``."""
    unknown = [key for key in settings if key not in SETTING_GROUPS]
    if unknown:
        raise ScenarioError(
            source, str(unknown[0]), f"not a group of robot settings; allowed: {', '.join(SETTING_GROUPS)}"
        )
    if not any(settings.values()):
        return scenario
    groups = {}
    for name, cls in SETTING_GROUPS.items():
        layer = settings.get(name) or {}
        _Reader(source, {name: layer}, "", (name,)).group(name, cls)  # the set's own values, checked alone
        own = scenario.given.get(name) or {}
        data = merged(layer, own) if isinstance(layer, dict) and isinstance(own, dict) else own
        groups[name] = _Reader(scenario.source, {name: data}, "", (name,)).group(name, cls)
    return replace(scenario, **groups)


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


#: How many files deep ``extends:`` may chain.
MAX_EXTENDS = 8


def load_scenario(path: str | Path) -> Scenario:
    """Read and validate a scenario file; raise :class:`ScenarioError` on any problem.

    A file may start from another: ``extends: OTHER.yaml`` (a path relative to this file's
    folder) takes every key of that scenario, and this file's keys replace them, mappings
    merged key by key (``body: {drive: {model: kinematic}}`` changes that value only), lists
    and other values replaced whole; the name is this file's own (``name:``, else its file
    name). Up to `MAX_EXTENDS` files deep, without cycles."""
    path = Path(path)
    return scenario_from_dict(_read_extended(path, ()), source=str(path), default_name=path.stem)


def _read_extended(path: Path, chain: tuple[Path, ...]) -> Any:
    """The mapping of a scenario file with its ``extends:`` resolved (see `load_scenario`)."""
    data = _read_data(path)
    source = str(chain[0] if chain else path)
    if not isinstance(data, dict) or "extends" not in data:
        return data
    base = data.pop("extends")
    if not isinstance(base, str) or not base.endswith((".yaml", ".yml")):
        raise ScenarioError(
            str(path),
            "extends",
            f"must name a scenario file (.yaml), relative to this file's folder, got {quote(base)}",
        )
    base_path = Path(base) if Path(base).is_absolute() else path.parent / base
    resolved = base_path.resolve()
    if resolved in (p.resolve() for p in (*chain, path)):
        raise ScenarioError(source, "extends", f"{base} extends itself (a cycle of extends:)")
    if len(chain) + 1 >= MAX_EXTENDS:
        raise ScenarioError(source, "extends", f"more than {MAX_EXTENDS} files deep")
    if not base_path.is_file():
        raise ScenarioError(str(path), "extends", f"{base}: no such file")
    parent = _read_extended(base_path, (*chain, path))
    if not isinstance(parent, dict):
        raise ScenarioError(str(base_path), "", "must be a mapping of scenario keys")
    parent = dict(parent)
    parent.pop("name", None)  # the name is the extending file's own
    channels = parent.get("channels")
    if isinstance(channels, str) and not Path(channels).is_absolute():  # a table file, relative to its own file
        parent["channels"] = str(base_path.parent / channels)
    return merged(parent, data)


def merged(base: dict, top: dict) -> dict:
    """``top``'s keys over ``base``'s, mappings merged key by key (``extends:``, the parameter sets' layers)."""
    out = dict(base)
    for key, value in top.items():
        out[key] = merged(out[key], value) if isinstance(value, dict) and isinstance(out.get(key), dict) else value
    return out


def _read_data(path: Path) -> Any:
    source = str(path)
    try:
        text = strict_yaml.read_text(path)
    except FileNotFoundError:
        raise ScenarioError(source, "", "no such file") from None
    except strict_yaml.FileTooLarge as err:
        raise ScenarioError(source, "", f"cannot be read: it {err}; a scenario is a few hundred bytes") from None
    except (OSError, UnicodeDecodeError) as err:
        raise ScenarioError(
            source, "", f"cannot be read ({err.__class__.__name__}: {quote(err, 120, plain=True)})"
        ) from None
    try:
        data = strict_yaml.load(text)
    except yaml.YAMLError as err:
        raise ScenarioError(source, "", f"is not valid YAML{strict_yaml.one_line(err)}") from None
    return data


def scenario_from_dict(data: Any, source: str = "<scenario>", default_name: str = "scenario") -> Scenario:
    """Validate a plain mapping (as ``yaml.safe_load`` gives) into a :class:`Scenario`.

    Besides types and keys, every size is bounded: ``arena.wall_thickness`` <= size / 2,
    heights <= :data:`MAX_HEIGHT_M`, obstacle sides and heights <= the arena size, at most
    :data:`MAX_OBSTACLES` obstacles and :data:`MAX_RESOURCES` resources, ``duration_s`` in
    (0, :data:`MAX_DURATION_S`].
    """
    top = _Reader(source, data, "", TOP_KEYS)
    name = top.text("name", default_name)

    a = _Reader(source, top.mapping("arena"), "arena", ("size", "wall_height", "wall_thickness"))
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
        o = _Reader(source, raw, f"obstacles[{i}]", ("position", "size", "height", "yaw_deg"))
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

    r = _Reader(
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
        p = _Reader(source, raw, f"resources.placed[{i}]", ("type", "position"))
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
            if _box_circle_overlap(obstacle, pos, size / 2.0):
                raise p.fail("position", f"overlaps obstacles[{k}]; a resource must be reachable")
        placed.append(Resource(rtype, pos))
    rnd = _Reader(source, r.mapping("random"), "resources.random", RESOURCE_TYPES)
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

    b = _Reader(source, top.mapping("robot"), "robot", ("position", "yaw_deg", "E", "Ep", "clearance"))
    position = None
    if b.data.get("position", "random") != "random":
        position = b.pair("position")
        _inside(source, b.key("position"), position, half, ROBOT_RADIUS)
        for k, obstacle in enumerate(obstacles):
            if _box_circle_overlap(obstacle, position, ROBOT_RADIUS):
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
        raise top.fail("behaviour", f"must be a mapping of the behaviours' settings, got {_kind(behaviour)}")

    selection = top.mapping("selection") or {}
    if not isinstance(selection, dict):
        raise top.fail("selection", f"must be a mapping of selection-parameter overrides , got {_kind(selection)}")

    selector = top.text("selector", "cbg") if "selector" in top.data else None
    selectors = top.mapping("selectors") if "selectors" in top.data else None
    if selectors is not None and not isinstance(selectors, dict):
        raise top.fail("selectors", f"must map selector names to their parameters, got {_kind(selectors)}")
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
