"""python -m scenarios.drives FOLDER: the two drive models compared in one sweep folder
(`scenarios.analysis.drives`)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from .analysis import drives
from .analysis.records import ReportError
from .cli import ArgumentParser, UsageError, run


def main(argv: Sequence[str] | None = None) -> int:
    parser = ArgumentParser(prog="python -m scenarios.drives", description=drives.__doc__.splitlines()[0])
    parser.add_argument("folder", help="a sweep folder whose conditions ran both drive models")
    args = parser.parse_args(argv)
    try:
        paths = drives.write(Path(args.folder))
    except ReportError as err:
        raise UsageError(str(err)) from None
    for p in paths:
        print(p)
    return 0


if __name__ == "__main__":
    run(main)
