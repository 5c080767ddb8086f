"""The sweep: plan trials, guard their folder, run what is missing, keep every result.

A sweep folder holds exactly one experiment:

- ``manifest.json`` is written once, when the folder is first used: the settings of the
  experiment (every condition's full settings, see `scenarios.store.fingerprint`; the seeds,
  models, selector, duration, project version) and the fingerprint of every planned
  trial. A later sweep into the folder with other settings is refused (`SettingsMismatch`,
  naming the settings that differ) unless it asks to start afresh, which moves the old
  files aside into ``old-<time>/``; nothing is ever deleted.
- ``results.jsonl`` gets one line per finished trial, appended as it finishes
  (`scenarios.store.results.JsonlAppender`). A trial is reused only when a valid record with its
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

import json
import shutil
import sys
import time
import traceback
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from tqdm import tqdm

from robot.errors import ScenarioError
from robot.param_values import ParameterError
from robot.scenario import Scenario
from robot.scenario_files import load_scenario

from .. import LAYOUTS
from ..core.errors import ConditionsError, InputError, SettingsMismatch, SweepFailed, SweepWriteError
from ..core.portable import environment
from ..core.version import __version__
from ..cycle.settings import DEFAULT_SELECTOR, Settings, resolve, selector_of
from ..cycle.trial import TrialConfig, run_trial
from ..store.files import write_text
from ..store.fingerprint import describe_diff, diff, digest, trial_fingerprint
from ..store.lock import FolderLock
from ..store.parallel import default_workers, imap_unordered
from ..store.results import ERRORS, MANIFEST, MODELS, RESULTS, JsonlAppender, TrialRecord, read_folder, read_manifest

#: Files and folders of an experiment, moved aside together by a fresh start.
EXPERIMENT_FILES = (
    MANIFEST,
    RESULTS,
    ERRORS,
    "runs.jsonl",
    "table1.md",
    "table1.csv",
    "survival.png",
    "consumption.png",
    "action_shares.png",
    "choice",
)


@dataclass(frozen=True)
class TrialKey:
    """One planned trial: what to run, and the fingerprint of everything that decides it."""

    condition: str
    seed: int
    model: str  # "NA" or "A"
    selector: str
    duration_s: float
    fingerprint: str = ""
    parameters: str | None = None  # the parameter set (preset name or YAML file), if any
    drive: str | None = None  # a drive model imposed on the condition's scenario (`with_drive`), if any

    @classmethod
    def of(cls, record: dict) -> TrialKey:
        drive = (((record.get("parameters") or {}).get("body") or {}).get("drive") or {}).get("model")
        return cls(
            record["condition"],
            int(record["seed"]),
            record["model"],
            record["selector"],
            float(record["duration_s"]),
            record.get("fingerprint", ""),
            record.get("parameter_set"),
            drive,
        )


def condition_path(condition: str) -> Path:
    """The layout file of a condition: a scenario file's path (it names a .yaml/.yml file or a
    folder), else a shipped scenario's name (``scenarios/layouts/<name>.yaml``)."""
    if condition.endswith((".yaml", ".yml")) or "/" in condition:
        return Path(condition)
    return LAYOUTS / f"{condition}.yaml"


def check_distinct(conditions: Sequence[str], settings: Mapping[str, dict]) -> None:
    """Refuse two of ``conditions`` whose ``settings`` (`Settings.content`) are the same:
    one file under two spellings (``1E1Ep``, ``scenarios/layouts/1E1Ep.yaml``,
    ``./scenarios/...``) or two files of the same content (whatever their ``name:``). Their
    trials would have the same fingerprints: planned twice, run twice, and counted once in one
    row of the report under either name. `ConditionsError` names both."""
    first_of: dict[str, str] = {}
    for c in conditions:
        first = first_of.setdefault(digest(settings[c]), c)
        if first == c and conditions.count(c) == 1:
            continue
        if first == c:
            raise ConditionsError(f"{c!r} is named twice; give each condition once")
        if condition_path(first).resolve() == condition_path(c).resolve():
            raise ConditionsError(f"{first!r} and {c!r} name the same scenario file; give it once")
        raise ConditionsError(
            f"{first!r} and {c!r} are scenarios of the same content, so the same trials "
            "(a row each would count them twice); give one of them"
        )


