"""One trial from its description: `TrialConfig` -> its parts (`build`) -> the loop -> its result.

`TrialConfig` describes a trial: a scenario under a parameter set and flags, resolved once into
its `scenarios.cycle.settings.Settings`, and what is the trial's own (seed, model, start state,
fixed rho, disabled channels, outputs). `build` makes the body, the agent, the recorder and the
stop conditions from it and nothing else; `execute` runs them through the decision cycle
(`scenarios.cycle.loop.Trial`) and returns a `TrialRun`; `run_trial` returns the typed
`scenarios.store.results.TrialResult` (`scenarios.cycle.trial_result`).
"""

from __future__ import annotations

import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from behaviours.params import BehaviourParams
from robot.body import Body, BodyParams
from robot.errors import quote
from robot.frames import FrameWriter
from robot.param_values import is_real
from robot.scenario import Layout, Scenario

from ..core.seeding import streams
from ..store.recorder import Recorder
from ..store.results import TrialResult
from .agent import Agent, check_disabled
from .loop import Duration, EnergyOut, Stop, Trial
from .settings import Settings, resolve
from .trial_result import save_recording, trial_result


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
    environment's, `scenarios.cycle.gym_survival`): the body is open; close it (``with parts.body``)."""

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


def build(cfg: TrialConfig, extra_stops: Sequence[Stop] = (), client: int | None = None) -> TrialParts:
    """The parts of the trial ``cfg`` describes, ending also at any of ``extra_stops``: made
    from its resolved `Settings` and the trial's own values, nothing else; its world in a client
    of its own, or in ``client`` (`robot.world.World`)."""
    settings = cfg.settings
    scenario, params, body_params = settings.scenario, settings.selection, settings.body
    rng = streams(cfg.seed)
    layout = scenario.layout(rng.layout)
    length = Duration.of(settings.duration_s, body_params.clocks.decision_dt)
    agent = Agent.of(settings, rng.behaviour, cfg.adaptive, cfg.rho, cfg.disabled)
    recorder = Recorder(length.cycles, params.channels.names, stalls=body_params.drive.model == "kinematic")
    stops = (length, EnergyOut(), *extra_stops)
    body = Body(scenario, layout, body_params, gui=cfg.gui, E=cfg.E, Ep=cfg.Ep, client=client)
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
    result = trial_result(cfg, parts, final_pose, time.perf_counter() - wall_start)
    if cfg.record is not None:
        save_recording(cfg.record, parts.recorder, result)
    return TrialRun(result, reason, parts.recorder, parts.stops)


def run_trial(cfg: TrialConfig) -> TrialResult:
    """The survival trial ``cfg`` describes, to its duration or to E = 0."""
    return execute(cfg).result
