"""The Gymnasium environment's arguments checked (`scenarios.cycle.gym_env.SurvivalEnv`): its
scenario, modes and flags, and the start state a ``reset`` may set; a bad one is a ValueError
naming it and the allowed values.
"""

from __future__ import annotations

import numbers
from collections.abc import Mapping
from dataclasses import replace
from pathlib import Path

import numpy as np

from robot.display import display_problem
from robot.errors import quote
from robot.scenario import Scenario
from robot.scenario_files import load_scenario

from .. import LAYOUTS
from .gym_spaces import ACTION_MODES
from .trial import TrialConfig

#: "rgb_array": `render` returns the overhead view and camera strip; "human": PyBullet's own
#: window (needs a display: under Xvfb for a headless machine), `render` follows the robot with it.
RENDER_MODES = ("rgb_array", "human")
#: The keys of `SurvivalEnv.reset`'s ``options``: the episode's start state.
RESET_OPTIONS = ("E", "Ep")
#: The environment seeds a reset draws when it is given none (from the environment's generator,
#: itself seeded by the last seed given): never below 2**20, so that the seeds the project's
#: experiments report (0-49) and explore on (1000-3219) stay held out from any training.
DRAWN_SEEDS = (2**20, 2**31 - 1)


def render_modes() -> list[str]:
    """The render modes that work here: "human" only where PyBullet's window can open."""
    return [m for m in RENDER_MODES if m != "human" or display_problem() is None]


def flag(name: str, value, meaning: str) -> bool:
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


def check_modes(action_mode: str, render_mode: str | None) -> None:
    """The action mode one of `ACTION_MODES`; the render mode None or one of `RENDER_MODES`,
    "human" only where PyBullet's window can open."""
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


def start_state(options: Mapping | None, config: TrialConfig) -> dict:
    """``options`` of a reset checked: the start state it sets ({"E": ..., "Ep": ...}, either or
    none), each value as ``config`` (the episodes' `TrialConfig`) checks it."""
    if options is None:
        return {}
    if not isinstance(options, Mapping):
        raise ValueError(
            f"options: must be None or a mapping with keys among {', '.join(RESET_OPTIONS)}, got {quote(options, 40)}"
        )
    unknown = [k for k in options if k not in RESET_OPTIONS]
    if unknown:
        raise ValueError(
            f"options: unknown key {quote(unknown[0], 40)}; allowed: {', '.join(RESET_OPTIONS)} "
            "(the episode's start state, each in [0, 1])"
        )
    start = dict(options)
    try:
        replace(config, **start)  # TrialConfig's own check of E and Ep
    except ValueError as err:
        raise ValueError(f"options: {err}") from None
    return start


def start_range(name: str, value) -> tuple[float, float] | None:
    """The constructor's ``E`` or ``Ep`` when it is a range: a (low, high) pair in [0, 1] with
    low <= high, drawn uniformly at each reset from the episode's seed; None when it is a
    number or None (`TrialConfig` checks those)."""
    if value is None or isinstance(value, numbers.Real) and not isinstance(value, bool):
        return None
    allowed = "None (the scenario's), a number in [0, 1] or a (low, high) pair with 0 <= low <= high <= 1"
    try:
        if isinstance(value, (str, bytes)) or any(isinstance(x, bool) for x in value):
            raise TypeError
        low, high = (float(x) for x in value)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: must be {allowed}, got {quote(value, 40)}") from None
    if not 0.0 <= low <= high <= 1.0:
        raise ValueError(f"{name}: must be {allowed}, got {quote(value, 40)}")
    return low, high


def draw_start(ranges: Mapping[str, tuple[float, float]], seed: int) -> dict[str, float]:
    """The start state drawn for the episode of environment seed ``seed``: each ranged key
    uniformly in its range, from a generator of the seed alone (same seed, same start)."""
    rng = np.random.default_rng([seed, 0x57A27])  # a stream of its own: the layout's is the seed's
    return {key: float(rng.uniform(low, high)) for key, (low, high) in ranges.items()}
