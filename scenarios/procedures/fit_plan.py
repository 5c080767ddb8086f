"""A fit's plan (issue 20): the plan file read and checked, and the files one evaluation writes.

The plan file (YAML) names the conditions, the exploration seeds, the trial length, the number
of evaluations, the sampler's seed and start-up trials, the knobs (each a range over one or more
declared keys of a scenario file, ``body.``, ``behaviour.`` or ``selection.``, or a set of
choices), the targets (the paper's NA column) and the floors of the sampling errors
(results/fit/PLAN.md explains each). `read_plan` checks it: a bad plan is a `PlanError`, one
line naming the file and the key. An evaluation's values become, per condition, a scenario
file that ``extends:`` the shipped layout (`evaluation_files`), and the best ones a parameter
set (`parameter_set_text`, ``--parameters``).
"""

from __future__ import annotations

import math
import os
import tempfile
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from robot import strict_yaml
from robot.errors import ScenarioError
from robot.param_values import ParameterError
from robot.scenario_files import load_scenario

from .. import LAYOUTS
from ..core.errors import InputError
from ..core.seeding import parse_seeds
from ..cycle.settings import resolve
from ..store.files import write_text
from ..store.fingerprint import digest
from .calibration import REFERENCE_KEYS

ROOTS = ("body", "behaviour", "selection")


TARGET_KEYS = ("survivors", "T", "C_Ep", "sleep")


PLAN_KEYS = (
    "name",
    "conditions",
    "seeds",
    "duration_s",
    "evaluations",
    "sampler",
    "knobs",
    "targets",
    "paper_n",
    "floors",
)


class PlanError(InputError):
    """A plan file that cannot be used: one line naming the file and the key."""


@dataclass(frozen=True)
class Knob:
    """One searched value: a float range (``low``, ``high``, ``log``) or ``choices``, written to
    every key of ``keys`` (key -> factor: the value times the factor, for a float knob)."""

    name: str
    keys: Mapping[str, float]
    low: float | None = None
    high: float | None = None
    log: bool = False
    choices: tuple | None = None

    def suggest(self, trial) -> Any:
        if self.choices is not None:
            return trial.suggest_categorical(self.name, list(self.choices))
        return trial.suggest_float(self.name, self.low, self.high, log=self.log)

    def writes(self, value) -> dict[str, Any]:
        """Dotted key -> the value it gets."""
        if self.choices is not None:
            return dict.fromkeys(self.keys, value)
        return {key: value * factor for key, factor in self.keys.items()}


@dataclass(frozen=True)
class FitPlan:
    source: str
    data: Mapping[str, Any]
    conditions: tuple[str, ...]
    seeds: tuple[int, ...]
    duration_s: float
    evaluations: int
    sampler_seed: int
    startup: int
    knobs: tuple[Knob, ...]
    targets: Mapping[str, Mapping[str, float]]
    paper_n: int
    floors: Mapping[str, float]

    @property
    def study_name(self) -> str:
        return f"{self.data.get('name', 'fit')}-{digest(self.data)}"


def _fail(source: str, key: str, detail: str) -> PlanError:
    return PlanError(f"{source}: {key}: {detail}")


def _number(source: str, key: str, value: Any, lo: float, hi: float, integer: bool = False) -> float:
    ok = isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)
    if not ok or not lo <= value <= hi or (integer and value != int(value)):
        kind = "an integer" if integer else "a number"
        raise _fail(source, key, f"must be {kind} in [{lo:g}, {hi:g}], got {value!r}")
    return int(value) if integer else float(value)


