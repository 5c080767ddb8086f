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
3. otherwise it is computed and cached.

A stored file is used only if its ``fingerprint`` matches the current one: a digest of
everything that shapes the exposure (the condition's validated scenario, the selection,
behaviour and body parameters, the seeds, the duration and the project version; see
`scenarios.sweep.condition_settings`), so changing any of them, in the code defaults or in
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

from robot.params import is_real
from robot.scenario import load_scenario
from selection import ACTIONS
from selection.motivation import MotivationParams, rho_bounds

from .. import CONDITIONS
from ..cache import cache_dir, read_cached, write_cached
from ..errors import InputError
from ..fingerprint import digest
from ..sweep import condition_path, condition_settings, own_settings
from .conditions import motivation_of, run_condition

SHIPPED = Path(__file__).resolve().parents[1] / "rho"
SEED_BASE = 200_000
DEFAULT_SEEDS = 6


def seeds_of(n: int) -> list[int]:
    return [SEED_BASE + k for k in range(n)]


def settings(condition: str, seeds: int, duration: float | None = None, parameters: str | None = None,
             selector: str | None = None) -> dict:
    """Everything that decides an exposure's rho (its fingerprint is the digest of this);
    ``duration`` and ``selector``: None for the condition's own (`own_settings`)."""
    selector, duration = own_settings(condition, selector, duration)
    return {"kind": "exposure", "model": "A", "seeds": seeds_of(seeds),
            "condition": condition_settings(load_scenario(condition_path(condition)), selector, duration, parameters)}


def fingerprint(condition: str, seeds: int, duration: float | None = None, parameters: str | None = None,
                selector: str | None = None) -> str:
    return digest(settings(condition, seeds, duration, parameters, selector))


def compute(condition: str, seeds: int = DEFAULT_SEEDS, duration: float | None = None,
            workers: int | None = None, parameters: str | None = None, selector: str | None = None) -> dict:
    """Run the exposure: model A in ``seeds`` environments (the ``selector`` robot; default:
    the condition's own ``selector:``, else the CBG) for ``duration`` s (default: the
    condition's own ``duration_s:``); the mean final rho and a_E, a_Ep."""
    selector, duration = own_settings(condition, selector, duration)
    results = run_condition(condition, seeds_of(seeds), "A", duration, parameters, selector, workers)
    rho = np.mean([[r.final["rho"][a] for a in ACTIONS] for r in results], axis=0)
    return {
        "condition": condition,
        "rho": dict(zip(ACTIONS, map(float, rho))),
        "a_E": float(np.mean([r.final["a_E"] for r in results])),
        "a_Ep": float(np.mean([r.final["a_Ep"] for r in results])),
        "seeds": seeds_of(seeds),
        "duration_s": duration,
        "survived": int(sum(r.survived for r in results)),
        "parameter_set": parameters,
        "fingerprint": fingerprint(condition, seeds, duration, parameters, selector),
        **({"selector": selector} if selector != "cbg" else {}),
    }


def rho_problem(rho: Any, motivation: MotivationParams | None = None) -> str | None:
    """What is wrong with a rho (None if usable): a mapping by channel name or a list in
    channel order, every channel given once, each a number in the open interval (0, 1). With
    ``motivation``, each must also lie within its group's adaptation bounds (what an exposure
    can reach: a stored exposure outside them is stale)."""
    if isinstance(rho, dict):
        unknown = sorted(set(rho) - set(ACTIONS))
        missing = [a for a in ACTIONS if a not in rho]
        if unknown or missing:
            what = f"unknown key {unknown[0]!r}" if unknown else f"missing {missing[0]}"
            return f"rho: {what}; it must give all of {', '.join(ACTIONS)}"
        values = [rho[a] for a in ACTIONS]
    elif isinstance(rho, list) and len(rho) == len(ACTIONS):
        values = rho
    else:
        return (f"rho: must be {len(ACTIONS)} numbers in (0, 1), as a list or a mapping by action "
                f"({', '.join(ACTIONS)})")
    bounds = rho_bounds(motivation) if motivation is not None else [(0.0, 1.0)] * len(ACTIONS)
    for a, v, (lo, hi) in zip(ACTIONS, values, bounds):
        if not is_real(v) or not math.isfinite(v) or not 0.0 < v < 1.0:
            return f"rho.{a}: must be a number in (0, 1), got {v!r}"
        if not lo - 1e-12 <= v <= hi + 1e-12:
            return f"rho.{a} = {v:.4g} lies outside the configured bounds [{lo:g}, {hi:g}]"
    return None


def stored_problem(data: dict, motivation: MotivationParams | None = None) -> str | None:
    """What is wrong with a stored exposure (None if usable): its rho must map every channel
    and lie within the adaptation bounds (`rho_problem`)."""
    rho = data.get("rho")
    if not isinstance(rho, dict):
        return f"rho must map exactly the channels {', '.join(ACTIONS)}"
    return rho_problem(rho, motivation_of() if motivation is None else motivation)


def exposure_rho(condition: str, seeds: int = DEFAULT_SEEDS, duration: float | None = None,
                 quiet: bool = False, parameters: str | None = None) -> dict:
    """The stored or cached exposure for ``condition`` under the parameter set
    ``parameters``, computed (and cached) if need be (``duration``: None for the condition's own)."""
    if condition not in CONDITIONS:
        raise InputError(f"unknown condition {condition!r}; allowed: {', '.join(CONDITIONS)}")
    _, duration = own_settings(condition, None, duration)
    fp = fingerprint(condition, seeds, duration, parameters)
    cached = cache_dir() / f"rho-{condition}-{fp}.json"
    motivation = motivation_of(parameters)
    for path in (SHIPPED / f"{condition}.json", cached):
        data = read_cached(path, fp, lambda d: stored_problem(d, motivation))
        if data is not None:
            return data
    if not quiet:
        print(f"exposure to {condition}: running model A in {seeds} environments of {duration:g} s "
              f"(once; cached in {cache_dir()})", file=sys.stderr)
    data = compute(condition, seeds, duration, parameters=parameters)
    write_cached(cached, data)  # a read-only home still gets its answer
    return data


def rho_for(label: str, parameters: str | None = None) -> list[float]:
    """rho in channel order: "rho0" (the initial rho, no exposure) or a condition's exposure,
    under the parameter set ``parameters``."""
    if label == "rho0":
        return list(motivation_of(parameters).rho0)
    return [exposure_rho(label, parameters=parameters)["rho"][a] for a in ACTIONS]


def load_rho_file(path: str | Path) -> list[float]:
    """rho in channel order from a JSON file: {"rho": {action: value, ...}} (every channel) or
    {"rho": [one value per channel]}, each in (0, 1) (`rho_problem`); InputError otherwise."""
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
    problem = rho_problem(rho)
    if problem is not None:
        raise InputError(f"{path}: {problem}")
    values = [rho[a] for a in ACTIONS] if isinstance(rho, dict) else rho
    return [float(v) for v in values]


def write_exposure(data: dict, path: Path) -> bool:
    """Store an exposure (False, with a warning, if the file cannot be written)."""
    return write_cached(path, data)


def exposure_path(data: dict, ship: bool) -> Path:
    """Where ``--ship`` (the packaged files) or the cache keeps an exposure."""
    return SHIPPED / f"{data['condition']}.json" if ship else cache_dir() / f"rho-{data['condition']}-{data['fingerprint']}.json"

