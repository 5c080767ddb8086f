"""Running a sweep: every planned trial its folder does not hold yet, every result kept.

`run_sweep` takes a plan (`scenarios.procedures.sweep_plan`), makes the folder its own
(`scenarios.procedures.sweep_folder.claim`: the manifest) and runs the missing trials in
local processes or on a Dask cluster:

- ``results.jsonl`` gets one line per finished trial, appended as it finishes
  (`scenarios.store.result_files.JsonlAppender`). A trial is reused only when a valid record with its
  exact fingerprint is there; unusable lines are skipped and named in one warning.
- ``errors.jsonl`` gets the trials that raised; the others go on. If every trial crashed and
  the folder holds none of the plan's, the sweep ends with `SweepFailed` (one line naming
  errors.jsonl and the first error), not with a report of nothing.
- ``.lock`` keeps a second process out while a sweep runs (`scenarios.store.lock`).

If a result cannot be written (a full disk, a folder made read-only), the sweep stops at
once with `SweepWriteError`; every trial finished before is kept, and rerunning the same
command resumes.
"""

from __future__ import annotations

import sys
import time
import traceback
from collections.abc import Iterator, Sequence
from pathlib import Path

from tqdm import tqdm

from robot.errors import ScenarioError
from robot.param_values import ParameterError
from robot.scenario_files import load_scenario

from ..core.errors import InputError, SweepFailed, SweepWriteError
from ..core.version import __version__
from ..cycle.trial import TrialConfig, run_trial
from ..store.lock import FolderLock
from ..store.parallel import default_workers, imap_unordered
from ..store.result_files import ERRORS, RESULTS, JsonlAppender, read_folder
from ..store.results import MODELS, TrialRecord
from .sweep_folder import claim
from .sweep_plan import Plan, TrialKey, condition_path, make_plan


def run_one(key: TrialKey) -> dict:
    """One trial of the sweep, as the line written to results.jsonl."""
    result = run_trial(
        TrialConfig(
            load_scenario(condition_path(key.condition)),
            seed=key.seed,
            adaptive=MODELS[key.model],
            selector=key.selector,
            duration_s=key.duration_s,
            parameters=key.parameters,
            drive=key.drive,
        )
    )
    return TrialRecord(key.condition, key.model, key.fingerprint, __version__, result).to_json()


#: The errors that are bad input (a plug-in breaking its protocol is a ParameterError), not a bug.
INPUT_ERRORS = (ScenarioError, ParameterError, InputError)


def _guarded(key: TrialKey):
    """Run a trial in a worker; a crash comes back as data, not as an exception (``bad_input``:
    whether it was the input's fault, `INPUT_ERRORS`)."""
    try:
        return run_one(key)
    except Exception as err:  # reported and written to errors.jsonl; the sweep goes on
        return {
            "error": f"{err.__class__.__name__}: {err}",
            "traceback": traceback.format_exc(),
            "key": key.__dict__,
            "bad_input": isinstance(err, INPUT_ERRORS),
        }


def _all_failed(out: Path, crashes: list[dict]) -> SweepFailed:
    """The one line of a sweep none of whose trials finished."""
    first = " ".join(crashes[0]["error"].split())
    first = first if len(first) <= 200 else first[:199] + "…"
    bad_input = all(c.get("bad_input") for c in crashes)
    return SweepFailed(
        f"every one of the {len(crashes)} trials crashed, nothing to report (the first: {first}); see {out / ERRORS}",
        bad_input,
    )


def _local(keys: list[TrialKey], workers: int) -> Iterator[tuple[TrialKey, dict]]:
    for i, result in imap_unordered(_guarded, keys, workers):
        yield keys[i], result


def _dask(keys: list[TrialKey], address: str) -> Iterator[tuple[TrialKey, dict]]:
    from distributed import Client, as_completed  # optional extra, checked by the CLI

    client = Client(address, timeout=10)
    try:
        futures = {client.submit(_guarded, key, pure=False, key=f"trial-{key.fingerprint}"): key for key in keys}
        try:
            for fut in as_completed(futures):
                yield futures[fut], fut.result()
        finally:
            client.cancel(list(futures))
    finally:
        client.close()


def run_sweep(
    out: Path,
    the_plan: Plan,
    workers: int | None = None,
    scheduler: str | None = None,
    progress: bool = True,
    fresh: bool = False,
    wait: bool = False,
    command: Sequence[str] | None = None,
) -> dict:
    """Run every planned trial not yet in ``out``; return counts of what happened.

    Raises `scenarios.store.lock.FolderBusy`, `SettingsMismatch`, `SweepWriteError`, or `SweepFailed`
    when every trial crashed and the folder holds none of the plan's (errors.jsonl is kept)."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    warn = lambda m: print(m, file=sys.stderr)
    with FolderLock(out, wait=wait):
        aside = claim(out, the_plan, fresh, command)
        planned = set(the_plan.fingerprints)
        done = {r["fingerprint"] for r in read_folder(out, warn) if r["fingerprint"] in planned}
        todo = [k for k in the_plan.keys if k.fingerprint not in done]
        counts = {
            "planned": len(the_plan.keys),
            "reused": len(done),
            "ran": 0,
            "crashed": 0,
            "set_aside": str(aside) if aside else None,
        }
        started = time.time()
        crashes: list[dict] = []
        if todo:
            workers = min(workers or default_workers(), len(todo))
            stream = _dask(todo, scheduler) if scheduler else _local(todo, workers)
            bar = tqdm(
                total=len(todo), unit="trial", disable=not progress, file=sys.stderr, dynamic_ncols=True, desc="trials"
            )
            try:
                # errors.jsonl first: results.jsonl was read above, so a folder in either's place is
                # refused (ResultsFileError) before anything is created
                with JsonlAppender(out / ERRORS) as errors, JsonlAppender(out / RESULTS) as results:
                    for key, result in stream:
                        crashed = "error" in result
                        try:
                            (errors if crashed else results).append(result)
                        except OSError as err:
                            raise SweepWriteError(
                                f"cannot write {out / (ERRORS if crashed else RESULTS)} "
                                f"({err.strerror or err}); the {len(done) + counts['ran']} finished trials are "
                                "kept: free the space or make the folder writable, then rerun the same command "
                                "to resume"
                            ) from None
                        if crashed:
                            counts["crashed"] += 1
                            crashes.append(result)
                            bar.write(f"trial {key.condition} seed {key.seed} {key.model} crashed: {result['error']}")
                        else:
                            counts["ran"] += 1
                        bar.update(1)
            finally:
                bar.close()
                stream.close()
        counts["wall_s"] = time.time() - started
    if crashes and not done and not counts["ran"]:
        raise _all_failed(out, crashes)
    return counts


def sweep(
    out: Path,
    conditions: Sequence[str],
    environments: int,
    selector: str | None = None,
    duration: float | None = None,
    workers: int | None = None,
    scheduler: str | None = None,
    progress: bool = True,
    fresh: bool = False,
    wait: bool = False,
) -> dict:
    """`run_sweep` for environment seeds 0 .. environments - 1."""
    return run_sweep(
        out, make_plan(conditions, range(environments), selector, duration), workers, scheduler, progress, fresh, wait
    )
