"""The survival experiment of Coninx et al. (Table 1), in parallel and resumable.

    python -m scenarios.experiment --conditions 1E1Ep 4E1Ep 1E4Ep --environments 50 \\
        --out results/table1 [--seeds 1000-1019 ...] [--parameters PRESET|FILE] [--workers N] \\
        [--duration S] [--selector NAME] [--scheduler tcp://HOST:PORT] [--body dynamic|kinematic] [--choice] \\
        [--no-report]
    python -m scenarios.experiment --conditions 1E1Ep 4E1Ep 1E4Ep --environments 50 --models NA \
        --selectors cbg gpr wta ite --out results/compare      (selectors side by side: compare.md)

Every environment seed 0 .. N-1 (or those of ``--seeds``) of every condition runs twice on the same layout, with
model NA (rho frozen) and model A (rho adapts). Each trial lasts the scenarios' own ``duration_s:`` and runs
their own ``selector:`` (else the CBG) unless ``--duration`` / ``--selector`` set them for all; conditions
whose own settings differ are refused, as is a condition given twice (by two spellings of one file, or two
files of the same content: the same trials). One process per trial (``--workers``,
default: every core), or the workers of a Dask distributed cluster (``--scheduler``,
needs ``pip install .[distributed]``). A progress bar shows the time left. ``--body`` imposes a
drive model on every scenario the command runs, the exposures and the choice maps included:
``kinematic`` for Stage's position model (`robot.kinematic`), ``dynamic`` for the wheeled robot.

Every finished trial is appended at once, as one line, to ``OUT/results.jsonl``, with
its parameters and seed; a trial that raises is appended to ``OUT/errors.jsonl`` and the
rest go on (if every one raised, the command ends with one line naming errors.jsonl and the
first error: exit 2 when they were bad input, a plug-in breaking its protocol, else 1). An interrupted run (Ctrl-C, kill -9) loses no finished trial: running the
same command again reads ``results.jsonl``, skips every trial already there and runs the
others. A truncated last line (a kill during a write) is ignored and its trial rerun.
At the end the report (``scenarios.analysis.report``) is written into OUT, and with ``--choice``
the choice maps after exposure to each condition (``OUT/choice/``). With ``--selectors``
every selector runs on the same environments (``--models`` chooses NA, A or both) and the
report is the comparison (`scenarios.analysis.compare`: compare.md, compare.csv, compare_survival.png).

The folder holds one experiment (see `scenarios.procedures.sweep_folder` and
`scenarios.procedures.sweep`): its settings are written once
to ``OUT/manifest.json``; a trial is reused only when its fingerprint matches exactly;
a rerun with other settings is refused with one line naming them (``--fresh`` moves the
old files aside into ``OUT/old-<time>/`` and starts again); a second sweep on the same
folder is refused while the first runs (``--wait`` queues behind it instead).
"""

from __future__ import annotations

import sys
import time
from collections.abc import Sequence
from pathlib import Path

from selection import SELECTORS

from . import CONDITIONS
from .analysis.choice_maps import EXPERIMENT_GRID, choice_key
from .analysis.report import build_report
from .cli import ArgumentParser, UsageError, check_conditions, check_parameters, check_plan_size, run
from .core.checks import layout_names
from .core.errors import ConditionsError
from .flags import check_selector_flags
from .options import add_body, add_duration, add_environments, add_out, add_seed_list, add_workers
from .procedures.choice_grid import choice_grid
from .procedures.exposure import rho_for
from .procedures.sweep import run_sweep
from .procedures.sweep_plan import make_plan
from .store.result_files import JsonlAppender
from .store.results import MODELS


