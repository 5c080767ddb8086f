"""The behavioural choice test (Coninx et al., Figs. 5-6).

    python -m scenarios.choice_test --E 0.4 --Ep 0.7 [--exposure 1E1Ep|4E1Ep|1E4Ep] [--rho FILE]
        [--seed 0] [--selector cbg] [--time-limit 60] [--json]
    python -m scenarios.choice_test --grid --exposure 4E1Ep [--step 0.1] [--out results/choice]

The robot stands in the choice arena (``scenarios/layouts/choice.yaml``) facing one E and
one Ep resource at equal distance, with its inner state set to (E, Ep) and its rho set to
the values reached after exposure to a condition (``--exposure``; see
`scenarios.exposure`), or read from a file (``--rho``), or the initial rho0 (neither),
and then frozen. It runs until it is on one resource (blob width 45 degrees) or until the
time limit: the resource it is on is its choice ("none" at the limit). ``--grid`` runs
every (E, Ep) cell of a grid and writes the Fig. 6 style map (PNG) and its data (CSV).

Every cell is run twice: in the arena as shipped (E on the left) and in its mirror image
(`robot.scenario.mirrored`: E on the right). The chosen resource type is what counts; a
cell whose two answers differ is "split", and the grid summary reports the share of split
cells (``split_share``) and the E share of the mirrored map (``share_E_mirrored``). Each
run also reports ``co_selected``: whether ApproachE and ApproachEp were ever active in the
same cycle (their summed commands then nearly cancel and the side can decide).
"""

from __future__ import annotations

import csv
import json
import math
import os
import tempfile
from pathlib import Path
from typing import Sequence

import numpy as np

from robot.scenario import load_scenario, mirrored
from selection import ACTIONS, SELECTORS

from . import LAYOUTS
from .cli import ArgumentParser, UsageError, check_duration, check_output, check_parameters, run
from . import CONDITIONS
from .exposure import load_rho_file, rho_for
from .cache import read_cached
from .files import atomic_path, write_text
from .fingerprint import digest
from .parallel import run_all
from .recorder import load_recording
from .sweep import condition_settings
from .trial import TrialConfig, run_trial

ARENA = LAYOUTS / "choice.yaml"


_APPROACH = (ACTIONS.index("ApproachE"), ACTIONS.index("ApproachEp"))


def choice_arena(mirror: bool = False):
    """The choice arena, or its mirror image (E on the right) with ``mirror``."""
    scenario = load_scenario(ARENA)
    return mirrored(scenario) if mirror else scenario


def run_cell(E: float, Ep: float, rho: Sequence[float], seed: int = 0, selector: str = "cbg",
             time_limit: float = 60.0, mirror: bool = False, parameters: str | None = None) -> dict:
    """One cell: which resource the robot reaches first from (E, Ep) with frozen ``rho``, in
    the arena or (``mirror``) its mirror image. ``co_selected``: ApproachE and ApproachEp
    were both active in at least one cycle (read from a temporary recording)."""
    fd, tmp = tempfile.mkstemp(suffix=".npz", prefix="choice-cell-")
    os.close(fd)
    try:
        result = run_trial(TrialConfig(choice_arena(mirror), seed=seed, selector=selector, duration_s=time_limit,
                                       E=E, Ep=Ep, rho=list(rho), stop_on_resource=True, record=tmp,
                                       parameters=parameters))
        active = load_recording(tmp)["active"]
    finally:
        try:
            os.unlink(tmp)
        except OSError:
            pass
    co_selected = bool(active.size and np.any(active[:, _APPROACH[0]] & active[:, _APPROACH[1]]))
    return {"chosen": result["chosen"], "time_s": result["time_s"], "co_selected": co_selected,
            "mirror": bool(mirror), "E": E, "Ep": Ep, "seed": seed,
            "selector": selector, "parameter_set": parameters, "rho": dict(zip(ACTIONS, map(float, rho))),
            "time_limit_s": time_limit,
            "cycles": result["cycles"], "wall_time_s": result["wall_time_s"],
            "layout": result["layout"]}


def run_cell_both(E: float, Ep: float, rho: Sequence[float], seed: int = 0, selector: str = "cbg",
                  time_limit: float = 60.0, parameters: str | None = None) -> dict:
    """The cell in the arena, with ``mirror`` = {chosen, time_s, co_selected} of the mirror
    image and ``same_in_mirror`` (the same resource type chosen in both)."""
    cell = run_cell(E, Ep, rho, seed, selector, time_limit, parameters=parameters)
    other = run_cell(E, Ep, rho, seed, selector, time_limit, mirror=True, parameters=parameters)
    return _merge(cell, other)


def _merge(cell: dict, other: dict) -> dict:
    out = {k: v for k, v in cell.items() if k != "mirror"}
    out["mirror"] = {"chosen": other["chosen"], "time_s": other["time_s"], "co_selected": other["co_selected"]}
    out["same_in_mirror"] = cell["chosen"] == other["chosen"]
    return out


