"""Fit settings the paper leaves open to its non-adaptive column, with Optuna (issue 20).

    python -m scenarios.fit results/fit/PLAN.yaml --out results/fit [--workers N] [--quiet]

The plan (`scenarios.procedures.fit_plan`: conditions, exploration seeds, knobs, targets) is
read and checked; each evaluation is a fingerprinted NA sweep scored by its loss
(`scenarios.procedures.fitting`). The study lives in ``OUT/fit.sqlite3`` (``optuna-dashboard
sqlite:///OUT/fit.sqlite3`` reads it), so a stopped fit resumes; at the end ``OUT/fit.csv``,
``OUT/trials.csv``, ``OUT/best.json`` and ``OUT/best.yaml`` (a parameter set). A bad plan is one
line naming the file and key (exit 2).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from .cli import ArgumentParser, UsageError, run
from .options import add_out, add_workers
from .procedures.fit_checks import completed
from .procedures.fit_plan import PlanError, read_plan
from .procedures.fitting import fit


def main(argv: Sequence[str] | None = None) -> int:
    parser = ArgumentParser(prog="python -m scenarios.fit", description=__doc__.splitlines()[0])
    parser.add_argument("plan", help="the fit's plan (YAML)")
    add_out(parser, "output folder (fit.sqlite3, evals/, fit.csv, best.json)", required=True)
    add_workers(parser)
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    args = parser.parse_args(argv)
    try:
        plan = read_plan(args.plan)
    except PlanError as err:
        raise UsageError(str(err)) from None
    try:
        import optuna  # noqa: F401
    except ImportError:
        raise UsageError("the fit needs Optuna: pip install '.[fit]'") from None
    study = fit(plan, Path(args.out), args.workers, progress=not args.quiet)
    best = study.best_trial
    print(f"{len(completed(study))} evaluations complete; best {best.number}: loss {best.value:.2f}, {best.params}")
    print(Path(args.out) / "best.json")
    return 0


if __name__ == "__main__":
    run(main)
