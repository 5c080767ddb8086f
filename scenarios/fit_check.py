"""What a fit's answer is worth (issue 20): validation, knife edges, and the ten best settings' A columns.

    python -m scenarios.fit_check results/fit/PLAN.yaml --out results/fit \\
        [--stage validate|robustness|ten-best|reach|figures|all|reference|preset|reported] [--workers N]

Run after ``python -m scenarios.fit`` (from its study in ``OUT/fit.sqlite3``), by the rules its
PLAN.md fixed before the fit:

- ``validate``: the best setting (as a parameter set, ``OUT/best.yaml``) run as model NA on fresh
  exploration seeds (``--validation-seeds``, 50 environments), judged by the plan's criterion
  (`judge`: survivors inside the central 95 % interval of Binomial(n, p_paper), mean T within
  150 s, the Sleep shares within 5 points; C_Ep within 0.0003, reported but not blocking) ->
  ``OUT/validation.md`` and ``.json``.
- ``robustness``: each continuous knob of the best setting moved by ±10 % (``--step``), one at a
  time, on the fit's own seeds (the fit's cache serves the centre);
  a knob is a knife edge if a move shifts a survivor count by more than ``--edge`` (4 of 20) ->
  ``OUT/robustness.md`` and ``.csv``.
- ``ten-best``: the settings within ``--tolerance`` (ΔL <= 14.1) of the best, at most ten, each
  run NA and A on ``--ten-best-seeds`` and scored by the claims (`scenarios.analysis.scorecard.scorecard`;
  (e) needs choice maps and is not run here) -> ``OUT/ten-best.md`` and ``.json``.
- ``reach``: per target, the closest any evaluation came (the smallest |z|), which one, and what
  that evaluation gave up on the other targets; a target no evaluation brings within |z| <= 2
  is named unreached -> ``OUT/reach.md`` (from the study alone: nothing runs).
- ``reference`` (only when named): the best setting's own reference availabilities a_ref_E,
  a_ref_Ep, measured on it as ``scenarios.calibrate`` measures the default's (model NA in 1E1Ep,
  20 environments of 30 min) -> ``OUT/reference.json``: model A compares against them
  (`scenarios.procedures.fit_reference`; PLAN.md, amendment 1).
- ``preset`` (only when named, after ``validate`` and ``reference``): the best setting, with its
  reference, as the shipped preset ``selection/presets/coninx2011-fit.yaml`` (``--preset``), its
  header naming the study, the evaluation, the validation's verdict and this command:
  `scenarios.procedures.fit_answer.write_preset`.
- ``reported`` (only when named, after the preset's Table 1 on seeds 0-49: ``python -m
  scenarios.experiment --parameters coninx2011-fit ... --out results/table1-fit``): that NA
  column judged by the same rule, C_Ep's bound included (the issue's test of the fit) ->
  ``OUT/reported.md`` and ``.json``; ``--table`` names the folder. Only the trials of the preset
  as it is now count, and the preset must be the study's best.
- ``figures``: the fit's trajectory (``OUT/fit-trajectory.png``, from ``fit.csv``) and the targets
  against the validated values with 95 % intervals (``OUT/fit-targets.png``, from
  ``validation.json``): `scenarios.analysis.fit_figures`.

The checks are `scenarios.procedures.fit_checks` (validation),
`scenarios.procedures.fit_dependence` (knife edges, reach), `scenarios.procedures.fit_ten_best` and
`scenarios.procedures.fit_answer` (the preset, and its test on the reported seeds). Every sweep goes through
the project's runner (resumable, fingerprinted); every table says the seeds and the command.
Model A runs here only in ``ten-best``, never inside the fit.
"""

from __future__ import annotations

import math
import sys
from collections.abc import Sequence
from pathlib import Path

from .analysis import fit_figures, scorecard
from .cli import ArgumentParser, UsageError, run
from .options import SeedList, add_out, add_workers
from .procedures.fit_answer import reported, write_preset
from .procedures.fit_checks import validate
from .procedures.fit_dependence import reach, robustness
from .procedures.fit_plan import PlanError, read_plan
from .procedures.fit_reference import SEEDS, write_reference
from .procedures.fit_ten_best import ten_best

STAGES = ("validate", "robustness", "ten-best", "reach", "figures")  # "all"; the others only when named
NAMED = ("reference", "preset", "reported")
PRESET = Path(__file__).resolve().parents[1] / "selection" / "presets" / "coninx2011-fit.yaml"
TABLE = Path("results") / "table1-fit"


def main(argv: Sequence[str] | None = None) -> int:
    parser = ArgumentParser(prog="python -m scenarios.fit_check", description=__doc__.splitlines()[0])
    parser.add_argument("plan", help="the fit's plan (YAML)")
    add_out(parser, "the fit's output folder (python -m scenarios.fit --out)", required=True)
    parser.add_argument("--stage", choices=(*STAGES, "all", *NAMED), default="all", help="which check (default: all)")
    parser.add_argument(
        "--preset",
        default=str(PRESET),
        help="where --stage preset writes, and reported reads (default: the shipped one)",
    )
    parser.add_argument(
        "--table",
        default=str(TABLE),
        help=f"the preset's Table 1 on seeds 0-49, for --stage reported (default {TABLE})",
    )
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
    parser.add_argument(
        "--reference-seeds",
        type=int,
        default=SEEDS,
        help=f"environments of a setting's reference measurement, for reference and ten-best (default {SEEDS})",
    )
    parser.add_argument(
        "--reference-duration",
        type=float,
        default=None,
        metavar="S",
        help="their duration in s (default: the reference scenario's own, 1800)",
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
        if min(seeds) < scorecard.EXPLORATION_SEED_MIN or set(seeds) & set(plan.seeds):
            raise UsageError(f"{flag}: exploration seeds (1000 and up) the fit did not use, got {min(seeds)}..")
    if (
        not (0.0 < args.step < 1.0)
        or args.edge < 0
        or not math.isfinite(args.tolerance)
        or args.tolerance < 0
        or args.most < 1
        or args.reference_seeds < 1
        or (args.reference_duration is not None and not args.reference_duration >= 30)
    ):
        raise UsageError(
            "--step in (0, 1), --edge >= 0, --tolerance >= 0, --most >= 1, --reference-seeds >= 1 "
            "and --reference-duration >= 30 (a measurement needs whole 25-s periods)"
        )
    calibration = (args.reference_seeds, args.reference_duration)
    out = Path(args.out)
    command = ["scenarios.fit_check", *(argv if argv is not None else sys.argv[1:])]
    stages = STAGES if args.stage == "all" else (args.stage,)
    written = []
    if "validate" in stages:
        written += validate(plan, out, validation, args.workers, command)
    if "robustness" in stages:
        written += robustness(plan, out, args.step, args.edge, args.workers, command)
    if "ten-best" in stages:
        written += ten_best(plan, out, tenbest, args.tolerance, args.most, args.workers, command, calibration)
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
    if args.stage == "reference":
        written += write_reference(plan, out, args.workers, command, *calibration)
    if args.stage == "preset":
        written += write_preset(plan, out, Path(args.preset), command)
    if args.stage == "reported":
        preset = Path(args.preset)
        name = preset.stem if preset.resolve() == PRESET else str(preset)  # as --parameters takes it
        written += reported(plan, out, Path(args.table), name, preset, command)
    for path in written:
        print(path)
    return 0


if __name__ == "__main__":
    run(main)
