"""What every entry point shares: one-line errors with exit code 2, no tracebacks.

- a bad flag, value, scenario file or output path: ``error: <message>`` on one line of
  stderr, exit 2 (`USAGE_ERROR`), before anything is simulated;
- a result computed but not saved (its file could not be written at the end): the result
  is printed first, then ``error: cannot write ...``, exit 1 (`OUTPUT_ERROR`);
- a sweep every trial of which crashed (`SweepFailed`): one line naming errors.jsonl and the
  first error, exit 2 if every crash was bad input (a plug-in breaking its protocol), else 1;
- stdout closed early by the reader (``... | head``): no BrokenPipeError traceback; the
  rest of the output goes to /dev/null and the exit code is 141 (`BROKEN_PIPE`,
  128 + SIGPIPE, what a shell reports for a writer killed by the pipe), so a pipeline
  under ``set -o pipefail`` still sees that the output was cut;
- Ctrl-C: ``interrupted``, exit 130; SIGTERM or SIGHUP: ``terminated (SIGTERM)``, exit 128 +
  the signal's number (143, 129). Both unwind like Ctrl-C (`Terminated` is a
  KeyboardInterrupt), so every command's cleanup runs: worker processes are stopped, locks
  freed, temporary files removed, and work finished before the signal is kept. Python's
  default for SIGTERM and SIGHUP is to die on the spot, cleaning up nothing.
"""

from __future__ import annotations

import argparse
import os
import signal
import sys
import threading
from collections.abc import Callable, Sequence
from typing import NoReturn

from robot.errors import ScenarioError
from robot.scenario import Scenario
from selection import ParameterError, load_parameters
from selection.parameters import resolve_parameter_set

from . import MAX_RUNS, quit_while_starting
from .core.checks import check_conditions, check_duration, shorten  # value checks shared with plan files
from .core.errors import InputError, SweepFailed, SweepWriteError  # SettingsMismatch is an InputError
from .core.parameter_sets import scenario_under_set
from .core.seeding import parse_seeds  # the flags' parser of seed lists
from .store.files import OutputPathError, check_output_file, check_output_folder
from .store.lock import FolderBusy

__all__ = [
    "ArgumentParser",
    "BROKEN_PIPE",
    "OUTPUT_ERROR",
    "OutputError",
    "USAGE_ERROR",
    "UsageError",
    "check_conditions",
    "check_duration",
    "check_output",
    "check_parameters",
    "check_plan_size",
    "parse_seeds",
    "run",
    "shorten",
]

USAGE_ERROR = 2
OUTPUT_ERROR = 1
BROKEN_PIPE = 141


class ArgumentParser(argparse.ArgumentParser):
    """argparse, but a bad flag gets one line (``prog: error: ...``) and exit code 2."""

    def error(self, message: str) -> NoReturn:
        self.exit(USAGE_ERROR, f"{self.prog}: error: {message} (see --help)\n")


class UsageError(InputError):
    """A bad flag or value given on the command line (raised by entry points, printed on one line)."""


class OutputError(RuntimeError):
    """A result file could not be written after the work was done (printed on one line, exit 1)."""


def check_parameters(value: str | None, flag: str = "--parameters") -> None:
    """Refuse a parameter set (preset name or YAML file) that does not resolve or load."""
    if value is None:
        return
    try:
        load_parameters(resolve_parameter_set(value))
        scenario_under_set(Scenario(name="check"), value)  # its body: and behaviour:, if any
    except (ParameterError, ScenarioError) as err:
        raise UsageError(f"{flag}: {err}") from None


def check_plan_size(runs: int, flags: str, detail: str) -> None:
    """Refuse a plan of more than `scenarios.MAX_RUNS` runs, naming the flags that set it,
    its size and how it is made (``detail``, e.g. "3 conditions x 50000 seeds x 2 models")."""
    if runs > MAX_RUNS:
        raise UsageError(
            f"{flags}: the plan is {runs} runs ({detail}), more than the {MAX_RUNS} one command may run; split it"
        )


def check_output(path: str | None, flag: str, folder: bool = False, suffixes: Sequence[str] | None = None) -> None:
    """Refuse an output path given to ``flag`` before anything runs (see `scenarios.store.files`): a
    folder (``folder``) or a file, ending in one of ``suffixes`` if given."""
    if path is None:
        return
    try:
        if folder:
            check_output_folder(path, flag)
        else:
            check_output_file(path, flag, suffixes)
    except OutputPathError as err:
        raise UsageError(str(err)) from None


class Terminated(KeyboardInterrupt):
    """SIGTERM or SIGHUP, raised where the main thread is, so that it unwinds like Ctrl-C."""

    def __init__(self, signum: int):
        super().__init__(signum)
        self.signum = signum


#: The signals turned into `Terminated` while a command runs (one left ignored, as by nohup, stays so).
TERMINATING = (signal.SIGTERM, signal.SIGHUP)


def _terminate(signum: int, frame) -> NoReturn:
    for other in TERMINATING:  # once: a second signal must not break the cleanup the first started
        signal.signal(other, signal.SIG_IGN)
    raise Terminated(signum)


def _catch_terminating() -> dict:
    """Install `_terminate` for `TERMINATING`; return the handlers it replaced."""
    if threading.current_thread() is not threading.main_thread():
        return {}
    replaced = {}
    for signum in TERMINATING:
        if signal.getsignal(signum) is not signal.SIG_IGN:
            replaced[signum] = signal.signal(signum, _terminate)
    return replaced


def _interrupted(exc: KeyboardInterrupt) -> int:
    """Print the one line of an interrupt; its exit code (128 + the signal's number)."""
    signum = getattr(exc, "signum", signal.SIGINT)
    if signum == signal.SIGINT:
        print("interrupted", file=sys.stderr)
    else:
        print(f"terminated ({signal.Signals(signum).name})", file=sys.stderr)
    return 128 + signum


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
    if signal.getsignal(signal.SIGINT) is quit_while_starting:  # set by scenarios/__init__ for the imports
        signal.signal(signal.SIGINT, signal.default_int_handler)  # from now on Ctrl-C unwinds and keeps work
    replaced = _catch_terminating()
    try:
        try:
            code = main(argv)
        except SystemExit as exc:  # argparse's --help and errors: flush their output below
            code = exc.code
        except (ScenarioError, InputError, ParameterError, OutputPathError, FolderBusy) as err:  # UsageError too
            print(f"error: {err}", file=sys.stderr)
            code = USAGE_ERROR
        except (OutputError, SweepWriteError) as err:
            sys.stdout.flush()
            print(f"error: {err}", file=sys.stderr)
            code = OUTPUT_ERROR
        except SweepFailed as err:
            sys.stdout.flush()
            print(f"error: {err}", file=sys.stderr)
            code = USAGE_ERROR if err.bad_input else OUTPUT_ERROR
        except KeyboardInterrupt as exc:  # Ctrl-C, or a `Terminated`
            code = _interrupted(exc)
        sys.stdout.flush()  # here, not at exit, so a closed pipe is caught below
    except BrokenPipeError:
        _silence_stdout()
        code = BROKEN_PIPE
    finally:
        for signum, handler in replaced.items():  # a caller's own handlers (a test runner's) come back
            signal.signal(signum, signal.SIG_DFL if handler is None else handler)  # None: set outside Python
    sys.exit(code)
