"""What the paper's claims depend on: one-at-a-time changes and a Morris screening.

    python -m scenarios.sensitivity --out results/sensitivity --seeds 1030-1033 \\
        [--base selection/parameters.yaml] [--trajectories 2] [--levels 4] [--calibrate-seeds 4] \\
        [--only oat|morris] [--workers N]

Around a base parameter set (default: the packaged defaults):

- **one at a time** (OAT): every discrete option of `DISCRETE` set, alone, to each of its
  other values;
- **Morris** (SALib's ``morris.sample``/``morris.analyze``, Morris 1991, with Campolongo's
  μ*): the continuous parameters of `FACTORS` over the ranges given there, ``--trajectories``
  trajectories on a ``--levels`` grid, i.e. trajectories × (factors + 1) points.

The points are `scenarios.procedures.sensitivity`'s, their analysis
`scenarios.analysis.sensitivity`'s. Every point is a variant of a `scenarios.procedures.study` plan (its own folder, parameters, calibrated
a_ref, fingerprinted resumable sweep, claims scorecard), run on the given exploration seeds;
``OUT/plan.yaml`` is that plan. The analysis, from the results alone, writes
``OUT/sensitivity.md`` / ``.json`` and ``OUT/sensitivity.png``: μ* and σ of each outcome per
factor, and for each factor and claim the share of points that pass at each level of the
factor; and the OAT table (each option's verdicts and outcomes beside the base's).
"""

from __future__ import annotations

import json
import math
import sys
import time
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from robot.param_values import is_real

from . import CONDITIONS
from .analysis.sensitivity import FACTORS, analyse_morris, figure, outcomes, render
from .cli import ArgumentParser, UsageError, check_plan_size, run
from .options import add_integer, add_out, add_seed_count, add_seed_list, add_workers
from .procedures.sensitivity import (
    morris_points,
    morris_variants,
    most_points,
    oat_variants,
    plan_data,
    plan_places,
    write_plan,
)
from .procedures.study import check_variant_folder, run_variant
from .procedures.study_plan import check_plan, variant_parameters
from .procedures.study_summary import records_version, render_summary, with_versions
from .store.files import repository_name, write_text
from .store.result_files import JsonlAppender, read_json_object, read_log


