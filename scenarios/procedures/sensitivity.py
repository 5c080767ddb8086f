"""The sensitivity study's points (issue 9, item 4): one-at-a-time changes and Morris trajectories as a study plan.

Around a base parameter set: **one at a time** (OAT), every discrete option of `DISCRETE` set,
alone, to each of its other values (`oat_variants`); **Morris**, the continuous factors of
`scenarios.analysis.sensitivity.FACTORS` sampled on a grid of levels (SALib's
``morris.sample``; `morris_points`, `morris_variants`). Every point is a variant of a
`scenarios.procedures.study` plan (`plan_data`, written as ``OUT/plan.yaml`` by `write_plan`).
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import yaml

from selection.parameters import PRESETS

from .. import CONDITIONS
from ..analysis.sensitivity import FACTORS, morris_problem
from ..store.files import write_text

#: Discrete options and their values (section, key) -> values; the base's own value is skipped.
DISCRETE = {
    ("saliences", "sleep_input"): ("thresholded", "product"),
    ("motivation", "law"): ("linear", "log", "saturating"),
    ("motivation", "count"): ("appearances", "frames"),
    ("motivation", "normalise"): ("period", "waking_time"),
    ("motivation", "start_at_reference"): (False, True),
    ("arbitration", "idle"): ("stand_still", "wander"),
    ("arbitration", "blend"): ("sum", "mean", "most_disinhibited"),
}


def factor_changes(values: dict) -> dict:
    """The parameter changes {section: {key: value}} of one point of the factors."""
    changes: dict = {}
    for name, value in values.items():
        target, lo, hi, integer = FACTORS[name]
        section, key, *channels = target.split(".")
        value = int(round(value)) if integer else round(float(value), 6)
        if channels:
            changes.setdefault(section, {}).setdefault(key, {}).update({c: value for c in channels[0].split("+")})
        else:
            changes.setdefault(section, {})[key] = value
    return changes


def oat_variants(base: dict) -> dict:
    """{name: changes}: each discrete option alone at each value other than the base's."""
    out = {"base": {}}
    for (section, key), values in DISCRETE.items():
        for value in values:
            if base[section][key] != value:
                out[f"oat-{key}-{str(value).lower()}"] = {section: {key: value}}
    return out


def morris_points(trajectories: int, levels: int, seed: int = 1) -> np.ndarray:
    from SALib.sample import morris

    return morris.sample(morris_problem(), N=trajectories, num_levels=levels, seed=seed)


def most_points(trajectories: int, only: str | None = None) -> int:
    """An upper bound on the points a run has (before the base's values are known): every
    OAT value and the base, and trajectories x (factors + 1) Morris points."""
    oat = 1 + sum(len(values) for values in DISCRETE.values()) if only != "morris" else 0
    return oat + (trajectories * (len(FACTORS) + 1) if only != "oat" else 0)


def morris_variants(points: np.ndarray) -> dict:
    return {f"morris-{i:03d}": factor_changes(dict(zip(FACTORS, row))) for i, row in enumerate(points)}


#: The flags a sensitivity study makes its plan's keys from, named in messages about those keys.
PLAN_FLAGS = {"base": "--base", "seeds": "--seeds", "calibrate_seeds": "--calibrate-seeds"}


def plan_places(path: Path):
    """What a message about a key of the plan begins with: the flag it came from, else the plan file's key."""
    return lambda key: PLAN_FLAGS.get(key) or (f"{path}: {key}" if key else str(path))


def plan_data(base: str, seeds: str, calibrate_seeds: int, variants: dict) -> dict:
    """The study plan (`scenarios.study`) of the sensitivity study's points."""
    return {
        "base": base,
        "conditions": list(CONDITIONS),
        "seeds": seeds,
        "duration_s": 1800.0,
        "calibrate_seeds": calibrate_seeds,
        "choice": [],
        "note": "Written by scenarios.sensitivity: the one-at-a-time variants and the Morris points.",
        "variants": variants,
    }


def write_plan(out: Path, plan: dict) -> Path:
    """``OUT/plan.yaml``: the checked plan as a study plan of its own (its base a preset's
    name, or the file relative to OUT, as a plan's ``base:`` is read)."""
    base = plan["base"]
    name = base.stem if base.parent.resolve() == PRESETS.resolve() else os.path.relpath(base.resolve(), out.resolve())
    data = plan_data(name, ",".join(map(str, plan["seeds"])), plan["calibrate_seeds"], plan["variants"])
    return write_text(out / "plan.yaml", yaml.safe_dump(data, sort_keys=False))
