"""The fit's answer (issue 20): the best setting written as the shipped preset, and the preset
tested on the reported seeds.

`write_preset` writes the study's best setting as ``selection/presets/coninx2011-fit.yaml`` (once
the plan's budget is spent and the same evaluation is validated), with its own reference
availabilities (``OUT/reference.json``), so that the file is made by
the committed code; `reported` judges the NA column of that preset's Table 1 on seeds 0-49 by
the plan's rule (`scenarios.procedures.fit_checks.judge`), C_Ep's bound included: the issue's
test of the fit.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path

import yaml

from ..analysis.scorecard import REPORTED_SEEDS
from ..analysis.table1 import seed_text
from ..core.errors import InputError
from ..store.files import write_text
from ..store.result_files import read_folder
from .fit_checks import column, completed, criterion_table, judge, study_of
from .fit_plan import FitPlan, parameter_set, parameter_set_text
from .fit_reference import NAME, read_reference
from .sweep_plan import make_plan


def write_preset(plan: FitPlan, out: Path, path: Path, command: Sequence[str]) -> list[Path]:
    """The fit's answer as the shipped preset ``path`` (PLAN.md: ``coninx2011-fit``, whatever the
    verdict): the study's best setting, as `parameter_set_text`, under a header naming the
    study, the evaluation, its loss, the validation's verdict and the command that wrote it, so
    that the file is made by the committed code, not by hand. InputError before the plan's
    budget is spent, or without ``OUT/validation.json`` and ``OUT/reference.json`` (its own
    reference availabilities, `scenarios.procedures.fit_reference`) of this same evaluation."""
    done = completed(study_of(plan, out))
    if len(done) < plan.evaluations:
        raise InputError(
            f"{Path(out) / 'fit.sqlite3'}: {len(done)} of the plan's {plan.evaluations} evaluations are "
            "complete; the preset is the answer of the whole fit"
        )
    best = done[0]
    checked = Path(out) / "validation.json"
    if not checked.is_file():
        raise InputError(f"{checked}: missing; --stage validate checks the best setting first")
    validation = json.loads(checked.read_text())
    if validation.get("evaluation") != best.number:
        raise InputError(
            f"{checked}: validates evaluation {validation.get('evaluation')}, but the best is "
            f"evaluation {best.number}; run --stage validate again"
        )
    reference = read_reference(out, best.number)
    seeds = validation["seeds"]
    missed = sorted(  # the blocking targets (C_Ep is reported, not blocking: `judge`)
        {f"{r['condition']} {r['target']}" for r in validation["rows"] if not r["passed"] and r["blocking"]}
    )
    verdict = (
        "every target within the plan's bounds: the fitted setting is to become the default"
        if validation["default"]
        else f"misses {', '.join(missed)}: the defaults stay, and this preset is the fitted robot"
    )
    header = (
        f"The robot fitted to the paper's non-adaptive column (issue 20, {plan.source}).\n"
        f"The best of the {len(done)} evaluations of the fit {plan.study_name}: evaluation "
        f"{best.number}, loss {best.value:.2f}, on exploration seeds {seed_text(plan.seeds)}.\n"
        f"Validated as model NA on seeds {seed_text(seeds)} ({Path(out) / 'validation.md'}): {verdict}.\n"
        f"Its reference availabilities a_ref_E, a_ref_Ep measured on it, model NA in 1E1Ep on seeds "
        f"{seed_text(reference['seeds'])} ({Path(out) / NAME}, PLAN.md amendment 1).\n"
        f"Written by python -m {' '.join(command)}; not edited by hand (tests/test_fit_preset.py)."
    )
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    return [write_text(Path(path), parameter_set_text(plan, best.params, header, reference))]


def reported(
    plan: FitPlan,
    out: Path,
    table: Path,
    parameters: str,
    preset: Path,
    command: Sequence[str],
    seeds: Sequence[int] = REPORTED_SEEDS,
) -> list[Path]:
    """The issue's test of the fit: the NA column of Table 1 run with the fitted preset
    (``parameters``, the name or file the experiment was given; ``preset``, that file) on the
    reported seeds, judged by the plan's rule (`judge`) -> ``OUT/reported.md`` and ``.json``.
    Only the trials of the preset as it is now count (by fingerprint); InputError if the preset is
    not the study's best, or the table folder lacks any of its NA trials. The A column is the
    table's own report (``table/table1.md``, ``claims.md``): a prediction, not judged here."""
    best = completed(study_of(plan, out))[0]
    preset, table = Path(preset), Path(table)
    if not preset.is_file():
        raise InputError(f"{preset}: missing; --stage preset writes it")
    if yaml.safe_load(preset.read_text()) != parameter_set(plan, best.params, read_reference(out, best.number)):
        raise InputError(f"{preset}: not the study's best setting (evaluation {best.number}); run --stage preset again")
    the_plan = make_plan(plan.conditions, seeds, duration=plan.duration_s, parameters=parameters, models=("NA",))
    planned = set(the_plan.fingerprints)
    records = [r for r in read_folder(table) if r["fingerprint"] in planned] if table.is_dir() else []
    if len({r["fingerprint"] for r in records}) < len(planned):
        raise InputError(
            f"{table}: {len(records)} of the preset's {len(planned)} NA trials on seeds {seed_text(seeds)}; "
            f"python -m scenarios.experiment --parameters {parameters} --conditions {' '.join(plan.conditions)} "
            f"--environments {len(seeds)} --out {table} runs them"
        )
    columns = {c: column([r for r in records if r["condition"] == c]) for c in plan.conditions}
    verdict = judge(plan, columns)
    missed = [f"{r['condition']} {r['target']}" for r in verdict["rows"] if not r["passed"]]
    within = not missed
    data = {
        "evaluation": best.number,
        "parameters": parameters,
        "table": str(table),
        "seeds": [int(s) for s in seeds],
        "columns": columns,
        **verdict,
        "within": within,
        "command": list(command),
    }
    md = [
        "# The fitted robot on the reported seeds (model NA), judged by the plan's rule",
        "",
        f"The preset `{parameters}` (evaluation {best.number} of the fit) as model NA on seeds "
        f"{seed_text(seeds)} ({len(seeds)} environments per condition), from `{table}`: the fit's "
        "answer tested on the seeds the fit never saw, by the bounds PLAN.md fixed (here C_Ep's too, "
        "as the issue asks).",
        "",
        "`" + " ".join(["python", "-m", *command]) + "`",
        "",
        *criterion_table(plan, verdict),
        "",
        "**Within the paper's sampling error on every target.**"
        if within
        else f"**Not within the paper's sampling error on every target: misses {', '.join(missed)}.**",
        "",
        f"The A column, an out-of-sample prediction, is in `{table / 'table1.md'}`, with the claims' verdicts "
        f"in `{table / 'claims.md'}`.",
        "",
    ]
    return [
        write_text(out / "reported.md", "\n".join(md)),
        write_text(out / "reported.json", json.dumps(data, indent=1, sort_keys=True) + "\n"),
    ]