def main(argv: Sequence[str] | None = None) -> int:
    parser = ArgumentParser(prog="python -m scenarios.sensitivity", description=__doc__.splitlines()[0])
    add_out(parser, "output folder (plan.yaml, one subfolder per point, sensitivity.md)", required=True)
    parser.add_argument(
        "--base",
        default=str(Path(__file__).resolve().parents[1] / "selection" / "parameters.yaml"),
        help="the parameter set varied around (preset name or YAML file; default: the packaged one)",
    )
    add_seed_list(parser, ["1030-1033"], help="exploration seeds (1000 and up; default 1030-1033)")
    add_integer(parser, "--trajectories", 1, 100, 2, "Morris trajectories (default 2)")
    add_integer(parser, "--levels", 2, 20, 4, "Morris grid levels (default 4)")
    add_seed_count(parser, 4, "--calibrate-seeds", lo=0, help="a_ref calibration seeds per point, 0: the base's")
    parser.add_argument("--only", choices=("oat", "morris"), default=None)
    add_workers(parser)
    parser.add_argument("--quiet", action="store_true")
    parser.add_argument(
        "--report",
        action="store_true",
        help="run nothing: rebuild sensitivity.md from OUT/sensitivity.json and the points' records",
    )
    args = parser.parse_args(argv)
    if args.report:
        return rebuild(Path(args.out))
    try:
        import SALib  # noqa: F401  (an optional extra)
    except ImportError:
        raise UsageError("the Morris screening needs SALib: pip install '.[sensitivity]'") from None
    seeds = args.seeds
    if min(seeds) < 1000:
        raise UsageError("--seeds: the sensitivity study runs on exploration seeds only (1000 and up)")
    points = most_points(args.trajectories, args.only)
    check_plan_size(
        points * (len(seeds) * 2 * len(CONDITIONS) + args.calibrate_seeds),
        "--seeds, --trajectories, --calibrate-seeds",
        f"up to {points} points x ({len(seeds)} seeds x 2 models x {len(CONDITIONS)} conditions "
        f"+ {args.calibrate_seeds} calibration seeds)",
    )
    out = Path(args.out)
    seed_text = ",".join(str(s) for s in seeds)
    # the plan is checked whole before anything is written; what the flags gave is named by the flag
    where = plan_places(out / "plan.yaml")
    probe = check_plan(plan_data(args.base, seed_text, args.calibrate_seeds, {"base": {}}), where, Path.cwd())
    base_params = variant_parameters(probe["base"], {})
    points = morris_points(args.trajectories, args.levels)
    variants = {}
    if args.only != "morris":
        variants.update(oat_variants(base_params))
    if args.only != "oat":
        variants.update(morris_variants(points))
    plan = check_plan(plan_data(args.base, seed_text, args.calibrate_seeds, variants), where, Path.cwd())
    for name in variants:  # a point's folder made with other seeds is refused before anything runs
        check_variant_folder(out / name, plan)
    out.mkdir(parents=True, exist_ok=True)
    write_plan(out, plan)
    np.savetxt(out / "morris_points.csv", points, delimiter=",", header=",".join(FACTORS), comments="")
    started = time.time()
    rows = {}
    for i, name in enumerate(variants):
        print(f"point {i + 1}/{len(variants)}: {name}", file=sys.stderr, flush=True)
        row = run_variant(out, name, plan, args.workers, not args.quiet, log=lambda m: None)
        row["outcomes"] = outcomes(row)
        rows[name] = row
    wall = time.time() - started
    morris = analyse_morris(points, rows, args.levels) if args.only != "oat" else None
    trials = len(variants) * len(seeds) * 2 * len(CONDITIONS)
    ran = sum(r.get("trials_run") or 0 for r in rows.values())
    with JsonlAppender(out / "runs.jsonl") as log:  # one line per invocation: what ran, how long it took
        log.append(
            {
                "argv": list(sys.argv[1:] if argv is None else argv),
                "trials_run": ran,
                "wall_s": wall,
                "finished": time.strftime("%Y-%m-%dT%H:%M:%S%z"),
            }
        )
    runs = [
        r
        for r in read_log(out / "runs.jsonl")  # every invocation's line that holds both numbers
        if all(is_real(r.get(k)) and math.isfinite(r[k]) for k in ("wall_s", "trials_run"))
    ]
    meta = {
        "base": repository_name(args.base),
        "seeds": seeds,
        "calibrate_seeds": args.calibrate_seeds,
        "points": len(variants),
        "trials": trials,
        "wall_s": sum(r["wall_s"] for r in runs),
        "trials_run": sum(r["trials_run"] for r in runs),
        "invocations": len(runs),
        "trajectories": args.trajectories,
        "levels": args.levels,
        "version": records_version([{"version": r.get("version")} for r in rows.values()]),
    }
    oat_rows = [r for n, r in rows.items() if n.startswith("oat-")]
    write_text(
        out / "sensitivity.json",
        json.dumps({"meta": meta, "rows": rows, "morris": morris}, indent=1, default=str) + "\n",
    )
    write_text(out / "sensitivity.md", render(rows.get("base"), oat_rows, morris, meta))
    write_text(out / "summary.md", render_summary(plan, list(rows.values())))
    if morris:
        figure(morris, out / "sensitivity.png")
    print(f"{out / 'sensitivity.md'} ({wall / 60:.1f} min, {trials} trials)")
    return 0


def rebuild(out: Path) -> int:
    """sensitivity.md again from OUT/sensitivity.json (rows, Morris indices, meta), nothing run;
    a meta made before it carried the version gets the points' records' version."""
    data = read_json_object(
        out / "sensitivity.json",
        "a sensitivity study",
        {"rows": dict, "meta": dict},
        "no study to rebuild: run the sensitivity study",
    )
    rows, morris, meta = data["rows"], data.get("morris"), data["meta"]
    if not meta.get("version"):
        rows = dict(zip(rows, with_versions(list(rows.values()), out)))
        meta = {
            **meta,
            "base": repository_name(meta["base"]),
            "version": records_version([{"version": r["version"]} for r in rows.values()]),
        }
    write_text(out / "sensitivity.json", json.dumps({**data, "meta": meta, "rows": rows}, indent=1, default=str) + "\n")
    oat_rows = [r for n, r in rows.items() if n.startswith("oat-")]
    write_text(out / "sensitivity.md", render(rows.get("base"), oat_rows, morris, meta))
    print(out / "sensitivity.md")
    return 0


if __name__ == "__main__":
    run(main)
