"""What a trial gives (`TrialResult`, `ChoiceResult`), the record schema of results.jsonl,
its checked reading and crash-safe appending. Analysis code reads results through this
module only; it imports nothing of the simulator.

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
import math
import os
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import Any

from robot.errors import quote
from robot.param_values import is_real
from selection.actions import ACTIONS

from ..core.errors import ResultsFileError


def effect_names(channels) -> tuple[str, ...]:
    """What a trial's ``action_share`` names: every channel (names in channel order), then
    "none" (nothing took effect)."""
    return (*channels, "none")


#: The effect names of the packaged channel table.
EFFECT_NAMES = effect_names(ACTIONS)

MANIFEST = "manifest.json"
RESULTS = "results.jsonl"
ERRORS = "errors.jsonl"

#: Models of the experiment: NA (ρ frozen) and A (ρ adapts).
MODELS = {"NA": False, "A": True}


@dataclass(frozen=True)
class TrialResult:
    """One trial's outcome and everything needed to redo it (one line of results.jsonl,
    without the sweep's own fields). Fields named ``wall_*`` are wall-clock measurements:
    two runs of one seed give equal results apart from them (`without_wall_fields`).

    ``survived``: alive at the end of the trial's duration (E never reached 0);
    ``survival_time_s``: the time of death, else the time simulated; ``action_share``: the
    share of cycles in which each channel (and ``none``) took effect; ``period_counts`` /
    ``period_awake_s``: sightings (E, Ep) and waking time of every completed motivation
    period; ``final``: E, Ep, a_E, a_Ep, rho by channel and the pose at the end."""

    scenario: str
    scenario_file: str
    seed: int
    adaptive: bool
    selector: str
    parameter_set: str | None
    duration_s: float
    survived: bool
    survival_time_s: float
    ep_consumed: float
    ep_consumption_rate: float
    action_share: Mapping[str, float]
    cycles: int
    period_counts: list
    period_awake_s: list
    final: Mapping[str, Any]
    layout: Mapping[str, Any]
    start: Mapping[str, float]
    disabled: list
    parameters: Mapping[str, Any]
    wall_time_s: float
    wall_rtf: float
    #: how the selector selected (`scenarios.store.metrics.selection_stats`); None in records made before
    selection_stats: Mapping[str, Any] | None = None
    #: the process's numerics (`scenarios.core.portable.numerics`: "portable", "native" or "other") and the
    #: trace of the trial's path (`scenarios.store.trace`); None in records made before version 0.4.0
    numerics: str | None = None
    trace: Mapping[str, Any] | None = None
    #: the share of cycles whose move was refused (a kinematic drive's stalls, `robot.kinematic`);
    #: None for the wheeled drive
    stall_share: float | None = None

    def to_record(self) -> dict[str, Any]:
        """The JSON-able mapping written to results.jsonl and printed by ``--json``."""
        out = {f.name: getattr(self, f.name) for f in fields(self)}
        for name in ("selection_stats", "numerics", "trace", "stall_share"):  # records without them keep their form
            if out[name] is None:
                del out[name]
        return out

    @classmethod
    def from_record(cls, record: Mapping[str, Any]) -> TrialResult:
        """The result held in a record (a sweep's extra fields are ignored)."""
        return cls(**{f.name: record[f.name] for f in fields(cls) if f.name in record})


@dataclass(frozen=True)
class TrialRecord:
    """A finished trial of a sweep: which planned trial it is (condition, model, fingerprint),
    the project version that ran it, and its `TrialResult`. ``to_json`` is the line of
    results.jsonl (the result's fields at the top level, as `SCHEMA` reads them)."""

    condition: str
    model: str
    fingerprint: str
    version: str
    result: TrialResult

    def to_json(self) -> dict[str, Any]:
        return {
            "condition": self.condition,
            "model": self.model,
            "fingerprint": self.fingerprint,
            "version": self.version,
            **self.result.to_record(),
        }

    @classmethod
    def from_json(cls, record: Mapping[str, Any]) -> TrialRecord:
        """The typed record of a (schema-checked, `record_problem`) results.jsonl line."""
        return cls(
            record["condition"],
            record["model"],
            record["fingerprint"],
            record.get("version", ""),
            TrialResult.from_record(record),
        )


@dataclass(frozen=True)
class ChoiceResult:
    """One run of the behavioural choice test (Coninx et al. Fig. 6): the resource the robot
    reached first ("E", "Ep", or "none" at the time limit), when, and whether ApproachE and
    ApproachEp were ever active in the same cycle (``co_selected``)."""

    chosen: str
    time_s: float | None
    co_selected: bool
    cycles: int
    layout: Mapping[str, Any]
    wall_time_s: float


def without_wall_fields(result: Mapping[str, Any]) -> dict[str, Any]:
    """A record without its wall-clock fields: what two runs of one seed must agree on."""
    return {k: v for k, v in result.items() if not k.startswith("wall_")}


def _number(v: Any) -> bool:
    return is_real(v) and math.isfinite(v)


def _nonneg(v: Any) -> bool:
    return _number(v) and v >= 0


def _share_map(v: Any) -> bool:
    return isinstance(v, dict) and bool(v) and all(isinstance(k, str) and _nonneg(x) for k, x in v.items())


#: Field -> (what it must be, check). Every finished trial's record has at least these.
SCHEMA = {
    "fingerprint": ("a fingerprint string", lambda v: isinstance(v, str) and len(v) >= 8),
    "condition": ("a condition name", lambda v: isinstance(v, str) and bool(v)),
    "model": (f"one of {', '.join(MODELS)}", lambda v: v in MODELS),
    "seed": ("an integer >= 0", lambda v: isinstance(v, int) and not isinstance(v, bool) and v >= 0),
    "selector": ("a selector name", lambda v: isinstance(v, str) and bool(v)),
    "adaptive": ("true or false", lambda v: isinstance(v, bool)),
    "duration_s": ("a number > 0", lambda v: _number(v) and v > 0),
    "survived": ("true or false", lambda v: isinstance(v, bool)),
    "survival_time_s": ("a number >= 0", _nonneg),
    "ep_consumption_rate": ("a number >= 0", _nonneg),
    "action_share": ("a mapping of action names to shares", _share_map),
    "final": (
        "a mapping with a_E and a_Ep",
        lambda v: isinstance(v, dict) and _number(v.get("a_E")) and _number(v.get("a_Ep")),
    ),
}


def record_problem(record: Any) -> str | None:
    """What is wrong with a results.jsonl record (None if it is a complete trial record)."""
    if not isinstance(record, dict):
        return "not a JSON object"
    for key, (what, ok) in SCHEMA.items():
        if key not in record:
            return f"no {key!r}"
        if not ok(record[key]):
            return f"{key!r} is not {what}"
    if record["adaptive"] != MODELS[record["model"]]:
        return "'adaptive' contradicts 'model'"
    return None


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
