"""Fitting the settings the paper leaves open to its non-adaptive column, with Optuna (issue 20).

Each evaluation of a plan (`scenarios.procedures.fit_plan.FitPlan`):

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
from the trials it finished). At the end ``OUT/fit.csv`` lists every evaluation (values, loss,
each target's z) and ``OUT/trials.csv`` every trial it ran (one row each), ``OUT/best.json`` the
best one, ``OUT/best.yaml`` the same as a parameter set (``--parameters``).
"""

from __future__ import annotations

import csv
import json
import math
from collections.abc import Collection, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from ..store.files import atomic_path, write_text
from ..store.result_files import read_folder
from .fit_checks import column
from .fit_plan import FitPlan, evaluation_files, parameter_set_text
from .sweep import run_sweep
from .sweep_plan import make_plan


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
    """One evaluation: the NA sweep of the values' scenario files, its loss, per-target z and
    per-condition column (`scenarios.procedures.fit_checks.column`)."""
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
        "columns": {c: column(rs) for c, rs in by_condition.items()},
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
        best = min(done, key=lambda t: t.value)
        bar.set_postfix_str(
            f"last {result['loss']:.1f}, best {best.value:.1f} (evaluation {best.number})", refresh=False
        )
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
        f"The best setting of the fit {plan.study_name} ({plan.source}): evaluation {best.number}, the best "
        f"of {len(trials)} complete, loss {best.value:.2f}.\n(Evaluations are numbered as Optuna's trials: one cut "
        "short by an interruption keeps its number, and its setting is evaluated again under the next.)\n"
        f"A parameter set: --parameters {Path(out) / 'best.yaml'}"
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


def write_trials(folders: Path, path: Path, names: Collection[str] | None = None) -> Path:
    """Every trial of the sweep folders under ``folders`` (those named in ``names``, or all) as one
    CSV row (`TRIAL_COLUMNS`): what each loss was computed from, small enough to commit where the
    full records are not."""
    rows = []
    for folder in sorted(p for p in Path(folders).iterdir() if p.is_dir() and (names is None or p.name in names)):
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