def run_settings(
    scenarios: Mapping[str, Scenario], selector: str | Sequence[str] | None = None, duration: float | None = None
) -> tuple[str | Sequence[str], float]:
    """The selector (or selectors) and duration with which trials of ``scenarios`` (condition
    -> scenario) run: ``selector`` and ``duration`` when given (a flag, a plan's key), else
    each scenario's own ``selector:`` (default cbg) and ``duration_s:``, which must then be
    the same for every scenario (`ConditionsError` naming them and their values otherwise):
    a scenario's own settings are never silently replaced by a command's defaults."""

    def one(key: str, given, own, shown):
        if given is not None:
            return given
        values = {c: own(s) for c, s in scenarios.items()}
        distinct = list(dict.fromkeys(values.values()))
        if len(distinct) > 1:
            listed = ", ".join(f"{c} {shown(v)}" for c, v in values.items())
            raise ConditionsError(f"the scenarios' own {key} differ ({listed}); set one for all", key)
        return distinct[0] if distinct else None

    chosen = one("selector", selector, selector_of, str)
    length = one("duration_s", duration, lambda s: s.duration_s, lambda v: f"{v:g} s")
    return (DEFAULT_SELECTOR if chosen is None else chosen, _default_duration() if length is None else float(length))


def own_settings(condition: str, selector: str | None = None, duration: float | None = None) -> tuple[str, float]:
    """`run_settings` of one condition: ``selector`` and ``duration`` if given, else its own."""
    return run_settings({condition: load_scenario(condition_path(condition))}, selector, duration)


def _default_duration() -> float:
    return Scenario.__dataclass_fields__["duration_s"].default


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


@dataclass(frozen=True)
class Plan:
    """Every trial of an experiment and the settings that define it (the manifest's body)."""

    settings: dict
    keys: tuple[TrialKey, ...]
    sources: dict = field(default_factory=dict)  # condition -> {dotted key: layer} (`Settings.sources`)

    @property
    def fingerprints(self) -> list[str]:
        return [k.fingerprint for k in self.keys]


def make_plan(
    conditions: Sequence[str],
    seeds: Sequence[int],
    selector: str | Sequence[str] | None = None,
    duration: float | None = None,
    parameters: str | None = None,
    models: Sequence[str] = tuple(MODELS),
    drive: str | None = None,
) -> Plan:
    """The trials of ``conditions`` x ``seeds`` x selectors x ``models`` (default NA and A),
    each with its fingerprint, under the parameter set ``parameters`` (a preset name or YAML
    file; None: the packaged defaults). ``selector``: one name, or several to run every
    selector on the same environments (a comparison, `scenarios.analysis.compare`); None: the
    scenarios' own ``selector:`` (default cbg). ``duration``: s per trial; None: the
    scenarios' own ``duration_s:`` (`run_settings`). The conditions must be distinct
    scenarios (`check_distinct`); `ConditionsError` otherwise.

    ``drive``: a drive model imposed on every condition's scenario (`robot.scenario_layers.with_drive`;
    None: each scenario's own ``body.drive.model``).

    One selector and both models give the settings an experiment has always had, so the
    fingerprints of folders made before comparisons existed still match."""
    conditions = list(conditions)
    scenarios = {c: load_scenario(condition_path(c)) for c in conditions}
    selector, duration = run_settings(scenarios, selector, duration)
    selectors = [selector] if isinstance(selector, str) else list(selector)
    unknown = [m for m in models if m not in MODELS]
    if unknown or not models or len(set(models)) != len(models):
        raise ValueError(f"models must be distinct names among {', '.join(MODELS)}, got {list(models)}")
    if not selectors or len(set(selectors)) != len(selectors):
        raise ValueError(f"selectors must be distinct names, got {selectors}")
    ordered_models = [m for m in MODELS if m in models]
    resolved: dict[str, dict[str, Settings]] = {
        sel: {c: resolve(scenarios[c], parameters, sel, duration, drive) for c in conditions} for sel in selectors
    }
    per_selector = {sel: {c: resolved[sel][c].content() for c in conditions} for sel in selectors}
    check_distinct(conditions, per_selector[selectors[0]])
    keys = []
    for c in conditions:
        for sel in selectors:
            fp = digest(per_selector[sel][c])
            keys += [
                TrialKey(c, int(s), m, sel, float(duration), trial_fingerprint(fp, s, m), parameters, drive)
                for s in seeds
                for m in ordered_models
            ]
    settings = {
        "conditions": per_selector[selectors[0]],
        "seeds": [int(s) for s in seeds],
        "models": ordered_models,
        "selector": selectors[0],
        "duration_s": float(duration),
        "version": __version__,
    }
    if len(selectors) > 1:  # every selector's condition settings (they differ only by the selector's name)
        settings["selectors"] = selectors
        settings["conditions"] = {c: {sel: per_selector[sel][c] for sel in selectors} for c in conditions}
        settings.pop("selector")
    if parameters is not None:
        settings["parameter_set"] = str(parameters)
    if drive is not None:  # only when imposed: the settings of other folders keep their form
        settings["drive"] = drive
    sources = {c: dict(resolved[selectors[0]][c].sources) for c in conditions}
    return Plan(settings, tuple(keys), sources)


