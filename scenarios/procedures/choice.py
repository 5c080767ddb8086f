"""The behavioural choice test (Coninx et al., Figs. 5-6): one cell, in the arena and in its
mirror image (the E x Ep grid of cells is `scenarios.procedures.choice_grid`).

The robot stands in the choice arena (``scenarios/layouts/choice.yaml``) facing one E and
one Ep resource at equal distance, with its inner state set to (E, Ep) and its rho frozen
(after an exposure, `scenarios.procedures.exposure`), and runs until it is on one resource
(blob width 45 degrees) or until the time limit: the resource it is on is its choice
("none" at the limit).

Every cell is run twice: in the arena as shipped (E on the left) and in its mirror image
(`robot.scenario.mirrored`: E on the right). The chosen resource type is what counts; a
cell whose two answers differ is "split". Each run also reports ``co_selected``: whether
ApproachE and ApproachEp were ever active in the same cycle (their summed commands then
nearly cancel and the side can decide), read from the approach channels of the arena's table.

rho crosses by channel name (`arena_rho`): an arena with a channel table of its own (the
packaged channels in another order, or others) gets each value on its own channel, and a
rho without a value for one of its channels is refused naming it.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from robot.scenario import Scenario, mirrored
from robot.scenario_files import load_scenario
from selection.channel_table import ChannelTable

from .. import LAYOUTS
from ..core.errors import InputError
from ..cycle.loop import OnResource
from ..cycle.settings import scenario_channels
from ..cycle.trial import TrialConfig, execute
from ..store.files import repository_name
from ..store.results import ChoiceResult
from .exposure import rho_problem

ARENA = LAYOUTS / "choice.yaml"
#: What a run's answer can be: a resource type of the arena, or none at the time limit.
ANSWERS = ("E", "Ep", "none")


def choice_arena(mirror: bool = False, arena: str | Path = ARENA) -> Scenario:
    """The choice arena (``arena``: the shipped one, or a two-resource scenario of one's own), or
    its mirror image (E on the other side) with ``mirror``."""
    scenario = load_scenario(arena)
    return mirrored(scenario) if mirror else scenario


def arena_rho(rho: Any, arena: str | Path = ARENA, source: str = "rho") -> dict[str, float]:
    """``rho`` (by channel name) checked against the channel table of ``arena`` and put in its
    channel order: every channel of the table given once, no other, each in (0, 1)
    (`scenarios.procedures.exposure.rho_problem`). A rho never crosses by position: the arena's
    table may hold the packaged channels in another order, or others. InputError (one line
    naming ``source``, the channel and the arena) otherwise."""
    table = scenario_channels(load_scenario(arena))
    problem = rho_problem(dict(rho) if isinstance(rho, Mapping) else rho, channels=table)
    if problem is not None:
        raise InputError(f"{source}: {problem} (the channel table of the arena {repository_name(arena)})")
    if isinstance(rho, list):
        rho = dict(zip(table.names, rho))
    return {n: float(v) for n, v in zip(table.names, table.by_name(rho))}


def approach_channels(table: ChannelTable) -> tuple[np.ndarray, np.ndarray]:
    """The channels (boolean masks over ``table``) that approach the E and the Ep resource."""
    return table.mask(behaviour="approach", resource="E"), table.mask(behaviour="approach", resource="Ep")


@dataclass(frozen=True)
class CellSetting:
    """What one choice run is: the start state, the frozen rho and how the robot is run.

    ``rho`` is given as a mapping {channel name: value} (every channel of the arena's table)
    and held as (name, value) pairs; it reaches the robot by name."""

    E: float
    Ep: float
    rho: Any
    seed: int = 0
    selector: str = "cbg"
    time_limit: float = 60.0
    parameters: str | None = None
    arena: str = str(ARENA)
    drive: str | None = None  # a drive model imposed on the arena (`robot.scenario_layers.with_drive`), if any

    def __post_init__(self) -> None:
        rho = self.rho
        if isinstance(rho, Mapping):
            rho = tuple((str(n), float(v)) for n, v in rho.items())
        if not (
            isinstance(rho, tuple) and all(isinstance(p, tuple) and len(p) == 2 and isinstance(p[0], str) for p in rho)
        ):
            raise TypeError(f"CellSetting.rho: must map channel names to values, got {type(self.rho).__name__}")
        object.__setattr__(self, "rho", rho)

    @property
    def rho_by_name(self) -> dict[str, float]:
        return dict(self.rho)

    def describe(self) -> dict[str, Any]:
        out = {
            "E": self.E,
            "Ep": self.Ep,
            "seed": self.seed,
            "selector": self.selector,
            "parameter_set": self.parameters,
            "rho": self.rho_by_name,
            "time_limit_s": self.time_limit,
        }
        if self.drive is not None:  # only when imposed: other cells keep their form
            out["drive"] = self.drive
        return out


def cell_config(setting: CellSetting, mirror: bool = False) -> TrialConfig:
    """The trial of one choice run, in the arena or (``mirror``) its mirror image."""
    return TrialConfig(
        choice_arena(mirror, setting.arena),
        seed=setting.seed,
        selector=setting.selector,
        duration_s=setting.time_limit,
        E=setting.E,
        Ep=setting.Ep,
        rho=setting.rho_by_name,
        parameters=setting.parameters,
        drive=setting.drive,
    )


def run_choice(setting: CellSetting, mirror: bool = False) -> ChoiceResult:
    """One run: which resource the robot reaches first, in the arena or (``mirror``) its mirror
    image; ``co_selected`` reads the approach channels of the arena's own table."""
    on = OnResource()
    config = cell_config(setting, mirror)
    run = execute(config, extra_stops=(on,))
    active = run.recorder.active[: run.recorder.n]
    to_E, to_Ep = approach_channels(config.settings.channels)
    co_selected = bool(active.size and np.any(active[:, to_E].any(axis=1) & active[:, to_Ep].any(axis=1)))
    return ChoiceResult(
        chosen=on.resource or "none",
        time_s=on.time_s,
        co_selected=co_selected,
        cycles=run.result.cycles,
        layout=run.result.layout,
        wall_time_s=run.result.wall_time_s,
    )


@dataclass(frozen=True)
class ChoiceCell:
    """A cell of the choice test: its setting, and the run in the arena and in its mirror image."""

    setting: CellSetting
    shipped: ChoiceResult
    mirror: ChoiceResult

    @property
    def chosen(self) -> str:
        return self.shipped.chosen

    @property
    def same_in_mirror(self) -> bool:
        return self.shipped.chosen == self.mirror.chosen

    def to_record(self, layout: bool = False) -> dict[str, Any]:
        """The cell as one JSON object (``--json``; the grid's summary reads the same fields)."""
        s, m = self.shipped, self.mirror
        out = {
            "chosen": s.chosen,
            "time_s": s.time_s,
            "co_selected": s.co_selected,
            **self.setting.describe(),
            "cycles": s.cycles,
            "wall_time_s": s.wall_time_s,
            "mirror": {"chosen": m.chosen, "time_s": m.time_s, "co_selected": m.co_selected},
            "same_in_mirror": self.same_in_mirror,
        }
        if layout:
            out["layout"] = s.layout
        return out


def run_cell(setting: CellSetting) -> ChoiceCell:
    """The cell in the arena and in its mirror image."""
    return ChoiceCell(setting, run_choice(setting), run_choice(setting, mirror=True))
