"""rho after exposure to a condition, for the behavioural choice test (Coninx et al., Fig. 6).

    python -m scenarios.exposure 4E1Ep [--seeds 6] [--duration 1800] [--parameters SET]
    python -m scenarios.exposure --all --ship      (rewrites the packaged scenarios/rho/*.json)

The command line of `scenarios.protocols.exposure` (what an exposure is, and how it is
shipped, cached and fingerprinted, is described there). Each finished run is kept as it
finishes: an interrupted exposure (Ctrl-C, exit 130) resumes on the same command.
"""

from __future__ import annotations

from typing import Sequence

from . import CONDITIONS
from .cli import ArgumentParser, UsageError, check_conditions, check_duration, check_parameters, check_seed_count, run
from .flags import check_selector_flags
from .protocols.exposure import (DEFAULT_DURATION, DEFAULT_SEEDS, SHIPPED, compute, exposure_path, finished,
                                 write_exposure)


def main(argv: Sequence[str] | None = None) -> int:
    parser = ArgumentParser(prog="python -m scenarios.exposure", description=__doc__.splitlines()[0])
    parser.add_argument("conditions", nargs="*", metavar="CONDITION", help=", ".join(CONDITIONS))
    parser.add_argument("--all", action="store_true", help="all three conditions")
    parser.add_argument("--ship", action="store_true", help=f"write into {SHIPPED} (the packaged files)")
    parser.add_argument("--seeds", type=int, default=DEFAULT_SEEDS)
    parser.add_argument("--duration", type=float, default=DEFAULT_DURATION)
    parser.add_argument("--selector", default="cbg", metavar="NAME|MODULE:CLASS",
                        help="the exposed robot's selector (default cbg; a built-in name or a plug-in)")
    parser.add_argument("--parameters", default=None, metavar="PRESET|FILE",
                        help="parameter set under the layouts' own overrides (a preset name or a YAML file)")
    args = parser.parse_args(argv)
    conditions = list(CONDITIONS) if args.all else args.conditions
    if not conditions:
        raise UsageError(f"name a condition ({', '.join(CONDITIONS)}) or give --all")
    check_conditions(conditions)
    check_seed_count(args.seeds)
    check_duration(args.duration, "--duration")
    check_parameters(args.parameters)
    check_selector_flags([args.selector])
    if args.ship and args.selector != "cbg":
        raise UsageError("--ship writes the packaged exposures, which are the CBG robot's: drop --selector or --ship")
    if args.ship and args.parameters is not None:
        raise UsageError("--ship writes the packaged exposures, which are those of the packaged parameters: "
                         "drop --parameters or --ship")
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
