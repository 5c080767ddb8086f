"""The survival task as a Gymnasium environment (``pip install ".[gym]"``).

    import gymnasium, scenarios.cycle.gym_env                      # registers the id below
    env = gymnasium.make("AdaptiveMotivation/Survival-v0", scenario="4E1Ep", action_mode="discrete")

or ``SurvivalEnv(scenario="my_arena.yaml", ...)`` directly. The environment is the trial's own
loop (`scenarios.cycle.trial.Trial`), not a copy of it: one `step` is one 100 ms decision cycle,
``Trial.sense`` (the body's percept) then, with the action, ``Trial.live`` (the body drives and
lives the cycle, the recorder records it, the motivation observes it). The body, the mind and
the recorder are the ones `scenarios.cycle.trial.execute` builds (`scenarios.cycle.trial.build`) from the
same `TrialConfig`; ``reset(seed=s)`` builds them for environment seed ``s`` (layout and
behaviour noise as ``run_trial`` with ``seed=s``), so that the same seed gives the same trajectory.

Action modes (``action_mode``):

- ``"discrete"``: ``Discrete(n_channels)``, one channel of the table (`SurvivalEnv.channels`;
  the packaged eight: WanderEp, ApproachEp, ReloadEp, WanderE, ApproachE, ReloadE,
  AvoidObstacle, Sleep). It takes effect as a lone active channel would: a `selection.Decision` with that
  channel alone active at efficiency 1 (no GPi) through the agent's arbitration (a movement
  at full speed, a reload where the resource is under the robot, Sleep). The selector does not
  run; ``info["gpi"]`` is None.
- ``"saliences"``: ``Box(0, 1, (n_channels,))`` saliences handed to the selector (the CBG by
  default) in place of Eq. 1's: the selector still selects, its frontal cortex fed the same
  vector, and the arbitration does the rest. The action must be exactly that: shape
  ``(n_channels,)``, real numbers in [0, 1].
- ``"agent"``: ``Discrete(1)``, the action (0, the space's one element) carries nothing and the
  robot's own mind acts (saliences, selection, arbitration: `scenarios.cycle.agent.Agent.act`): the
  CBG robot driven through the environment, which reproduces ``run_trial`` for the same seed.

An action outside its space is a ValueError naming it and the allowed values, before anything
of the episode changes.

Observation (``Dict``; R = the table's resources, ("E", "Ep"), in that order; float32 unless said):

    E, Ep        (1,) in [0, 1]   the reserves
    seen, on     MultiBinary(R)   a blob of the resource's colour is in the image / spans the on-width
    bearing      (R,) in [-pi, pi] rad, + is left, of the widest blob (0 when not seen)
    width        (R,) in [0, 2 pi] rad, of the widest blob
    count        (R,) int64 >= 0  separate blobs of that colour
    sfl, sfr     (1,) in [0, max_range] m, front-left / front-right range
    ranges       (n_rays,) in [0, max_range] m, ray k at 2 pi (k + 0.5) / n_rays counter-clockwise
    camera       (H, W, 3) uint8  the camera image (only with ``camera_image=True``)

`step` returns ``(obs, reward, terminated, truncated, info)``: terminated when E reaches 0,
truncated at the scenario's duration (or ``duration_s``). The reward is the survival time of the
step, ``info["lived_s"]``: the cycle's ``decision_dt`` (0.1 s), except on the step in which the
robot dies, where it is the time from the step's start to the exact death time
(`robot.metabolism.Metabolism.death_time`), so that the rewards of an episode add up to its
survival time. A callable ``reward(info) -> float`` replaces it, of the step's ``info``: ``E``,
``Ep`` (after the cycle), ``time_s`` (at its start), ``lived_s``, ``effect`` (the index of the
channel that took effect, -1 for none), ``action`` (its name, or None), ``gpi`` (the selector's
GPi per channel, a copy, or None), ``alive``.

Other keywords: ``selector`` (a registered name or a plug-in), ``adaptive`` (True: model A,
False: NA), ``parameters`` (a parameter set: a preset name or a YAML file), ``duration_s`` and the
start state ``E``, ``Ep`` in [0, 1] (default: the scenario's), as in `scenarios.cycle.trial.TrialConfig`;
``camera_image`` (True or False). Every argument is checked by the constructor: a bad one is a
ValueError naming it and the allowed values.

``reset(seed=s, options={"E": 0.3, "Ep": 0.8})``: ``options`` sets the start state of this
episode only (either key, each in [0, 1]); any other key is a ValueError.

A failed `reset` frees the PyBullet client it opened. An environment owns its client, which a
copy would share: `copy.copy`, `copy.deepcopy` and `pickle` work before the first `reset` and
after `close`, and raise TypeError mid-episode.

``render_mode="rgb_array"``: `render` returns the overhead view (`robot.frames.overhead_image`,
with the robot's trail) above the camera strip (enlarged to the same width). ``"human"``:
PyBullet's own window, listed in ``metadata["render_modes"]`` and accepted only where it can
open (a display, `robot.display`); elsewhere the constructor raises ValueError (PyBullet itself
would end the interpreter).
"""

