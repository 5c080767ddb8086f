"""The survival task as a Gymnasium environment, `SurvivalEnv` (``pip install ".[gym]"``);
`scenarios.cycle.gym_env` registers it:

    import gymnasium, scenarios.cycle.gym_env                      # registers the ids
    env = gymnasium.make("AdaptiveMotivation/Survival-v0", scenario="4E1Ep", action_mode="discrete")

or ``SurvivalEnv(scenario="my_arena.yaml", ...)`` directly. The environment is the trial's own
loop (`scenarios.cycle.loop.Trial`), not a copy of it: one `step` is one 100 ms decision cycle,
``Trial.sense`` (the body's percept) then, with the action, ``Trial.live`` (the body drives and
lives the cycle, the recorder records it, the motivation observes it). The body, the mind and
the recorder are the ones `scenarios.cycle.trial.execute` builds (`scenarios.cycle.trial.build`) from the
same `TrialConfig`; ``reset(seed=s)`` builds them for environment seed ``s`` (layout and
behaviour noise as ``run_trial`` with ``seed=s``), so that the same seed gives the same trajectory.

Action modes (``action_mode``: "discrete", one channel; "saliences", the selector's input; "agent",
the robot's own mind) and the observation (a ``Dict`` of the percept) are described in
`scenarios.cycle.gym_spaces`, which makes the spaces and checks every action.

`step` returns ``(obs, reward, terminated, truncated, info)``: terminated when E reaches 0,
truncated at the scenario's duration (or ``duration_s``; ``max_steps`` steps). The observation of
the last step is the state the episode ends in (sensed after the cycle), which is what a learner
bootstraps a truncated episode from. The reward is the survival time of the step,
``info["lived_s"]``: the cycle's ``decision_dt`` (0.1 s), except on the step in which the robot
dies, where it is the time from the step's start to the exact death time
(`robot.metabolism.Metabolism.death_time`), so that the rewards of an episode add up to its
survival time. A callable ``reward(info) -> float`` replaces it, of the step's ``info``.

``info`` has the same keys and types at every reset and step: ``E``, ``Ep`` (after the cycle),
``time_s`` (at its start), ``lived_s`` (0 at a reset), ``effect`` (the index of the channel that
took effect, -1 for none), ``action`` (its name, or None), ``gpi`` (the selector's GPi per
channel, a float64 copy; -1 where no selector ran: at a reset and in the discrete mode, as GPi
is never negative; NaN would defeat the checkers' comparisons),
``alive`` and ``seed`` (the episode's environment seed).

Other keywords: ``selector`` (a registered name or a plug-in), ``adaptive`` (True: model A,
False: NA), ``parameters`` (a parameter set: a preset name or a YAML file), ``duration_s`` and the
start state ``E``, ``Ep`` (default: the scenario's), as in `scenarios.cycle.trial.TrialConfig`,
each a number in [0, 1] or a ``(low, high)`` range drawn uniformly at each reset from the
episode's seed; ``camera_image``, ``flatten`` and ``time_left`` (True or False: the observation,
`scenarios.cycle.gym_spaces`). Every argument is checked by the constructor: a bad one is a
ValueError naming it and the allowed values.

``reset(seed=s, options={"E": 0.3, "Ep": 0.8})``: ``options`` sets the start state of this
episode only (either key, each in [0, 1]); any other key is a ValueError. Without a seed, a reset
draws one of `scenarios.cycle.gym_arguments.DRAWN_SEEDS` (from 2**20 up), so that the seeds the
project reports on stay held out of training.

``AdaptiveMotivation/Survival-v0`` is this environment with any scenario and duration; its spec
has no ``max_episode_steps`` (its length is ``max_steps``, and a registered limit would truncate a
longer ``duration_s`` without a word). The benchmark tasks (`scenarios.cycle.gym_benchmarks`) fix
the scenario, the duration and the start state, and their specs carry the limit.

An environment opens one PyBullet client at its first `reset` and builds every episode's world
in it (`robot.world`); `close` frees it, and a failed `reset` leaves it ready for the next. An
environment owns its client, which a copy would share: `copy.copy`, `copy.deepcopy` and `pickle`
work before the first `reset` and after `close`, and raise TypeError mid-episode.

``render_mode``: "rgb_array" or "human" (`scenarios.cycle.gym_render`); "human" is listed in
``metadata["render_modes"]`` and accepted only where PyBullet's window can open (`robot.display`),
elsewhere the constructor raises ValueError (PyBullet itself would end the interpreter).
"""

from __future__ import annotations

import os
from collections.abc import Callable, Mapping
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

try:
    import gymnasium
except ImportError as err:  # pragma: no cover - depends on the installation
    raise ImportError('scenarios.cycle.gym_survival needs gymnasium: pip install ".[gym]"') from err

