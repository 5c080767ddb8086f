"""rho after exposure to a condition, for the behavioural choice test (Coninx et al., Fig. 6).

    python -m scenarios.exposure 4E1Ep [--seeds 6] [--duration S] [--selector NAME] [--parameters SET]
    python -m scenarios.exposure --all --ship      (rewrites the packaged scenarios/rho/*.json)

The command line of `scenarios.procedures.exposure` (what an exposure is, and how it is
shipped, cached and fingerprinted, is described there). Each condition runs its own
``selector:`` (else the CBG) for its own ``duration_s:`` unless ``--selector`` / ``--duration`` say
otherwise. Each finished run is kept as it finishes: an interrupted exposure (Ctrl-C, exit
130) resumes on the same command.
"""

from __future__ import annotations

from collections.abc import Sequence

from . import CONDITIONS
from .cli import ArgumentParser, UsageError, check_conditions, check_parameters, run
from .flags import check_selector_flags
from .options import add_duration, add_seed_count
from .procedures.exposure import DEFAULT_SEEDS, SHIPPED, compute, exposure_path, finished, write_exposure
from .procedures.sweep_plan import own_settings


def main(argv: Sequence[str] | None = None) -> int:
    parser = ArgumentParser(prog="python -m scenarios.exposure", description=__doc__.splitlines()[0])
    parser.add_argument("conditions", nargs="*", metavar="CONDITION", help=", ".join(CONDITIONS))
    parser.add_argument("--all", action="store_true", help="all three conditions")
    parser.add_argument("--ship", action="store_true", help=f"write into {SHIPPED} (the packaged files)")
    add_seed_count(parser, DEFAULT_SEEDS, help="environments of the exposure")
    add_duration(parser, None, help="s per run (default: the condition's duration_s, 1800 for the paper's)")
    parser.add_argument(
        "--selector",
        default=None,
        metavar="NAME|MODULE:CLASS",
        help="the exposed robot's selector (default: the condition's selector:, else cbg; "
        "a built-in name or a plug-in)",
    )
    parser.add_argument(
        "--parameters",
        default=None,
        metavar="PRESET|FILE",
        help="parameter set under the layouts' own overrides (a preset name or a YAML file)",
    )
    args = parser.parse_args(argv)
    conditions = list(CONDITIONS) if args.all else args.conditions
    if not conditions:
        raise UsageError(f"name a condition ({', '.join(CONDITIONS)}) or give --all")
    check_conditions(conditions)
    check_parameters(args.parameters)
    check_selector_flags([args.selector])
    if args.ship and any(own_settings(c, args.selector)[0] != "cbg" for c in conditions):
        raise UsageError("--ship writes the packaged exposures, which are the CBG robot's: drop --selector or --ship")
    if args.ship and args.parameters is not None:
        raise UsageError(
            "--ship writes the packaged exposures, which are those of the packaged parameters: "
            "drop --parameters or --ship"
        )
    for condition in conditions:
        data = compute(condition, args.seeds, args.duration, parameters=args.parameters, selector=args.selector)
        path = exposure_path(data, args.ship)
        if not write_exposure(data, path):
            return 1
        finished(data)
        rho = ", ".join(f"{a} {v:.3f}" for a, v in data["rho"].items())
        print(f"{condition}: a_E {data['a_E']:.2f}, a_Ep {data['a_Ep']:.2f}; rho {rho} -> {path}")
    return 0


if __name__ == "__main__":
    run(main)
