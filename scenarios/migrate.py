"""Stamp a results folder made before fingerprints, after checking every record.

    python -m scenarios.migrate results/table1 --conditions 1E1Ep 4E1Ep 1E4Ep --environments 50 \\
        [--selector cbg] [--duration 1800]

Older sweeps wrote results.jsonl without fingerprints or a manifest, and the sweep now
refuses such a folder. This command adopts one for the given settings only if the
current code would have produced its records: every record must be one of the planned
trials (condition, seed, model, selector, duration), exactly once; the selection,
behaviour and body parameters it stored must equal the current ones; and the layout it
stored must be the one the current scenario file gives for its seed. Then each record
gets its trial's fingerprint, the manifest is written, and a rerun of the sweep reuses
them all. If anything does not match, nothing is changed and the first mismatch is named.
"""

from __future__ import annotations

import json
import math
from collections.abc import Sequence
from pathlib import Path

from robot.scenario_files import load_scenario

from . import CONDITIONS
from .cli import ArgumentParser, UsageError, check_conditions, check_output, run
from .core.seeding import streams
from .core.version import __version__
from .cycle.settings import resolve
from .options import add_duration, add_environments
from .procedures.sweep_folder import write_manifest
from .procedures.sweep_plan import Plan, condition_path, make_plan
from .store.files import write_text
from .store.fingerprint import describe_diff, diff
from .store.result_files import MANIFEST, RESULTS, read_file_bytes, read_manifest

#: Recorded parameters that version 0.2.0 moved without changing any value: the stored key,
#: and where its value lives now (both must agree for the record to be adopted).
#: - behaviour.on_width: the approach now reads the vision's one on-resource width;
#: - body.senses.vision.hfov_deg: the vision now takes the camera's field of view.
RELOCATED = {
    ("behaviour", "on_width"): lambda cur: math.radians(cur["body"]["senses"]["vision"]["on_width_deg"]),
    ("body", "senses", "vision", "hfov_deg"): lambda cur: cur["body"]["senses"]["camera"]["hfov_deg"],
}


def _pop(data: dict, path: tuple[str, ...]):
    for key in path[:-1]:
        data = data.get(key, {}) if isinstance(data, dict) else {}
    return data.pop(path[-1], None) if isinstance(data, dict) else None


class MigrationError(ValueError):
    """A record that the current code would not have produced (nothing is changed)."""


def _layout_of(condition: str, seed: int) -> dict:
    layout = load_scenario(condition_path(condition)).layout(streams(seed).layout)
    return {
        "resources": [{"type": r.type, "position": list(r.position)} for r in layout.resources],
        "robot": {"position": list(layout.robot_position), "yaw": layout.robot_yaw},
    }


def read_lines(path: Path) -> list[dict]:
    """Every non-blank line of an old results.jsonl as a JSON object; `MigrationError` naming
    the first line that is not one (torn by a kill, not UTF-8, not JSON, a list...), so that
    nothing is stamped from a damaged file."""
    data = read_file_bytes(path, "a results file of one JSON record per line")
    records = []
    for n, line in enumerate(data.split(b"\n"), 1):
        if not line.strip():
            continue
        try:
            record = json.loads(line.decode("utf-8"))
        except UnicodeDecodeError as err:
            raise MigrationError(f"{path}: line {n} is not UTF-8 text (byte {err.start}); nothing changed") from None
        except (ValueError, RecursionError):
            raise MigrationError(
                f"{path}: line {n} is not JSON (torn by an interrupted write?); nothing changed"
            ) from None
        if not isinstance(record, dict):
            raise MigrationError(
                f"{path}: line {n} holds a JSON {type(record).__name__}, not a trial record; nothing changed"
            )
        records.append(record)
    return records


