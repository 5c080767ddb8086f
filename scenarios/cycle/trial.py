"""One trial of the sense-select-act loop, every 100 ms (Girard et al. 2008, §5.1).

`Trial.step` is the only copy of the decision cycle::

    percept = body.perceive()                camera, vision, rays, E, Ep      (robot)
    outcome = agent.act(percept)             saliences, selection, arbitration (scenarios.cycle.agent)
    body.drive(outcome.command)              the wheels for the next 100 ms
    recorder.record(...)                     every signal of the cycle
    body.live(outcome.activity)              physics steps 100 ms; E, Ep from what took effect
    agent.observe(percept, outcome)          sightings -> a_E, a_Ep -> rho

A trial ends when one of its stop conditions says so: `Duration` (the trial's length),
`EnergyOut` (E reached 0) and, for the choice test, `OnResource`. `run_trial` builds the
body, the agent and the recorder from a `TrialConfig` and returns a typed
`scenarios.store.results.TrialResult`.
"""

from __future__ import annotations

import json
import math
import time
from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from behaviours.params import BehaviourParams
from robot.body import Body, BodyParams
from robot.errors import quote
from robot.frames import FrameWriter
from robot.params import is_real
from robot.percept import Percept
from robot.scenario import Layout, Scenario
from selection.plugins import is_plugin, plugin_identity

from ..core.portable import numerics
from ..core.seeding import streams
from ..store.files import repository_name
from ..store.fingerprint import plain
from ..store.metrics import selection_stats
from ..store.recorder import Recorder
from ..store.results import TrialResult, effect_names, without_wall_fields
from ..store.trace import trace_of
from .agent import Agent, check_disabled
from .arbitration import NONE, Outcome
from .settings import BODY_RESOURCES, Settings, resolve


class Stop:
    """A condition that ends a trial. `before` sees each cycle's percept before the agent
    acts, `after` the body once the cycle is lived; either returns a reason to stop, or None.
    ``cycles``: the most cycles the condition allows (None: no limit of its own)."""

    cycles: int | None = None

    def before(self, percept: Percept) -> str | None:
        return None

    def after(self, body: Body) -> str | None:
        return None


@dataclass(frozen=True)
class Duration(Stop):
    """The trial's length: ``cycles`` decision cycles (`Duration.of` from seconds)."""

    cycles: int

    @classmethod
    def of(cls, seconds: float, dt: float) -> Duration:
        return cls(int(math.ceil(seconds / dt - 1e-9)))


class EnergyOut(Stop):
    """E reached 0: the robot is dead."""

    def after(self, body: Body) -> str | None:
        return None if body.alive else "energy"


class OnResource(Stop):
    """The robot is on a resource (the choice test's end); `resource` and `time_s` say which,
    when (``resources`` are looked at in their order)."""

    def __init__(self, resources: Sequence[str] = BODY_RESOURCES) -> None:
        self.resources = tuple(resources)
        self.resource: str | None = None
        self.time_s: float | None = None

    def before(self, percept: Percept) -> str | None:
        on = next((r for r in self.resources if percept.on(r)), None)
        if on is None:
            return None
        self.resource, self.time_s = on, percept.time_s
        return f"on {on}"