def _cell(args) -> dict:
    cell = run_cell(*args)
    cell.pop("layout", None)
    return cell


def grid_values(step: float) -> list[float]:
    n = int(round(1.0 / step))
    return [round(k * step, 10) for k in range(1, n)]


def run_grid(rho: Sequence[float], step: float, seed: int, selector: str, time_limit: float,
             workers: int | None = None, parameters: str | None = None) -> tuple[list[float], list[float], list[dict]]:
    """Every cell in both images: each cell as `run_cell_both` gives it (without layout)."""
    Es = Eps = grid_values(step)
    jobs = [(E, Ep, list(rho), seed, selector, time_limit, mirror, parameters)
            for Ep in Eps for E in Es for mirror in (False, True)]
    runs = run_all(_cell, jobs, workers)
    return Es, Eps, [_merge(runs[i], runs[i + 1]) for i in range(0, len(runs), 2)]


def grid_fingerprint(rho: Sequence[float], step: float, seed: int, selector: str, time_limit: float,
                     parameters: str | None = None) -> str:
    """Digest of everything that decides a choice map: the arena, every parameter (see
    `scenarios.sweep.condition_settings`), the frozen rho, the grid step, seed and time limit;
    ``"mirrored": True`` since every cell is run in both images, so a map made before that
    (one image only) is never reused as a mirrored one."""
    return digest({"kind": "choice-grid",
                   "arena": condition_settings(load_scenario(ARENA), selector, time_limit, parameters),
                   "rho": [float(v) for v in rho], "step": float(step), "seed": int(seed), "mirrored": True})


def _files(out: Path, label: str) -> list[Path]:
    return [out / f"choice_{label}.{ext}" for ext in ("csv", "png", "json")]


def choice_grid(out: Path, label: str, rho: Sequence[float], step: float = 0.1, seed: int = 0,
                selector: str = "cbg", time_limit: float = 60.0, workers: int | None = None,
                reuse: bool = True, parameters: str | None = None) -> dict:
    """Run the grid for ``rho`` and write its map (PNG), data (CSV) and summary (JSON) into
    ``out`` as ``choice_<label>.*``; return the summary (shares of each choice, files).

    With ``reuse``, a map already in ``out`` whose fingerprint matches is returned as it is
    (``"reused": True``) instead of being run again."""
    fp = grid_fingerprint(rho, step, seed, selector, time_limit, parameters)
    csv_path, png, meta_path = _files(Path(out), label)
    if reuse and csv_path.exists() and png.exists():
        summary = read_cached(meta_path, fp)
        if summary is not None:
            return {**summary, "reused": True, "files": [str(p) for p in (csv_path, png, meta_path)]}
    Es, Eps, cells = run_grid(rho, step, seed, selector, time_limit, workers, parameters)
    meta = {"seed": seed, "selector": selector, "time_limit_s": time_limit, "rho": dict(zip(ACTIONS, rho)),
            "step": step, "parameter_set": parameters, "fingerprint": fp}
    return write_grid(out, label, Es, Eps, cells, meta)


def _time(t) -> str:
    return "" if t is None else f"{t:.1f}"


def write_grid(out: Path, label: str, Es, Eps, cells: list[dict], meta: dict) -> dict:
    from .figures import choice_map

    out.mkdir(parents=True, exist_ok=True)
    by_cell = {(c["E"], c["Ep"]): c["chosen"] for c in cells}
    chosen = np.array([[by_cell[(E, Ep)] for E in Es] for Ep in Eps], dtype=object)
    csv_path = out / f"choice_{label}.csv"
    with atomic_path(csv_path) as tmp, open(tmp, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["E", "Ep", "chosen", "time_s", "seed", "exposure",
                    "chosen_mirror", "time_s_mirror", "co_selected", "co_selected_mirror"])
        for c in cells:
            m = c["mirror"]
            w.writerow([c["E"], c["Ep"], c["chosen"], _time(c["time_s"]), c["seed"], label,
                        m["chosen"], _time(m["time_s"]), int(c["co_selected"]), int(m["co_selected"])])
    n = len(cells)
    split = sum(c["chosen"] != c["mirror"]["chosen"] for c in cells)
    summary = {"exposure": label, "cells": n,
               "share_E": sum(c["chosen"] == "E" for c in cells) / n,
               "share_Ep": sum(c["chosen"] == "Ep" for c in cells) / n,
               "share_none": sum(c["chosen"] == "none" for c in cells) / n,
               "split_share": split / n,
               "share_E_mirrored": sum(c["mirror"]["chosen"] == "E" for c in cells) / n,
               "share_Ep_mirrored": sum(c["mirror"]["chosen"] == "Ep" for c in cells) / n,
               "share_none_mirrored": sum(c["mirror"]["chosen"] == "none" for c in cells) / n,
               "split_cells": split,
               "co_selected_cells": sum(bool(c["co_selected"]) for c in cells),
               "co_selected_cells_mirror": sum(bool(c["mirror"]["co_selected"]) for c in cells),
               "co_selected_split_cells": sum(c["chosen"] != c["mirror"]["chosen"]
                                              and (c["co_selected"] or c["mirror"]["co_selected"]) for c in cells),
               **meta}
    png = choice_map(Es, Eps, chosen, out / f"choice_{label}.png",
                     f"choice after exposure to {label}: E chosen in {summary['share_E']:.0%} of cells")
    meta_path = out / f"choice_{label}.json"
    write_text(meta_path, json.dumps(summary, indent=1) + "\n")
    summary["files"] = [str(csv_path), str(png), str(meta_path)]
    return summary


