"""The Gymnasium environment's spaces (`scenarios.cycle.gym_env.SurvivalEnv`): its action and
observation spaces, each observation made from a `robot.percept.Percept`, each action checked.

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
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Sequence
from typing import Any

import numpy as np
from gymnasium import spaces

from robot.body import BodyParams
from robot.errors import quote
from robot.percept import Percept

ACTION_MODES = ("discrete", "saliences", "agent")


def action_space(mode: str, n: int) -> spaces.Space:
    """``Discrete(n)`` (one channel), ``Box(0, 1, (n,))`` (saliences) or ``Discrete(1)`` (the agent's own mind)."""
    if mode == "discrete":
        return spaces.Discrete(n)
    if mode == "saliences":
        return spaces.Box(0.0, 1.0, (n,), np.float32)
    return spaces.Discrete(1)


def observation_space(body: BodyParams, n_resources: int, camera_image: bool) -> spaces.Dict:
    """The observation's ``Dict`` space for a body and ``n_resources`` resources (the camera
    image's key only with ``camera_image``)."""
    far, r = float(body.senses.rays.max_range), n_resources
    obs = {
        "E": spaces.Box(0.0, 1.0, (1,), np.float32),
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
    if camera_image:
        cam = body.senses.camera
        obs["camera"] = spaces.Box(0, 255, (cam.height, cam.width, 3), np.uint8)
    return spaces.Dict(obs)


def observation(percept: Percept, resources: Sequence[str], image: np.ndarray | None = None) -> dict[str, Any]:
    """The observation of ``percept`` (its views of ``resources`` in that order); ``image``: the
    camera image, for the ``camera`` key (None: no such key)."""
    p = percept
    views = [p.view(r) for r in resources]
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
    if image is not None:
        obs["camera"] = np.array(image, np.uint8)
    return obs


def channel_action(action, n: int, mode: str) -> int:
    """A discrete action checked: an integer (not a bool) in [0, n)."""
    value = action.item() if isinstance(action, np.ndarray) and action.shape == () else action
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral) or not 0 <= value < n:
        allowed = "0 (the robot's own mind acts)" if mode == "agent" else f"an integer in [0, {n})"
        raise ValueError(f"action: {quote(action, 40)} is not allowed; allowed: {allowed}")
    return int(value)


def saliences_action(action, channels: Sequence[str]) -> np.ndarray:
    """A saliences action checked: exactly ``(n_channels,)`` real numbers in [0, 1], as float64."""
    n = len(channels)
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
        raise ValueError(f"action: saliences must be {n} finite numbers in [0, 1], got {s[k]!r} for {channels[k]}")
    return s
