"""The Gymnasium environment's spaces (`scenarios.cycle.gym_env.SurvivalEnv`): its action and
observation spaces, each observation made from a `robot.percept.Percept`, each action checked.

Action modes (``action_mode``):

- ``"discrete"``: ``Discrete(n_channels)``, one channel of the table (`SurvivalEnv.channels`;
  the packaged eight: WanderEp, ApproachEp, ReloadEp, WanderE, ApproachE, ReloadE,
  AvoidObstacle, Sleep). It takes effect as a lone active channel would: a `selection.Decision` with that
  channel alone active at efficiency 1 (no GPi) through the agent's arbitration (a movement
  at full speed, a reload where the resource is under the robot, Sleep). The selector does not
  run; ``info["gpi"]`` is -1 for every channel.
- ``"saliences"``: ``Box(-1, 1, (n_channels,))``, mapped to saliences s = (a + 1) / 2 in [0, 1]
  and handed to the selector (the CBG by default) in place of Eq. 1's: the selector still
  selects, its frontal cortex fed the same vector, and the arbitration does the rest. The action
  must be exactly that: shape ``(n_channels,)``, real numbers in [-1, 1] (a symmetric box, as
  Stable-Baselines3 recommends; it clips a policy's actions to it).
- ``"agent"``: ``Discrete(1)``, the action (0, the space's one element) carries nothing and the
  robot's own mind acts (saliences, selection, arbitration: `scenarios.cycle.agent.Agent.act`): the
  CBG robot driven through the environment, which reproduces ``run_trial`` for the same seed.

An action outside its space is a ValueError naming it and the allowed values, before anything
of the episode changes.

Observation (`ObservationLayout`): a ``Dict`` of float32 boxes with tight bounds (R = the
table's resources, ("E", "Ep"), in that order; hfov = the camera's horizontal field of view,
far = the range sensors' reach, W x H = the camera image's size in pixels):

    E, Ep        (1,) in [0, 1]            the reserves
    seen, on     (R,) in {0, 1}            a blob of the resource's colour is in the image / spans the on-width
    bearing      (R,) in [-hfov/2, hfov/2] rad, + is left, of the widest blob (0 when not seen)
    width        (R,) in [0, hfov]         rad, of the widest blob
    count        (R,) in [0, ceil(W/2)]    separate blobs of that colour (runs of image columns)
    sfl, sfr     (1,) in [0, far]          m, front-left / front-right range
    ranges       (n_rays,) in [0, far]     m, ray k at 2 pi (k + 0.5) / n_rays counter-clockwise
    time_left    (1,) in [0, 1]            share of the episode's steps still to come (``time_left=True``)
    camera       (3, H, W) uint8           the camera image, channel first (``camera_image=True``)

``flatten=True``: one float32 ``Box`` instead, the same values in the same order (no camera),
each scaled into [0, 1] (bearing into [-1, 1]) by its bound above: what ``MlpPolicy`` and
``VecNormalize`` take as they are, and the cheapest to send between processes.
`ObservationLayout.names` names its elements ("E", "seen[Ep]", "ranges[3]", ...).
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np
from gymnasium import spaces

from robot.body import BodyParams
from robot.errors import quote
from robot.percept import Percept

ACTION_MODES = ("discrete", "saliences", "agent")


def action_space(mode: str, n: int) -> spaces.Space:
    """``Discrete(n)`` (one channel), ``Box(-1, 1, (n,))`` (saliences) or ``Discrete(1)`` (the agent's own mind)."""
    if mode == "discrete":
        return spaces.Discrete(n)
    if mode == "saliences":
        return spaces.Box(-1.0, 1.0, (n,), np.float32)
    return spaces.Discrete(1)


@dataclass(frozen=True)
class ObservationLayout:
    """What an observation holds and its bounds (module docstring): made once per environment
    by `of`, then `space` is its space and `observe` makes each observation."""

    resources: tuple[str, ...]
    n_rays: int
    far: float  # m: the range sensors' reach
    half_fov: float  # rad: half the camera's horizontal field of view
    max_count: int  # blobs of one colour at most: separate runs of the image's columns
    camera_shape: tuple[int, int] | None  # (H, W) with the camera image, else None
    time_left: bool
    flat: bool

    @classmethod
    def of(
        cls, body: BodyParams, resources: Sequence[str], camera_image: bool, time_left: bool, flatten: bool
    ) -> ObservationLayout:
        cam = body.senses.camera
        if flatten and camera_image:
            raise ValueError(
                "flatten: the flat observation holds no camera image; "
                "allowed: flatten=True without camera_image, or camera_image=True with the Dict observation"
            )
        return cls(
            resources=tuple(resources),
            n_rays=int(body.senses.rays.n_rays),
            far=float(body.senses.rays.max_range),
            half_fov=math.radians(cam.hfov_deg) / 2.0,
            max_count=(int(cam.width) + 1) // 2,
            camera_shape=(int(cam.height), int(cam.width)) if camera_image else None,
            time_left=time_left,
            flat=flatten,
        )

    @cached_property
    def _scales(self) -> dict[str, float]:
        """What the flat observation divides each key by: its bound (the others are in [0, 1])."""
        h, far = self.half_fov, self.far
        return {"bearing": h, "width": 2.0 * h, "count": float(self.max_count), "sfl": far, "sfr": far, "ranges": far}

    def _bounds(self) -> dict[str, tuple[float, float, int]]:
        """Every vector key's (low, high, size), in the observation's order."""
        r, far = len(self.resources), self.far
        bounds = {
            "E": (0.0, 1.0, 1),
            "Ep": (0.0, 1.0, 1),
            "seen": (0.0, 1.0, r),
            "on": (0.0, 1.0, r),
            "bearing": (-self.half_fov, self.half_fov, r),
            "width": (0.0, 2.0 * self.half_fov, r),
            "count": (0.0, float(self.max_count), r),
            "sfl": (0.0, far, 1),
            "sfr": (0.0, far, 1),
            "ranges": (0.0, far, self.n_rays),
        }
        if self.time_left:
            bounds["time_left"] = (0.0, 1.0, 1)
        return bounds

    def space(self) -> spaces.Space:
        bounds = self._bounds()
        if self.flat:
            low = np.concatenate([np.full(n, -1.0 if lo < 0 else 0.0) for lo, _, n in bounds.values()])
            return spaces.Box(low.astype(np.float32), np.ones(len(low), np.float32), dtype=np.float32)
        obs = {key: spaces.Box(lo, hi, (n,), np.float32) for key, (lo, hi, n) in bounds.items()}
        if self.camera_shape is not None:
            obs["camera"] = spaces.Box(0, 255, (3, *self.camera_shape), np.uint8)
        return spaces.Dict(obs)

    def names(self) -> tuple[str, ...]:
        """The flat observation's element names, in order: a key, or key[resource] / key[k]."""
        out = []
        for key, (_, _, n) in self._bounds().items():
            if key in ("seen", "on", "bearing", "width", "count"):
                out += [f"{key}[{r}]" for r in self.resources]
            elif n == 1:
                out.append(key)
            else:
                out += [f"{key}[{k}]" for k in range(n)]
        return tuple(out)

    def observe(self, percept: Percept, image: np.ndarray | None, time_left: float) -> dict[str, Any] | np.ndarray:
        """The observation of ``percept`` (``image``: the camera image, used with the camera key;
        ``time_left``: the share of the episode's steps still to come, used with its key)."""
        p = percept
        views = [p.view(r) for r in self.resources]
        values = {
            "E": [p.E],
            "Ep": [p.Ep],
            "seen": [float(v.seen) for v in views],
            "on": [float(v.on) for v in views],
            "bearing": [v.bearing for v in views],
            "width": [v.width for v in views],
            "count": [float(v.count) for v in views],
            "sfl": [p.sfl],
            "sfr": [p.sfr],
            "ranges": list(p.ranges),
        }
        if self.time_left:
            values["time_left"] = [time_left]
        if self.flat:
            flat = []
            for key, row in values.items():
                s = self._scales.get(key)
                flat += row if s is None else [x / s for x in row]
            return np.array(flat, np.float32)
        obs = {key: np.array(row, np.float32) for key, row in values.items()}
        if self.camera_shape is not None:
            obs["camera"] = np.ascontiguousarray(np.asarray(image, np.uint8).transpose(2, 0, 1))
        return obs


def channel_action(action, n: int, mode: str) -> int:
    """A discrete action checked: an integer (not a bool) in [0, n)."""
    value = action.item() if isinstance(action, np.ndarray) and action.shape == () else action
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral) or not 0 <= value < n:
        allowed = "0 (the robot's own mind acts)" if mode == "agent" else f"an integer in [0, {n})"
        raise ValueError(f"action: {quote(action, 40)} is not allowed; allowed: {allowed}")
    return int(value)


def saliences_action(action, channels: Sequence[str]) -> np.ndarray:
    """A saliences action checked, exactly ``(n_channels,)`` real numbers in [-1, 1], and mapped
    to the saliences (a + 1) / 2 in [0, 1], as float64."""
    n = len(channels)
    allowed = f"{n} finite numbers in [-1, 1] (shape ({n},), mapped to saliences (a + 1) / 2)"
    try:
        a = np.asarray(action)
    except Exception:  # an object numpy cannot hold
        a = np.asarray(None)
    if a.dtype.kind not in "iuf" or a.shape != (n,):
        got = f"shape {a.shape} of {a.dtype}" if a.dtype.kind != "O" else quote(action, 40)
        raise ValueError(f"action: saliences must be {allowed}, got {got}")
    a = a.astype(np.float64)
    bad = ~(np.isfinite(a) & (a >= -1.0) & (a <= 1.0))
    if bad.any():
        k = int(np.argmax(bad))
        raise ValueError(f"action: saliences must be {allowed}, got {a[k]!r} for {channels[k]}")
    return (a + 1.0) / 2.0