class Trial:
    """``body`` and ``agent`` in the loop, every cycle into ``recorder``, until a ``stop``.
    ``frames``: a `robot.frames.FrameWriter` fed every ``frame_every`` cycles (optional)."""

    def __init__(
        self,
        body: Body,
        agent: Agent,
        recorder: Recorder,
        stop: Sequence[Stop],
        frames: FrameWriter | None = None,
        frame_every: int = 1,
    ):
        self.body, self.agent, self.recorder, self.stops = body, agent, recorder, tuple(stop)
        limits = [s.cycles for s in self.stops if s.cycles is not None]
        if not limits:
            raise ValueError("a trial needs a stop condition with a length (e.g. Duration)")
        self.max_cycles = min(limits)
        # Only the conditions that look before or after a cycle are asked each cycle (a
        # `Duration` is kept by `run`'s count): the bound methods, in the order given.
        self._before = tuple(s.before for s in self.stops if type(s).before is not Stop.before)
        self._after = tuple(s.after for s in self.stops if type(s).after is not Stop.after)
        self.frames, self.frame_every = frames, frame_every
        self.cycle = 0
        self.reason: str | None = None
        self._dt = body.params.clocks.decision_dt
        self._stalls = "stalled" in recorder.names  # a kinematic drive's refused moves

    def step(self) -> bool:
        """One decision cycle (module docstring); False once a stop condition ended the trial."""
        percept = self.sense()
        if percept is None:
            return False
        return self.live(percept, self.agent.act(percept))

    def sense(self) -> Percept | None:
        """The first half of a cycle: the body's percept, or None when a stop condition that
        looks before the cycle (``reason``) ended the trial."""
        percept = self.body.perceive()
        for before in self._before:
            self.reason = before(percept)
            if self.reason is not None:
                return None
        return percept

    def live(self, percept: Percept, outcome: Outcome) -> bool:
        """The second half: the body drives and lives ``outcome`` for one cycle, recorded, and
        the agent observes; False once a stop condition that looks after it ended the trial."""
        body, agent = self.body, self.agent
        command = outcome.command
        body.drive(command.v, command.omega)
        pose = body.pose  # no physics step since perceive(): still the pose now
        if self.frames is not None and self.cycle % self.frame_every == 0:
            self.frames.write(body.image, pose)
        self.recorder.record(
            percept.time_s,
            pose,
            percept.E,
            percept.Ep,
            agent.last_saliences,
            agent.last_decision,
            outcome.effect,
            agent.motivation.availability,
            agent.last_rho,
            (command.v, command.omega),
        )
        body.live(outcome.activity)
        if self._stalls:
            self.recorder.record_stall(body.stalled)
        agent.observe(percept, outcome, self._dt)
        self.cycle += 1
        for after in self._after:
            self.reason = after(body)
            if self.reason is not None:
                return False
        return True

    def run(self) -> str:
        """Step until a stop condition ends the trial; return its reason ("duration" at the end)."""
        while self.cycle < self.max_cycles:
            if not self.step():
                return self.reason
        self.reason = "duration"
        return self.reason


@dataclass(frozen=True)
class TrialConfig:
    """One trial: a scenario under a parameter set and flags (resolved once into ``settings``,
    `scenarios.cycle.settings.resolve`) and what is the trial's own: its seed, model, start
    state, fixed rho, disabled channels and outputs. A bad value raises here, before a body
    (a PyBullet client) is built."""

    scenario: Scenario
    seed: int = 0
    adaptive: bool = False
    selector: str | None = None  # default: the scenario's ``selector:``, else "cbg"
    parameters: str | None = None  # a parameter set (preset name or YAML file) under the scenario's overrides
    duration_s: float | None = None  # default: the scenario's
    E: float | None = None  # start state; default: the scenario's
    Ep: float | None = None
    rho: Mapping[str, float] | None = None  # fixed rho (frozen) by channel name, e.g. after an exposure
    disabled: tuple[str, ...] = ()  # channels forced off (salience 0, never active)
    record: str | Path | None = None  # .npz path
    frames: str | Path | None = None  # folder for frame dumps
    frame_every: int = 1  # decision cycles between frames
    gui: bool = False  # open PyBullet's window (people at a screen; the camera then renders with OpenGL)
    behaviour: BehaviourParams | None = None  # replaces the layers' behaviour whole (default: resolved)
    body: BodyParams | None = None  # replaces the layers' body whole (default: resolved)
    drive: str | None = None  # a drive model imposed over the scenario's (the ``--drive`` flag)
    settings: Settings = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        settings = resolve(
            self.scenario, self.parameters, self.selector, self.duration_s, self.drive, self.behaviour, self.body
        )
        object.__setattr__(self, "settings", settings)
        check_disabled(self.disabled, settings.channels)
        if self.rho is not None:  # by channel name: the scenario's table may order its channels otherwise
            settings.channels.by_name(self.rho, "rho")
        for name in ("E", "Ep"):  # checked here, before a body (a PyBullet client) is built from them
            value = getattr(self, name)
            if value is not None and (not is_real(value) or not 0.0 <= value <= 1.0):
                raise ValueError(
                    f"{name} must be a number in [0, 1] or None (the scenario's start state), got {quote(value, 40)}"
                )