def plan(
    conditions: Sequence[str], environments: int, selector: str | None = None, duration: float | None = None
) -> list[TrialKey]:
    """The planned trials for environment seeds 0 .. environments - 1."""
    return list(make_plan(conditions, range(environments), selector, duration).keys)


def write_manifest(out: Path, the_plan: Plan, command: Sequence[str] | None = None) -> Path:
    data = {
        "settings": the_plan.settings,
        "sources": the_plan.sources,  # where each value not a default came from (not compared)
        "fingerprints": the_plan.fingerprints,
        "created": time.strftime("%Y-%m-%dT%H:%M:%S%z"),
        "command": list(command or []),
        "environment": environment(),
    }  # the numerics and package versions that made it
    return write_text(Path(out) / MANIFEST, json.dumps(data, indent=1, sort_keys=True) + "\n")


def set_aside(out: Path) -> Path | None:
    """Move the folder's experiment files into ``old-<time>/``; return it (None if nothing)."""
    out = Path(out)
    present = [out / name for name in EXPERIMENT_FILES if (out / name).exists()]
    if not present:
        return None
    aside = out / time.strftime("old-%Y%m%d-%H%M%S")
    n = 1
    while aside.exists():
        n += 1
        aside = out / time.strftime(f"old-%Y%m%d-%H%M%S-{n}")
    aside.mkdir()
    for p in present:
        shutil.move(str(p), str(aside / p.name))
    return aside


def claim(out: Path, the_plan: Plan, fresh: bool = False, command: Sequence[str] | None = None) -> Path | None:
    """Make ``out`` the folder of ``the_plan``: check or write its manifest.

    Refuses (`SettingsMismatch`) a folder that holds another experiment, or results made
    before manifests existed, unless ``fresh``, which sets its files aside first (returns
    where they went)."""
    out = Path(out)
    aside = set_aside(out) if fresh else None
    manifest = read_manifest(out)
    how = "use another --out, or --fresh to move the old files aside and start afresh"
    if manifest is None:
        if (out / RESULTS).exists() and (out / RESULTS).stat().st_size:
            raise SettingsMismatch(
                f"{out}: holds results but no {MANIFEST} (made before fingerprints); {how}, "
                "or check and stamp them with python -m scenarios.migrate"
            )
        write_manifest(out, the_plan, command)
        return aside
    differences = diff(manifest["settings"], the_plan.settings)
    top = {key for key, _, _ in differences if "." not in key}
    # each condition's settings repeat the selector, duration and version: name them once
    differences = [d for d in differences if not (d[0].startswith("conditions.") and d[0].rsplit(".", 1)[-1] in top)]
    if differences:
        raise SettingsMismatch(f"{out}: holds another experiment, settings differ: {describe_diff(differences)}; {how}")
    return aside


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
