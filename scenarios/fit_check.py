"""What a fit's answer is worth (issue 20): validation, knife edges, and the ten best settings' A columns.

    python -m scenarios.fit_check results/fit/PLAN.yaml --out results/fit \\
        [--stage validate|robustness|ten-best|all] [--workers N]

Run after ``python -m scenarios.fit`` (from its study in ``OUT/fit.sqlite3``), by the rules its
PLAN.md fixed before the fit:

- ``validate``: the best setting (as a parameter set, ``OUT/best.yaml``) run as model NA on fresh
  exploration seeds (``--validation-seeds``, 50 environments), judged by the plan's criterion
  (`judge`: survivors inside the central 95 % interval of Binomial(n, p_paper), mean T within
  150 s, the Sleep shares within 5 points; C_Ep within 0.0003, reported but not blocking) ->
  ``OUT/validation.md`` and ``.json``.
- ``robustness``: each continuous knob of the best setting moved by ±10 % (``--step``), one at a
  time, on the fit's own seeds (`scenarios.fit.evaluate`, so the fit's cache serves the centre);
  a knob is a knife edge if a move shifts a survivor count by more than ``--edge`` (4 of 20) ->
  ``OUT/robustness.md`` and ``.csv``.
- ``ten-best``: the settings within ``--tolerance`` (ΔL <= 14.1) of the best, at most ten, each
  run NA and A on ``--ten-best-seeds`` and scored by the claims (`scenarios.analysis.claims.scorecard`;
  (e) needs choice maps and is not run here) -> ``OUT/ten-best.md`` and ``.json``.
- ``reach``: per target, the closest any evaluation came (the smallest |z|), which one, and what
  that evaluation gave up on the other targets; a target no evaluation brings within |z| <= 2
  is named unreached -> ``OUT/reach.md`` (from the study alone: nothing runs).
- ``figures``: the fit's trajectory (``OUT/fit-trajectory.png``, from ``fit.csv``) and the targets
  against the validated values with 95 % intervals (``OUT/fit-targets.png``, from
  ``validation.json``): `scenarios.analysis.fit_figures`.

Every sweep goes through the project's runner (resumable, fingerprinted); every table says the
seeds and the command. Model A runs here only in ``ten-best``, never inside the fit.
"""

from __future__ import annotations

import csv
import json
import math
import sys
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from scipy.stats import binom

from .analysis import claims, fit_figures
from .analysis.intervals import Z95, wilson
from .analysis.report import PAPER
from .cli import ArgumentParser, UsageError, run
from .fit import FitPlan, PlanError, evaluate, parameter_set_text, read_plan
from .options import SeedList, add_out, add_workers
from .procedures.sweep import make_plan, run_sweep
from .store.files import atomic_path, write_text
from .store.fingerprint import digest
from .store.results import read_folder

STAGES = ("validate", "robustness", "ten-best", "reach", "figures")
#: The plan's criterion (results/fit/PLAN.md): mean T within, Sleep share within, C_Ep within.
T_WITHIN, SLEEP_WITHIN, C_EP_WITHIN = 150.0, 0.05, 0.0003


def study_of(plan: FitPlan, out: Path):
    """The fit's study (read from ``OUT/fit.sqlite3``); UsageError if the fit has not run."""
    import optuna

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    storage = Path(out) / "fit.sqlite3"
    if not storage.is_file():
        raise UsageError(f"{storage}: no fit here; run python -m scenarios.fit {plan.source} --out {out} first")
    try:
        return optuna.load_study(study_name=plan.study_name, storage=f"sqlite:///{storage}")
    except KeyError:
        raise UsageError(f"{storage}: no study {plan.study_name} (the fit of this plan has not run)") from None


def completed(study) -> list:
    """The finished evaluations, lowest loss first (ties by evaluation number)."""
    import optuna

    done = [t for t in study.trials if t.state == optuna.trial.TrialState.COMPLETE]
    return sorted(done, key=lambda t: (t.value, t.number))


def setting_file(plan: FitPlan, out: Path, trial) -> Path:
    """The evaluation ``trial``'s values as a parameter set, ``OUT/sets/<digest>.yaml``."""
    path = Path(out) / "sets" / f"{digest({'values': trial.params})}.yaml"
    text = parameter_set_text(
        plan,
        trial.params,
        f"Evaluation {trial.number} of the fit {plan.study_name}, loss {trial.value:.2f} ({plan.source}).",
    )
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