class RecordWriteError(OSError):
    """The trial ran but its recording could not be saved: ``result`` holds the summary
    and ``recording`` the arrays (as `scenarios.store.recorder.load_recording` returns them)."""

    def __init__(self, path, err: OSError, result: TrialResult, recording: dict[str, Any]):
        super().__init__(
            err.errno,
            f"cannot write the recording {quote(path, 200, plain=True)} ({quote(err.strerror or err, 80, plain=True)})",
        )
        self.path, self.result, self.recording = path, result, recording

    def __str__(self) -> str:
        return self.strerror


@dataclass
class TrialRun:
    """A finished trial: its result, why it ended, its recorder and its stop conditions."""

    result: TrialResult
    reason: str
    recorder: Recorder
    stops: tuple[Stop, ...]


@dataclass
class TrialParts:
    """What `execute` builds from a `TrialConfig` before the loop (also the Gymnasium
    environment's, `scenarios.cycle.gym_env`): the body is open; close it (``with parts.body``)."""

    params: Any  # selection.SelectionParameters
    selector: str
    layout: Layout
    duration: float
    agent: Agent
    recorder: Recorder
    stops: tuple[Stop, ...]
    body: Body
    frames: FrameWriter | None
    start: dict


def build(cfg: TrialConfig, extra_stops: Sequence[Stop] = ()) -> TrialParts:
    """The parts of the trial ``cfg`` describes, ending also at any of ``extra_stops``: made
    from its resolved `Settings` and the trial's own values, nothing else."""
    settings = cfg.settings
    scenario, params, body_params = settings.scenario, settings.selection, settings.body
    rng = streams(cfg.seed)
    layout = scenario.layout(rng.layout)
    length = Duration.of(settings.duration_s, body_params.clocks.decision_dt)
    agent = Agent.of(settings, rng.behaviour, cfg.adaptive, cfg.rho, cfg.disabled)
    recorder = Recorder(length.cycles, params.channels.names, stalls=body_params.drive.model == "kinematic")
    stops = (length, EnergyOut(), *extra_stops)
    body = Body(scenario, layout, body_params, gui=cfg.gui, E=cfg.E, Ep=cfg.Ep)
    try:
        frames = (
            FrameWriter(cfg.frames, scenario, layout, hfov_deg=body_params.senses.camera.hfov_deg)
            if cfg.frames is not None
            else None
        )
    except BaseException:
        body.close()
        raise
    start = {"E": body.metabolism.E, "Ep": body.metabolism.Ep}
    return TrialParts(
        params, settings.selector, layout, settings.duration_s, agent, recorder, stops, body, frames, start
    )


def execute(cfg: TrialConfig, extra_stops: Sequence[Stop] = ()) -> TrialRun:
    """Build and run the trial ``cfg`` describes, ending also at any of ``extra_stops``."""
    wall_start = time.perf_counter()
    parts = build(cfg, extra_stops)
    with parts.body as body:
        reason = Trial(body, parts.agent, parts.recorder, parts.stops, parts.frames, cfg.frame_every).run()
        final_pose = body.robot.pose()
    result = _result(cfg, parts, final_pose, time.perf_counter() - wall_start)
    if cfg.record is not None:
        _save(cfg.record, parts.recorder, result)
    return TrialRun(result, reason, parts.recorder, parts.stops)


