"""One definition of every shared command-line flag: its name, meaning, default and bounds.

Each ``add_*`` puts one flag on a parser (`scenarios.cli.ArgumentParser`). Its argparse
``type=`` (or action) checks the value as argparse reads it, so a bad value is one line,
``prog: error: argument --workers: must be ...``, and exit 2, before any file is read or
written and before any work starts. Integers refuse floats (``2.0`` too), NaN and
infinities; numbers refuse NaN and infinities; every count has an upper bound that keeps
work and memory finite. What needs several flags at once is checked by the command, still
before any work: the size of a whole plan (`scenarios.cli.check_plan_size`, at most
`scenarios.MAX_RUNS` runs) and of a video (`scenarios.analysis.video.check_video_frames`, at most
`scenarios.MAX_FRAMES` frames).

=======================  =====================================================================
``--workers N``          processes, 1 .. `MAX_WORKERS`; 0 or omitted: every core (never more
                         than the runs to do)
``--seed N``             one seed, 0 .. `scenarios.core.seeding.MAX_SEED`
``--seeds N``            (calibrate, exposure) how many environments, 1 .. `scenarios.MAX_SEEDS`
``--seeds SEEDS``        (experiment, sensitivity) the seeds themselves: ranges and lists,
                         ``1000-1019 3,5,7`` (`scenarios.core.seeding.parse_seeds`)
``--environments N``     the seeds 0 .. N-1, N in 1 .. `scenarios.core.seeding.MAX_SEED_COUNT`
``--duration S``         seconds, > 0 and at most `robot.scenario_schema.MAX_DURATION_S` (one day);
                         ``--time-limit`` alike
``--speed X``            trial seconds per video second, > 0 and at most one day
``--fps N``              video frames per second, 1 .. `MAX_FPS`
``--step X``             the choice grid's step: divides 1, at most 0.5, a grid of at most
                         `scenarios.MAX_RUNS` runs
``--out PATH``           an output folder (or file) that can be written; nothing is created
``--body MODEL``         the drive model imposed on every scenario the command runs:
                         dynamic or kinematic (`robot.body_params.DRIVE_MODELS`)
=======================  =====================================================================

`add_integer` and `add_number` define the flags only one command has (``--frame-every``,
``--trajectories``, ``--E``, ...) the same way.
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Callable, Sequence
from typing import Any

from robot.body_params import DRIVE_MODELS
from robot.scenario_schema import MAX_DURATION_S

from . import DEFAULT_FPS, DEFAULT_SPEED, MAX_FPS, MAX_RUNS, MAX_SEEDS, MAX_SPEED  # noqa: F401 (the video flags' bounds)
from .core.checks import check_duration, check_integer, check_number
from .core.errors import InputError
from .core.seeding import MAX_SEED, MAX_SEED_COUNT, parse_seeds
from .store.files import OutputPathError, check_output_file, check_output_folder

#: Most worker processes (`--workers`).
MAX_WORKERS = 1024


def _int(text: str) -> Any:
    """``int(text)``, or the text itself for the check to refuse (floats, NaN, words)."""
    try:
        return int(text)
    except ValueError:
        return text


def _float(text: str) -> Any:
    try:
        return float(text)
    except ValueError:
        return text


def _argtype(name: str, parse: Callable[[str], Any], check: Callable[[Any], Any]) -> Callable[[str], Any]:
    """An argparse ``type=``: ``check(parse(text))``, whose InputError becomes argparse's one line."""

    def convert(text: str) -> Any:
        try:
            return check(parse(text))
        except InputError as err:
            raise argparse.ArgumentTypeError(str(err)) from None

    convert.__name__ = name
    return convert


def integer(lo: int, hi: int, note: str = "") -> Callable[[str], int]:
    """An argparse type: an integer in [lo, hi] (``note``: what a special value means)."""
    return _argtype("integer", _int, lambda v: check_integer(v, "", lo, hi, note))


def number(lo: float, hi: float, above: bool = False) -> Callable[[str], float]:
    """An argparse type: a finite number in [lo, hi], or in (lo, hi] with ``above``."""
    return _argtype("number", _float, lambda v: check_number(v, "", lo, hi, above))


def _workers(value: Any) -> int | None:
    return check_integer(value, "", 0, MAX_WORKERS, " (0: every core)") or None


workers = _argtype("workers", _int, _workers)
seed = integer(0, MAX_SEED)
duration = _argtype("duration", _float, lambda v: check_duration(v, ""))
speed = number(0.0, MAX_SPEED, above=True)
fps = integer(1, MAX_FPS)


def _grid_step(value: Any) -> float:
    """A step that divides [0, 1] into whole steps, at most 0.5, whose grid (the cells
    k * step for k = 1 .. 1/step - 1 on both axes, each run twice: in the arena and in its
    mirror image) is at most `scenarios.MAX_RUNS` runs."""
    step = check_number(value, "", 0.0, 0.5, above=True)
    steps = 1.0 / step
    if not math.isfinite(steps) or 2 * (round(steps) - 1) ** 2 > MAX_RUNS:
        size = f"of {2 * (round(steps) - 1) ** 2} runs (2 per cell)" if math.isfinite(steps) else "too fine to count"
        raise InputError(f"step {step:g} makes a grid {size}, more than the {MAX_RUNS} runs one command may run")
    if abs(steps - round(steps)) > 1e-9:
        raise InputError(f"must divide 1 into whole steps, e.g. 0.1, 0.2, 0.25 (got {step:g})")
    return step


grid_step = _argtype("step", _float, _grid_step)


