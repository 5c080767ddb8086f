"""The sense-select-act loop, every 100 ms (Girard et al. 2008, §5.1), and its stop conditions.

`Trial.step` is the only copy of the decision cycle::

    percept = body.perceive()                camera, vision, rays, E, Ep      (robot)
    outcome = agent.act(percept)             saliences, selection, arbitration (scenarios.cycle.agent)
    body.drive(outcome.command)              the wheels for the next 100 ms
    recorder.record(...)                     every signal of the cycle
    body.live(outcome.activity)              physics steps 100 ms; E, Ep from what took effect
    agent.observe(percept, outcome)          sightings -> a_E, a_Ep -> rho

A trial ends when one of its stop conditions says so: `Duration` (the trial's length),
`EnergyOut` (E reached 0) and, for the choice test, `OnResource`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from robot.body import Body
from robot.frames import FrameWriter
from robot.percept import Percept

from ..store.recorder import Recorder
from .agent import Agent
from .arbitration import Outcome
from .settings import BODY_RESOURCES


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