from __future__ import annotations

import math
import numbers
import os
from collections.abc import Callable, Mapping
from dataclasses import replace
from pathlib import Path
from typing import Any

import cv2
import numpy as np
import pybullet as pb

try:
    import gymnasium
    from gymnasium import spaces
except ImportError as err:  # pragma: no cover - depends on the installation
    raise ImportError('scenarios.cycle.gym_env needs gymnasium: pip install ".[gym]"') from err

from robot.display import display_problem
from robot.errors import quote
from robot.frames import enlarge, overhead_image
from robot.scenario import Scenario, load_scenario
from selection.decision import trusted_decision

from .. import LAYOUTS
from .arbitration import NONE
from .trial import Trial, TrialConfig, build

#: The registered id (`gymnasium.make`); keyword arguments are `SurvivalEnv`'s.
ENV_ID = "AdaptiveMotivation/Survival-v0"
ACTION_MODES = ("discrete", "saliences", "agent")
#: "rgb_array": `render` returns the overhead view and camera strip; "human": PyBullet's own
#: window (needs a display: under Xvfb for a headless machine), `render` follows the robot with it.
RENDER_MODES = ("rgb_array", "human")
#: The keys of `SurvivalEnv.reset`'s ``options``: the episode's start state.
RESET_OPTIONS = ("E", "Ep")


def render_modes() -> list[str]:
    """The render modes that work here: "human" only where PyBullet's window can open."""
    return [m for m in RENDER_MODES if m != "human" or display_problem() is None]


def _flag(name: str, value, meaning: str) -> bool:
    if not isinstance(value, (bool, np.bool_)):
        raise ValueError(f"{name}: must be True or False ({meaning}), got {quote(value, 40)}")
    return bool(value)