def _trial_key(record: dict, where: str) -> tuple:
    """(condition, seed, model, selector, duration_s) of a record; MigrationError if one is not a
    plain value (a list, a mapping, a duration that is no number)."""
    key = [record.get(k) for k in ("condition", "seed", "model", "selector")]
    duration = record.get("duration_s", -1)
    if (
        not all(v is None or isinstance(v, (str, int, float)) for v in key)
        or isinstance(duration, bool)
        or not isinstance(duration, (int, float))
    ):
        raise MigrationError(
            f"{where}: not a trial record (condition, seed, model, selector and duration_s must be plain values)"
        )
    if not isinstance(record.get("parameters", {}), dict):
        raise MigrationError(f"{where}: not a trial record ('parameters' is not a mapping)")
    return (*key, float(duration))


def stamp(out: Path, the_plan: Plan) -> int:
    """Check every record of ``out`` against ``the_plan`` and stamp it; return how many."""
    out = Path(out)
    if read_manifest(out) is not None:
        raise MigrationError(f"{out}: already has a {MANIFEST}; nothing to migrate")
    path = out / RESULTS
    lines = read_lines(path)
    by_key = {(k.condition, k.seed, k.model, k.selector, k.duration_s): k for k in the_plan.keys}
    expected = {}
    for c in the_plan.settings["conditions"]:
        content = resolve(load_scenario(condition_path(c))).content()  # what a trial records of its settings
        expected[c] = json.loads(json.dumps({k: content[k] for k in ("selection", "behaviour", "body")}))
    layouts: dict = {}
    seen = set()
    for n, record in enumerate(lines, 1):
        where = f"{path}: line {n}"
        key = _trial_key(record, where)
        if key not in by_key:
            raise MigrationError(f"{where}: trial {key} is not one of the planned trials")
        if key in seen:
            raise MigrationError(f"{where}: trial {key} appears twice")
        seen.add(key)
        stored = json.loads(json.dumps({k: record.get("parameters", {}).get(k) for k in expected[key[0]]}))
        for path_, now in RELOCATED.items():
            old = _pop(stored, path_)
            if old is not None and old != now(expected[key[0]]):
                raise MigrationError(
                    f"{where}: {'.'.join(path_)} = {old} differs from its current value {now(expected[key[0]])}"
                )
        differences = diff(stored, expected[key[0]])
        if differences:
            raise MigrationError(f"{where}: its parameters differ from the current ones: {describe_diff(differences)}")
        if record.get("fixed_rho") is not None or record.get("parameters", {}).get("fixed_rho") is not None:
            raise MigrationError(f"{where}: a trial with a fixed rho is not a sweep trial")
        lay = layouts.setdefault((key[0], key[1]), _layout_of(key[0], key[1]))
        if record.get("layout") != lay:
            raise MigrationError(
                f"{where}: its layout is not the one {condition_path(key[0]).name} gives for seed {key[1]}"
            )
        record["fingerprint"] = by_key[key].fingerprint
        record["version"] = __version__
    text = "".join(json.dumps(r, sort_keys=True) + "\n" for r in lines)
    write_text(path, text)
    write_manifest(out, the_plan, ["(migrated by scenarios.migrate)"])
    return len(lines)


def main(argv: Sequence[str] | None = None) -> int:
    parser = ArgumentParser(prog="python -m scenarios.migrate", description=__doc__.splitlines()[0])
    parser.add_argument("dir")
    parser.add_argument("--conditions", nargs="+", default=list(CONDITIONS), metavar="CONDITION")
    add_environments(parser, 50, help="the folder's environment seeds 0 .. N-1 (default 50)")
    parser.add_argument("--selector", default="cbg")
    add_duration(parser, 1800.0, "s per trial of the folder's sweep (default 1800)")
    args = parser.parse_args(argv)
    check_conditions(args.conditions, "--conditions")
    out = Path(args.dir)
    if not (out / RESULTS).is_file():
        raise UsageError(f"{out}: no {RESULTS} here")
    check_output(args.dir, "the results folder", folder=True)  # its results.jsonl and manifest are rewritten
    the_plan = make_plan(args.conditions, range(args.environments), args.selector, args.duration)
    try:
        n = stamp(out, the_plan)
    except MigrationError as err:
        raise UsageError(str(err)) from None
    print(
        f"{out}: {n} records checked and stamped with fingerprints; {MANIFEST} written "
        f"({len(the_plan.keys)} trials planned)"
    )
    return 0


if __name__ == "__main__":
    run(main)
