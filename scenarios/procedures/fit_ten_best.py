"""How much the A column depends on the fit (issue 20, PLAN.md's last check): the ten best settings.

`ten_best`: the settings within ``tolerance`` (ΔL <= 14.1) of the best, at most ten, each run NA
and A on fresh exploration seeds, each with its own reference availabilities (measured on it:
`scenarios.procedures.fit_reference`, PLAN.md amendment 1), and scored by the claims
(`scenarios.analysis.scorecard.scorecard`; (e) needs choice maps and is not run here) ->
``OUT/ten-best.md`` and ``.json`` (rewritten after each setting: a stopped stage shows what it
has), and every trial as a row of ``OUT/ten-best-trials.csv`` (the sweeps under ``OUT/ten-best``
hold the full records).
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path

from ..analysis.effect_sizes import PAPER_EFFECTS
from ..analysis.scorecard import scorecard
from ..analysis.scorecard_render import verdict
from ..analysis.table1_rows import PAPER
from ..store.files import write_text
from .calibration import REFERENCE_KEYS
from .fit_checks import column, completed, setting_file, study_of, sweep
from .fit_plan import FitPlan
from .fit_reference import SEEDS, reference_of
from .fitting import write_trials

#: the effect sizes the report shows per setting, with the paper's value and a short label
EFFECTS = (
    ("sleep_ratio_4E1Ep", "4E1Ep Sleep A/NA"),
    ("c_ep_relative_fall_4E1Ep", "4E1Ep C_Ep fall"),
    ("ks_d_c_ep_4E1Ep", "4E1Ep KS D of C_Ep"),
)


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
        written = write_ten_best(plan, out, seeds, tolerance, command, entries, len(chosen))
    folders = {Path(e["parameter_set"]).stem for e in entries}
    return [*written, write_trials(out / "ten-best", out / "ten-best-trials.csv", folders)]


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
        "needs the choice maps and is not run here. The paper's values in brackets.",
        "",
        "`" + " ".join(["python", "-m", *command]) + "`",
        "",
        "| rank | evaluation | loss | a_ref_E, a_ref_Ep | "
        + " | ".join(
            f"{c} survived NA → A [{PAPER[(c, 'NA')]['n']} → {PAPER[(c, 'A')]['n']} of 50]" for c in plan.conditions
        )
        + " | "
        + " | ".join(f"{label} [{PAPER_EFFECTS[key]:.3g}]" for key, label in EFFECTS)
        + " | "
        + " | ".join(f"({i})" for i in ids)
        + " |",
        "|---|---|---|---|" + "---|" * (len(plan.conditions) + len(EFFECTS) + len(ids)),
    ]
    for e in entries:
        md.append(
            f"| {e['rank']} | {e['evaluation']} | {e['loss']:.1f} | "
            f"{e['reference']['a_ref_E']:g}, {e['reference']['a_ref_Ep']:g} | "
            + " | ".join(
                f"{e['columns'][f'{c}/NA']['survivors']} → {e['columns'][f'{c}/A']['survivors']} of {len(seeds)}"
                for c in plan.conditions
            )
            + " | "
            + " | ".join(_number(e["effect_sizes"].get(key)) for key, _ in EFFECTS)
            + " | "
            + " | ".join(verdict(e["verdicts"][i]) for i in ids)
            + " |"
        )
    md += ["", "Spread: " + ", ".join(_spread(entries, i) for i in ids) + ".", ""]
    if entries:
        md += [
            "Effect sizes across the settings: " + "; ".join(_range(entries, k, label) for k, label in EFFECTS) + ".",
            "",
        ]
    return [
        write_text(out / "ten-best.md", "\n".join(md)),
        write_text(out / "ten-best.json", json.dumps(data, indent=1, sort_keys=True) + "\n"),
    ]


def _number(v) -> str:
    return "—" if v is None else f"{v:.3g}"


def _spread(entries: Sequence[dict], cid: str) -> str:
    verdicts = [e["verdicts"][cid] for e in entries]
    text = f"({cid}) passes in {sum(v is True for v in verdicts)} of {len(verdicts)}"
    untestable = sum(v is None for v in verdicts)
    return text + (f" (not testable in {untestable})" if untestable else "")


def _range(entries: Sequence[dict], key: str, label: str) -> str:
    values = [e["effect_sizes"][key] for e in entries if e["effect_sizes"].get(key) is not None]
    if not values:
        return f"{label} not measured"
    return f"{label} {min(values):.3g} to {max(values):.3g} (paper {PAPER_EFFECTS[key]:.3g})"