def resolve_scenario(scenario: str | Path | Scenario) -> Scenario:
    """A loaded scenario, a shipped layout's name ("4E1Ep", one of ``scenarios/layouts``) or a file."""
    if isinstance(scenario, Scenario):
        return scenario
    text = str(scenario)
    shipped = LAYOUTS / f"{text}.yaml"
    if "/" not in text and not text.endswith((".yaml", ".yml")):
        if not shipped.is_file():
            names = sorted(p.stem for p in LAYOUTS.glob("*.yaml"))
            raise ValueError(f"scenario: no shipped layout {text!r}; allowed: {', '.join(names)} or a .yaml file")
        return load_scenario(shipped)
    return load_scenario(text)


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
        E: float | None = None,
        Ep: float | None = None,
    ):
        if action_mode not in ACTION_MODES:
            raise ValueError(f"action_mode: {action_mode!r} is not allowed; allowed: {', '.join(ACTION_MODES)}")
        if render_mode is not None and render_mode not in RENDER_MODES:
            raise ValueError(
                f"render_mode: {quote(render_mode, 40)} is not allowed; allowed: None, {', '.join(render_modes())}"
            )
        if render_mode == "human" and (problem := display_problem()) is not None:
            raise ValueError(
                f"render_mode: 'human' needs PyBullet's window, which cannot open here ({problem}); "
                f"allowed here: None, {', '.join(render_modes())}"
            )
        if reward is not None and not callable(reward):
            raise ValueError(f"reward: must be a callable reward(info) -> float, got {type(reward).__name__}")
        adaptive = _flag("adaptive", adaptive, "True: model A, rho adapts; False: model NA")
        camera_image = _flag("camera_image", camera_image, "whether the observation holds the camera image")
        if parameters is not None and not isinstance(parameters, (str, os.PathLike)):
            raise ValueError(f"parameters: must be None, a preset name or a YAML file, got {quote(parameters, 40)}")
        self.scenario = resolve_scenario(scenario)
        self.action_mode, self.render_mode, self.camera_image, self._reward = (
            action_mode,
            render_mode,
            camera_image,
            reward,
        )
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
            E=E,
            Ep=Ep,
        )
        settings = self._config.settings
        table = settings.channels
        self.channels: tuple[str, ...] = tuple(table.names)
        self.resources: tuple[str, ...] = tuple(table.resources)
        n, r = len(self.channels), len(self.resources)
        body = settings.body
        self.dt = body.clocks.decision_dt
        if action_mode == "discrete":
            self.action_space = spaces.Discrete(n)
        elif action_mode == "saliences":
            self.action_space = spaces.Box(0.0, 1.0, (n,), np.float32)
        else:
            self.action_space = spaces.Discrete(1)
        far = float(body.senses.rays.max_range)
        unit = spaces.Box(0.0, 1.0, (1,), np.float32)
        obs = {
            "E": unit,
            "Ep": spaces.Box(0.0, 1.0, (1,), np.float32),
            "seen": spaces.MultiBinary(r),
            "on": spaces.MultiBinary(r),
            "bearing": spaces.Box(-math.pi, math.pi, (r,), np.float32),
            "width": spaces.Box(0.0, 2 * math.pi, (r,), np.float32),
            "count": spaces.Box(0, np.iinfo(np.int64).max, (r,), np.int64),
            "sfl": spaces.Box(0.0, far, (1,), np.float32),
            "sfr": spaces.Box(0.0, far, (1,), np.float32),
            "ranges": spaces.Box(0.0, far, (body.senses.rays.n_rays,), np.float32),
        }
        if self.camera_image:
            cam = body.senses.camera
            obs["camera"] = spaces.Box(0, 255, (cam.height, cam.width, 3), np.uint8)
        self.observation_space = spaces.Dict(obs)
        self._lone = [(np.eye(n)[i], np.eye(n, dtype=bool)[i]) for i in range(n)]
        self.parts = None  # the episode's scenarios.cycle.trial.TrialParts
        self.trial: Trial | None = None
        self._percept = None
        self._done = True
        self._trail: list[tuple[float, float]] = []
        self.seed_used: int | None = None

    # -- episodes -------------------------------------------------------------------------

    def reset(self, *, seed: int | None = None, options: Mapping | None = None):
        """A new episode: environment seed ``seed`` (as ``run_trial``'s), else one drawn from the
        environment's generator (itself seeded by the last ``seed`` given); ``options``: this
        episode's start state (``E``, ``Ep``, module docstring). Bad options are a ValueError
        before anything changes; a failure while building the episode frees its client."""
        start = self._start_state(options)
        super().reset(seed=seed)
        trial_seed = seed if seed is not None else int(self.np_random.integers(0, 2**31 - 1))
        self._close_episode()
        cfg = replace(self._config, seed=trial_seed, gui=self.render_mode == "human", **start)
        self.parts = parts = build(cfg)
        try:
            self.trial = Trial(parts.body, parts.agent, parts.recorder, parts.stops)
            self.seed_used = trial_seed
            self._trail = []
            self._percept = self.trial.sense()
            self._trail.append(parts.body.pose[:2])
        except BaseException:
            self._close_episode()
            raise
        self._done = False
        info = {
            "E": parts.body.metabolism.E,
            "Ep": parts.body.metabolism.Ep,
            "time_s": self._percept.time_s,
            "seed": trial_seed,
        }
        return self._observation(), info

    def _start_state(self, options: Mapping | None) -> dict:
        """``options`` checked: the start state it sets ({"E": ..., "Ep": ...}, either or none)."""
        if options is None:
            return {}
        if not isinstance(options, Mapping):
            raise ValueError(
                f"options: must be None or a mapping with keys among {', '.join(RESET_OPTIONS)}, "
                f"got {quote(options, 40)}"
            )
        unknown = [k for k in options if k not in RESET_OPTIONS]
        if unknown:
            raise ValueError(
                f"options: unknown key {quote(unknown[0], 40)}; allowed: {', '.join(RESET_OPTIONS)} "
                "(the episode's start state, each in [0, 1])"
            )
        start = dict(options)
        try:
            replace(self._config, **start)  # TrialConfig's own check of E and Ep
        except ValueError as err:
            raise ValueError(f"options: {err}") from None
        return start

    def _channel(self, action) -> int:
        """A discrete action checked: an integer (not a bool) of the action space."""
        n = self.action_space.n
        value = action.item() if isinstance(action, np.ndarray) and action.shape == () else action
        if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral) or not 0 <= value < n:
            allowed = "0 (the robot's own mind acts)" if self.action_mode == "agent" else f"an integer in [0, {n})"
            raise ValueError(f"action: {quote(action, 40)} is not allowed; allowed: {allowed}")
        return int(value)

    def _saliences(self, action) -> np.ndarray:
        """A saliences action checked: exactly ``(n_channels,)`` real numbers in [0, 1], as float64."""
        n = len(self.channels)
        try:
            s = np.asarray(action)
        except Exception:  # an object numpy cannot hold
            s = np.asarray(None)
        if s.dtype.kind not in "iuf" or s.shape != (n,):
            got = f"shape {s.shape} of {s.dtype}" if s.dtype.kind != "O" else quote(action, 40)
            raise ValueError(f"action: saliences must be {n} finite numbers in [0, 1] (shape ({n},)), got {got}")
        s = s.astype(np.float64)
        bad = ~(np.isfinite(s) & (s >= 0.0) & (s <= 1.0))
        if bad.any():
            k = int(np.argmax(bad))
            raise ValueError(
                f"action: saliences must be {n} finite numbers in [0, 1], got {s[k]!r} for {self.channels[k]}"
            )
        return s

    def step(self, action):
        if self.trial is None or self._done:
            raise RuntimeError("step() called before reset() or after the episode ended; call reset()")
        trial, agent, percept = self.trial, self.parts.agent, self._percept
        mode = self.action_mode
        if mode == "agent":
            self._channel(action)
            outcome = agent.act(percept)
        elif mode == "discrete":
            channel = self._channel(action)
            full, _ = agent.saliences(percept)
            e, active = self._lone[channel]
            outcome = agent.take(trusted_decision(None, e.copy(), active.copy()), percept, full)
        else:
            s = self._saliences(action)
            agent.saliences(percept)  # rho for the recorder, as in act
            outcome = agent.take(agent.select(s, s.copy(), percept), percept, s)
        time_s = percept.time_s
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
                if self._percept is None:  # a stop before the cycle (none in the survival task)
                    truncated = True
        self._done = terminated or truncated
        if not self._done:
            self._trail.append(body.pose[:2])
        decision = agent.last_decision
        effect = int(outcome.effect)
        info = {
            "E": body.metabolism.E,
            "Ep": body.metabolism.Ep,
            "time_s": time_s,
            "lived_s": lived,
            "effect": effect,  # NONE (-1) when nothing took effect
            "action": None if effect == NONE else self.channels[effect],
            "gpi": None if decision.gpi is None else np.array(decision.gpi),
            "alive": body.alive,
        }
        reward = lived if self._reward is None else float(self._reward(info))
        return self._observation(), reward, terminated, truncated, info

    def _observation(self) -> dict[str, Any]:
        p = self._percept
        views = [p.view(r) for r in self.resources]
        obs = {
            "E": np.array([p.E], np.float32),
            "Ep": np.array([p.Ep], np.float32),
            "seen": np.array([v.seen for v in views], np.int8),
            "on": np.array([v.on for v in views], np.int8),
            "bearing": np.array([v.bearing for v in views], np.float32),
            "width": np.array([v.width for v in views], np.float32),
            "count": np.array([v.count for v in views], np.int64),
            "sfl": np.array([p.sfl], np.float32),
            "sfr": np.array([p.sfr], np.float32),
            "ranges": np.array(p.ranges, np.float32),
        }
        if self.camera_image:
            obs["camera"] = np.array(self.parts.body.image, np.uint8)
        return obs

    # -- rendering and closing ------------------------------------------------------------

    def render(self):
        """The overhead view above the camera strip (RGB uint8), or None without ``render_mode``;
        in ``human`` mode PyBullet's window is drawn by PyBullet itself and `render` points its
        camera at the robot (and returns None)."""
        if self.render_mode is None or self.parts is None:
            return None
        if self.render_mode == "human":
            x, y, _ = self.parts.body.pose or (0.0, 0.0, 0.0)
            pb.resetDebugVisualizerCamera(
                cameraDistance=6.0,
                cameraYaw=0.0,
                cameraPitch=-60.0,
                cameraTargetPosition=[x, y, 0.0],
                physicsClientId=self.parts.body.world.client,
            )
            return None
        body = self.parts.body
        pose = body.pose
        top = overhead_image(
            self.scenario,
            self.parts.layout,
            pose,
            self._trail,
            hfov_deg=self._config.settings.body.senses.camera.hfov_deg,
        )
        cam = enlarge(body.image, 8)
        width = top.shape[1]
        height = max(1, int(round(cam.shape[0] * width / cam.shape[1])))
        strip = cv2.resize(cam, (width, height), interpolation=cv2.INTER_NEAREST)
        return np.ascontiguousarray(np.vstack([top, strip]))

    def _close_episode(self) -> None:
        if self.parts is not None:
            self.parts.body.close()
            self.parts = self.trial = self._percept = None

    def close(self) -> None:
        self._close_episode()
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


if ENV_ID not in gymnasium.registry:
    gymnasium.register(id=ENV_ID, entry_point="scenarios.cycle.gym_env:SurvivalEnv")
