"""What every entry point shares: one-line errors with exit code 2, no tracebacks.

- a bad flag, value, scenario file or output path: ``error: <message>`` on one line of
  stderr, exit 2 (`USAGE_ERROR`), before anything is simulated;
- a result computed but not saved (its file could not be written at the end): the result
  is printed first, then ``error: cannot write ...``, exit 1 (`OUTPUT_ERROR`);
- stdout closed early by the reader (``... | head``): no BrokenPipeError traceback; the
  rest of the output goes to /dev/null and the exit code is 141 (`BROKEN_PIPE`,
  128 + SIGPIPE, what a shell reports for a writer killed by the pipe), so a pipeline
  under ``set -o pipefail`` still sees that the output was cut;
- Ctrl-C: ``interrupted``, exit 130.
"""

from __future__ import annotations

import argparse
import math
import os
import sys
from typing import Callable, NoReturn, Sequence

from robot.errors import ScenarioError, quote
from robot.scenario import MAX_DURATION_S

from selection import ParameterError, load_parameters
from selection.parameters import resolve_parameter_set

from . import CONDITIONS
from .files import OutputPathError, check_output_file, check_output_folder

USAGE_ERROR = 2
OUTPUT_ERROR = 1
BROKEN_PIPE = 141


class ArgumentParser(argparse.ArgumentParser):
    """argparse, but a bad flag gets one line (``prog: error: ...``) and exit code 2."""

    def error(self, message: str) -> NoReturn:
        self.exit(USAGE_ERROR, f"{self.prog}: error: {message} (see --help)\n")


class UsageError(ValueError):
    """A bad value given on the command line (raised by entry points, printed on one line)."""


class OutputError(RuntimeError):
    """A result file could not be written after the work was done (printed on one line, exit 1)."""


def shorten(value, limit: int = 80) -> str:
    """``str(value)`` for a message, on one line and cut to ``limit`` characters
    (`robot.errors.quote` without the quotes)."""
    return quote(value, limit, plain=True)


def check_duration(value: float | None, flag: str, maximum: float = MAX_DURATION_S) -> float | None:
    """A duration in seconds from the command line: finite, > 0 and at most ``maximum``
    (`robot.scenario.MAX_DURATION_S`, one day). None (flag not given) passes through."""
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise UsageError(f"{flag}: must be a number of seconds (got {shorten(value)})")
    if not math.isfinite(value) or value <= 0:
        raise UsageError(f"{flag}: must be a finite number of seconds > 0 (got {shorten(value)})")
    if value > maximum:
        raise UsageError(f"{flag}: must be at most {maximum:g} s (got {shorten(f'{value:g}')})")
    return float(value)


def check_conditions(names: Sequence[str], flag: str = "") -> None:
    """Refuse any name that is not one of the paper's conditions (`scenarios.CONDITIONS`)."""
    for name in names:
        if name not in CONDITIONS:
            prefix = f"{flag}: " if flag else ""
            raise UsageError(f"{prefix}unknown condition {shorten(repr(name))}; allowed: {', '.join(CONDITIONS)}")


def check_parameters(value: str | None, flag: str = "--parameters") -> None:
    """Refuse a parameter set (preset name or YAML file) that does not resolve or load."""
    if value is None:
        return
    try:
        load_parameters(resolve_parameter_set(value))
    except ParameterError as err:
        raise UsageError(f"{flag}: {err}") from None


#: Most environment seeds one command may name.
MAX_SEED_COUNT = 100_000


def parse_seeds(values: Sequence[str], flag: str = "--seeds") -> list[int]:
    """Seeds from ``["0-49"]``, ``["1000", "1003", "1010-1019"]`` or ``["3,5,7"]``: ranges
    (inclusive) and lists, each seed once, in the order given; UsageError otherwise."""
    seeds: list[int] = []
    for value in values:
        for part in str(value).split(","):
            part = part.strip()
            lo, sep, hi = part.partition("-")
            try:
                first, last = (int(lo), int(hi)) if sep else (int(part), int(part))
            except ValueError:
                raise UsageError(f"{flag}: {shorten(repr(part))} is not a seed (a number >= 0) or a range "
                                 "FIRST-LAST") from None
            if first < 0 or last < first:
                raise UsageError(f"{flag}: {shorten(repr(part))} must be FIRST-LAST with 0 <= FIRST <= LAST")
            if last - first + 1 + len(seeds) > MAX_SEED_COUNT:
                raise UsageError(f"{flag}: at most {MAX_SEED_COUNT} seeds")
            seeds.extend(range(first, last + 1))
    unique = list(dict.fromkeys(seeds))
    if not unique:
        raise UsageError(f"{flag}: name at least one seed")
    return unique


def check_output(path: str | None, flag: str, folder: bool = False) -> None:
    """Refuse an output path given to ``flag`` before anything runs (see `scenarios.files`)."""
    if path is None:
        return
    try:
        (check_output_folder if folder else check_output_file)(path, flag)
    except OutputPathError as err:
        raise UsageError(str(err)) from None


def _silence_stdout() -> None:
    """Point stdout at /dev/null, so the interpreter's final flush cannot fail again."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        os.close(devnull)
    except (OSError, ValueError, AttributeError):
        pass


def run(main: Callable[[Sequence[str] | None], int], argv: Sequence[str] | None = None) -> NoReturn:
    """Call ``main(argv)``; turn a bad scenario or value into one line on stderr and exit 2."""
    try:
        try:
            code = main(argv)
        except SystemExit as exc:  # argparse's --help and errors: flush their output below
            code = exc.code
        except (ScenarioError, UsageError, OutputPathError) as err:
            print(f"error: {err}", file=sys.stderr)
            code = USAGE_ERROR
        except OutputError as err:
            sys.stdout.flush()
            print(f"error: {err}", file=sys.stderr)
            code = OUTPUT_ERROR
        except KeyboardInterrupt:
            print("interrupted", file=sys.stderr)
            code = 130
        sys.stdout.flush()  # here, not at exit, so a closed pipe is caught below
    except BrokenPipeError:
        _silence_stdout()
        code = BROKEN_PIPE
    sys.exit(code)
