"""A results folder's files, read checked and appended crash-safe. Analysis code reads results
through this module and the record schema (`scenarios.store.results`) only; it imports
nothing of the simulator.

A sweep folder's ``results.jsonl`` holds one JSON object per finished trial. Reading it
never trusts a line: each is checked against the record schema (`record_problem`), and a
line that is torn (a kill mid-write), not JSON, or not a complete record is skipped and
reported, never used. A whole file that cannot be read (a folder in its place, no
permission) and a JSON file (`read_json_object`: manifest.json, claims.json, ...) that is not
UTF-8, not JSON, cut short, or not an object of its shape raise `ResultsFileError`: one line. Two lines with the same fingerprint are one trial: the first is
kept (`dedupe`). Appending writes each record with a single ``write`` on an ``O_APPEND``
file followed by ``fsync``, so a crash, a kill or a full disk leaves every earlier line
intact.
"""

from __future__ import annotations

import json
import os
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from robot.errors import quote

from ..core.errors import ResultsFileError
from .results import record_problem

MANIFEST = "manifest.json"
RESULTS = "results.jsonl"
ERRORS = "errors.jsonl"


@dataclass
class Reading:
    """The valid records of a results file, and the lines that were skipped (number, why)."""

    records: list[dict] = field(default_factory=list)
    skipped: list[tuple[int, str]] = field(default_factory=list)
    torn_tail: bool = False  # the last line had no newline: a kill during a write

    def warning(self, path: Path) -> str | None:
        """One line naming the skipped lines, or None when every line was used."""
        if not self.skipped:
            return None
        shown = ", ".join(f"line {n} ({why})" for n, why in self.skipped[:3])
        more = f" and {len(self.skipped) - 3} more" if len(self.skipped) > 3 else ""
        return f"warning: {path}: skipped {len(self.skipped)} unusable line(s): {shown}{more}"


def _shown(path: Path) -> str:
    return quote(str(path), 200, plain=True)


def read_file_bytes(path: Path, what: str) -> bytes:
    """The bytes of a results file; `ResultsFileError` naming it when it cannot be read (a folder
    in its place, no permission). FileNotFoundError is the caller's (a missing file often reads
    as empty)."""
    try:
        return Path(path).read_bytes()
    except FileNotFoundError:
        raise
    except IsADirectoryError:
        raise ResultsFileError(f"{_shown(path)}: a folder, not a file ({what})") from None
    except OSError as err:
        raise ResultsFileError(
            f"{_shown(path)}: cannot be read ({quote(err.strerror or err, 80, plain=True)}; {what})"
        ) from None


def _kind(value: Any) -> str:
    return {list: "a list", str: "a string", bool: "a boolean", type(None): "null"}.get(
        type(value), "a number" if isinstance(value, (int, float)) else type(value).__name__
    )


def read_json_object(path: Path, what: str, shape: Mapping[str, type | tuple] | None = None, hint: str = "") -> dict:
    """The JSON object in ``path`` (``what`` it should be, e.g. "a sweep manifest"), with every
    key of ``shape`` holding a value of its type; else `ResultsFileError`, one line naming the
    file, what is wrong (a folder, unreadable, not UTF-8, not JSON or cut short, not an
    object, a key missing) and ``hint`` (what to do)."""
    hint = f"; {hint}" if hint else ""
    try:
        raw = read_file_bytes(path, what)
    except FileNotFoundError:
        raise ResultsFileError(f"{_shown(path)}: no such file ({what}){hint}") from None
    except ResultsFileError as err:
        raise ResultsFileError(f"{err}{hint}") from None
    try:
        data = json.loads(raw.decode("utf-8"))
    except UnicodeDecodeError as err:
        problem = f"not UTF-8 text (byte {err.start})"
    except json.JSONDecodeError as err:
        problem = f"not JSON, or cut short ({err.msg} at line {err.lineno})"
    except (ValueError, RecursionError) as err:
        problem = f"not usable JSON ({err.__class__.__name__})"
    else:
        if not isinstance(data, dict):
            problem = f"holds {_kind(data)}, not a JSON object"
        else:
            wrong = [k for k, t in (shape or {}).items() if not isinstance(data.get(k), t)]
            if not wrong:
                return data
            problem = f"no {wrong[0]!r}" if wrong[0] not in data else f"its {wrong[0]!r} is {_kind(data[wrong[0]])}"
    raise ResultsFileError(f"{_shown(path)}: {problem}, not {what}{hint}")