def _spread(entries: Sequence[dict], cid: str) -> str:
    verdicts = [e["verdicts"][cid] for e in entries]
    text = f"({cid}) passes in {sum(v is True for v in verdicts)} of {len(verdicts)}"
    untestable = sum(v is None for v in verdicts)
    return text + (f" (not testable in {untestable})" if untestable else "")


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
        f"Evaluation {best.number} (loss {best.value:.2f} on the fit's {claims.seed_set(plan.seeds)} seeds "
        f"{min(plan.seeds)}-{max(plan.seeds)}), run on seeds {min(seeds)}-{max(seeds)} "
        f"({len(seeds)} environments per condition) as the parameter set `{pset}`.",
        "",
        "`" + " ".join(["python", "-m", *command]) + "`",
        "",
        "Values: "
        + ", ".join(f"{k} = {v:.4g}" if isinstance(v, float) else f"{k} = {v}" for k, v in best.params.items()),
        "",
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
        tag = "" if r["blocking"] else " (not blocking)"
        md.append(
            f"| {r['condition']} | {r['target']} | {ours} | {paper} | {r['bound']}{tag} | "
            f"{'pass' if r['passed'] else 'MISS'} |"
        )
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


def moves(plan: FitPlan, values: Mapping[str, Any], step: float) -> list[tuple[str, float, dict]]:
    """(knob, factor, values) for each continuous knob moved by ``1 - step`` and ``1 + step``."""
    out = []
    for knob in plan.knobs:
        if knob.choices is None:
            for factor in (1.0 - step, 1.0 + step):
                out.append((knob.name, factor, {**values, knob.name: values[knob.name] * factor}))
    return out


def robustness(plan: FitPlan, out: Path, step: float, edge: int, workers: int | None, command: list[str]) -> list[Path]:
    best = completed(study_of(plan, out))[0]
    centre = evaluate(plan, out, best.params, workers)
    rows = [("best", 1.0, centre)]
    for name, factor, values in moves(plan, best.params, step):
        print(f"{name} x {factor:g}")
        rows.append((name, factor, evaluate(plan, out, values, workers)))
    n = len(plan.seeds)
    table, edges = [], set()
    for name, factor, res in rows:
        shift = max(abs(res["survived"][c] - centre["survived"][c]) for c in plan.conditions)
        if shift > edge:
            edges.add(name)
        table.append(
            {
                "knob": name,
                "factor": factor,
                "loss": res["loss"],
                "max_shift": shift,
                **{f"{c}.survived": res["survived"][c] for c in plan.conditions},
                **res["z"],
            }
        )
    with atomic_path(out / "robustness.csv") as tmp, open(tmp, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(table[0]))
        w.writeheader()
        w.writerows(table)
    md = [
        f"# Knife edges: the best setting's knobs moved by ±{step:.0%}, one at a time (model NA)",
        "",
        f"Seeds {min(plan.seeds)}-{max(plan.seeds)} (the fit's, {n} environments per condition). A knob is a "
        f"knife edge if a move shifts a survivor count by more than {edge} of {n}.",
        "",
        "`" + " ".join(["python", "-m", *command]) + "`",
        "",
        "| knob | factor | " + " | ".join(f"{c} survived" for c in plan.conditions) + " | largest shift | loss |",
        "|---|---|" + "---|" * len(plan.conditions) + "---|---|",
    ]
    for r in table:
        md.append(
            f"| {r['knob']} | {r['factor']:g} | "
            + " | ".join(f"{r[f'{c}.survived']}/{n}" for c in plan.conditions)
            + f" | {r['max_shift']} | {r['loss']:.1f} |"
        )
    md += ["", f"Knife edges: {', '.join(sorted(edges)) if edges else 'none'}.", ""]
    return [write_text(out / "robustness.md", "\n".join(md)), out / "robustness.csv"]


