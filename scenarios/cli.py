"""What every entry point shares: one-line errors with exit code 2, no tracebacks."""

from __future__ import annotations

import argparse
import sys
from typing import Callable, NoReturn, Sequence

from robot.errors import ScenarioError

USAGE_ERROR = 2


class ArgumentParser(argparse.ArgumentParser):
    """argparse, but a bad flag gets one line (``prog: error: ...``) and exit code 2."""

    def error(self, message: str) -> NoReturn:
        self.exit(USAGE_ERROR, f"{self.prog}: error: {message} (see --help)\n")


class UsageError(ValueError):
    """A bad value given on the command line (raised by entry points, printed on one line)."""


def run(main: Callable[[Sequence[str] | None], int], argv: Sequence[str] | None = None) -> NoReturn:
    """Call ``main(argv)``; turn a bad scenario or value into one line on stderr and exit 2."""
    try:
        code = main(argv)
    except (ScenarioError, UsageError) as err:
        print(f"error: {err}", file=sys.stderr)
        code = USAGE_ERROR
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        code = 130
    sys.exit(code)
