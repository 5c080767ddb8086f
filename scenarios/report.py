"""python -m scenarios.report DIR: rebuild an experiment folder's tables, figures and claims
from its records alone (`scenarios.analysis.report`)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from .analysis import report
from .analysis.records import ReportError
from .cli import ArgumentParser, UsageError, check_output, run
from .store.result_files import RESULTS


def main(argv: Sequence[str] | None = None) -> int:
    parser = ArgumentParser(prog="python -m scenarios.report", description=report.__doc__.splitlines()[0])
    parser.add_argument("dir", help="an experiment folder holding results.jsonl")
    args = parser.parse_args(argv)
    out = Path(args.dir)
    if not (out / RESULTS).is_file():
        raise UsageError(f"{out}: no results.jsonl here (run scenarios.experiment --out {out} first)")
    check_output(args.dir, "the experiment folder", folder=True)  # the report is written into it
    try:
        paths = report.build_report(out)
    except ReportError as err:
        raise UsageError(str(err)) from None
    for path in paths:
        print(path)
    return 0


if __name__ == "__main__":
    run(main)