def ten_best(
    plan: FitPlan, out: Path, seeds: Sequence[int], tolerance: float, most: int, workers: int | None, command: list[str]
) -> list[Path]:
    ranked = completed(study_of(plan, out))
    chosen = [t for t in ranked if t.value <= ranked[0].value + tolerance][:most]
    entries = []
    for rank, trial in enumerate(chosen, 1):
        print(f"setting {rank} of {len(chosen)}: evaluation {trial.number}, loss {trial.value:.2f}")
        pset = setting_file(plan, out, trial)
        records = sweep(
            out / "ten-best" / pset.stem,
            plan.conditions,
            seeds,
            plan.duration_s,
            str(pset),
            ("NA", "A"),
            workers,
            command,
        )
        card = claims.scorecard(records)
        cols = {
            f"{c}/{m}": column([r for r in records if r["condition"] == c and r["model"] == m])
            for c in plan.conditions
            for m in ("NA", "A")
        }
        entries.append(
            {
                "rank": rank,
                "evaluation": trial.number,
                "loss": trial.value,
                "values": trial.params,
                "parameter_set": str(pset),
                "columns": cols,
                "verdicts": {c["id"]: c["pass"] for c in card["claims"]},
                "effect_sizes": {k: v["ours"] for k, v in card["effect_sizes"].items()},
            }
        )
    data = {"seeds": [int(s) for s in seeds], "tolerance": tolerance, "settings": entries, "command": command}
    ids = [c for c in ("a", "b", "c", "d") if entries and c in entries[0]["verdicts"]]
    md = [
        f"# The {len(entries)} best settings within ΔL <= {tolerance:g}: their A columns and the claims",
        "",
        f"Seeds {min(seeds)}-{max(seeds)} ({len(seeds)} environments per condition), models NA and A; claim (e) "
        "needs the choice maps and is not run here.",
        "",
        "`" + " ".join(["python", "-m", *command]) + "`",
        "",
        "| rank | evaluation | loss | "
        + " | ".join(f"{c} A survived [paper]" for c in plan.conditions)
        + " | 4E1Ep Sleep A/NA | "
        + " | ".join(f"({i})" for i in ids)
        + " |",
        "|---|---|---|" + "---|" * len(plan.conditions) + "---|" + "---|" * len(ids),
    ]
    for e in entries:
        ratio = e["effect_sizes"].get("sleep_ratio_4E1Ep")
        md.append(
            f"| {e['rank']} | {e['evaluation']} | {e['loss']:.1f} | "
            + " | ".join(
                f"{e['columns'][f'{c}/A']['survivors']}/{len(seeds)} [{PAPER[(c, 'A')]['n']}/50]"
                for c in plan.conditions
            )
            + f" | {'—' if ratio is None else f'{ratio:.2f}'} | "
            + " | ".join(claims.verdict(e["verdicts"][i]) for i in ids)
            + " |"
        )
    md += ["", "Spread: " + ", ".join(_spread(entries, i) for i in ids) + ".", ""]
    return [
        write_text(out / "ten-best.md", "\n".join(md)),
        write_text(out / "ten-best.json", json.dumps(data, indent=1, sort_keys=True) + "\n"),
    ]


REACHED = 2.0  # |z| at most this: within about two sampling errors of the paper's value


def reach(plan: FitPlan, out: Path, command: list[str]) -> list[Path]:
    done = completed(study_of(plan, out))
    best = done[0]
    keys = sorted(
        {k[2:] for t in done for k in t.user_attrs if k.startswith("z.")},
        key=lambda k: (plan.conditions.index(k.split(".")[0]), k),
    )
    z = lambda t, k: t.user_attrs.get(f"z.{k}", math.nan)  # noqa: E731
    md = [
        f"# Which targets the fit reaches ({len(done)} evaluations)",
        "",
        f"z: the misfit over its sampling error (PLAN.md); a target counts as reached by an evaluation with "
        f"|z| <= {REACHED:g}. For each target, the evaluation that came closest, and the worst |z| that "
        "evaluation has elsewhere (what reaching this target cost).",
        "",
        "`" + " ".join(["python", "-m", *command]) + "`",
        "",
        "| target | z of the best (eval. " + str(best.number) + ") | closest |z| | at evaluation | its loss | "
        "its worst other target | evaluations reaching it |",
        "|---|---|---|---|---|---|---|",
    ]
    unreached = []
    for k in keys:
        closest = min(done, key=lambda t: abs(z(t, k)))
        others = {o: abs(z(closest, o)) for o in keys if o != k}
        worst = max(others, key=others.get) if others else None
        hits = sum(abs(z(t, k)) <= REACHED for t in done)
        if not hits:
            unreached.append(k)
        md.append(
            f"| {k} | {z(best, k):+.1f} | {abs(z(closest, k)):.1f} | {closest.number} | {closest.value:.1f} | "
            + (f"{worst} ({z(closest, worst):+.1f})" if worst else "—")
            + f" | {hits} |"
        )
    md += ["", f"Unreached by every evaluation: {', '.join(unreached) if unreached else 'none'}.", ""]
    return [write_text(out / "reach.md", "\n".join(md))]