def read_plan(path: str | Path) -> FitPlan:
    """The plan in ``path``, checked (PlanError: one line naming the file and the key)."""
    source = str(path)
    try:
        data = strict_yaml.load(strict_yaml.read_text(Path(path)))
    except FileNotFoundError:
        raise PlanError(f"{source}: no such file") from None
    except Exception as err:  # YAML, encoding, size: one line
        raise PlanError(f"{source}: cannot be read ({' '.join(str(err).split())[:160]})") from None
    if not isinstance(data, dict):
        raise PlanError(f"{source}: the top level must be a mapping with keys {', '.join(PLAN_KEYS)}")
    unknown = [k for k in data if k not in PLAN_KEYS]
    if unknown:
        raise _fail(source, str(unknown[0]), f"unknown key; allowed: {', '.join(PLAN_KEYS)}")
    for key in ("conditions", "seeds", "knobs", "targets"):
        if key not in data:
            raise _fail(source, key, "missing")
    conditions = data["conditions"]
    if not isinstance(conditions, list) or not conditions or not all(isinstance(c, str) for c in conditions):
        raise _fail(source, "conditions", "must be a list of shipped scenario names")
    for c in conditions:
        if not (LAYOUTS / f"{c}.yaml").is_file():
            raise _fail(source, "conditions", f"{c!r} is not a shipped scenario")
    seeds_value = data["seeds"]
    try:
        seeds = parse_seeds([seeds_value] if isinstance(seeds_value, (str, int)) else list(seeds_value), "seeds")
    except (InputError, TypeError) as err:
        raise _fail(source, "seeds", str(err).removeprefix("seeds: ")) from None
    if any(s < 1000 for s in seeds):
        raise _fail(source, "seeds", "a fit uses exploration seeds only (1000 and up), never the reported 0-49")
    knobs = []
    if not isinstance(data["knobs"], dict) or not data["knobs"]:
        raise _fail(source, "knobs", "must map knob names to {keys, low, high[, log]} or {keys, choices}")
    for name, spec in data["knobs"].items():
        where = f"knobs.{name}"
        if not isinstance(spec, dict) or "keys" not in spec:
            raise _fail(source, where, "must be a mapping with keys (and low, high or choices)")
        keys = spec["keys"]
        keys = dict.fromkeys(keys, 1.0) if isinstance(keys, list) else keys
        if not isinstance(keys, dict) or not keys:
            raise _fail(source, f"{where}.keys", "must be a list of dotted keys or a mapping key -> factor")
        for key, factor in keys.items():
            if not isinstance(key, str) or key.split(".")[0] not in ROOTS or "." not in key:
                raise _fail(source, f"{where}.keys", f"{key!r}: a dotted key under {', '.join(ROOTS)}")
            _number(source, f"{where}.keys.{key}", factor, -1e6, 1e6)
        if "choices" in spec:
            choices = spec["choices"]
            if not isinstance(choices, list) or not choices:
                raise _fail(source, f"{where}.choices", "must be a non-empty list")
            knobs.append(Knob(str(name), keys, choices=tuple(choices)))
        else:
            low = _number(source, f"{where}.low", spec.get("low"), -1e6, 1e6)
            high = _number(source, f"{where}.high", spec.get("high"), low, 1e6)
            if spec.get("log", False) and low <= 0:
                raise _fail(source, f"{where}.low", "must be > 0 for a log range")
            knobs.append(Knob(str(name), keys, low, high, bool(spec.get("log", False))))
    targets = data["targets"]
    if not isinstance(targets, dict) or set(targets) - set(conditions) or not targets:
        raise _fail(source, "targets", "must map conditions of the plan to {survivors, T, C_Ep[, sleep]}")
    paper_n = _number(source, "paper_n", data.get("paper_n", 50), 1, 10_000, integer=True)
    for c, t in targets.items():
        if not isinstance(t, dict) or not t or set(t) - set(TARGET_KEYS):
            raise _fail(source, f"targets.{c}", f"allowed keys: {', '.join(TARGET_KEYS)}")
        for key, value in t.items():
            hi = {"survivors": paper_n, "T": 86_400.0, "C_Ep": 1.0, "sleep": 1.0}[key]
            _number(source, f"targets.{c}.{key}", value, 0.0, hi, integer=key == "survivors")
    floors = {"T": 60.0, "C_Ep": 0.0002, "sleep": 0.02}
    given = data.get("floors") or {}
    if not isinstance(given, dict) or set(given) - set(floors):
        raise _fail(source, "floors", f"must map some of {', '.join(floors)} to numbers > 0")
    for key, value in given.items():
        floors[key] = _number(source, f"floors.{key}", value, 1e-12, 1e6)
    sampler = data.get("sampler") or {}
    if not isinstance(sampler, dict) or set(sampler) - {"seed", "startup"}:
        raise _fail(source, "sampler", "must be a mapping with seed and startup")
    plan = FitPlan(
        source,
        data,
        tuple(conditions),
        tuple(seeds),
        _number(source, "duration_s", data.get("duration_s", 1800.0), 1.0, 86_400.0),
        _number(source, "evaluations", data.get("evaluations", 60), 1, 10_000, integer=True),
        _number(source, "sampler.seed", sampler.get("seed", 0), 0, 2**31, integer=True),
        _number(source, "sampler.startup", sampler.get("startup", 10), 0, 10_000, integer=True),
        tuple(knobs),
        targets,
        paper_n,
        floors,
    )
    for knob in plan.knobs:  # every value the knobs write must be one a scenario takes
        for value in knob.choices if knob.choices is not None else (knob.low, knob.high):
            check_overrides(plan, overrides(knob.writes(value)), f"knobs.{knob.name}")
    return plan


