"""Fit settings the paper leaves open to its non-adaptive column, with Optuna (issue 20).

    python -m scenarios.fit results/fit/PLAN.yaml --out results/fit [--workers N] [--quiet]

The plan file (YAML) names the conditions, the exploration seeds, the trial length, the number
of evaluations, the sampler's seed and start-up trials, the knobs (each a range over one or more
declared keys of a scenario file, ``body.``, ``behaviour.`` or ``selection.``, or a set of
choices), the targets (the paper's NA column) and the floors of the sampling errors. Each
evaluation:

1. writes, per condition, a scenario file that ``extends:`` the shipped layout with the
   knobs' values (``OUT/evals/<digest of the values>/<condition>.yaml``);
2. runs model NA on every seed through the project's runner (`scenarios.procedures.sweep.run_sweep`:
   fingerprinted, resumable, reused when the same values come again);
3. scores it: L = sum of z squared over the targets, each z the misfit divided by its sampling
   error, ours (n environments) and the paper's (``paper_n``) together (`loss`).

Model A never runs here. The study lives in ``OUT/fit.sqlite3`` (Optuna's RDB storage, which
``optuna-dashboard sqlite:///OUT/fit.sqlite3`` reads), named by the digest of the plan's
content, so a stopped fit resumes and two plans never share a study; the sampler is Optuna's
TPE, seeded; an evaluation cut short is asked again with the same values (its sweep resumes
from the trials it finished). At the end ``OUT/fit.csv`` lists every evaluation (values, loss, each target's z)
and ``OUT/trials.csv`` every trial it ran (one row each), ``OUT/best.json`` the best one, ``OUT/best.yaml`` the same as a parameter set (``--parameters``). A bad plan is one line naming the file and key (exit 2).
"""

from __future__ import annotations

import csv
import json
import math
import os
import tempfile
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from robot import strict_yaml
from robot.errors import ScenarioError
from robot.params import ParameterError
from robot.scenario import load_scenario

from . import LAYOUTS
from .cli import ArgumentParser, UsageError, run
from .core.errors import InputError
from .core.seeding import parse_seeds
from .cycle.settings import selection_parameters
from .options import add_out, add_workers
from .procedures.sweep import make_plan, run_sweep
from .store.files import atomic_path, write_text
from .store.fingerprint import digest
from .store.results import read_folder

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
                selection_parameters(load_scenario(path))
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


def parameter_set(plan: FitPlan, values: Mapping[str, Any]) -> dict:
    """The knobs' ``values`` as a parameter set (`selection.parameters`, `scenarios.core.parameter_sets`):
    ``body:`` and ``behaviour:`` as in a scenario, the ``selection.`` keys as its sections."""
    data = overrides(written(plan, values))
    return {**{k: v for k, v in data.items() if k != "selection"}, **data.get("selection", {})}


def parameter_set_text(plan: FitPlan, values: Mapping[str, Any], header: str) -> str:
    """`parameter_set` as a YAML file, ``header`` its comment lines."""
    lines = "".join(f"# {line}\n".replace("# \n", "#\n") for line in header.splitlines())
    return lines + yaml.safe_dump(parameter_set(plan, values), sort_keys=True)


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


def loss(plan: FitPlan, by_condition: Mapping[str, Sequence[Mapping]]) -> tuple[float, dict[str, float]]:
    """(L, z per target): z = (ours - paper) / sampling error of the difference, ours over n
    environments and the paper's over ``paper_n``; survivor shares binomial at the paper's p,
    means and shares by our between-environment sd (floored, `FitPlan.floors`)."""
    z = {}
    both = lambda n: math.sqrt(1.0 / n + 1.0 / plan.paper_n)  # noqa: E731
    for c, target in plan.targets.items():
        rs = by_condition[c]
        n = len(rs)
        if "survivors" in target:
            p = target["survivors"] / plan.paper_n
            p = min(max(p, 0.5 / plan.paper_n), 1.0 - 0.5 / plan.paper_n)
            share = sum(r["survived"] for r in rs) / n
            z[f"{c}.survivors"] = (share - p) / (math.sqrt(p * (1.0 - p)) * both(n))
        for key, field, floor in (("T", "survival_time_s", "T"), ("C_Ep", "ep_consumption_rate", "C_Ep")):
            if key in target:
                v = np.array([r[field] for r in rs], float)
                sd = max(float(v.std(ddof=1)) if n > 1 else 0.0, plan.floors[floor])
                z[f"{c}.{key}"] = (float(v.mean()) - target[key]) / (sd * both(n))
        if "sleep" in target:
            v = np.array([r["action_share"].get("Sleep", 0.0) for r in rs], float)
            sd = max(float(v.std(ddof=1)) if n > 1 else 0.0, plan.floors["sleep"])
            z[f"{c}.sleep"] = (float(v.mean()) - target["sleep"]) / (sd * both(n))
    return float(sum(v * v for v in z.values())), z


def evaluate(plan: FitPlan, out: Path, values: Mapping[str, Any], workers: int | None = None) -> dict:
    """One evaluation: the NA sweep of the values' scenario files, its loss and per-target z."""
    files = evaluation_files(plan, out, values)
    the_plan = make_plan(files, plan.seeds, duration=plan.duration_s, models=("NA",))
    folder = Path(files[0]).parent
    run_sweep(folder, the_plan, workers, progress=False, command=["scenarios.fit", plan.source])
    planned = set(the_plan.fingerprints)
    records = [r for r in read_folder(folder) if r["fingerprint"] in planned]
    by_condition = {c: [r for r in records if r["condition"] == f] for c, f in zip(plan.conditions, files)}
    L, z = loss(plan, by_condition)
    return {
        "loss": L,
        "z": z,
        "folder": str(folder),
        "survived": {c: int(sum(r["survived"] for r in rs)) for c, rs in by_condition.items()},
    }


