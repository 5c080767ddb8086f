"""Run the trials of a resource condition: seeds x model, in parallel, as sweep records."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from selection import load_parameters
from selection.motivation_params import MotivationParams
from selection.parameters import resolve_parameter_set

from ..store.results import TrialRecord, TrialResult, record_problem
from .runs import run_kept
from .sweep import run_one
from .sweep_plan import make_plan


def run_condition(
    condition: str,
    seeds: Sequence[int],
    model: str,
    duration: float | None = None,
    parameters: str | None = None,
    selector: str | None = None,
    workers: int | None = None,
    keep: Path | None = None,
    drive: str | None = None,
) -> list[TrialResult]:
    """The results of model ``model`` ("NA" or "A") in ``condition`` for each environment
    seed (in seed order), under the parameter set ``parameters``; ``selector`` and
    ``duration``: None for the scenario's own (`scenarios.procedures.sweep_plan.own_settings`). With ``keep``
    (a progress file, `scenarios.procedures.runs`), each finished trial is appended there as its
    sweep record, keyed by its trial fingerprint, and the trials already there are not run again.
    ``drive``: a drive model imposed on the condition's scenario (None: its own)."""
    keys = [
        k
        for k in make_plan([condition], list(seeds), selector, duration, parameters, drive=drive).keys
        if k.model == model
    ]
    records = run_kept(run_one, [(k.fingerprint, k) for k in keys], keep, lambda record: record, _record, workers)
    return [TrialRecord.from_json(r).result for r in records]


def _record(key: str, record: Any) -> dict:
    """A kept line's record, if it is a complete trial record of the trial ``key``."""
    problem = record_problem(record)
    if problem is not None or record["fingerprint"] != key:
        raise ValueError(problem or "another trial's record")
    return record


def motivation_of(parameters: str | None = None) -> MotivationParams:
    """The motivation parameters of a parameter set (None: the packaged defaults)."""
    return load_parameters(None if parameters is None else resolve_parameter_set(parameters)).motivation
