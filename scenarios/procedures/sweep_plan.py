"""Planning a sweep: every trial of an experiment (`TrialKey`), each with the fingerprint of
everything that decides it, and the settings that define the experiment (`make_plan` ->
`Plan`, the body of the folder's manifest: `scenarios.procedures.sweep_folder`).

A plan is checked before any trial runs: its conditions must be distinct scenarios
(`check_distinct`), and its selector and duration are those given, else the scenarios' own,
the same for every scenario (`run_settings`). A condition names a scenario file or a shipped
layout (`condition_path`).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from robot.scenario import Scenario
from robot.scenario_files import load_scenario

from .. import LAYOUTS
from ..core.errors import ConditionsError
from ..core.version import __version__
from ..cycle.settings import DEFAULT_SELECTOR, Settings, resolve, selector_of
from ..store.fingerprint import digest, trial_fingerprint
from ..store.results import MODELS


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
