"""Run the trials of a resource condition: seeds x model, in parallel, as sweep records."""

from __future__ import annotations

from typing import Sequence

from selection import load_parameters
from selection.motivation import MotivationParams
from selection.parameters import resolve_parameter_set

from ..parallel import run_all
from ..results import TrialRecord, TrialResult
from ..sweep import make_plan, run_one


def run_condition(condition: str, seeds: Sequence[int], model: str, duration: float | None = None,
                  parameters: str | None = None, selector: str | None = None, workers: int | None = None
                  ) -> list[TrialResult]:
    """The results of model ``model`` ("NA" or "A") in ``condition`` for each environment
    seed (in seed order), under the parameter set ``parameters``; ``selector`` and
    ``duration``: None for the scenario's own (`scenarios.sweep.own_settings`)."""
    keys = [k for k in make_plan([condition], list(seeds), selector, duration, parameters).keys if k.model == model]
    return [TrialRecord.from_json(r).result for r in run_all(run_one, keys, workers)]


def motivation_of(parameters: str | None = None) -> MotivationParams:
    """The motivation parameters of a parameter set (None: the packaged defaults)."""
    return load_parameters(None if parameters is None else resolve_parameter_set(parameters)).motivation
