"""A study: several parameter sets (variants) run through the same experiment, side by side.

    python -m scenarios.study PLAN.yaml --out results/exploration [--workers N] [--only NAME ...]

The plan (a YAML file) names a base parameter set, the variants as changes to it, and the
experiment every variant runs::

    base: v0.2-table1             # a preset name or a YAML file (complete or partial)
    conditions: [1E1Ep, 4E1Ep, 1E4Ep]
    seeds: 1000-1009              # as --seeds: ranges and lists
    duration_s: 1800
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
3. the fingerprinted, resumable sweep (`scenarios.sweep`) of the experiment, and its report
   with the claims scorecard (claims.md, claims.json), plus the choice maps if asked.

Then ``OUT/summary.md`` and ``OUT/summary.json`` put every variant's verdicts and main
figures side by side. Interrupting loses no finished trial: the same command resumes.
The procedure is `scenarios.protocols.study`; this module is its command line.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path
from typing import Sequence

from .cli import ArgumentParser, UsageError, check_output, run
from .files import write_text
from .protocols.study import read_plan, render_summary, run_variant, summarise_folder, variant_parameters


def main(argv: Sequence[str] | None = None) -> int:
    parser = ArgumentParser(prog="python -m scenarios.study", description=__doc__.splitlines()[0])
    parser.add_argument("plan", help="the study plan (YAML)")
    parser.add_argument("--out", required=True, help="output folder (one subfolder per variant)")
    parser.add_argument("--workers", type=int, default=None)
    parser.add_argument("--only", nargs="+", default=None, metavar="VARIANT", help="run only these variants")
    parser.add_argument("--quiet", action="store_true")
    args = parser.parse_args(argv)
    check_output(args.out, "--out", folder=True)
    plan = read_plan(Path(args.plan))
    names = list(plan["variants"])
    if args.only:
        missing = [n for n in args.only if n not in plan["variants"]]
        if missing:
            raise UsageError(f"--only: no variant {missing[0]!r}; the plan has {', '.join(names)}")
        names = [n for n in names if n in args.only]
    for name in plan["variants"]:  # every variant's parameters are checked before anything runs
        variant_parameters(plan["base"], plan["variants"][name])
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    started = time.time()
    rows = []
    for name in plan["variants"]:
        if name in names:
            rows.append(run_variant(out, name, plan, args.workers, not args.quiet,
                                    log=lambda m: print(m, file=sys.stderr)))
        elif (out / name / "claims.json").exists():  # summarised from what an earlier run left
            rows.append(summarise_folder(out / name, name, plan["variants"][name]))
    wall = time.time() - started
    write_text(out / "summary.json", json.dumps({"plan": {**plan, "base": str(plan["base"])}, "rows": rows,
                                                 "wall_s": wall}, indent=1, default=str) + "\n")
    write_text(out / "summary.md", render_summary(plan, rows))
    print(render_summary(plan, rows))
    print(f"{out / 'summary.md'} ({wall:.0f} s)")
    return 0


if __name__ == "__main__":
    run(main)
