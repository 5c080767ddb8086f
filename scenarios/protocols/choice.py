"""The behavioural choice test (Coninx et al., Figs. 5-6): one cell, and the E x Ep grid.

The robot stands in the choice arena (``scenarios/layouts/choice.yaml``) facing one E and
one Ep resource at equal distance, with its inner state set to (E, Ep) and its rho frozen
(after an exposure, `scenarios.protocols.exposure`), and runs until it is on one resource
(blob width 45 degrees) or until the time limit: the resource it is on is its choice
("none" at the limit).

Every cell is run twice: in the arena as shipped (E on the left) and in its mirror image
(`robot.scenario.mirrored`: E on the right). The chosen resource type is what counts; a
cell whose two answers differ is "split". Each run also reports ``co_selected``: whether
ApproachE and ApproachEp were ever active in the same cycle (their summed commands then
nearly cancel and the side can decide).
"""

from __future__ import annotations

import csv
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from robot.scenario import Scenario, load_scenario, mirrored
from selection import ACTIONS

from .. import LAYOUTS
from ..cache import read_cached
from ..files import atomic_path, write_text
from ..fingerprint import digest
from ..figures import choice_map
from ..parallel import run_all
from ..results import ChoiceResult
from ..sweep import condition_settings, run_settings
from ..trial import OnResource, TrialConfig, execute

ARENA = LAYOUTS / "choice.yaml"
_APPROACH = (ACTIONS.index("ApproachE"), ACTIONS.index("ApproachEp"))


def choice_arena(mirror: bool = False, arena: str | Path = ARENA) -> Scenario:
    """The choice arena (``arena``: the shipped one, or a two-resource scenario of one's own), or
    its mirror image (E on the other side) with ``mirror``."""
    scenario = load_scenario(arena)
    return mirrored(scenario) if mirror else scenario


@dataclass(frozen=True)
class CellSetting:
    """What one choice run is: the start state, the frozen rho and how the robot is run."""

    E: float
    Ep: float
    rho: tuple[float, ...]
    seed: int = 0
    selector: str = "cbg"
    time_limit: float = 60.0
    parameters: str | None = None
    arena: str = str(ARENA)

    def describe(self) -> dict[str, Any]:
        return {"E": self.E, "Ep": self.Ep, "seed": self.seed, "selector": self.selector,
                "parameter_set": self.parameters, "rho": dict(zip(ACTIONS, map(float, self.rho))),
                "time_limit_s": self.time_limit}


def run_choice(setting: CellSetting, mirror: bool = False) -> ChoiceResult:
    """One run: which resource the robot reaches first, in the arena or (``mirror``) its mirror image."""
    on = OnResource()
    run = execute(TrialConfig(choice_arena(mirror, setting.arena), seed=setting.seed, selector=setting.selector,
                              duration_s=setting.time_limit, E=setting.E, Ep=setting.Ep, rho=list(setting.rho),
                              parameters=setting.parameters), extra_stops=(on,))
    active = run.recorder.active[:run.recorder.n]
    co_selected = bool(active.size and np.any(active[:, _APPROACH[0]] & active[:, _APPROACH[1]]))
    return ChoiceResult(chosen=on.resource or "none", time_s=on.time_s, co_selected=co_selected,
                        cycles=run.result.cycles, layout=run.result.layout, wall_time_s=run.result.wall_time_s)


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
        out = {"chosen": s.chosen, "time_s": s.time_s, "co_selected": s.co_selected, **self.setting.describe(),
               "cycles": s.cycles, "wall_time_s": s.wall_time_s,
               "mirror": {"chosen": m.chosen, "time_s": m.time_s, "co_selected": m.co_selected},
               "same_in_mirror": self.same_in_mirror}
        if layout:
            out["layout"] = s.layout
        return out


def run_cell(setting: CellSetting) -> ChoiceCell:
    """The cell in the arena and in its mirror image."""
    return ChoiceCell(setting, run_choice(setting), run_choice(setting, mirror=True))


def _run(job: tuple[CellSetting, bool]) -> ChoiceResult:
    return run_choice(*job)


def grid_values(step: float) -> list[float]:
    n = int(round(1.0 / step))
    return [round(k * step, 10) for k in range(1, n)]


def run_grid(rho: Sequence[float], step: float, seed: int, selector: str, time_limit: float,
             workers: int | None = None, parameters: str | None = None, arena: str | Path = ARENA
             ) -> tuple[list[float], list[float], list[ChoiceCell]]:
    """Every cell of the grid, each in both images (runs spread over ``workers`` processes)."""
    Es = Eps = grid_values(step)
    settings = [CellSetting(E, Ep, tuple(rho), seed, selector, time_limit, parameters, str(arena))
                for Ep in Eps for E in Es]
    runs = run_all(_run, [(s, mirror) for s in settings for mirror in (False, True)], workers)
    return Es, Eps, [ChoiceCell(s, runs[2 * i], runs[2 * i + 1]) for i, s in enumerate(settings)]


