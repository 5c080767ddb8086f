"""Calibration: the reference availabilities of the adaptive motivation.

    python -m scenarios.calibrate [--seeds 20] [--duration 1800] [--write] [--parameters SET]

The command line of `scenarios.protocols.calibration` (what is measured, and how it is
cached, is described there). Prints the reference availabilities a_ref_E and a_ref_Ep; with
``--write`` writes them into ``selection/parameters.yaml`` in place (or into the
``--parameters`` file: ``--parameters`` calibrates the reference robot of another parameter set).
"""

from __future__ import annotations

import json
import sys
from typing import Sequence

from selection.parameters import resolve_parameter_set
from selection.params_io import DEFAULT_PARAMETER_FILE

from .cli import ArgumentParser, UsageError, check_duration, check_output, check_parameters, check_seed_count, run
from .checks import scenario_file
from .flags import check_selector_flags
from .protocols.calibration import REFERENCE, measure, write_references


def main(argv: Sequence[str] | None = None) -> int:
    parser = ArgumentParser(prog="python -m scenarios.calibrate", description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=20)
    parser.add_argument("--duration", type=float, default=1800.0)
    parser.add_argument("--workers", type=int, default=None)
    parser.add_argument("--write", action="store_true",
                        help="write the values into selection/parameters.yaml (or into the --parameters file)")
    parser.add_argument("--parameters", default=None, metavar="PRESET|FILE",
                        help="calibrate the reference robot of this parameter set (a preset name or a YAML file)")
    parser.add_argument("--selector", default="cbg", metavar="NAME|MODULE:CLASS",
                        help="the reference robot's selector (default cbg; a built-in name or a plug-in)")
    parser.add_argument("--reference", default=REFERENCE, metavar="NAME|FILE",
                        help=f"the reference world (default {REFERENCE}): a shipped scenario or a scenario file")
    args = parser.parse_args(argv)
    check_seed_count(args.seeds)
    check_duration(args.duration, "--duration")
    if args.workers is not None and args.workers < 1:
        raise UsageError(f"--workers: must be an integer >= 1 (got {args.workers})")
    check_parameters(args.parameters)
    check_selector_flags([args.selector])
    reference = str(scenario_file(args.reference)) if args.reference != REFERENCE else REFERENCE
    if args.write and args.parameters is None and reference != REFERENCE:
        raise UsageError(f"--write with --reference writes the reference of a parameter set of your own: give "
                         f"--parameters FILE (the packaged defaults are calibrated on {REFERENCE})")
    target = DEFAULT_PARAMETER_FILE if args.parameters is None else resolve_parameter_set(args.parameters)
    if args.write:  # the file to rewrite must be writable before the hours of trials, not after
        check_output(str(target), "--write")
    values = measure(args.seeds, args.duration, args.workers, parameters=args.parameters, reference=reference,
                     selector=args.selector)
    print(json.dumps(values if len(values["seeds"]) <= 5 else {**values, "seeds": "%d..%d" % (
        values["seeds"][0], values["seeds"][-1])}, indent=1))
    if args.write:
        write_references(values, target)
        print(f"wrote a_ref_E = {values['a_ref_E']:.4f}, a_ref_Ep = {values['a_ref_Ep']:.4f} "
              f"into {target}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    run(main)