def main(argv: Sequence[str] | None = None) -> int:
    parser = ArgumentParser(prog="python -m scenarios.experiment", description=__doc__.splitlines()[0])
    parser.add_argument(
        "--conditions",
        nargs="+",
        default=list(CONDITIONS),
        metavar="CONDITION",
        help=f"shipped scenarios ({', '.join(layout_names())}) or scenario files (.yaml)",
    )
    add_environments(parser, None, help="environment seeds 0 .. N-1 (default 50)")
    add_seed_list(parser, help="environment seeds instead: ranges and lists, e.g. 1000-1019 or 3,5,7")
    parser.add_argument(
        "--parameters",
        default=None,
        metavar="PRESET|FILE",
        help="parameter set under the layouts' own overrides (a preset name or a YAML file)",
    )
    add_out(parser, "output folder (results.jsonl, table1.*, figures)", required=True)
    add_workers(parser)
    add_duration(parser, None, "s per trial (default: the scenarios' own duration_s, 1800 for the shipped ones)")
    parser.add_argument(
        "--selector",
        default=None,
        metavar="NAME|MODULE:CLASS",
        help=f"default: the scenarios' own selector:, else cbg; {', '.join(sorted(SELECTORS))} "
        "or a plug-in package.module:ClassName",
    )
    parser.add_argument(
        "--selectors",
        nargs="+",
        default=None,
        metavar="SELECTOR",
        help="run several selectors on the same environments and compare them (compare.md)",
    )
    parser.add_argument(
        "--models",
        nargs="+",
        default=None,
        metavar="MODEL",
        choices=list(MODELS),
        help="NA (rho frozen), A (rho adapts); default both",
    )
    parser.add_argument("--scheduler", default=None, help="Dask scheduler address, e.g. tcp://127.0.0.1:8786")
    add_body(parser)
    parser.add_argument("--choice", action="store_true", help="also write the choice maps after each exposure")
    parser.add_argument("--no-report", action="store_true", help="skip the report at the end")
    parser.add_argument(
        "--fresh", action="store_true", help="start afresh: move the folder's old experiment files into OUT/old-<time>/"
    )
    parser.add_argument("--wait", action="store_true", help="if another sweep holds the folder, wait for it")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    args = parser.parse_args(argv)
    for condition in args.conditions:  # a shipped scenario's name, or a scenario file of one's own
        if not (condition.endswith((".yaml", ".yml")) and Path(condition).is_file()):
            check_conditions([condition], "--conditions", layout_names())
    if args.seeds is not None and args.environments is not None:
        raise UsageError("--seeds and --environments both name the seeds: give one")
    seeds = (
        args.seeds if args.seeds is not None else list(range(50 if args.environments is None else args.environments))
    )
    check_parameters(args.parameters)
    check_selector_flags([args.selector])
    check_selector_flags(args.selectors or [], "--selectors")
    if args.scheduler is not None:
        if "://" not in args.scheduler:
            raise UsageError(f"--scheduler: expected an address such as tcp://HOST:PORT (got {args.scheduler!r})")
        try:
            import distributed  # noqa: F401
        except ImportError:
            raise UsageError("--scheduler needs Dask's distributed scheduler: pip install '.[distributed]'") from None
    out = Path(args.out)  # checked as it was read
    if args.selector is not None and args.selectors is not None:
        raise UsageError("--selector and --selectors both name the selector: give one")
    selectors = args.selectors or [args.selector]
    if len(set(selectors)) != len(selectors):
        raise UsageError("--selectors: a selector is named twice")
    models = args.models or list(MODELS)
    if len(set(models)) != len(models):
        raise UsageError("--models: a model is named twice")
    if args.choice and len(selectors) > 1:
        raise UsageError("--choice runs the choice maps of one selector: give --selector, not --selectors")
    check_plan_size(
        len(args.conditions) * len(seeds) * len(models) * len(selectors),
        "--conditions, --environments/--seeds, --models, --selectors",
        f"{len(args.conditions)} conditions x {len(seeds)} seeds x {len(models)} models x {len(selectors)} selectors",
    )
    try:
        the_plan = make_plan(
            args.conditions,
            seeds,
            selectors if len(selectors) > 1 else selectors[0],
            args.duration,
            args.parameters,
            models,
            drive=args.body,
        )
    except ConditionsError as err:
        flag = {"selector": "; --selector sets one for all", "duration_s": "; --duration sets one for all"}
        raise UsageError(f"--conditions: {err.detail}{flag.get(err.setting, '')}") from None
    command = list(sys.argv[1:] if argv is None else argv)

    started = time.time()
    try:
        counts = run_sweep(
            out,
            the_plan,
            args.workers,
            args.scheduler,
            progress=not args.quiet,
            fresh=args.fresh,
            wait=args.wait,
            command=command,
        )
    except OSError as err:  # the folder itself could not be prepared
        print(f"error: {out}: {err.strerror or err}", file=sys.stderr)
        return 1
    if counts["set_aside"]:
        print(f"the folder's previous experiment was moved to {counts['set_aside']}")
    print(
        f"{counts['ran']} trials run, {counts['reused']} reused from {out / 'results.jsonl'}, "
        f"{counts['crashed']} crashed (see {out / 'errors.jsonl'}); {counts['wall_s']:.0f} s"
    )
    if args.choice:
        for label in ("rho0", *CONDITIONS):
            s = choice_grid(
                out / "choice",
                label,
                rho_for(label, args.parameters, drive=args.body),
                EXPERIMENT_GRID["step"],
                EXPERIMENT_GRID["seed"],
                the_plan.settings["selector"],
                EXPERIMENT_GRID["time_limit_s"],
                workers=args.workers,
                parameters=args.parameters,
                experiment=choice_key(the_plan.settings),
                drive=args.body,
            )
            reused = " (reused: same fingerprint)" if s.get("reused") else ""
            print(f"choice after {label}: E chosen in {s['share_E']:.0%} of cells, Ep in {s['share_Ep']:.0%}{reused}")
    wall = time.time() - started
    with JsonlAppender(out / "runs.jsonl") as log:  # one line per invocation: what ran and how long it took
        log.append(
            {"argv": command, "counts": counts, "wall_s_total": wall, "finished": time.strftime("%Y-%m-%dT%H:%M:%S%z")}
        )
    if not args.no_report:
        for path in build_report(out):
            print(path)
    return 0


if __name__ == "__main__":
    run(main)
