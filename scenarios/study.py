"""A study: several parameter sets (variants) run through the same experiment, side by side.

    python -m scenarios.study PLAN.yaml --out results/exploration [--workers N] [--only NAME ...]

The plan (a YAML file) names a base parameter set, the variants as changes to it, and the
experiment every variant runs::

    base: v0.2-table1             # a preset name or a YAML file (complete or partial), relative to the plan
    conditions: [1E1Ep, 4E1Ep, 1E4Ep]
    seeds: 1000-1009              # as --seeds: ranges and lists; or a YAML list, [1000, 1003-1005]
    duration_s: 1800              # s per trial (default: the conditions' own duration_s)
    calibrate_seeds: 10           # re-measure a_ref for every variant (0: keep the base's)
    choice: [product-md]          # variants that also get the four mirrored choice maps
    variants:
      legacy: {}
      product: {saliences: {sleep_input: product}, motivation: {rho0: {Sleep: 0.3}}}

For each variant, in ``OUT/<variant>/``:

1. ``parameters.yaml``: the base with the variant's changes, complete (every key), so it
   keeps its meaning whatever the packaged defaults become;
2. with ``calibrate_seeds``, the reference availabilities of *that* variant's reference
   robot (model NA in 1E1Ep, `scenarios.calibrate`, cached by fingerprint) written into it,
   since a variant that changes how the robot behaves changes what it sees;
3. the fingerprinted, resumable sweep (`scenarios.procedures.sweep`) of the experiment, and its report
   with the claims scorecard (claims.md, claims.json), plus the choice maps if asked.

Then ``OUT/summary.md`` and ``OUT/summary.json`` put every variant's verdicts and main
figures side by side. Interrupting loses no finished trial: the same command resumes.

The whole plan is checked before anything runs (every key, every variant's parameters).
Each variant's row is kept in ``OUT/<variant>/row.json`` under the fingerprint of what made
it (its complete parameters, the conditions' settings, seeds, duration, calibration, choice
maps, project version). A variant not run this time (``--only``) is summarised only from a
row this plan would make: a folder left by another plan is named and left out, never mixed in.
The procedure is `scenarios.procedures.study` (its plan `study_plan`, its summary
`study_summary`); this module is its command line.
"""

from __future__ import annotations

import json
import sys
import time
from collections.abc import Sequence
from pathlib import Path

from .cli import ArgumentParser, UsageError, check_output, check_plan_size, run
from .options import add_out, add_workers
from .procedures.study import check_variant_folder, reused_row, run_variant, variant_fingerprint
from .procedures.study_plan import read_plan
from .procedures.study_summary import render_summary, with_versions
from .store.files import write_text
from .store.result_files import read_json_object


def main(argv: Sequence[str] | None = None) -> int:
    parser = ArgumentParser(prog="python -m scenarios.study", description=__doc__.splitlines()[0])
    parser.add_argument("plan", help="the study plan (YAML)")
    add_out(parser, "output folder (one subfolder per variant)", required=True)
    add_workers(parser)
    parser.add_argument("--only", nargs="+", default=None, metavar="VARIANT", help="run only these variants")
    parser.add_argument("--quiet", action="store_true")
    parser.add_argument(
        "--report",
        action="store_true",
        help="run nothing: rebuild summary.md from OUT/summary.json and the variants' records",
    )
    args = parser.parse_args(argv)
    check_output(args.out, "--out", folder=True)
    plan = read_plan(Path(args.plan))
    if args.report:
        return rebuild(plan, Path(args.out))
    names = list(plan["variants"])
    if args.only:
        missing = [n for n in args.only if n not in plan["variants"]]
        if missing:
            raise UsageError(f"--only: no variant {missing[0]!r}; the plan has {', '.join(names)}")
        names = [n for n in names if n in args.only]
    seeds, conditions = len(plan["seeds"]), len(plan["conditions"])
    check_plan_size(
        len(names) * (seeds * conditions * 2 + plan["calibrate_seeds"]),
        f"{args.plan}, --only",
        f"{len(names)} variants x ({seeds} seeds x {conditions} conditions x 2 models + "
        f"{plan['calibrate_seeds']} calibration seeds)",
    )
    out = Path(args.out)
    for name in names:  # a variant folder another plan made is refused before anything runs
        check_variant_folder(out / name, plan)
    out.mkdir(parents=True, exist_ok=True)
    started = time.time()
    rows, left_out = [], []
    for name in plan["variants"]:
        if name in names:
            rows.append(
                run_variant(out, name, plan, args.workers, not args.quiet, log=lambda m: print(m, file=sys.stderr))
            )
            continue
        row = reused_row(out / name, variant_fingerprint(plan, name))  # only a row this plan would make
        if row is not None:
            rows.append(row)
        elif (out / name).exists():
            left_out.append(name)
    if left_out:
        print(
            f"warning: left out of the summary: {', '.join(left_out)} (their folders in {out} hold another "
            f"plan's results, or predate fingerprinted study rows); run them with --only {' '.join(left_out)} "
            "(trials of the same settings are reused)",
            file=sys.stderr,
        )
    wall = time.time() - started
    write_text(
        out / "summary.json",
        json.dumps(
            {"plan": {**plan, "base": str(plan["base"])}, "rows": rows, "left_out": left_out, "wall_s": wall},
            indent=1,
            default=str,
        )
        + "\n",
    )
    write_text(out / "summary.md", render_summary(plan, rows, left_out))
    print(render_summary(plan, rows, left_out))
    print(f"{out / 'summary.md'} ({wall:.0f} s)")
    return 0


def rebuild(plan: dict, out: Path) -> int:
    """summary.md (and .json) again from the rows already in OUT/summary.json, nothing run."""
    data = read_json_object(
        out / "summary.json", "a study summary", {"rows": list}, "no summary to rebuild: run the study"
    )
    rows, left_out = data["rows"], data.get("left_out", [])
    rows = with_versions(rows, out)
    write_text(out / "summary.json", json.dumps({**data, "rows": rows}, indent=1, default=str) + "\n")
    write_text(out / "summary.md", render_summary(plan, rows, left_out))
    print(out / "summary.md")
    return 0


if __name__ == "__main__":
    run(main)
