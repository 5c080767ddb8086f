"""A fitted setting's own reference availabilities (issue 20; results/fit/PLAN.md, amendment 1).

The adaptive motivation compares what the robot sees with a_ref_E and a_ref_Ep, "the values
measured in (1 E, 1 Ep) with the initial ρ, stored with the parameters" (survival-task.md,
Coninx et al. §2.2). They belong to the robot: a fitted robot, with its own camera range, speed
and wander, sees the reference world at its own rate, so its model A compares against a_ref
measured on it, the way `scenarios.calibrate` measured the default robot's (model NA in 1E1Ep,
`SEEDS` environments of 30 min, seeds 100000 and up: `scenarios.procedures.calibration`).

Model NA never reads them (rho stays at rho0), so the fit, its validation and the knife edges,
all NA, need none; the preset and the ten best settings' A columns do. `reference_of` measures
(cached by the calibration's fingerprint, which leaves a_ref out), and
`scenarios.procedures.fit_plan.parameter_set` writes the two values into a set;
`write_reference` stores the best setting's in ``OUT/reference.json``, which
`scenarios.procedures.fit_answer.write_preset` reads.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path

from ..core.errors import InputError
from ..store.files import write_text
from .calibration import REFERENCE_KEYS, measure, reference_text
from .fit_checks import completed, setting_file, study_of
from .fit_plan import FitPlan

SEEDS = 20  # as the default robot's: python -m scenarios.calibrate --seeds 20
NAME = "reference.json"


def reference_of(
    parameters: Path | str, workers: int | None, seeds: int = SEEDS, duration: float | None = None
) -> dict:
    """The reference availabilities of the robot ``parameters`` (a parameter-set file or name),
    measured as the calibration measures them (``seeds`` environments of ``duration`` s, None:
    the reference scenario's own 1800 s), each rounded as a parameter file holds it."""
    values = measure(seeds, duration, workers=workers, parameters=str(parameters))
    return {**values, **{key: float(reference_text(values[key])) for key in REFERENCE_KEYS}}


def write_reference(
    plan: FitPlan,
    out: Path,
    workers: int | None,
    command: Sequence[str],
    seeds: int = SEEDS,
    duration: float | None = None,
) -> list[Path]:
    """Measure the study's best setting's reference availabilities (`reference_of`) ->
    ``OUT/reference.json`` (the evaluation, the two values, what they were measured on, the command)."""
    best = completed(study_of(plan, out))[0]
    values = reference_of(setting_file(plan, out, best), workers, seeds, duration)
    data = {
        "evaluation": best.number,
        "values": best.params,
        **{key: values[key] for key in REFERENCE_KEYS},
        **{key: values[key] for key in ("periods", "sd_E", "sd_Ep", "seeds", "duration_s", "reference", "survived")},
        "calibration_fingerprint": values["fingerprint"],
        "command": list(command),
    }
    return [write_text(Path(out) / NAME, json.dumps(data, indent=1, sort_keys=True) + "\n")]


def read_reference(out: Path, evaluation: int) -> dict:
    """``OUT/reference.json``, which must be evaluation ``evaluation``'s; InputError otherwise."""
    path = Path(out) / NAME
    if not path.is_file():
        raise InputError(f"{path}: missing; --stage reference measures the best setting's a_ref first")
    data = json.loads(path.read_text())
    if data.get("evaluation") != evaluation:
        raise InputError(
            f"{path}: measured on evaluation {data.get('evaluation')}, but the best is evaluation "
            f"{evaluation}; run --stage reference again"
        )
    return data
