"""How much a fit's answer depends on the fit (issue 20): knife edges, the ten best settings, reach.

- `robustness`: each continuous knob of the best setting moved by ±10 % (``step``), one at a
  time, on the fit's own seeds (`scenarios.procedures.fitting.evaluate`, so the fit's cache
  serves the centre); a knob is a knife edge if a move shifts a survivor count by more than
  ``edge`` (4 of 20) -> ``OUT/robustness.md`` and ``.csv``, and every trial of the moves as a row of
  ``OUT/robustness-trials.csv``.
- `ten_best`: the settings within ``tolerance`` (ΔL <= 14.1) of the best, at most ten, each run NA
  and A on fresh seeds, each with its own reference availabilities (measured on it:
  `scenarios.procedures.fit_reference`), and scored by the claims
  (`scenarios.analysis.scorecard.scorecard`; (e) needs choice maps and is not run here) ->
  ``OUT/ten-best.md`` and ``.json`` (rewritten after each setting: a stopped stage shows what it has).
- `reach`: per target, the closest any evaluation came (the smallest |z|), which one, and what
  that evaluation gave up on the other targets; a target no evaluation brings within |z| <= 2 is
  named unreached -> ``OUT/reach.md`` (from the study alone: nothing runs).
"""

from __future__ import annotations

import csv
import json
import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from scipy.stats import fisher_exact

from ..analysis.scorecard import scorecard
from ..analysis.scorecard_render import verdict
from ..analysis.table1_rows import PAPER
from ..store.files import atomic_path, write_text
from .calibration import REFERENCE_KEYS
from .fit_checks import column, completed, setting_file, study_of, sweep
from .fit_plan import FitPlan
from .fit_reference import SEEDS, reference_of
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


def ten_best(
    plan: FitPlan,
    out: Path,
    seeds: Sequence[int],
    tolerance: float,
    most: int,
    workers: int | None,
    command: list[str],
    calibration: tuple[int, float | None] = (SEEDS, None),
) -> list[Path]:
    """`ten_best` of the module's doc; ``calibration``: the seeds and duration each setting's
    reference availabilities are measured with (`scenarios.procedures.fit_reference.reference_of`)."""
    ranked = completed(study_of(plan, out))
    chosen = [t for t in ranked if t.value <= ranked[0].value + tolerance][:most]
    entries = []
    for rank, trial in enumerate(chosen, 1):
        print(f"setting {rank} of {len(chosen)}: evaluation {trial.number}, loss {trial.value:.2f}")
        # model A compares against the robot's own reference availabilities (PLAN.md amendment 1)
        reference = reference_of(setting_file(plan, out, trial), workers, *calibration)
        pset = setting_file(plan, out, trial, reference)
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
        card = scorecard(records)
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
                "reference": {key: reference[key] for key in REFERENCE_KEYS},
                "columns": cols,
                "verdicts": {c["id"]: c["pass"] for c in card["claims"]},
                "effect_sizes": {k: v["ours"] for k, v in card["effect_sizes"].items()},
            }
        )
        write_ten_best(plan, out, seeds, tolerance, command, entries, len(chosen))
    return write_ten_best(plan, out, seeds, tolerance, command, entries, len(chosen))


def write_ten_best(
    plan: FitPlan, out: Path, seeds: Sequence[int], tolerance: float, command: list[str], entries: list, chosen: int
) -> list[Path]:
    """``OUT/ten-best.md`` and ``.json`` from the settings done so far (of ``chosen``): rewritten after
    each setting, so that a stopped stage shows what it has."""
    data = {
        "seeds": [int(s) for s in seeds],
        "tolerance": tolerance,
        "settings": entries,
        "chosen": chosen,
        "complete": len(entries) == chosen,
        "command": command,
    }
    ids = [c for c in ("a", "b", "c", "d") if entries and c in entries[0]["verdicts"]]
    md = [
        f"# The {chosen} best settings within ΔL <= {tolerance:g}: their A columns and the claims",
        "",
        *(
            []
            if len(entries) == chosen
            else [f"**Partial: {len(entries)} of the {chosen} settings done; the same command resumes.**", ""]
        ),
        f"Seeds {min(seeds)}-{max(seeds)} ({len(seeds)} environments per condition), models NA and A, each "
        "setting with its own reference availabilities measured on it (PLAN.md, amendment 1); claim (e) "
        "needs the choice maps and is not run here.",
        "",
        "`" + " ".join(["python", "-m", *command]) + "`",
        "",
        "| rank | evaluation | loss | a_ref_E, a_ref_Ep | "
        + " | ".join(f"{c} survived NA → A [paper]" for c in plan.conditions)
        + " | 4E1Ep Sleep A/NA | "
        + " | ".join(f"({i})" for i in ids)
        + " |",
        "|---|---|---|---|" + "---|" * len(plan.conditions) + "---|" + "---|" * len(ids),
    ]
    for e in entries:
        ratio = e["effect_sizes"].get("sleep_ratio_4E1Ep")
        md.append(
            f"| {e['rank']} | {e['evaluation']} | {e['loss']:.1f} | "
            f"{e['reference']['a_ref_E']:g}, {e['reference']['a_ref_Ep']:g} | "
            + " | ".join(
                f"{e['columns'][f'{c}/NA']['survivors']} → {e['columns'][f'{c}/A']['survivors']} of {len(seeds)} "
                f"[{PAPER[(c, 'NA')]['n']} → {PAPER[(c, 'A')]['n']} of 50]"
                for c in plan.conditions
            )
            + f" | {'—' if ratio is None else f'{ratio:.2f}'} | "
            + " | ".join(verdict(e["verdicts"][i]) for i in ids)
            + " |"
        )
    md += ["", "Spread: " + ", ".join(_spread(entries, i) for i in ids) + ".", ""]
    return [
        write_text(out / "ten-best.md", "\n".join(md)),
        write_text(out / "ten-best.json", json.dumps(data, indent=1, sort_keys=True) + "\n"),
    ]


def _spread(entries: Sequence[dict], cid: str) -> str:
    verdicts = [e["verdicts"][cid] for e in entries]
    text = f"({cid}) passes in {sum(v is True for v in verdicts)} of {len(verdicts)}"
    untestable = sum(v is None for v in verdicts)
    return text + (f" (not testable in {untestable})" if untestable else "")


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