def _path(folder: bool) -> Callable[[str], str]:
    check, what = (check_output_folder, "output folder") if folder else (check_output_file, "output file")

    def convert(text: str) -> str:
        if not text.strip():
            raise argparse.ArgumentTypeError(f"must name an {what} (got an empty name)")
        try:
            check(text, what)
        except OutputPathError as err:
            raise argparse.ArgumentTypeError(str(err)) from None
        return text

    convert.__name__ = "path"
    return convert


output_folder = _path(folder=True)
output_file = _path(folder=False)


class SeedList(argparse.Action):
    """``--seeds 1000-1019 3,5,7``: the seeds, each once (`scenarios.core.seeding.parse_seeds`)."""

    def __call__(self, parser, namespace, values: Sequence[str], option_string: str | None = None) -> None:
        flag = option_string or self.option_strings[0]
        try:
            seeds = parse_seeds(values, flag)
        except InputError as err:
            raise argparse.ArgumentError(self, str(err).removeprefix(f"{flag}: ")) from None
        setattr(namespace, self.dest, seeds)


# ---------------------------------------------------------------------------------------------
# The flags
# ---------------------------------------------------------------------------------------------


def add_workers(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--workers",
        type=workers,
        default=None,
        metavar="N",
        help=f"processes (0 or omitted: every core; never more than the runs to do; at most {MAX_WORKERS})",
    )


def add_seed(parser: argparse.ArgumentParser, help: str = "seed (default 0)") -> None:
    parser.add_argument("--seed", type=seed, default=0, metavar="N", help=f"{help}; 0 .. {MAX_SEED}")


def add_seed_count(
    parser: argparse.ArgumentParser,
    default: int,
    flag: str = "--seeds",
    lo: int = 1,
    help: str = "how many environments",
) -> None:
    """A number of environments for one procedure: ``lo`` .. `scenarios.MAX_SEEDS`."""
    parser.add_argument(
        flag,
        type=integer(lo, MAX_SEEDS),
        default=default,
        metavar="N",
        help=f"{help} (default {default}); {lo} .. {MAX_SEEDS}",
    )


def add_seed_list(
    parser: argparse.ArgumentParser,
    default: Sequence[str] | None = None,
    help: str = "environment seeds: ranges and lists, e.g. 1000-1019 or 3,5,7",
) -> None:
    """``--seeds SEEDS ...`` (at most `scenarios.core.seeding.MAX_SEED_COUNT` seeds): a list of ints,
    the default parsed the same way."""
    parser.add_argument(
        "--seeds",
        nargs="+",
        action=SeedList,
        metavar="SEEDS",
        help=help,
        default=None if default is None else parse_seeds(default),
    )


def add_environments(
    parser: argparse.ArgumentParser, default: int | None, help: str = "environment seeds 0 .. N-1"
) -> None:
    parser.add_argument(
        "--environments",
        type=integer(1, MAX_SEED_COUNT),
        default=default,
        metavar="N",
        help=f"{help}; at most {MAX_SEED_COUNT}",
    )


def add_duration(
    parser: argparse.ArgumentParser, default: float | None, help: str = "s per trial", flag: str = "--duration"
) -> None:
    parser.add_argument(
        flag, type=duration, default=default, metavar="S", help=f"{help}; > 0 and at most {MAX_DURATION_S:g}"
    )


def add_speed(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--speed",
        type=speed,
        default=DEFAULT_SPEED,
        metavar="X",
        help=f"video speed-up: trial s per video s (default {DEFAULT_SPEED:g}; > 0, at most {MAX_SPEED:g})",
    )


def add_fps(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--fps",
        type=fps,
        default=DEFAULT_FPS,
        metavar="N",
        help=f"video frames per second (default {DEFAULT_FPS}; 1 .. {MAX_FPS})",
    )


def add_grid_step(parser: argparse.ArgumentParser, default: float = 0.1) -> None:
    parser.add_argument(
        "--step",
        type=grid_step,
        default=default,
        metavar="X",
        help=f"grid step (default {default:g}: 9 x 9 cells); divides 1, at most 0.5",
    )


def add_out(
    parser: argparse.ArgumentParser, help: str, folder: bool = True, required: bool = False, default: str | None = None
) -> None:
    """``--out``: an output folder (``folder``) or file, checked (nothing is created)."""
    parser.add_argument(
        "--out",
        type=output_folder if folder else output_file,
        required=required,
        default=default,
        metavar="FOLDER" if folder else "FILE",
        help=help,
    )


def add_integer(parser: argparse.ArgumentParser, flag: str, lo: int, hi: int, default: int | None, help: str) -> None:
    parser.add_argument(flag, type=integer(lo, hi), default=default, metavar="N", help=f"{help}; {lo} .. {hi}")


def add_number(
    parser: argparse.ArgumentParser,
    flag: str,
    lo: float,
    hi: float,
    default: float | None,
    help: str,
    above: bool = False,
) -> None:
    parser.add_argument(flag, type=number(lo, hi, above), default=default, metavar="X", help=help)


def add_body(parser: argparse.ArgumentParser) -> None:
    """``--body dynamic|kinematic``: the drive model of every scenario the command runs (default:
    each scenario's own ``body.drive.model``, dynamic unless it says otherwise)."""
    parser.add_argument(
        "--body",
        default=None,
        choices=DRIVE_MODELS,
        help="the drive model: dynamic (wheels in Bullet) or kinematic (Stage's position model, "
        "robot/kinematic.py); default: the scenario's body.drive.model, else dynamic",
    )