def overrides(values: Mapping[str, Any]) -> dict:
    """Nested scenario mappings from dotted keys (``body.senses.camera.far`` -> ...)."""
    out: dict = {}
    for key, value in values.items():
        node = out
        *parents, leaf = key.split(".")
        for p in parents:
            node = node.setdefault(p, {})
        node[leaf] = value
    return out


def check_overrides(plan: FitPlan, data: dict, where: str) -> None:
    """Refuse (PlanError) overrides that a scenario of the plan does not take: each condition's
    file extended with them, as an evaluation writes it, is loaded and its selection resolved."""
    with tempfile.TemporaryDirectory(prefix="fit-check-") as tmp:
        for c in plan.conditions:
            path = Path(tmp) / f"{c}.yaml"
            path.write_text(evaluation_text(c, Path(tmp), data))
            try:
                resolve(load_scenario(path))  # every value of the extended file checked
            except (ScenarioError, ParameterError) as err:
                detail = " ".join(str(err).split()).replace(str(path), f"{c} with {where}")
                raise PlanError(f"{plan.source}: {detail}") from None


def evaluation_text(condition: str, folder: Path, data: Mapping) -> str:
    """The scenario file of one evaluation in ``folder``: the shipped layout, extended with ``data``."""
    base = os.path.relpath(LAYOUTS / f"{condition}.yaml", folder)
    return "# one evaluation of a fit (python -m scenarios.fit)\n" + yaml.safe_dump(
        {"extends": base, "name": condition, **data}, sort_keys=True
    )


def written(plan: FitPlan, values: Mapping[str, Any]) -> dict[str, Any]:
    """Dotted key -> value: what the knobs' ``values`` write (a tied key included)."""
    out: dict[str, Any] = {}
    for knob in plan.knobs:
        out.update(knob.writes(values[knob.name]))
    return out


def parameter_set(plan: FitPlan, values: Mapping[str, Any], reference: Mapping[str, Any] | None = None) -> dict:
    """The knobs' ``values`` as a parameter set (`selection.parameters`, `scenarios.core.parameter_sets`):
    ``body:`` and ``behaviour:`` as in a scenario, the ``selection.`` keys as its sections; with
    ``reference``, its a_ref_E and a_ref_Ep in ``motivation:`` (the robot's own reference
    availabilities, which model A compares against: `scenarios.procedures.fit_reference`)."""
    data = overrides(written(plan, values))
    data = {**{k: v for k, v in data.items() if k != "selection"}, **data.get("selection", {})}
    if reference is not None:
        data["motivation"] = {**data.get("motivation", {}), **{k: reference[k] for k in REFERENCE_KEYS}}
    return data


def parameter_set_text(
    plan: FitPlan, values: Mapping[str, Any], header: str, reference: Mapping[str, Any] | None = None
) -> str:
    """`parameter_set` as a YAML file, ``header`` its comment lines."""
    lines = "".join(f"# {line}\n".replace("# \n", "#\n") for line in header.splitlines())
    return lines + yaml.safe_dump(parameter_set(plan, values, reference), sort_keys=True)


def evaluation_files(plan: FitPlan, out: Path, values: Mapping[str, Any]) -> list[str]:
    """Write the evaluation's scenario files (one per condition); return their paths."""
    written_values = written(plan, values)
    data = overrides(written_values)
    folder = Path(out) / "evals" / digest({"values": written_values})
    folder.mkdir(parents=True, exist_ok=True)
    files = []
    for c in plan.conditions:
        path = folder / f"{c}.yaml"
        text = evaluation_text(c, folder, data)
        if not path.exists() or path.read_text() != text:
            write_text(path, text)
        files.append(str(path))
    return files
