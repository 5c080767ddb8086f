"""Finished runs kept as they finish, so that an interrupted grid, calibration or exposure resumes.

A long procedure (a choice grid, a calibration, an exposure) is many independent runs. As
the sweep does with its trials, each finished run is appended at once, as one JSON line
``{"run": KEY, "result": ...}``, to a progress file (`scenarios.store.result_files.JsonlAppender`:
whole lines, each flushed to disk), KEY being a fingerprint of everything that decides that
run. Running the procedure again with the same settings reads the file, keeps every run
whose key is planned and whose line checks out, and runs only the others: an interruption
(Ctrl-C, exit 130; a kill) loses only the runs that were still going. Lines that are torn
(a kill mid-write), not JSON or not a run of this kind are skipped and named in one warning;
lines of other keys (other settings) are left alone. When the procedure's result has been
written, its progress file is removed (`discard`): the result holds everything.

If the progress file cannot be written (a read-only cache, a full disk) the runs go on
without it, after one warning.
"""

from __future__ import annotations

import json
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any, TypeVar

from ..store.parallel import imap_unordered
from ..store.result_files import JsonlAppender

T = TypeVar("T")
R = TypeVar("R")


def _warn(message: str) -> None:
    print(message, file=sys.stderr)


def read_kept(path: Path, keys: set[str], decode: Callable[[str, Any], R], warn=_warn) -> dict[str, R]:
    """The usable finished runs in ``path`` whose key is one of ``keys`` (the first line of a
    key wins); ``decode(key, result)`` turns a line's result back into a run's result, raising
    ValueError, KeyError or TypeError if it is not one. A missing file holds none."""
    try:
        data = Path(path).read_bytes()
    except FileNotFoundError:
        return {}
    except OSError as err:
        warn(f"warning: {path}: cannot be read ({err.strerror or err}); its finished runs are run again")
        return {}
    lines = data.split(b"\n")
    torn = bool(lines) and lines[-1] != b""
    if not torn and lines:
        lines.pop()
    kept: dict[str, R] = {}
    skipped: list[str] = []
    for number, line in enumerate(lines, 1):
        if torn and number == len(lines):
            skipped.append(f"line {number} (torn by an interrupted write)")
            break
        if not line.strip():
            continue
        try:
            entry = json.loads(line)
            key = entry["run"]
            if not isinstance(key, str):
                raise TypeError("run key")
            if key in keys and key not in kept:
                kept[key] = decode(key, entry["result"])
        except (ValueError, KeyError, TypeError) as err:
            skipped.append(f"line {number} ({'not JSON' if isinstance(err, json.JSONDecodeError) else 'not a run'})")
    if skipped:
        more = f" and {len(skipped) - 3} more" if len(skipped) > 3 else ""
        warn(
            f"warning: {path}: skipped {len(skipped)} unusable line(s): {', '.join(skipped[:3])}{more}; "
            "their runs are run again"
        )
    return kept


def run_kept(
    fn: Callable[[T], R],
    jobs: Sequence[tuple[str, T]],
    path: Path | None,
    encode: Callable[[R], Any],
    decode: Callable[[str, Any], R],
    workers: int | None = None,
    warn=_warn,
) -> list[R]:
    """``fn(item)`` for every ``(key, item)`` of ``jobs``, in job order: the runs already in
    ``path`` are read back, the others run (over ``workers`` processes) and each appended to
    ``path`` as it finishes (``encode(result)`` must be JSON-able). ``path`` None keeps
    nothing. The first run that raises ends the call with its exception; the runs finished
    before it are kept, and so are they on KeyboardInterrupt."""
    keys = [key for key, _ in jobs]
    if len(set(keys)) != len(keys):
        raise ValueError("run_kept: two jobs share a key")
    kept = read_kept(path, set(keys), decode, warn) if path is not None else {}
    todo = [(key, item) for key, item in jobs if key not in kept]
    appender = _open(path, warn) if path is not None and todo else None
    try:
        for i, result in imap_unordered(fn, [item for _, item in todo], workers):
            if isinstance(result, BaseException):
                raise result
            key = todo[i][0]
            kept[key] = result
            if appender is not None:
                try:
                    appender.append({"run": key, "result": encode(result)})
                except OSError as err:
                    warn(
                        f"warning: cannot keep the finished runs in {path} ({err.strerror or err}); going on "
                        "without: an interruption would lose them"
                    )
                    appender.close()
                    appender = None
    finally:
        if appender is not None:
            appender.close()
    return [kept[key] for key in keys]


def _open(path: Path, warn) -> JsonlAppender | None:
    try:
        Path(path).parent.mkdir(parents=True, exist_ok=True)
        return JsonlAppender(path)
    except OSError as err:
        warn(
            f"warning: cannot keep the finished runs in {path} ({err.strerror or err}); going on without: "
            "an interruption would lose them"
        )
        return None


def discard(path: Path | None) -> None:
    """Remove a progress file once the result it fed has been written (a failure is harmless)."""
    if path is None:
        return
    try:
        Path(path).unlink(missing_ok=True)
    except OSError:
        pass