def main(argv: Sequence[str] | None = None) -> int:
    parser = ArgumentParser(prog="python -m scenarios.choice_test", description=__doc__.splitlines()[0])
    parser.add_argument("--E", type=float, default=None, help="initial E in [0, 1]")
    parser.add_argument("--Ep", type=float, default=None, help="initial Ep in [0, 1]")
    parser.add_argument("--exposure", default=None, help=f"rho adapted to a condition: {', '.join(CONDITIONS)}")
    parser.add_argument("--rho", default=None, help="JSON file with rho (overrides --exposure)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--selector", default="cbg", choices=sorted(SELECTORS))
    parser.add_argument("--time-limit", type=float, default=None, help="s (default: the arena's duration)")
    parser.add_argument("--grid", action="store_true", help="run the whole E x Ep grid")
    parser.add_argument("--step", type=float, default=0.1, help="grid step (default 0.1: 9 x 9 cells)")
    parser.add_argument("--out", default="results/choice", help="grid output folder")
    parser.add_argument("--workers", type=int, default=None)
    parser.add_argument("--parameters", default=None, metavar="PRESET|FILE",
                        help="parameter set (a preset name or a YAML file); the exposure is that of this set")
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args(argv)
    check_parameters(args.parameters)

    if args.grid:
        if args.E is not None or args.Ep is not None:
            raise UsageError("--grid runs every (E, Ep) cell: give no --E / --Ep with it")
        if not (0.0 < args.step <= 0.5) or abs(1.0 / args.step - round(1.0 / args.step)) > 1e-9:
            raise UsageError(f"--step: must divide 1 into whole steps, e.g. 0.1, 0.2, 0.25 (got {args.step})")
    else:
        for name in ("E", "Ep"):
            value = getattr(args, name)
            if value is None:
                raise UsageError(f"--{name}: required (a number in [0, 1]), or use --grid")
            if not (math.isfinite(value) and 0.0 <= value <= 1.0):
                raise UsageError(f"--{name}: must be a number in [0, 1] (got {value})")
    if args.seed < 0:
        raise UsageError(f"--seed: must be an integer >= 0 (got {args.seed})")
    check_duration(args.time_limit, "--time-limit")
    if args.grid:
        check_output(args.out, "--out", folder=True)
    arena = load_scenario(ARENA)
    time_limit = arena.duration_s if args.time_limit is None else args.time_limit
    if args.rho is not None:
        rho, label = load_rho_file(args.rho), Path(args.rho).stem
    else:
        label = args.exposure or "rho0"
        rho = rho_for(label, args.parameters)

    if args.grid:
        summary = choice_grid(Path(args.out), label, rho, args.step, args.seed, args.selector, time_limit,
                              args.workers, parameters=args.parameters)
        if args.json:
            print(json.dumps(summary))
        else:
            print(f"exposure {label}: E chosen in {summary['share_E']:.0%} of {summary['cells']} cells, "
                  f"Ep in {summary['share_Ep']:.0%}, none in {summary['share_none']:.0%}; mirrored arena: "
                  f"E in {summary['share_E_mirrored']:.0%}; answers differ in {summary['split_share']:.0%} "
                  f"of cells")
            for f in summary["files"]:
                print(f"  {f}")
        return 0

    cell = run_cell_both(args.E, args.Ep, rho, args.seed, args.selector, time_limit, args.parameters)
    cell.pop("layout", None)
    cell["exposure"] = label
    if args.json:
        print(json.dumps(cell))
        return 0
    m = cell["mirror"]
    where = {(True, True): "co-selected", (True, False): "co-selected (in the shipped arena only)",
             (False, True): "co-selected (in the mirrored arena only)", (False, False): "never co-selected"}
    print(f"E={args.E:g}, Ep={args.Ep:g}, rho {label}: {_answer(cell, time_limit, 'chose ')} "
          f"(mirrored arena: {_answer(m, time_limit)}; "
          f"{'same answer' if cell['same_in_mirror'] else 'DIFFERENT answer'}; "
          f"the two approaches were {where[(cell['co_selected'], m['co_selected'])]})")
    return 0


def _answer(run: dict, time_limit: float, verb: str = "") -> str:
    if run["chosen"] == "none":
        return f"no resource reached within {time_limit:g} s"
    return f"{verb}{run['chosen']} after {run['time_s']:.1f} s"


if __name__ == "__main__":
    run(main)
