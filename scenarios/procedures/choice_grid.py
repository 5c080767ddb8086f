"""The E x Ep grid of the choice test (`scenarios.procedures.choice`): every cell of the grid
in both images, the grid's fingerprint, and its files in ``out``: ``choice_<label>.csv`` (one
row per cell), ``.png`` (the map) and ``.json`` (the summary).

A grid keeps each finished run as it finishes (`progress_file`, `scenarios.procedures.runs`)
and resumes from them; its summary carries its fingerprint and, when made for an experiment,
that experiment's key (`scenarios.analysis.choice_maps.choice_key`), so that a report uses its own
maps only.
"""

from __future__ import annotations

import csv
import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import asdict
from pathlib import Path
from typing import Any

import numpy as np

from robot.param_values import is_real
from robot.scenario_files import load_scenario

from ..analysis.figures import choice_map
from ..cycle.settings import resolve, scenario_channels
from ..store.cache import read_cached
from ..store.files import atomic_path, repository_name, write_text
from ..store.fingerprint import digest
from ..store.results import ChoiceResult
from .choice import ANSWERS, ARENA, CellSetting, ChoiceCell, arena_rho, run_choice
from .runs import discard, run_kept
from .sweep_plan import run_settings


def _run(job: tuple[CellSetting, bool]) -> ChoiceResult:
    return run_choice(*job)


def grid_values(step: float) -> list[float]:
    n = int(round(1.0 / step))
    return [round(k * step, 10) for k in range(1, n)]


def run_key(grid: str, E: float, Ep: float, mirror: bool) -> str:
    """The key of one run of the grid whose fingerprint is ``grid`` (`scenarios.procedures.runs`)."""
    return digest({"grid": grid, "E": float(E), "Ep": float(Ep), "mirror": bool(mirror)})


def _encode(result: ChoiceResult) -> dict:
    return asdict(result)


def _decode(key: str, data: Any) -> ChoiceResult:
    """A kept run's result, checked field by field (ValueError if it is not one)."""
    result = ChoiceResult(**data)  # TypeError on missing or unknown fields
    ok = (
        result.chosen in ANSWERS
        and isinstance(result.co_selected, bool)
        and isinstance(result.cycles, int)
        and not isinstance(result.cycles, bool)
        and result.cycles >= 0
        and (result.time_s is None or (is_real(result.time_s) and math.isfinite(result.time_s)))
        and isinstance(result.layout, dict)
        and is_real(result.wall_time_s)
    )
    if not ok or (result.chosen == "none") != (result.time_s is None):
        raise ValueError("not a choice run")
    return result


def run_grid(
    rho: Mapping[str, float],
    step: float,
    seed: int,
    selector: str,
    time_limit: float,
    workers: int | None = None,
    parameters: str | None = None,
    arena: str | Path = ARENA,
    keep: Path | None = None,
    drive: str | None = None,
) -> tuple[list[float], list[float], list[ChoiceCell]]:
    """Every cell of the grid, each in both images (runs spread over ``workers`` processes).
    With ``keep`` (a progress file), each finished run is appended there as it finishes and
    the runs already there are not run again (`scenarios.procedures.runs`)."""
    Es = Eps = grid_values(step)
    settings = [
        CellSetting(E, Ep, rho, seed, selector, time_limit, parameters, str(arena), drive) for Ep in Eps for E in Es
    ]
    fp = grid_fingerprint(rho, step, seed, selector, time_limit, parameters, arena, drive)
    jobs = [(run_key(fp, s.E, s.Ep, mirror), (s, mirror)) for s in settings for mirror in (False, True)]
    runs = run_kept(_run, jobs, keep, _encode, _decode, workers)
    return Es, Eps, [ChoiceCell(s, runs[2 * i], runs[2 * i + 1]) for i, s in enumerate(settings)]


def grid_fingerprint(
    rho: Mapping[str, float],
    step: float,
    seed: int,
    selector: str,
    time_limit: float,
    parameters: str | None = None,
    arena: str | Path = ARENA,
    drive: str | None = None,
) -> str:
    """Digest of everything that decides a choice map: the arena (its channel table included),
    every parameter (see `scenarios.cycle.settings.Settings.content`), the frozen rho (in the arena's
    channel order, taken by name), the grid step, seed and time limit; ``"mirrored": True``
    since every cell is run in both images, so a map made before that (one image only) is
    never reused as a mirrored one. ``drive``: a drive model imposed on the arena (its body
    settings then differ; None: the arena's own)."""
    scenario = load_scenario(arena)
    values = scenario_channels(scenario).by_name(rho, "rho")
    return digest(
        {
            "kind": "choice-grid",
            "arena": resolve(scenario, parameters, selector, time_limit, drive).content(),
            "rho": [float(v) for v in values],
            "step": float(step),
            "seed": int(seed),
            "mirrored": True,
        }
    )


def _files(out: Path, label: str) -> list[Path]:
    return [out / f"choice_{label}.{ext}" for ext in ("csv", "png", "json")]


def progress_file(out: Path, label: str, fp: str) -> Path:
    """Where the finished runs of a grid being run are kept (removed once its map is written)."""
    return Path(out) / f"choice_{label}.{fp}.runs.jsonl"


