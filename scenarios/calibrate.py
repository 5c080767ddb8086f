"""Calibration: the reference availabilities of the adaptive motivation.

    python -m scenarios.calibrate [--seeds 20] [--duration S] [--write] [--parameters SET] [--reference FILE]

The command line of `scenarios.procedures.calibration` (what is measured, and how it is
cached, is described there). Prints the reference availabilities a_ref_E and a_ref_Ep; with
``--write`` writes them into ``selection/parameters.yaml`` in place (or into the
``--parameters`` file: ``--parameters`` calibrates the reference robot of another parameter set).
The reference robot runs the reference scenario's own ``selector:`` (else the CBG) for its own
``duration_s:`` (1800 s for the shipped 1E1Ep) unless ``--selector`` / ``--duration`` say otherwise.

The new file replaces the old one only once it has been loaded back and holds the values; a
measurement that cannot make a valid file (a reference world without one of the resources
gives a_ref = 0) is refused in one line, exit 2, nothing written. Each finished trial is kept
as it finishes: an interrupted calibration (Ctrl-C, exit 130) resumes on the same command.
"""

from __future__ import annotations

import json
import sys
from collections.abc import Sequence

from selection.parameters import resolve_parameter_set
from selection.params_io import DEFAULT_PARAMETER_FILE

from .cli import ArgumentParser, UsageError, check_output, check_parameters, run
from .core.checks import scenario_file
from .flags import check_selector_flags
from .options import add_duration, add_seed_count, add_workers
from .procedures.calibration import (
    REFERENCE,
    check_references_file,
    measure,
    reference_text,
    unseen_resources,
    write_references,
)


def main(argv: Sequence[str] | None = None) -> int:
    parser = ArgumentParser(prog="python -m scenarios.calibrate", description=__doc__.splitlines()[0])
    add_seed_count(parser, 20, help="environments of the reference world")
    add_duration(parser, None, help="s per run (default: the reference scenario's duration_s, 1800 for 1E1Ep)")
    add_workers(parser)
    parser.add_argument(
        "--write",
        action="store_true",
        help="write the values into selection/parameters.yaml (or into the --parameters file)",
    )
    parser.add_argument(
        "--parameters",
        default=None,
        metavar="PRESET|FILE",
        help="calibrate the reference robot of this parameter set (a preset name or a YAML file)",
    )
    parser.add_argument(
        "--selector",
        default=None,
        metavar="NAME|MODULE:CLASS",
        help="the reference robot's selector (default: the reference scenario's selector:, else cbg; "
        "a built-in name or a plug-in)",
    )
    parser.add_argument(
        "--reference",
        default=REFERENCE,
        metavar="NAME|FILE",
        help=f"the reference world (default {REFERENCE}): a shipped scenario or a scenario file",
    )
    args = parser.parse_args(argv)
    check_parameters(args.parameters)
    check_selector_flags([args.selector])
    reference = str(scenario_file(args.reference)) if args.reference != REFERENCE else REFERENCE
    if args.write and args.parameters is None and reference != REFERENCE:
        raise UsageError(
            f"--write with --reference writes the reference of a parameter set of your own: give "
            f"--parameters FILE (the packaged defaults are calibrated on {REFERENCE})"
        )
    target = None
    if args.write:  # a file that could not take the values is refused before anything is measured
        target = DEFAULT_PARAMETER_FILE if args.parameters is None else resolve_parameter_set(args.parameters)
        check_references_file(target)
        check_output(str(target), "--write")
        unseen = unseen_resources(reference)
        if unseen:
            raise UsageError(
                f"--reference {args.reference}: holds no {unseen[0]} resource, so a_ref_{unseen[0]} "
                f"would be 0, which no parameter file may hold: --write needs a reference world "
                f"with every resource"
            )
    values = measure(
        args.seeds, args.duration, args.workers, parameters=args.parameters, reference=reference, selector=args.selector
    )
    print(
        json.dumps(
            values
            if len(values["seeds"]) <= 5
            else {**values, "seeds": f"{values['seeds'][0]}..{values['seeds'][-1]}"},
            indent=1,
        )
    )
    if target is not None:
        write_references(values, target)
        print(
            f"wrote a_ref_E = {reference_text(values['a_ref_E'])}, a_ref_Ep = {reference_text(values['a_ref_Ep'])} "
            f"into {target}",
            file=sys.stderr,
        )
    return 0


if __name__ == "__main__":
    run(main)