def main(argv: Sequence[str] | None = None) -> int:
    parser = ArgumentParser(prog="python -m scenarios.fit_check", description=__doc__.splitlines()[0])
    parser.add_argument("plan", help="the fit's plan (YAML)")
    add_out(parser, "the fit's output folder (python -m scenarios.fit --out)", required=True)
    parser.add_argument("--stage", choices=(*STAGES, "all"), default="all", help="which check (default: all)")
    parser.add_argument(
        "--validation-seeds",
        nargs="+",
        action=SeedList,
        default=list(range(3100, 3150)),
        metavar="SEEDS",
        help="validation seeds (default 3100-3149, PLAN.md)",
    )
    parser.add_argument(
        "--ten-best-seeds",
        nargs="+",
        action=SeedList,
        default=list(range(3200, 3220)),
        metavar="SEEDS",
        help="seeds of the ten best settings' NA and A (default 3200-3219)",
    )
    parser.add_argument(
        "--tolerance",
        type=float,
        default=14.1,
        help="ΔL of the ten best (default 14.1, chi-squared 95 %% with 7 degrees of freedom)",
    )
    parser.add_argument("--most", type=int, default=10, help="at most this many settings (default 10)")
    parser.add_argument("--step", type=float, default=0.10, help="the relative move of a knob (default 0.10)")
    parser.add_argument("--edge", type=int, default=4, help="a survivor shift above this is a knife edge (default 4)")
    add_workers(parser)
    args = parser.parse_args(argv)
    try:
        plan = read_plan(args.plan)
    except PlanError as err:
        raise UsageError(str(err)) from None
    validation, tenbest = args.validation_seeds, args.ten_best_seeds
    for flag, seeds in (("--validation-seeds", validation), ("--ten-best-seeds", tenbest)):
        if min(seeds) < claims.EXPLORATION_SEED_MIN or set(seeds) & set(plan.seeds):
            raise UsageError(f"{flag}: exploration seeds (1000 and up) the fit did not use, got {min(seeds)}..")
    if (
        not (0.0 < args.step < 1.0)
        or args.edge < 0
        or not math.isfinite(args.tolerance)
        or args.tolerance < 0
        or args.most < 1
    ):
        raise UsageError("--step in (0, 1), --edge >= 0, --tolerance >= 0 and --most >= 1")
    out = Path(args.out)
    command = ["scenarios.fit_check", *(argv if argv is not None else sys.argv[1:])]
    stages = STAGES if args.stage == "all" else (args.stage,)
    written = []
    if "validate" in stages:
        written += validate(plan, out, validation, args.workers, command)
    if "robustness" in stages:
        written += robustness(plan, out, args.step, args.edge, args.workers, command)
    if "ten-best" in stages:
        written += ten_best(plan, out, tenbest, args.tolerance, args.most, args.workers, command)
    if "reach" in stages:
        written += reach(plan, out, command)
    if "figures" in stages:
        for name in ("fit.csv", "validation.json"):
            if not (out / name).is_file():
                raise UsageError(f"{out / name}: missing (the fit, then --stage validate, make it)")
        written += [
            fit_figures.trajectory(out / "fit.csv", out / "fit-trajectory.png", plan.startup),
            fit_figures.targets(out / "validation.json", out / "fit-targets.png", plan.paper_n),
        ]
    for path in written:
        print(path)
    return 0


if __name__ == "__main__":
    run(main)