def fit(plan: FitPlan, out: Path, workers: int | None = None, progress: bool = True):
    """Run the plan's evaluations not yet in the study (a stopped fit resumes); return the study."""
    import optuna
    from tqdm import tqdm

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    sampler = optuna.samplers.TPESampler(seed=plan.sampler_seed, n_startup_trials=plan.startup, multivariate=True)
    study = optuna.create_study(
        study_name=plan.study_name,
        storage=f"sqlite:///{out / 'fit.sqlite3'}",
        sampler=sampler,
        direction="minimize",
        load_if_exists=True,
    )
    study.set_user_attr("plan", json.loads(json.dumps(plan.data)))
    for orphan in study.get_trials(deepcopy=False, states=(optuna.trial.TrialState.RUNNING,)):
        # an evaluation cut short (Ctrl-C, a kill): asked again with its values, whose sweep resumes
        study.enqueue_trial(orphan.params)
        study.tell(orphan.number, state=optuna.trial.TrialState.FAIL)
    done = [t for t in study.trials if t.state == optuna.trial.TrialState.COMPLETE]
    bar = tqdm(total=plan.evaluations, initial=len(done), desc="fit", unit="evaluation", disable=not progress)
    while len(done) < plan.evaluations:
        trial = study.ask()
        values = {k.name: k.suggest(trial) for k in plan.knobs}
        result = evaluate(plan, out, values, workers)
        for key, value in result["z"].items():
            trial.set_user_attr(f"z.{key}", value)
        trial.set_user_attr("folder", result["folder"])
        study.tell(trial, result["loss"])
        done = [t for t in study.trials if t.state == optuna.trial.TrialState.COMPLETE]
        bar.update(1)
    bar.close()
    write_summary(plan, out, study)
    return study


def write_summary(plan: FitPlan, out: Path, study) -> list[Path]:
    import optuna

    trials = [t for t in study.trials if t.state == optuna.trial.TrialState.COMPLETE]
    names = [k.name for k in plan.knobs]
    zs = sorted({k for t in trials for k in t.user_attrs if k.startswith("z.")})
    path = Path(out) / "fit.csv"
    with atomic_path(path) as tmp, open(tmp, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["evaluation", *names, "loss", *zs])
        for t in trials:
            w.writerow([t.number, *(t.params[n] for n in names), t.value, *(t.user_attrs.get(k) for k in zs)])
    best = min(trials, key=lambda t: t.value)
    summary = {
        "study": plan.study_name,
        "plan": plan.source,
        "evaluations": len(trials),
        "best": {
            "evaluation": best.number,
            "values": best.params,
            "loss": best.value,
            "z": {k[2:]: v for k, v in best.user_attrs.items() if k.startswith("z.")},
            "folder": best.user_attrs.get("folder"),
        },
    }
    best_path = write_text(Path(out) / "best.json", json.dumps(summary, indent=1, sort_keys=True) + "\n")
    header = (
        f"The best setting of the fit {plan.study_name} ({plan.source}): evaluation {best.number} of "
        f"{len(trials)}, loss {best.value:.2f}.\nA parameter set: --parameters {Path(out) / 'best.yaml'}"
    )
    set_path = write_text(Path(out) / "best.yaml", parameter_set_text(plan, best.params, header))
    return [path, best_path, set_path, write_trials(Path(out) / "evals", Path(out) / "trials.csv")]


TRIAL_COLUMNS = (
    "folder",
    "condition",
    "seed",
    "model",
    "survived",
    "survival_time_s",
    "ep_consumption_rate",
    "sleep_share",
    "fingerprint",
)


def write_trials(folders: Path, path: Path) -> Path:
    """Every trial of the sweep folders under ``folders`` as one CSV row (`TRIAL_COLUMNS`): what
    each loss was computed from, small enough to commit where the full records are not."""
    rows = []
    for folder in sorted(p for p in Path(folders).iterdir() if p.is_dir()):
        for r in read_folder(folder):
            rows.append(
                [
                    folder.name,
                    Path(r["condition"]).stem,
                    r["seed"],
                    r["model"],
                    int(r["survived"]),
                    r["survival_time_s"],
                    r["ep_consumption_rate"],
                    r["action_share"].get("Sleep", 0.0),
                    r["fingerprint"],
                ]
            )
    rows.sort(key=lambda row: (row[0], row[1], row[2], row[3]))
    with atomic_path(path) as tmp, open(tmp, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(TRIAL_COLUMNS)
        w.writerows(rows)
    return path


def main(argv: Sequence[str] | None = None) -> int:
    parser = ArgumentParser(prog="python -m scenarios.fit", description=__doc__.splitlines()[0])
    parser.add_argument("plan", help="the fit's plan (YAML)")
    add_out(parser, "output folder (fit.sqlite3, evals/, fit.csv, best.json)", required=True)
    add_workers(parser)
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    args = parser.parse_args(argv)
    try:
        plan = read_plan(args.plan)
    except PlanError as err:
        raise UsageError(str(err)) from None
    try:
        import optuna  # noqa: F401
    except ImportError:
        raise UsageError("the fit needs Optuna: pip install '.[fit]'") from None
    study = fit(plan, Path(args.out), args.workers, progress=not args.quiet)
    best = study.best_trial
    print(f"{len(study.trials)} evaluations; best {best.number}: loss {best.value:.2f}, {best.params}")
    print(Path(args.out) / "best.json")
    return 0


if __name__ == "__main__":
    run(main)
