"""Check a committed results folder on the machine at hand: rerun some of its trials, compare.

    python -m scenarios.verify results/table1 --sample 12
    python -m scenarios.verify results/table1 --trials 4E1Ep:0:A 1E4Ep:1:NA
    python -m scenarios.verify results/compare --trials 1E1Ep:0:NA:gpr

Reruns a random sample of the folder's trials (``--sample N``, drawn with ``--pick-seed``,
printed so that the same draw can be repeated; or the trials named by ``--trials``) with the
code and packages installed here, as a portable process (`scenarios.core.portable`), and prints
how many records are reproduced exactly (every field but the wall-clock ones). For a trial
that is not, it names the fields that differ and, from the two traces (`scenarios.store.trace`),
the first window of cycles and the signals where the runs part.

Exit status: 0 when every rerun trial is identical, 1 when one is not, 2 for bad input, a
folder made by another version of the code (rerunning it would test other code: check out
that version, whose number the folder's records carry), or trials whose condition or parameter
set no longer resolves to the settings they were made with (a preset or scenario file edited
since: their fingerprints say so before anything runs).
"""

from __future__ import annotations

import random
import sys
from collections.abc import Sequence

from .cli import ArgumentParser, UsageError, run
from .core.portable import environment
from .core.seeding import MAX_SEED
from .core.version import __version__
from .cycle.settings import DEFAULT_SELECTOR
from .options import add_integer, add_workers
from .procedures.sweep import run_one
from .procedures.sweep_plan import TrialKey, make_plan
from .store.parallel import imap_unordered
from .store.result_files import read_folder, read_manifest
from .store.results import MODELS, without_wall_fields
from .store.trace import first_difference

#: Most trials one verification reruns.
MAX_SAMPLE = 10_000


def _selector(record: dict) -> str:
    return record.get("selector") or DEFAULT_SELECTOR


def _trial_name(record: dict) -> str:
    """CONDITION:SEED:MODEL, and :SELECTOR when it is not the default (a comparison's folder)."""
    name = f"{record['condition']}:{record['seed']}:{record['model']}"
    return name if _selector(record) == DEFAULT_SELECTOR else f"{name}:{_selector(record)}"


def _parse_trial(text: str) -> tuple[str, int, str, str | None]:
    """(condition, seed, model, selector or None) of CONDITION:SEED:MODEL[:SELECTOR]; the selector
    may be a plugin's ``package.module:Class``."""
    parts = text.split(":")
    for i in range(1, len(parts) - 1):
        if parts[i].isdigit() and parts[i + 1] in MODELS:
            return ":".join(parts[:i]), int(parts[i]), parts[i + 1], ":".join(parts[i + 2 :]) or None
    raise UsageError(
        f"--trials: {text!r} is not CONDITION:SEED:MODEL[:SELECTOR] (MODEL one of {', '.join(MODELS)}; "
        f"SELECTOR default {DEFAULT_SELECTOR})"
    )


def pick(records: list[dict], sample: int | None, trials: Sequence[str] | None, pick_seed: int) -> list[dict]:
    """The records to rerun: the named trials, or a sample drawn with ``pick_seed``."""
    if trials:
        chosen = []
        for text in trials:
            condition, seed, model, selector = _parse_trial(text)
            same = [r for r in records if (r["condition"], r["seed"], r["model"]) == (condition, seed, model)]
            if selector is not None or len(same) > 1:  # unnamed: the CBG's, or the folder's only selector's
                same = [r for r in same if _selector(r) == (selector or DEFAULT_SELECTOR)]
            if not same:
                raise UsageError(f"--trials: no trial {text} in the folder")
            chosen.append(same[0])
        return chosen
    n = min(sample or 12, len(records))
    return random.Random(pick_seed).sample(sorted(records, key=_trial_name), n)


def describe(got: dict, want: dict) -> str:
    """One line: which fields differ and, from the traces, where the runs part."""
    fields = sorted(k for k in set(got) | set(want) if got.get(k) != want.get(k) and k != "trace")
    where = ""
    if want.get("trace") and got.get("trace"):
        diff = first_difference(got["trace"], want["trace"])
        where = f"; {diff}" if diff else "; the traces agree"
    elif not want.get("trace"):
        where = "; the committed record has no trace (made before version 0.4.0)"
    return f"fields {', '.join(fields)}{where}"