from robot.bullet import pb
from robot.errors import quote
from robot.scenario import Scenario
from robot.world import open_client
from selection.decision import trusted_decision

from .arbitration import NONE
from .gym_arguments import (
    DRAWN_SEEDS,
    check_modes,
    draw_start,
    flag,
    render_modes,
    resolve_scenario,
    start_range,
    start_state,
)
from .gym_render import follow_robot, overhead_frame
from .gym_spaces import ObservationLayout, action_space, channel_action, saliences_action
from .loop import Duration, Trial
from .trial import TrialConfig, build


class SurvivalEnv(gymnasium.Env):
    """The survival task of Coninx, Guillot & Girard as a Gymnasium environment (module docstring)."""

    metadata = {"render_modes": render_modes(), "render_fps": 10}

    def __init__(
        self,
        scenario: str | Path | Scenario = "4E1Ep",
        selector: str = "cbg",
        adaptive: bool = False,
        action_mode: str = "discrete",
        render_mode: str | None = None,
        camera_image: bool = False,
        reward: Callable[[dict], float] | None = None,
        duration_s: float | None = None,
        parameters: str | None = None,
        E: float | tuple[float, float] | None = None,
        Ep: float | tuple[float, float] | None = None,
        flatten: bool = False,
        time_left: bool = False,
    ):
        check_modes(action_mode, render_mode)
        if reward is not None and not callable(reward):
            raise ValueError(f"reward: must be a callable reward(info) -> float, got {type(reward).__name__}")
        adaptive = flag("adaptive", adaptive, "True: model A, rho adapts; False: model NA")
        camera_image = flag("camera_image", camera_image, "whether the observation holds the camera image")
        flatten = flag("flatten", flatten, "True: one flat float32 Box of the observation, scaled into [-1, 1]")
        time_left = flag("time_left", time_left, "whether the observation holds the share of the episode left")
        if parameters is not None and not isinstance(parameters, (str, os.PathLike)):
            raise ValueError(f"parameters: must be None, a preset name or a YAML file, got {quote(parameters, 40)}")
        # a (low, high) start state is drawn per episode; a number (or None) is the config's
        self._start_ranges = {k: r for k, v in (("E", E), ("Ep", Ep)) if (r := start_range(k, v)) is not None}
        self.scenario = resolve_scenario(scenario)
        self.action_mode, self.render_mode = action_mode, render_mode
        self.camera_image, self._reward = camera_image, reward
        # The config of every episode but its seed (checks the selector, the duration, E and Ep,
        # the scenario's tables); the parameter set is loaded once here, so that a bad one is
        # refused now rather than by every reset.
        self._config = TrialConfig(
            self.scenario,
            seed=0,
            adaptive=adaptive,
            selector=selector,
            parameters=None if parameters is None else str(parameters),
            duration_s=duration_s,
            E=None if "E" in self._start_ranges else E,
            Ep=None if "Ep" in self._start_ranges else Ep,
        )
        settings = self._config.settings
        table = settings.channels
        self.channels: tuple[str, ...] = tuple(table.names)
        self.resources: tuple[str, ...] = tuple(table.resources)
        n = len(self.channels)
        body = settings.body
        self.dt = body.clocks.decision_dt
        #: steps in an episode that lives to its end (the scenario's duration, or ``duration_s``)
        self.max_steps = Duration.of(settings.duration_s, self.dt).cycles
        self.layout = ObservationLayout.of(body, self.resources, camera_image, time_left, flatten)
        self.action_space = action_space(action_mode, n)
        self.observation_space = self.layout.space()
        self._lone = [(np.eye(n)[i], np.eye(n, dtype=bool)[i]) for i in range(n)]
        self._no_gpi = np.full(n, -1.0)  # GPi is a rectified activity, never negative
        self.parts = None  # the episode's scenarios.cycle.trial.TrialParts
        self.trial: Trial | None = None
        self._percept = None
        self._done = True
        self._trail: list[tuple[float, float]] = []
        self.seed_used: int | None = None
        self._client: int | None = None  # PyBullet's, opened at the first reset, freed by close

    # -- episodes -------------------------------------------------------------------------

    def reset(self, *, seed: int | None = None, options: Mapping | None = None):
        """A new episode: environment seed ``seed`` (as ``run_trial``'s), else one drawn from the
        environment's generator (itself seeded by the last ``seed`` given; `DRAWN_SEEDS`);
        ``options``: this episode's start state (``E``, ``Ep``, module docstring). Bad options
        are a ValueError before anything changes; a failure while building the episode leaves no
        world behind (the environment's client stays, for the next reset)."""
        start = start_state(options, self._config)
        super().reset(seed=seed)
        trial_seed = seed if seed is not None else int(self.np_random.integers(*DRAWN_SEEDS))
        start = {**draw_start(self._start_ranges, trial_seed), **start}
        self._close_episode()
        cfg = replace(self._config, seed=trial_seed, gui=self.render_mode == "human", **start)
        if self._client is None:  # one client for every episode's world (robot.world)
            self._client = open_client(cfg.gui)
        self.parts = parts = build(cfg, client=self._client)
        try:
            self.trial = Trial(parts.body, parts.agent, parts.recorder, parts.stops)
            self.seed_used = trial_seed
            self._percept = self.trial.sense()
            self._trail = [parts.body.pose[:2]]
        except BaseException:
            self._close_episode()
            raise
        self._done = False
        return self._observation(), self._info(self._percept.time_s, 0.0, NONE, self._no_gpi.copy())

    def step(self, action):
        if self.trial is None or self._done:
            raise RuntimeError("step() called before reset() or after the episode ended; call reset()")
        trial, agent, percept = self.trial, self.parts.agent, self._percept
        mode = self.action_mode
        if mode == "agent":
            channel_action(action, 1, mode)
            outcome = agent.act(percept)
        elif mode == "discrete":
            channel = channel_action(action, self.action_space.n, mode)
            full, _ = agent.saliences(percept)
            e, active = self._lone[channel]
            outcome = agent.take(trusted_decision(None, e.copy(), active.copy()), percept, full)
        else:
            s = saliences_action(action, self.channels)
            agent.saliences(percept)  # rho for the recorder, as in act
            outcome = agent.take(agent.select(s, s.copy(), percept), percept, s)
        body = self.parts.body
        started = body.metabolism.time_s
        going = trial.live(percept, outcome)
        terminated = not body.alive
        # the survival time of the step: all of it, or up to the exact death time within it
        lived = self.dt if not terminated else min(self.dt, max(0.0, body.metabolism.death_time - started))
        truncated = False
        if going and not terminated:
            if trial.cycle >= trial.max_cycles:
                truncated = True
            else:
                self._percept = trial.sense()
                truncated = self._percept is None  # a stop before the cycle (none in the survival task)
        self._done = terminated or truncated
        if self._done:  # the state the episode ends in, not the last cycle's: what a bootstrap reads
            self._percept = body.perceive()
        else:
            self._trail.append(body.pose[:2])
        decision = agent.last_decision
        gpi = self._no_gpi.copy() if decision.gpi is None else np.array(decision.gpi, np.float64)
        info = self._info(percept.time_s, lived, int(outcome.effect), gpi)
        reward = lived if self._reward is None else float(self._reward(info))
        return self._observation(), reward, terminated, truncated, info

    def _info(self, time_s: float, lived: float, effect: int, gpi: np.ndarray) -> dict[str, Any]:
        """The same keys and types at every reset and step (module docstring)."""
        m = self.parts.body.metabolism
        return {
            "E": m.E,
            "Ep": m.Ep,
            "time_s": time_s,
            "lived_s": lived,
            "effect": effect,  # NONE (-1) when nothing took effect
            "action": None if effect == NONE else self.channels[effect],
            "gpi": gpi,  # a fresh array; -1 where no selector ran (a reset, the discrete mode)
            "alive": m.alive,
            "seed": self.seed_used,
        }

    def _observation(self):
        image = self.parts.body.image if self.camera_image else None
        left = 1.0 - min(self.trial.cycle, self.max_steps) / self.max_steps
        return self.layout.observe(self._percept, image, left)

    # -- rendering and closing ------------------------------------------------------------

    def render(self):
        """The overhead view above the camera strip (RGB uint8), or None without ``render_mode``;
        in ``human`` mode PyBullet's window is drawn by PyBullet itself and `render` points its
        camera at the robot (and returns None)."""
        if self.render_mode is None or self.parts is None:
            return None
        if self.render_mode == "human":
            follow_robot(self.parts)
            return None
        return overhead_frame(self.parts, self.scenario, self._trail, self._config.settings.body.senses.camera.hfov_deg)

    def _close_episode(self) -> None:
        if self.parts is not None:
            self.parts.body.close()
            self.parts = self.trial = self._percept = None

    def close(self) -> None:
        self._close_episode()
        if self._client is not None:
            pb.disconnect(physicsClientId=self._client)
            self._client = None
        self._done = True

    # -- copies ---------------------------------------------------------------------------

    def __getstate__(self) -> dict:
        """What `copy`, `copy.deepcopy` and `pickle` take: everything, outside an episode. Mid-episode
        the environment holds a PyBullet client, which a copy would share (stepping the copy
        would move this one, closing it would break it): TypeError."""
        if self.parts is not None:
            raise TypeError(
                f"{type(self).__name__} cannot be copied or pickled mid-episode: its world is a "
                "PyBullet client, which the copy would share; copy it before reset() or after "
                "close(), or make another environment with the same arguments"
            )
        return self.__dict__.copy()
