"""A fit's validation (issue 20): its study read back, the best setting run on fresh seeds and judged.

`validate` runs the fit's best setting (as a parameter set, ``OUT/sets/<digest>.yaml``) as model
NA on fresh exploration seeds and judges it by the criterion results/fit/PLAN.md fixed before
the fit (`judge`): every survivor count inside the central 95 % interval of Binomial(n,
p_paper), every mean T within 150 s, the Sleep shares within 5 points; C_Ep within 0.0003,
reported but not blocking -> ``OUT/validation.md`` and ``.json``. The helpers here (the study,
its evaluations ranked, a setting as a parameter set, a sweep under it, one model's column of
Table 1) serve the other checks too (`scenarios.procedures.fit_dependence`,
`scenarios.procedures.fit_answer`).
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
from scipy.stats import binom

from ..analysis.intervals import Z95, wilson
from ..analysis.scorecard import seed_set
from ..core.errors import InputError
from ..store.files import write_text
from ..store.fingerprint import digest
from ..store.result_files import read_folder
from .calibration import REFERENCE_KEYS
from .fit_plan import FitPlan, parameter_set_text
from .sweep import run_sweep
from .sweep_plan import make_plan

#: The plan's criterion (results/fit/PLAN.md): mean T within, Sleep share within, C_Ep within.
T_WITHIN, SLEEP_WITHIN, C_EP_WITHIN = 150.0, 0.05, 0.0003


def study_of(plan: FitPlan, out: Path):
    """The fit's study (read from ``OUT/fit.sqlite3``); InputError if the fit has not run."""
    import optuna

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    storage = Path(out) / "fit.sqlite3"
    if not storage.is_file():
        raise InputError(f"{storage}: no fit here; run python -m scenarios.fit {plan.source} --out {out} first")
    try:
        return optuna.load_study(study_name=plan.study_name, storage=f"sqlite:///{storage}")
    except KeyError:
        raise InputError(f"{storage}: no study {plan.study_name} (the fit of this plan has not run)") from None


def completed(study) -> list:
    """The finished evaluations, lowest loss first (ties by evaluation number)."""
    import optuna

    done = [t for t in study.trials if t.state == optuna.trial.TrialState.COMPLETE]
    return sorted(done, key=lambda t: (t.value, t.number))


def setting_file(plan: FitPlan, out: Path, trial, reference: Mapping | None = None) -> Path:
    """The evaluation ``trial``'s values as a parameter set, ``OUT/sets/<digest>.yaml``; with
    ``reference``, its own a_ref_E and a_ref_Ep too (what model A needs:
    `scenarios.procedures.fit_reference`)."""
    if reference is not None:  # the two values the file holds, not how they were measured (or whether reused)
        reference = {key: float(reference[key]) for key in REFERENCE_KEYS}
    key = {"values": trial.params} if reference is None else {"values": trial.params, "reference": reference}
    path = Path(out) / "sets" / f"{digest(key)}.yaml"
    header = f"Evaluation {trial.number} of the fit {plan.study_name}, loss {trial.value:.2f} ({plan.source})."
    if reference is not None:
        header += "\nIts reference availabilities measured on it in 1E1Ep (scenarios.procedures.fit_reference)."
    text = parameter_set_text(plan, trial.params, header, reference)
    if not path.is_file() or path.read_text() != text:
        path.parent.mkdir(parents=True, exist_ok=True)
        write_text(path, text)
    return path


def sweep(
    folder: Path,
    conditions: Sequence[str],
    seeds: Sequence[int],
    duration: float,
    parameters: str,
    models: Sequence[str],
    workers: int | None,
    command: list[str],
) -> list[dict]:
    """Run (or resume) a sweep of the shipped ``conditions`` under a parameter set; its records."""
    the_plan = make_plan(conditions, seeds, duration=duration, parameters=parameters, models=models)
    run_sweep(folder, the_plan, workers, progress=True, command=command)
    planned = set(the_plan.fingerprints)
    return [r for r in read_folder(folder) if r["fingerprint"] in planned]


def column(records: Sequence[Mapping]) -> dict:
    """One model's column of Table 1 from its records: n, survivors, mean and sd of T and C_Ep, Sleep share."""
    T = np.array([r["survival_time_s"] for r in records], float)
    C = np.array([r["ep_consumption_rate"] for r in records], float)
    S = np.array([r["action_share"].get("Sleep", 0.0) for r in records], float)
    sd = lambda v: float(v.std(ddof=1)) if len(v) > 1 else 0.0  # noqa: E731
    return {
        "n": len(records),
        "survivors": int(sum(r["survived"] for r in records)),
        "T": float(T.mean()),
        "T_sd": sd(T),
        "C_Ep": float(C.mean()),
        "C_Ep_sd": sd(C),
        "sleep": float(S.mean()),
        "sleep_sd": sd(S),
    }


def survivor_interval(n: int, paper_k: int, paper_n: int) -> tuple[int, int]:
    """The central 95 % interval of Binomial(n, paper_k / paper_n)."""
    p = paper_k / paper_n
    return int(binom.ppf(0.025, n, p)), int(binom.ppf(0.975, n, p))


