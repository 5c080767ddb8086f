"""The record schema: what a trial gives (`TrialResult`, `ChoiceResult`), a sweep's record of
it (`TrialRecord`, one line of results.jsonl) and the check of such a line (`SCHEMA`,
`record_problem`). It imports nothing of the simulator; reading and appending the files that
hold records is `scenarios.store.result_files`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, fields
from typing import Any

from robot.param_values import is_real
from selection.actions import ACTIONS


def effect_names(channels) -> tuple[str, ...]:
    """What a trial's ``action_share`` names: every channel (names in channel order), then
    "none" (nothing took effect)."""
    return (*channels, "none")


#: The effect names of the packaged channel table.
EFFECT_NAMES = effect_names(ACTIONS)

#: Models of the experiment: NA (ρ frozen) and A (ρ adapts).
MODELS = {"NA": False, "A": True}


@dataclass(frozen=True)
class TrialResult:
    """One trial's outcome and everything needed to redo it (one line of results.jsonl,
    without the sweep's own fields). Fields named ``wall_*`` are wall-clock measurements:
    two runs of one seed give equal results apart from them (`without_wall_fields`).

    ``survived``: alive at the end of the trial's duration (E never reached 0);
    ``survival_time_s``: the time of death, else the time simulated; ``action_share``: the
    share of cycles in which each channel (and ``none``) took effect; ``period_counts`` /
    ``period_awake_s``: sightings (E, Ep) and waking time of every completed motivation
    period; ``final``: E, Ep, a_E, a_Ep, rho by channel and the pose at the end."""

    scenario: str
    scenario_file: str
    seed: int
    adaptive: bool
    selector: str
    parameter_set: str | None
    duration_s: float
    survived: bool
    survival_time_s: float
    ep_consumed: float
    ep_consumption_rate: float
    action_share: Mapping[str, float]
    cycles: int
    period_counts: list
    period_awake_s: list
    final: Mapping[str, Any]
    layout: Mapping[str, Any]
    start: Mapping[str, float]
    disabled: list
    parameters: Mapping[str, Any]
    wall_time_s: float
    wall_rtf: float
    #: how the selector selected (`scenarios.store.metrics.selection_stats`); None in records made before
    selection_stats: Mapping[str, Any] | None = None
    #: the process's numerics (`scenarios.core.portable.numerics`: "portable", "native" or "other") and the
    #: trace of the trial's path (`scenarios.store.trace`); None in records made before version 0.4.0
    numerics: str | None = None
    trace: Mapping[str, Any] | None = None
    #: the share of cycles whose move was refused (a kinematic drive's stalls, `robot.kinematic`);
    #: None for the wheeled drive
    stall_share: float | None = None

    def to_record(self) -> dict[str, Any]:
        """The JSON-able mapping written to results.jsonl and printed by ``--json``."""
        out = {f.name: getattr(self, f.name) for f in fields(self)}
        for name in ("selection_stats", "numerics", "trace", "stall_share"):  # records without them keep their form
            if out[name] is None:
                del out[name]
        return out

    @classmethod
    def from_record(cls, record: Mapping[str, Any]) -> TrialResult:
        """The result held in a record (a sweep's extra fields are ignored)."""
        return cls(**{f.name: record[f.name] for f in fields(cls) if f.name in record})


@dataclass(frozen=True)
class TrialRecord:
    """A finished trial of a sweep: which planned trial it is (condition, model, fingerprint),
    the project version that ran it, and its `TrialResult`. ``to_json`` is the line of
    results.jsonl (the result's fields at the top level, as `SCHEMA` reads them)."""

    condition: str
    model: str
    fingerprint: str
    version: str
    result: TrialResult

    def to_json(self) -> dict[str, Any]:
        return {
            "condition": self.condition,
            "model": self.model,
            "fingerprint": self.fingerprint,
            "version": self.version,
            **self.result.to_record(),
        }

    @classmethod
    def from_json(cls, record: Mapping[str, Any]) -> TrialRecord:
        """The typed record of a (schema-checked, `record_problem`) results.jsonl line."""
        return cls(
            record["condition"],
            record["model"],
            record["fingerprint"],
            record.get("version", ""),
            TrialResult.from_record(record),
        )


@dataclass(frozen=True)
class ChoiceResult:
    """One run of the behavioural choice test (Coninx et al. Fig. 6): the resource the robot
    reached first ("E", "Ep", or "none" at the time limit), when, and whether ApproachE and
    ApproachEp were ever active in the same cycle (``co_selected``)."""

    chosen: str
    time_s: float | None
    co_selected: bool
    cycles: int
    layout: Mapping[str, Any]
    wall_time_s: float


def without_wall_fields(result: Mapping[str, Any]) -> dict[str, Any]:
    """A record without its wall-clock fields: what two runs of one seed must agree on."""
    return {k: v for k, v in result.items() if not k.startswith("wall_")}


def _number(v: Any) -> bool:
    return is_real(v) and math.isfinite(v)


def _nonneg(v: Any) -> bool:
    return _number(v) and v >= 0


def _share_map(v: Any) -> bool:
    return isinstance(v, dict) and bool(v) and all(isinstance(k, str) and _nonneg(x) for k, x in v.items())


#: Field -> (what it must be, check). Every finished trial's record has at least these.
SCHEMA = {
    "fingerprint": ("a fingerprint string", lambda v: isinstance(v, str) and len(v) >= 8),
    "condition": ("a condition name", lambda v: isinstance(v, str) and bool(v)),
    "model": (f"one of {', '.join(MODELS)}", lambda v: v in MODELS),
    "seed": ("an integer >= 0", lambda v: isinstance(v, int) and not isinstance(v, bool) and v >= 0),
    "selector": ("a selector name", lambda v: isinstance(v, str) and bool(v)),
    "adaptive": ("true or false", lambda v: isinstance(v, bool)),
    "duration_s": ("a number > 0", lambda v: _number(v) and v > 0),
    "survived": ("true or false", lambda v: isinstance(v, bool)),
    "survival_time_s": ("a number >= 0", _nonneg),
    "ep_consumption_rate": ("a number >= 0", _nonneg),
    "action_share": ("a mapping of action names to shares", _share_map),
    "final": (
        "a mapping with a_E and a_Ep",
        lambda v: isinstance(v, dict) and _number(v.get("a_E")) and _number(v.get("a_Ep")),
    ),
}


def record_problem(record: Any) -> str | None:
    """What is wrong with a results.jsonl record (None if it is a complete trial record)."""
    if not isinstance(record, dict):
        return "not a JSON object"
    for key, (what, ok) in SCHEMA.items():
        if key not in record:
            return f"no {key!r}"
        if not ok(record[key]):
            return f"{key!r} is not {what}"
    if record["adaptive"] != MODELS[record["model"]]:
        return "'adaptive' contradicts 'model'"
    return None