def run_trial(cfg: TrialConfig) -> TrialResult:
    """The survival trial ``cfg`` describes, to its duration or to E = 0."""
    return execute(cfg).result


def _result(cfg: TrialConfig, parts: TrialParts, final_pose, wall: float) -> TrialResult:
    params, selector, layout, duration, recorder = (
        parts.params,
        parts.selector,
        parts.layout,
        parts.duration,
        parts.recorder,
    )
    metabolism, motivation = parts.body.metabolism, parts.agent.motivation
    died = not metabolism.alive
    survival = metabolism.death_time if died else min(metabolism.time_s, duration)
    names = params.channels.names
    effect_keys = effect_names(names)
    n = recorder.n
    effects = recorder.effect[:n]
    counts = np.bincount(np.where(effects == NONE, len(names), effects), minlength=len(effect_keys))
    share = counts / max(1, n)
    a_E, a_Ep = motivation.availability
    settings = cfg.settings
    dt = settings.body.clocks.decision_dt
    parameters = {
        "selection": params.to_dict(),
        "behaviour": asdict(settings.behaviour),
        "body": plain(settings.body),
        "fixed_rho": (
            {n: float(v) for n, v in zip(names, params.channels.by_name(cfg.rho))} if cfg.rho is not None else None
        ),
    }
    if is_plugin(selector):  # which code made the decisions (only for plug-ins: built-in records keep their form)
        parameters["selector_identity"] = plugin_identity(selector)
    if settings.scenario.selectors:  # only when given, so that records without them keep their form
        parameters["selectors"] = _jsonable(dict(settings.scenario.selectors))
    stats = selection_stats(
        effects, recorder.efficiencies[:n], recorder.gpi[:n], params.channels.of_kind("consumptive"), dt
    )
    return TrialResult(
        scenario=settings.scenario.name,
        scenario_file=repository_name(settings.scenario.source),
        seed=cfg.seed,
        adaptive=cfg.adaptive,
        selector=selector,
        parameter_set=cfg.parameters,
        duration_s=duration,
        survived=not died,
        survival_time_s=survival,
        ep_consumed=metabolism.ep_consumed,
        ep_consumption_rate=metabolism.ep_consumed / survival if survival > 0 else 0.0,
        action_share={name: float(v) for name, v in zip(effect_keys, share)},
        cycles=n,
        period_counts=[list(c) for c in motivation.period_counts],  # sightings (E, Ep) per period
        period_awake_s=[round(t, 6) for t in motivation.period_awake_s],  # time not asleep per period
        final={
            "E": metabolism.E,
            "Ep": metabolism.Ep,
            "a_E": a_E,
            "a_Ep": a_Ep,
            "rho": dict(zip(names, map(float, motivation.rho))),
            "pose": list(final_pose),
        },
        layout={
            "resources": [{"type": r.type, "position": list(r.position)} for r in layout.resources],
            "robot": {"position": list(layout.robot_position), "yaw": layout.robot_yaw},
        },
        start=parts.start,
        disabled=list(cfg.disabled),
        parameters=parameters,
        selection_stats=stats,
        numerics=numerics(),
        trace=trace_of(recorder.arrays()),
        stall_share=(
            float(np.count_nonzero(recorder.stalled[:n])) / max(1, n) if "stalled" in recorder.names else None
        ),
        wall_time_s=wall,
        wall_rtf=(n * dt) / wall if wall > 0 else float("inf"),
    )


def _save(path, recorder: Recorder, result: TrialResult) -> None:
    meta = without_wall_fields(result.to_record())
    try:
        recorder.save(path, meta)
    except OSError as err:
        recording = {**recorder.arrays(), "actions": list(recorder.actions), "meta": json.loads(json.dumps(meta))}
        raise RecordWriteError(path, err, result, recording) from err


def _jsonable(value):
    if isinstance(value, Mapping):
        return {k: _jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_jsonable(v) for v in value]
    return value