def read_records(path: Path) -> Reading:
    """Every line of ``path`` checked against the schema; a missing file reads as empty, one
    that cannot be read raises `ResultsFileError`."""
    reading = Reading()
    try:
        data = read_file_bytes(path, "a results file of one JSON record per line")
    except FileNotFoundError:
        return reading
    lines = data.split(b"\n")
    if lines and lines[-1] == b"":
        lines.pop()
    elif lines:
        reading.torn_tail = True
    for number, line in enumerate(lines, 1):
        if reading.torn_tail and number == len(lines):
            reading.skipped.append((number, "torn by an interrupted write; its trial is rerun"))
            break
        if not line.strip():
            continue
        try:
            record = json.loads(line)
        except ValueError:
            reading.skipped.append((number, "not JSON"))
            continue
        problem = record_problem(record)
        if problem is not None:
            reading.skipped.append((number, problem))
        else:
            reading.records.append(record)
    return reading


def read_log(path: Path) -> list[dict]:
    """The JSON objects of a log of one object per line (runs.jsonl, errors.jsonl); a line that
    is torn, not UTF-8, not JSON or not an object is skipped (a log informs, it decides nothing).
    A missing file reads as empty; one that cannot be read raises `ResultsFileError`."""
    try:
        data = read_file_bytes(path, "a log of one JSON object per line")
    except FileNotFoundError:
        return []
    out = []
    for line in data.split(b"\n"):
        try:
            item = json.loads(line.decode("utf-8")) if line.strip() else None
        except (ValueError, RecursionError):
            continue
        if isinstance(item, dict):
            out.append(item)
    return out


def dedupe(records: Iterable[dict]) -> list[dict]:
    """One record per fingerprint (the first), in file order."""
    seen: set[str] = set()
    out = []
    for r in records:
        if r["fingerprint"] not in seen:
            seen.add(r["fingerprint"])
            out.append(r)
    return out


def read_folder(out: Path, warn=None) -> list[dict]:
    """The valid, de-duplicated records of ``out/results.jsonl``; skipped lines are named in
    one warning passed to ``warn`` (if given)."""
    path = Path(out) / RESULTS
    reading = read_records(path)
    message = reading.warning(path)
    if message and warn is not None:
        warn(message)
    return dedupe(reading.records)


class JsonlAppender:
    """Appends one JSON object per line, each with a single write on an O_APPEND file,
    flushed to disk, so a crash or kill leaves every earlier line intact. A torn last line
    (from a kill mid-write) is cut when the file is opened, so the next line starts clean."""

    def __init__(self, path: Path):
        self.path = Path(path)
        self.fd = -1
        self._repair()
        self.fd = os.open(self.path, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o644)

    def _repair(self) -> None:
        try:
            data = read_file_bytes(self.path, "a log of one JSON object per line")
        except FileNotFoundError:
            return
        if data and not data.endswith(b"\n"):
            with open(self.path, "r+b") as fh:
                fh.truncate(data.rfind(b"\n") + 1)

    def append(self, record: dict) -> None:
        """Write one line; OSError (a full disk, a read-only folder) is the caller's to report."""
        line = (json.dumps(record, sort_keys=True) + "\n").encode()
        written = os.write(self.fd, line)
        if written != len(line):  # a short write: the disk filled up mid-line
            raise OSError(28, f"short write to {self.path} ({written} of {len(line)} bytes)")
        os.fsync(self.fd)

    def close(self) -> None:
        if self.fd >= 0:
            os.close(self.fd)
            self.fd = -1

    def __enter__(self) -> JsonlAppender:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def read_manifest(out: Path) -> dict | None:
    """The folder's manifest, or None if there is none; `ResultsFileError` (a ValueError) if it
    cannot be used (a folder, unreadable, not UTF-8, not JSON, not a manifest's shape)."""
    path = Path(out) / MANIFEST
    if not path.exists():
        return None
    hint = "use --fresh to set the folder's files aside and start again"
    data = read_json_object(path, "a sweep manifest", {"settings": dict, "fingerprints": list}, hint)
    if not all(isinstance(f, str) for f in data["fingerprints"]):
        raise ResultsFileError(f"{_shown(path)}: its 'fingerprints' are not all strings, not a sweep manifest; {hint}")
    return data
