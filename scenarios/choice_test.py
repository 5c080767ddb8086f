"""The behavioural choice test (Coninx et al., Figs. 5-6).

    python -m scenarios.choice_test --E 0.4 --Ep 0.7 [--exposure 1E1Ep|4E1Ep|1E4Ep] [--rho FILE]
        [--seed 0] [--selector NAME] [--time-limit S] [--body dynamic|kinematic] [--json]
    python -m scenarios.choice_test --grid --exposure 4E1Ep [--step 0.1] [--out results/choice]

The command line of `scenarios.procedures.choice` and `scenarios.procedures.choice_grid` (the
procedure is described there).

The robot stands in the choice arena (``scenarios/layouts/choice.yaml``) facing one E and
one Ep resource at equal distance, with its inner state set to (E, Ep) and its rho set to
the values reached after exposure to a condition (``--exposure``; see
`scenarios.exposure`), or read from a file (``--rho``: {"rho": {channel: value}} for every
channel of the arena's table), or the initial rho0 (neither), and then frozen. rho reaches
the robot by channel name, so an arena with a channel table of its own (``channels:``, in
any order, with channels of its own) gets each value on its own channel. It runs until it is
on one resource (blob width 45 degrees) or until the time limit (default: the arena's
``duration_s:``): the resource it is on is its choice ("none" at the limit). The robot runs
the arena's own ``selector:`` (else the CBG) unless ``--selector`` says otherwise. ``--grid``
runs every (E, Ep) cell of a grid and writes the Fig. 6 style map (PNG) and its data (CSV);
each finished run is kept as it finishes (``OUT/choice_<label>.<fingerprint>.runs.jsonl``),
so that an interrupted grid (Ctrl-C, exit 130) resumes on the same command. ``--body``
imposes a drive model on the arena and on the exposure that gives rho (``kinematic``: Stage's
position model, `robot.kinematic`).

Every cell is run twice: in the arena as shipped (E on the left) and in its mirror image
(`robot.scenario.mirrored`: E on the right). The chosen resource type is what counts; a
cell whose two answers differ is "split", and the grid summary reports the share of split
cells (``split_share``) and the E share of the mirrored map (``share_E_mirrored``). Each
run also reports ``co_selected``: whether ApproachE and ApproachEp were ever active in the
same cycle (their summed commands then nearly cancel and the side can decide).
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from robot.scenario import mirrored
from robot.scenario_files import load_scenario
from selection import SELECTORS

from . import CONDITIONS
from .cli import ArgumentParser, UsageError, check_output, check_parameters, run
from .core.checks import scenario_file
from .cycle.settings import scenario_channels, selector_of, validate_scenario
from .flags import check_selector_flags
from .options import add_body, add_duration, add_grid_step, add_number, add_out, add_seed, add_workers
from .procedures.choice import ARENA, CellSetting, arena_rho, run_cell
from .procedures.choice_grid import choice_grid
from .procedures.exposure import load_rho_file, rho_for

#: Where ``--grid`` writes without ``--out``.
DEFAULT_OUT = "results/choice"


def main(argv: Sequence[str] | None = None) -> int:
    parser = ArgumentParser(prog="python -m scenarios.choice_test", description=__doc__.splitlines()[0])
    add_number(parser, "--E", 0.0, 1.0, None, "initial E in [0, 1]")
    add_number(parser, "--Ep", 0.0, 1.0, None, "initial Ep in [0, 1]")
    parser.add_argument("--exposure", default=None, help=f"rho adapted to a condition: {', '.join(CONDITIONS)}")
    parser.add_argument("--rho", default=None, help="JSON file with rho (overrides --exposure)")
    add_seed(parser)
    parser.add_argument(
        "--scenario",
        default=None,
        metavar="NAME|FILE",
        help="a choice arena of one's own: one E and one Ep resource (default: the shipped one)",
    )
    parser.add_argument(
        "--selector",
        default=None,
        metavar="NAME|MODULE:CLASS",
        help=f"default: the arena's selector:, else cbg; {', '.join(sorted(SELECTORS))} "
        "or a plug-in package.module:ClassName",
    )
    add_duration(parser, None, "s (default: the arena's duration)", flag="--time-limit")
    parser.add_argument("--grid", action="store_true", help="run the whole E x Ep grid")
    add_grid_step(parser)
    add_out(parser, f"grid output folder (default {DEFAULT_OUT})")
    add_workers(parser)
    parser.add_argument(
        "--parameters",
        default=None,
        metavar="PRESET|FILE",
        help="parameter set (a preset name or a YAML file); the exposure is that of this set",
    )
    add_body(parser)
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args(argv)
    check_parameters(args.parameters)
    check_selector_flags([args.selector])

    out = DEFAULT_OUT if args.out is None else args.out  # a given --out is checked as it is read
    if args.grid:
        if args.E is not None or args.Ep is not None:
            raise UsageError("--grid runs every (E, Ep) cell: give no --E / --Ep with it")
        check_output(out, "--out", folder=True)
    else:
        for name in ("E", "Ep"):
            if getattr(args, name) is None:
                raise UsageError(f"--{name}: required (a number in [0, 1]), or use --grid")
    arena_file = ARENA if args.scenario is None else scenario_file(args.scenario)
    arena = load_scenario(arena_file)
    validate_scenario(arena)
    if sorted(r.type for r in arena.layout(np.random.default_rng(args.seed)).resources) != ["E", "Ep"]:
        raise UsageError(f"--scenario: {arena_file}: a choice arena holds exactly one E and one Ep resource")
    mirrored(arena)  # every cell also runs in the mirror image: placed resources only (ScenarioError otherwise)
    time_limit = arena.duration_s if args.time_limit is None else args.time_limit
    selector = selector_of(arena, args.selector)  # the arena's own unless the flag says otherwise
    table = scenario_channels(arena)
    if args.rho is not None:  # by channel name, for the arena's own channel table
        rho, label = load_rho_file(args.rho, table), Path(args.rho).stem
    else:
        label = args.exposure or "rho0"
        rho = arena_rho(
            rho_for(label, args.parameters, arena, drive=args.body),
            arena_file,
            "rho0 (the initial rho)" if label == "rho0" else f"--exposure {label}",
        )

    if args.grid:
        summary = choice_grid(
            Path(out),
            label,
            rho,
            args.step,
            args.seed,
            selector,
            time_limit,
            args.workers,
            parameters=args.parameters,
            arena=arena_file,
            drive=args.body,
        )
        if args.json:
            print(json.dumps(summary))
        else:
            print(
                f"exposure {label}: E chosen in {summary['share_E']:.0%} of {summary['cells']} cells, "
                f"Ep in {summary['share_Ep']:.0%}, none in {summary['share_none']:.0%}; mirrored arena: "
                f"E in {summary['share_E_mirrored']:.0%}; answers differ in {summary['split_share']:.0%} "
                f"of cells"
            )
            for f in summary["files"]:
                print(f"  {f}")
        return 0

    cell = run_cell(
        CellSetting(args.E, args.Ep, rho, args.seed, selector, time_limit, args.parameters, str(arena_file), args.body)
    ).to_record()
    cell["exposure"] = label
    if args.json:
        print(json.dumps(cell))
        return 0
    m = cell["mirror"]
    where = {
        (True, True): "co-selected",
        (True, False): "co-selected (in the shipped arena only)",
        (False, True): "co-selected (in the mirrored arena only)",
        (False, False): "never co-selected",
    }
    print(
        f"E={args.E:g}, Ep={args.Ep:g}, rho {label}: {_answer(cell, time_limit, 'chose ')} "
        f"(mirrored arena: {_answer(m, time_limit)}; "
        f"{'same answer' if cell['same_in_mirror'] else 'DIFFERENT answer'}; "
        f"the two approaches were {where[(cell['co_selected'], m['co_selected'])]})"
    )
    return 0


def _answer(run: dict, time_limit: float, verb: str = "") -> str:
    if run["chosen"] == "none":
        return f"no resource reached within {time_limit:g} s"
    return f"{verb}{run['chosen']} after {run['time_s']:.1f} s"


if __name__ == "__main__":
    run(main)
