"""rho after exposure to a condition, for the behavioural choice test (Coninx et al., Fig. 6).

The choice test sets the robot's rho "to the values reached after exposure to a
condition" and freezes it. An exposure here is model A run for ``duration_s`` in
``seeds`` environments of that condition (seeds 200000 + k, which no experiment uses);
the exposure's rho is the mean over those runs of the rho each had at its end.

Computing it takes a minute, so it is kept:

1. ``scenarios/rho/<condition>.json`` ship with the package (written by
   ``python -m scenarios.exposure --all --ship``);
2. otherwise a per-user cache, ``$XDG_CACHE_HOME/adaptive-motivation-cbg/`` (or
   ``~/.cache/...``);
3. otherwise it is computed and cached. While it is computed, each finished run is kept in
   the cache (``rho-<condition>-<fingerprint>.runs.jsonl``, `scenarios.procedures.runs`):
   an interrupted exposure resumes where it stopped.

A stored file is used only if its ``fingerprint`` matches the current one: a digest of
everything that shapes the exposure (the condition's validated scenario, the selection,
behaviour and body parameters, the seeds, the duration and the project version; see
`scenarios.cycle.settings.Settings.content`), so changing any of them, in the code defaults or in
the condition's layout file, never silently reuses stale rho. A stored file that is
unreadable, incomplete, or holds a rho outside the configured bounds is treated as absent
(with one warning) and the exposure is recomputed.
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path
from typing import Any

import numpy as np

from robot.errors import quote
from robot.param_values import is_real
from robot.scenario import Scenario
from robot.scenario_files import load_scenario
from selection.channel_table import ChannelTable
from selection.channels import DEFAULT_CHANNELS
from selection.motivation_params import MotivationParams
from selection.rho_laws import rho_bounds

from .. import CONDITIONS
from ..core.errors import InputError
from ..cycle.settings import resolve
from ..store.cache import cache_dir, read_cached, write_cached
from ..store.fingerprint import digest
from .conditions import motivation_of, run_condition
from .runs import discard
from .sweep_plan import condition_path, own_settings

SHIPPED = Path(__file__).resolve().parents[1] / "rho"
SEED_BASE = 200_000
DEFAULT_SEEDS = 6


def seeds_of(n: int) -> list[int]:
    return [SEED_BASE + k for k in range(n)]


def settings(
    condition: str,
    seeds: int,
    duration: float | None = None,
    parameters: str | None = None,
    selector: str | None = None,
    drive: str | None = None,
) -> dict:
    """Everything that decides an exposure's rho (its fingerprint is the digest of this);
    ``duration`` and ``selector``: None for the condition's own (`own_settings`); ``drive``: a
    drive model imposed on the condition (`robot.scenario_layers.with_drive`; None: its own)."""
    selector, duration = own_settings(condition, selector, duration)
    scenario = load_scenario(condition_path(condition))
    return {
        "kind": "exposure",
        "model": "A",
        "seeds": seeds_of(seeds),
        "condition": resolve(scenario, parameters, selector, duration, drive).content(),
    }


def fingerprint(
    condition: str,
    seeds: int,
    duration: float | None = None,
    parameters: str | None = None,
    selector: str | None = None,
    drive: str | None = None,
) -> str:
    return digest(settings(condition, seeds, duration, parameters, selector, drive))


def progress_file(condition: str, fp: str) -> Path:
    """Where the finished runs of an exposure being computed are kept (`scenarios.procedures.runs`)."""
    return cache_dir() / f"rho-{condition}-{fp}.runs.jsonl"


def compute(
    condition: str,
    seeds: int = DEFAULT_SEEDS,
    duration: float | None = None,
    workers: int | None = None,
    parameters: str | None = None,
    selector: str | None = None,
    drive: str | None = None,
) -> dict:
    """Run the exposure: model A in ``seeds`` environments (the ``selector`` robot; default:
    the condition's own ``selector:``, else the CBG) for ``duration`` s (default: the
    condition's own ``duration_s:``); the mean final rho and a_E, a_Ep. Each finished run is
    kept as it finishes (`progress_file`), so that an interrupted exposure resumes; `finished`
    removes them once the exposure is stored."""
    selector, duration = own_settings(condition, selector, duration)
    fp = fingerprint(condition, seeds, duration, parameters, selector, drive)
    results = run_condition(
        condition,
        seeds_of(seeds),
        "A",
        duration,
        parameters,
        selector,
        workers,
        keep=progress_file(condition, fp),
        drive=drive,
    )
    names = list(results[0].final["rho"])  # the condition's channels, by name
    rho = np.mean([[r.final["rho"][a] for a in names] for r in results], axis=0)
    return {
        "condition": condition,
        "rho": dict(zip(names, map(float, rho))),
        "a_E": float(np.mean([r.final["a_E"] for r in results])),
        "a_Ep": float(np.mean([r.final["a_Ep"] for r in results])),
        "seeds": seeds_of(seeds),
        "duration_s": duration,
        "survived": int(sum(r.survived for r in results)),
        "parameter_set": parameters,
        "fingerprint": fp,
        **({"selector": selector} if selector != "cbg" else {}),
        **({"drive": drive} if drive is not None else {}),
    }


def finished(data: dict) -> None:
    """An exposure has been stored: its kept runs go."""
    discard(progress_file(data["condition"], data["fingerprint"]))


def rho_problem(
    rho: Any, motivation: MotivationParams | None = None, channels: ChannelTable | None = None
) -> str | None:
    """What is wrong with a rho (None if usable): a mapping by channel name (or a list in the
    table's channel order), every channel of the table given once and no other, each a
    number in the open interval (0, 1). The table is ``channels``, else that of
    ``motivation``, else the packaged one. With ``motivation``, each must also lie within its
    group's adaptation bounds (what an exposure can reach: a stored exposure outside them is
    stale)."""
    table = channels if channels is not None else motivation.channels if motivation is not None else DEFAULT_CHANNELS
    if isinstance(rho, list) and len(rho) == len(table):
        rho = dict(zip(table.names, rho))
    if not isinstance(rho, dict):
        return (
            f"rho: must be {len(table)} numbers in (0, 1), as a mapping by channel "
            f"({', '.join(table.names)}) or a list in that order"
        )
    try:
        values = table.by_name(rho, "rho")
    except ValueError as err:
        return str(err)
    bounds = rho_bounds(motivation) if motivation is not None else [(0.0, 1.0)] * len(table)
    for a, v, (lo, hi) in zip(table.names, values, bounds):
        if not is_real(v) or not math.isfinite(v) or not 0.0 < v < 1.0:
            return f"rho.{a}: must be a number in (0, 1), got {quote(v)}"
        if not lo - 1e-12 <= v <= hi + 1e-12:
            return f"rho.{a} = {v:.4g} lies outside the configured bounds [{lo:g}, {hi:g}]"
    return None


def stored_problem(data: dict, motivation: MotivationParams | None = None) -> str | None:
    """What is wrong with a stored exposure (None if usable): its rho must map every channel
    and lie within the adaptation bounds (`rho_problem`)."""
    motivation = motivation_of() if motivation is None else motivation
    rho = data.get("rho")
    if not isinstance(rho, dict):
        return f"rho must map exactly the channels {', '.join(motivation.channels.names)}"
    return rho_problem(rho, motivation)


def exposure_rho(
    condition: str,
    seeds: int = DEFAULT_SEEDS,
    duration: float | None = None,
    quiet: bool = False,
    parameters: str | None = None,
    drive: str | None = None,
) -> dict:
    """The stored or cached exposure for ``condition`` under the parameter set
    ``parameters``, computed (and cached) if need be (``duration``: None for the condition's own;
    ``drive``: a drive model imposed on it, None for its own)."""
    if condition not in CONDITIONS:
        raise InputError(f"unknown condition {condition!r}; allowed: {', '.join(CONDITIONS)}")
    _, duration = own_settings(condition, None, duration)
    fp = fingerprint(condition, seeds, duration, parameters, drive=drive)
    cached = cache_dir() / f"rho-{condition}-{fp}.json"
    motivation = motivation_of(parameters)
    for path in (SHIPPED / f"{condition}.json", cached):
        data = read_cached(path, fp, lambda d: stored_problem(d, motivation))
        if data is not None:
            return data
    if not quiet:
        body = "" if drive is None else f", {drive} drive"
        print(
            f"exposure to {condition}{body}: running model A in {seeds} environments of {duration:g} s "
            f"(once; cached in {cache_dir()})",
            file=sys.stderr,
        )
    data = compute(condition, seeds, duration, parameters=parameters, drive=drive)
    if write_cached(cached, data):  # a read-only home still gets its answer
        finished(data)
    return data


def rho_for(
    label: str, parameters: str | None = None, scenario: Scenario | None = None, drive: str | None = None
) -> dict[str, float]:
    """rho by channel name: "rho0" (the initial rho, no exposure: that of ``scenario``'s own
    parameters and channel table when given, else of the parameter set ``parameters``) or a
    condition's exposure under the parameter set ``parameters`` (``drive``: with that drive model
    imposed on the condition; None: its own)."""
    if label == "rho0":
        motivation = (
            motivation_of(parameters) if scenario is None else resolve(scenario, parameters).selection.motivation
        )
        return {n: float(v) for n, v in zip(motivation.channels.names, motivation.rho0)}
    return {a: float(v) for a, v in exposure_rho(label, parameters=parameters, drive=drive)["rho"].items()}


def load_rho_file(path: str | Path, channels: ChannelTable = DEFAULT_CHANNELS) -> dict[str, float]:
    """rho by channel name from a JSON file: {"rho": {channel: value, ...}} (every channel of
    ``channels``, the table it is for, and no other) or {"rho": [one value per channel, in
    that table's order]}, each in (0, 1) (`rho_problem`); InputError otherwise (one line
    naming the file and the channel)."""
    path = Path(path)
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise InputError(f"{path}: no such file") from None
    except (OSError, UnicodeDecodeError) as err:
        raise InputError(f"{path}: cannot be read ({err.__class__.__name__})") from None
    except ValueError as err:
        raise InputError(f"{path}: is not valid JSON ({err})") from None
    rho = data.get("rho") if isinstance(data, dict) else None
    problem = rho_problem(rho, channels=channels)
    if problem is not None:
        raise InputError(f"{path}: {problem}")
    if isinstance(rho, list):
        rho = dict(zip(channels.names, rho))
    return {n: float(v) for n, v in zip(channels.names, channels.by_name(rho))}


def write_exposure(data: dict, path: Path) -> bool:
    """Store an exposure (False, with a warning, if the file cannot be written)."""
    return write_cached(path, data)


def exposure_path(data: dict, ship: bool) -> Path:
    """Where ``--ship`` (the packaged files) or the cache keeps an exposure."""
    return (
        SHIPPED / f"{data['condition']}.json"
        if ship
        else cache_dir() / f"rho-{data['condition']}-{data['fingerprint']}.json"
    )