def judge(plan: FitPlan, columns: Mapping[str, dict]) -> dict:
    """The plan's criterion on NA columns (by condition): per target its value, bound and verdict;
    ``default``: every blocking target passes (C_Ep is reported, not blocking)."""
    rows = []
    for c, target in plan.targets.items():
        col = columns[c]
        if "survivors" in target:
            lo, hi = survivor_interval(col["n"], target["survivors"], plan.paper_n)
            rows.append(
                {
                    "condition": c,
                    "target": "survivors",
                    "ours": col["survivors"],
                    "n": col["n"],
                    "paper": target["survivors"],
                    "bound": f"{lo}..{hi} of {col['n']}",
                    "passed": lo <= col["survivors"] <= hi,
                    "blocking": True,
                }
            )
        for key, within, bound, blocking in (
            ("T", T_WITHIN, "± 150 s", True),
            ("sleep", SLEEP_WITHIN, "± 5 points", True),
            ("C_Ep", C_EP_WITHIN, "± 0.0003", False),
        ):
            if key in target:
                half = Z95 * col[f"{key}_sd"] / math.sqrt(col["n"]) if col["n"] else math.nan
                rows.append(
                    {
                        "condition": c,
                        "target": key,
                        "ours": col[key],
                        "ours_ci": half,
                        "n": col["n"],
                        "paper": target[key],
                        "bound": bound,
                        "passed": abs(col[key] - target[key]) <= within,
                        "blocking": blocking,
                    }
                )
    return {
        "rows": rows,
        "default": all(r["passed"] for r in rows if r["blocking"]),
        "c_ep": all(r["passed"] for r in rows if r["target"] == "C_Ep"),
    }


def _value(target: str, v) -> str:
    return {"survivors": "{:d}", "T": "{:.1f} s", "sleep": "{:.1%}", "C_Ep": "{:.5f}"}[target].format(v)


def criterion_table(plan: FitPlan, verdict: Mapping) -> list[str]:
    """`judge`'s verdict as Markdown: per condition and target ours (with its 95 % interval),
    the paper's, the bound and pass or MISS."""
    md = [
        "Ours: the mean ± the half-width of its 95 % interval (1.96 sd / √n); survivors with their 95 % Wilson "
        "interval (as counts). The survivors' criterion is the "
        "central 95 % interval of Binomial(n, p_paper).",
        "",
        "| condition | target | ours | paper | criterion | verdict |",
        "|---|---|---|---|---|---|",
    ]
    for r in verdict["rows"]:
        lo, hi = wilson(r["ours"], r["n"]) if r["target"] == "survivors" else (0.0, 0.0)
        ours = (
            f"{r['ours']}/{r['n']} ({lo * r['n']:.1f}–{hi * r['n']:.1f})"
            if r["target"] == "survivors"
            else f"{_value(r['target'], r['ours'])} ± {_value(r['target'], r['ours_ci'])}"
        )
        paper = f"{r['paper']}/{plan.paper_n}" if r["target"] == "survivors" else _value(r["target"], r["paper"])
        tag = "" if r["blocking"] else " (does not block the default)"
        md.append(
            f"| {r['condition']} | {r['target']} | {ours} | {paper} | {r['bound']}{tag} | "
            f"{'pass' if r['passed'] else 'MISS'} |"
        )
    return md


def validate(plan: FitPlan, out: Path, seeds: Sequence[int], workers: int | None, command: list[str]) -> list[Path]:
    best = completed(study_of(plan, out))[0]
    pset = setting_file(plan, out, best)
    records = sweep(out / "validation", plan.conditions, seeds, plan.duration_s, str(pset), ("NA",), workers, command)
    columns = {c: column([r for r in records if r["condition"] == c]) for c in plan.conditions}
    verdict = judge(plan, columns)
    data = {
        "evaluation": best.number,
        "loss": best.value,
        "values": best.params,
        "parameter_set": str(pset),
        "seeds": [int(s) for s in seeds],
        "columns": columns,
        **verdict,
        "command": command,
    }
    md = [
        "# The fit's best setting on fresh seeds (validation, model NA)",
        "",
        f"Evaluation {best.number} (loss {best.value:.2f} on the fit's {seed_set(plan.seeds)} seeds "
        f"{min(plan.seeds)}-{max(plan.seeds)}), run on seeds {min(seeds)}-{max(seeds)} "
        f"({len(seeds)} environments per condition) as the parameter set `{pset}`.",
        "",
        "`" + " ".join(["python", "-m", *command]) + "`",
        "",
        "Values: "
        + ", ".join(f"{k} = {v:.4g}" if isinstance(v, float) else f"{k} = {v}" for k, v in best.params.items()),
        "",
    ]
    md += criterion_table(plan, verdict)
    md += [
        "",
        f"**By the plan's criterion: {'the fitted setting becomes the default' if verdict['default'] else 'the defaults stay; the setting ships only as the preset coninx2011-fit'}.**"
        + ("" if verdict["c_ep"] else " C_Ep misses in at least one condition (see PLAN.md on its bound)."),
        "",
    ]
    return [
        write_text(out / "validation.md", "\n".join(md)),
        write_text(out / "validation.json", json.dumps(data, indent=1, sort_keys=True) + "\n"),
    ]