def grid_fingerprint(rho: Sequence[float], step: float, seed: int, selector: str, time_limit: float,
                     parameters: str | None = None, arena: str | Path = ARENA) -> str:
    """Digest of everything that decides a choice map: the arena, every parameter (see
    `scenarios.sweep.condition_settings`), the frozen rho, the grid step, seed and time limit;
    ``"mirrored": True`` since every cell is run in both images, so a map made before that
    (one image only) is never reused as a mirrored one."""
    return digest({"kind": "choice-grid",
                   "arena": condition_settings(load_scenario(arena), selector, time_limit, parameters),
                   "rho": [float(v) for v in rho], "step": float(step), "seed": int(seed), "mirrored": True})


def _files(out: Path, label: str) -> list[Path]:
    return [out / f"choice_{label}.{ext}" for ext in ("csv", "png", "json")]


def choice_grid(out: Path, label: str, rho: Sequence[float], step: float = 0.1, seed: int = 0,
                selector: str | None = None, time_limit: float | None = None, workers: int | None = None,
                reuse: bool = True, parameters: str | None = None, arena: str | Path = ARENA) -> dict:
    """Run the grid for ``rho`` and write its map (PNG), data (CSV) and summary (JSON) into
    ``out`` as ``choice_<label>.*``; return the summary (shares of each choice, files).
    ``selector`` and ``time_limit``: None for the arena's own ``selector:`` (else cbg) and
    ``duration_s:`` (`scenarios.sweep.run_settings`).

    With ``reuse``, a map already in ``out`` whose fingerprint matches is returned as it is
    (``"reused": True``) instead of being run again."""
    selector, time_limit = run_settings({str(arena): load_scenario(arena)}, selector, time_limit)
    fp = grid_fingerprint(rho, step, seed, selector, time_limit, parameters, arena)
    csv_path, png, meta_path = _files(Path(out), label)
    if reuse and csv_path.exists() and png.exists():
        summary = read_cached(meta_path, fp)
        if summary is not None:
            return {**summary, "reused": True, "files": [str(p) for p in (csv_path, png, meta_path)]}
    Es, Eps, cells = run_grid(rho, step, seed, selector, time_limit, workers, parameters, arena)
    meta = {"seed": seed, "selector": selector, "time_limit_s": time_limit, "rho": dict(zip(ACTIONS, rho)),
            "step": step, "parameter_set": parameters, "fingerprint": fp}
    return write_grid(Path(out), label, Es, Eps, cells, meta)


def _time(t) -> str:
    return "" if t is None else f"{t:.1f}"


def grid_summary(label: str, cells: Sequence[ChoiceCell]) -> dict:
    """Shares of each answer in both images, split and co-selected cells."""
    n = len(cells)

    def share(image: str, answer: str) -> float:
        return sum(getattr(c, image).chosen == answer for c in cells) / n

    split = sum(not c.same_in_mirror for c in cells)
    return {"exposure": label, "cells": n,
            "share_E": share("shipped", "E"), "share_Ep": share("shipped", "Ep"), "share_none": share("shipped", "none"),
            "split_share": split / n,
            "share_E_mirrored": share("mirror", "E"), "share_Ep_mirrored": share("mirror", "Ep"),
            "share_none_mirrored": share("mirror", "none"),
            "split_cells": split,
            "co_selected_cells": sum(c.shipped.co_selected for c in cells),
            "co_selected_cells_mirror": sum(c.mirror.co_selected for c in cells),
            "co_selected_split_cells": sum(not c.same_in_mirror and (c.shipped.co_selected or c.mirror.co_selected)
                                           for c in cells)}


def write_grid(out: Path, label: str, Es, Eps, cells: Sequence[ChoiceCell], meta: dict) -> dict:
    """The grid's CSV (one row per cell, both images), its map (PNG) and summary (JSON)."""
    out.mkdir(parents=True, exist_ok=True)
    by_cell = {(c.setting.E, c.setting.Ep): c.chosen for c in cells}
    chosen = np.array([[by_cell[(E, Ep)] for E in Es] for Ep in Eps], dtype=object)
    csv_path = out / f"choice_{label}.csv"
    with atomic_path(csv_path) as tmp, open(tmp, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["E", "Ep", "chosen", "time_s", "seed", "exposure",
                    "chosen_mirror", "time_s_mirror", "co_selected", "co_selected_mirror"])
        for c in cells:
            s, m = c.shipped, c.mirror
            w.writerow([c.setting.E, c.setting.Ep, s.chosen, _time(s.time_s), c.setting.seed, label,
                        m.chosen, _time(m.time_s), int(s.co_selected), int(m.co_selected)])
    summary = {**grid_summary(label, cells), **meta}
    png = choice_map(Es, Eps, chosen, out / f"choice_{label}.png",
                     f"choice after exposure to {label}: E chosen in {summary['share_E']:.0%} of cells")
    meta_path = out / f"choice_{label}.json"
    write_text(meta_path, json.dumps(summary, indent=1) + "\n")
    summary["files"] = [str(csv_path), str(png), str(meta_path)]
    return summary
