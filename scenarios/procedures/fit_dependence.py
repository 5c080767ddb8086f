"""How much a fit's answer depends on the fit (issue 20): knife edges and reach.

- `robustness`: each continuous knob of the best setting moved by ±10 % (``step``), one at a
  time, on the fit's own seeds (`scenarios.procedures.fitting.evaluate`, so the fit's cache
  serves the centre); a knob is a knife edge if a move shifts a survivor count by more than
  ``edge`` (4 of 20) -> ``OUT/robustness.md`` and ``.csv``, and every trial of the moves as a row of
  ``OUT/robustness-trials.csv``.
- the ten best settings' A columns: `scenarios.procedures.fit_ten_best`.
- `reach`: per target, the closest any evaluation came (the smallest |z|), which one, and what
  that evaluation gave up on the other targets; a target no evaluation brings within |z| <= 2 is
  named unreached -> ``OUT/reach.md`` (from the study alone: nothing runs).
"""

from __future__ import annotations

import csv
import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from scipy.stats import fisher_exact

from ..store.files import atomic_path, write_text
from .fit_checks import completed, study_of
from .fit_plan import FitPlan
from .fitting import evaluate, write_trials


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
        survivors = {c: (res["columns"][c]["survivors"], centre["columns"][c]["survivors"]) for c in plan.conditions}
        moved = max(plan.conditions, key=lambda c: abs(survivors[c][0] - survivors[c][1]))
        a, b = survivors[moved]
        shift = abs(a - b)
        if shift > edge:
            edges.add(name)
        # the moved robot's layouts are the centre's, but their runs part within seconds: as two samples
        p_shift = float(fisher_exact([[a, n - a], [b, n - b]]).pvalue)
        table.append(
            {
                "knob": name,
                "factor": factor,
                "folder": Path(res["folder"]).name,
                "loss": res["loss"],
                "max_shift": shift,
                "max_shift_condition": moved,
                "max_shift_fisher_p": p_shift,
                **{f"{c}.survived": res["columns"][c]["survivors"] for c in plan.conditions},
                **{f"{c}.mean_T_s": res["columns"][c]["T"] for c in plan.conditions},
                **{f"{c}.sleep_share": res["columns"][c]["sleep"] for c in plan.conditions},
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
        f"knife edge if a move shifts a survivor count by more than {edge} of {n}. Every trial: "
        "`robustness-trials.csv` (its `folder` is the row's here).",
        "",
        "`" + " ".join(["python", "-m", *command]) + "`",
        "",
        "Each condition: survivors, mean survival time, Sleep share. The largest shift's p: Fisher's exact test "
        "of its two survivor counts, as two samples (the layouts are the same, but the runs part within seconds); "
        "the plan's criterion is the shift itself.",
        "",
        "| knob | factor | " + " | ".join(plan.conditions) + " | largest shift (condition, p) | loss |",
        "|---|---|" + "---|" * len(plan.conditions) + "---|---|",
    ]
    for r in table:
        md.append(
            f"| {r['knob']} | {r['factor']:g} | "
            + " | ".join(
                f"{r[f'{c}.survived']}/{n}, {r[f'{c}.mean_T_s']:.0f} s, {r[f'{c}.sleep_share']:.0%}"
                for c in plan.conditions
            )
            + (
                f" | {r['max_shift']} ({r['max_shift_condition']}, {r['max_shift_fisher_p']:.2g})"
                if r["max_shift"]
                else " | 0"
            )
            + f" | {r['loss']:.1f} |"
        )
    beyond = sorted({r["knob"] for r in table if r["max_shift"] > edge and r["max_shift_fisher_p"] < 0.05})
    md += [
        "",
        f"Knife edges: {', '.join(sorted(edges)) if edges else 'none'}; of them, with a shift beyond its "
        f"sampling error (p < 0.05): {', '.join(beyond) if beyond else 'none'}.",
        "",
    ]
    # the moves' trials, one row each (their sweeps, under OUT/evals, are not committed)
    trials = write_trials(out / "evals", out / "robustness-trials.csv", {r["folder"] for r in table})
    return [write_text(out / "robustness.md", "\n".join(md)), out / "robustness.csv", trials]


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