def choice_grid(
    out: Path,
    label: str,
    rho: Mapping[str, float],
    step: float = 0.1,
    seed: int = 0,
    selector: str | None = None,
    time_limit: float | None = None,
    workers: int | None = None,
    reuse: bool = True,
    parameters: str | None = None,
    arena: str | Path = ARENA,
    experiment: str | None = None,
    drive: str | None = None,
) -> dict:
    """Run the grid for ``rho`` (by channel name, `arena_rho`) and write its map (PNG), data
    (CSV) and summary (JSON) into ``out`` as ``choice_<label>.*``; return the summary (shares
    of each choice, files). ``selector`` and ``time_limit``: None for the arena's own
    ``selector:`` (else cbg) and ``duration_s:`` (`scenarios.procedures.sweep_plan.run_settings`).
    ``experiment``: the key of the experiment the map is made for (`scenarios.analysis.choice_maps.choice_key`),
    stored in the summary so that its report uses the map and no other.

    With ``reuse``, a map already in ``out`` whose fingerprint matches is returned as it is
    (``"reused": True``) instead of being run again, and a grid interrupted before its map was
    written resumes from its finished runs (`progress_file`)."""
    selector, time_limit = run_settings({str(arena): load_scenario(arena)}, selector, time_limit)
    rho = arena_rho(rho, arena, f"rho {label}")
    fp = grid_fingerprint(rho, step, seed, selector, time_limit, parameters, arena, drive)
    csv_path, png, meta_path = _files(Path(out), label)
    files = [str(p) for p in (csv_path, png, meta_path)]
    if reuse and csv_path.exists() and png.exists():
        summary = read_cached(meta_path, fp)
        if summary is not None:
            if experiment is not None and summary.get("experiment") != experiment:
                summary["experiment"] = experiment  # the same map (same fingerprint), now made for this experiment
                write_text(meta_path, json.dumps(summary, indent=1) + "\n")
            return {**summary, "reused": True, "files": files}
    keep = progress_file(Path(out), label, fp) if reuse else None
    Es, Eps, cells = run_grid(rho, step, seed, selector, time_limit, workers, parameters, arena, keep=keep, drive=drive)
    meta = {
        "seed": seed,
        "selector": selector,
        "time_limit_s": time_limit,
        "rho": rho,
        "step": step,
        "parameter_set": parameters,
        "fingerprint": fp,
    }
    if Path(arena) != ARENA:
        meta["arena"] = repository_name(arena)
    if experiment is not None:
        meta["experiment"] = experiment
    if drive is not None:
        meta["drive"] = drive
    summary = write_grid(Path(out), label, Es, Eps, cells, meta)
    discard(keep)
    return summary


def _time(t) -> str:
    return "" if t is None else f"{t:.1f}"


def grid_summary(label: str, cells: Sequence[ChoiceCell]) -> dict:
    """Shares of each answer in both images, split and co-selected cells."""
    n = len(cells)

    def share(image: str, answer: str) -> float:
        return sum(getattr(c, image).chosen == answer for c in cells) / n

    split = sum(not c.same_in_mirror for c in cells)
    return {
        "exposure": label,
        "cells": n,
        "share_E": share("shipped", "E"),
        "share_Ep": share("shipped", "Ep"),
        "share_none": share("shipped", "none"),
        "split_share": split / n,
        "share_E_mirrored": share("mirror", "E"),
        "share_Ep_mirrored": share("mirror", "Ep"),
        "share_none_mirrored": share("mirror", "none"),
        "split_cells": split,
        "co_selected_cells": sum(c.shipped.co_selected for c in cells),
        "co_selected_cells_mirror": sum(c.mirror.co_selected for c in cells),
        "co_selected_split_cells": sum(
            not c.same_in_mirror and (c.shipped.co_selected or c.mirror.co_selected) for c in cells
        ),
    }


def write_grid(out: Path, label: str, Es, Eps, cells: Sequence[ChoiceCell], meta: dict) -> dict:
    """The grid's CSV (one row per cell, both images), its map (PNG) and summary (JSON)."""
    out.mkdir(parents=True, exist_ok=True)
    by_cell = {(c.setting.E, c.setting.Ep): c.chosen for c in cells}
    chosen = np.array([[by_cell[(E, Ep)] for E in Es] for Ep in Eps], dtype=object)
    csv_path = out / f"choice_{label}.csv"
    with atomic_path(csv_path) as tmp, open(tmp, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(
            [
                "E",
                "Ep",
                "chosen",
                "time_s",
                "seed",
                "exposure",
                "chosen_mirror",
                "time_s_mirror",
                "co_selected",
                "co_selected_mirror",
            ]
        )
        for c in cells:
            s, m = c.shipped, c.mirror
            w.writerow(
                [
                    c.setting.E,
                    c.setting.Ep,
                    s.chosen,
                    _time(s.time_s),
                    c.setting.seed,
                    label,
                    m.chosen,
                    _time(m.time_s),
                    int(s.co_selected),
                    int(m.co_selected),
                ]
            )
    summary = {**grid_summary(label, cells), **meta}
    png = choice_map(
        Es,
        Eps,
        chosen,
        out / f"choice_{label}.png",
        f"choice after exposure to {label}: E chosen in {summary['share_E']:.0%} of cells",
    )
    meta_path = out / f"choice_{label}.json"
    write_text(meta_path, json.dumps(summary, indent=1) + "\n")
    summary["files"] = [str(csv_path), str(png), str(meta_path)]
    return summary
