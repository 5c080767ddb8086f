"""Take the machine out of committed results: absolute paths of a checkout become relative ones.

    python -m scenarios.repath results [--check]

Records made before version 0.4.0 named their scenario file by the absolute path of the
checkout that ran them (``/home/someone/project/scenarios/layouts/1E1Ep.yaml``), and reports
quoted it. Results name files relative to the repository now (`scenarios.store.files.repository_name`);
this rewrites the older ones in place: in every ``.json``, ``.jsonl``, ``.md`` and ``.csv``
file under the folders given, an absolute path that runs into one of the repository's own
top-level folders (`TOP_LEVEL`) loses the part before that folder. Nothing else changes (no
fingerprint covers a scenario file's path: `scenarios.cycle.settings.scenario_content`), and each file
is rewritten whole (`scenarios.store.files.write_text`). ``--check`` changes nothing and exits 1 if
there is a path to rewrite (for CI).
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from pathlib import Path

from .cli import ArgumentParser, UsageError, check_output, run
from .core.errors import ResultsFileError
from .store.files import write_text

#: The repository's top-level folders that results name files in.
TOP_LEVEL = ("scenarios", "selection", "robot", "behaviours", "urdf", "examples", "results", "tests", "benchmarks")
SUFFIXES = (".json", ".jsonl", ".md", ".csv")
#: An absolute POSIX path (no quote, space or bracket in it) up to one of `TOP_LEVEL`.
ABSOLUTE = re.compile(r"(?<![\w.~:/-])/(?:[\w.+-]+/)+?(?=(?:" + "|".join(TOP_LEVEL) + r")/)")


def relative_text(text: str) -> tuple[str, int]:
    """``text`` with every absolute checkout prefix removed, and how many there were."""
    return ABSOLUTE.subn("", text)


def repath(folders: Sequence[Path], write: bool = True) -> dict[Path, int]:
    """{file: paths rewritten} for the files under ``folders`` that held any. Every file is read
    before any is rewritten: a damaged one (not UTF-8) is `ResultsFileError` and changes nothing."""
    changed: dict[Path, int] = {}
    new_texts: dict[Path, str] = {}
    for folder in folders:
        for path in sorted(p for p in Path(folder).rglob("*") if p.suffix in SUFFIXES and p.is_file()):
            try:
                text = path.read_text(encoding="utf-8")
            except UnicodeDecodeError as err:  # a results file is UTF-8 text: this one is damaged
                raise ResultsFileError(f"{path}: not UTF-8 text (byte {err.start}); nothing rewritten") from None
            except OSError as err:
                raise ResultsFileError(f"{path}: cannot be read ({err.strerror or err}); nothing rewritten") from None
            new, count = relative_text(text)
            if count:
                changed[path], new_texts[path] = count, new
    if write:
        for path, new in new_texts.items():
            write_text(path, new)
    return changed


def main(argv: Sequence[str] | None = None) -> int:
    parser = ArgumentParser(prog="python -m scenarios.repath", description=__doc__.splitlines()[0])
    parser.add_argument("folders", nargs="+", type=Path)
    parser.add_argument("--check", action="store_true", help="change nothing; exit 1 if a path would be rewritten")
    args = parser.parse_args(argv)
    for folder in args.folders:
        if not folder.is_dir():
            raise UsageError(f"{folder}: not a folder")
        if not args.check:  # its files are rewritten in place
            check_output(str(folder), "folder", folder=True)
    changed = repath(args.folders, write=not args.check)
    for path, count in changed.items():
        print(f"{path}: {count} path(s) {'to rewrite' if args.check else 'rewritten'}")
    print(f"{sum(changed.values())} path(s) in {len(changed)} file(s)" + (" to rewrite" if args.check else ""))
    return 1 if args.check and changed else 0


if __name__ == "__main__":
    run(main)