def changed_settings(chosen: Sequence[dict]) -> list[dict]:
    """The chosen records whose condition and parameter set, as they resolve today, no longer give
    the fingerprint they were made with (a preset or scenario file edited since): a rerun would
    run other settings, so it would test nothing. One plan per group of records that differ only
    in their seed, so that a large sample resolves each setting once."""
    groups: dict[tuple, list[dict]] = {}
    for record in chosen:
        key = TrialKey.of(record)
        groups.setdefault(
            (key.condition, key.selector, key.duration_s, key.parameters, key.model, key.drive), []
        ).append(record)
    changed = []
    for (condition, selector, duration, parameters, model, drive), records in groups.items():
        seeds = sorted({int(r["seed"]) for r in records})
        today = {
            k.seed: k.fingerprint
            for k in make_plan([condition], seeds, selector, duration, parameters, (model,), drive).keys
        }
        changed += [r for r in records if today[int(r["seed"])] != r.get("fingerprint", "")]
    return changed


def _rerun(record: dict) -> dict:
    return run_one(TrialKey.of(record))


def main(argv: Sequence[str] | None = None) -> int:
    parser = ArgumentParser(prog="python -m scenarios.verify", description=__doc__.splitlines()[0])
    parser.add_argument("folder", help="a results folder of the experiment runner (manifest.json, results.jsonl)")
    which = parser.add_mutually_exclusive_group()
    add_integer(which, "--sample", 1, MAX_SAMPLE, None, "trials drawn at random (default 12)")
    which.add_argument(
        "--trials", nargs="+", metavar="COND:SEED:MODEL[:SELECTOR]", help="these trials (the selector when not cbg)"
    )
    add_integer(parser, "--pick-seed", 0, MAX_SEED, 0, "seed of the random draw (default 0)")
    add_workers(parser)
    args = parser.parse_args(argv)
    try:
        manifest = read_manifest(args.folder)
    except ValueError as err:
        raise UsageError(str(err)) from None
    if manifest is None:
        raise UsageError(f"{args.folder}: no manifest.json: not a results folder of the experiment runner")
    records = read_folder(args.folder, warn=lambda m: print(f"warning: {m}", file=sys.stderr))
    if not records:
        raise UsageError(f"{args.folder}: no finished trial in results.jsonl")
    versions = sorted({r.get("version", "?") for r in records})
    if versions != [__version__]:
        raise UsageError(
            f"{args.folder} was made by version {', '.join(versions)}, this code is {__version__}: "
            "rerunning it would test other code (check out that version to verify it)"
        )
    chosen = pick(records, args.sample, args.trials, args.pick_seed)
    changed = changed_settings(chosen)
    if changed:
        names = [_trial_name(r) for r in changed]
        named = sorted({str(r.get("parameter_set") or "the packaged defaults") for r in changed})
        raise UsageError(
            f"{args.folder}: {len(changed)} of the {len(chosen)} trials ({', '.join(names[:3])}"
            f"{', ...' if len(names) > 3 else ''}) were made with other settings than their condition and "
            f"parameter set ({', '.join(named)}) give today: that file was changed since, and a rerun would "
            "test other settings (the folder's README or manifest.json says what made it)"
        )
    env = environment()
    made = manifest.get("environment", {})
    print(
        f"{args.folder}: {len(records)} trials, version {__version__}; rerunning {len(chosen)}"
        + ("" if args.trials else f" (drawn with --pick-seed {args.pick_seed})")
        + f" here: numerics {env['numerics']}, packages "
        + ", ".join(f"{k} {v}" for k, v in env["packages"].items())
    )
    if made and made.get("packages") != env["packages"]:
        print(
            "note: the folder was made with other packages: "
            + ", ".join(f"{k} {v}" for k, v in made.get("packages", {}).items() if env["packages"].get(k) != v)
        )
    same = 0
    for i, got in imap_unordered(_rerun, chosen, args.workers):
        want = chosen[i]
        if isinstance(got, BaseException):
            print(f"{_trial_name(want)}: the rerun failed: {got.__class__.__name__}: {got}")
            continue
        if without_wall_fields(got) == without_wall_fields(want):
            same += 1
            print(f"{_trial_name(want)}: identical")
        else:
            print(f"{_trial_name(want)}: DIFFERS: {describe(without_wall_fields(got), without_wall_fields(want))}")
    print(f"{same} of {len(chosen)} identical")
    return 0 if same == len(chosen) else 1


if __name__ == "__main__":
    run(main)
