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
from typing import Sequence

import numpy as np

from robot.scenario import load_scenario
from selection import ACTIONS, load_parameters
from selection.motivation import rho_bounds
from selection.parameters import resolve_parameter_set

from . import CONDITIONS
from .cli import ArgumentParser, UsageError, check_conditions, check_duration, check_parameters, run
from .cache import cache_dir, read_cached, write_cached
from .fingerprint import digest
from .parallel import run_all
from .sweep import condition_path, condition_settings, make_plan, run_one

SHIPPED = Path(__file__).resolve().parent / "rho"
SEED_BASE = 200_000
DEFAULT_SEEDS = 6
DEFAULT_DURATION = 1800.0
MAX_SEEDS = 1000


def seeds_of(n: int) -> list[int]:
    return [SEED_BASE + k for k in range(n)]


def settings(condition: str, seeds: int, duration: float, parameters: str | None = None) -> dict:
    """Everything that decides an exposure's rho (its fingerprint is the digest of this)."""
    return {"kind": "exposure", "model": "A", "seeds": seeds_of(seeds),
            "condition": condition_settings(load_scenario(condition_path(condition)), "cbg", duration, parameters)}


def fingerprint(condition: str, seeds: int, duration: float, parameters: str | None = None) -> str:
    return digest(settings(condition, seeds, duration, parameters))


def motivation_of(parameters: str | None = None):
    """The motivation parameters of a parameter set (None: the packaged defaults)."""
    return load_parameters(None if parameters is None else resolve_parameter_set(parameters)).motivation


def compute(condition: str, seeds: int = DEFAULT_SEEDS, duration: float = DEFAULT_DURATION,
            workers: int | None = None, parameters: str | None = None) -> dict:
    keys = [k for k in make_plan([condition], seeds_of(seeds), "cbg", duration, parameters).keys if k.model == "A"]
    results = run_all(run_one, keys, workers)
    rho = np.mean([[r["final"]["rho"][a] for a in ACTIONS] for r in results], axis=0)
    return {
        "condition": condition,
        "rho": dict(zip(ACTIONS, map(float, rho))),
        "a_E": float(np.mean([r["final"]["a_E"] for r in results])),
        "a_Ep": float(np.mean([r["final"]["a_Ep"] for r in results])),
        "seeds": seeds_of(seeds),
        "duration_s": duration,
        "survived": int(sum(r["survived"] for r in results)),
        "parameter_set": parameters,
        "fingerprint": fingerprint(condition, seeds, duration, parameters),
    }


def rho_problem(rho, motivation=None) -> str | None:
    """What is wrong with a stored rho mapping (None if usable): every channel, a number in
    (0, 1), within its group's bounds for the channels that adapt and equal to rho0 for the
    others, as the motivation parameters (default: the packaged ones) say."""
    m = load_parameters().motivation if motivation is None else motivation
    if not isinstance(rho, dict) or set(rho) != set(ACTIONS):
        return f"rho must map exactly the channels {', '.join(ACTIONS)}"
    for a, (lo, hi) in zip(ACTIONS, rho_bounds(m)):
        v = rho[a]
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            return f"rho.{a} is not a number"
        if not (0.0 < v < 1.0 and lo - 1e-12 <= v <= hi + 1e-12):
            return f"rho.{a} = {v:.4g} lies outside the configured bounds [{lo:g}, {hi:g}]"
    return None


def _problem(data: dict, motivation=None) -> str | None:
    return rho_problem(data.get("rho"), motivation)


def exposure_rho(condition: str, seeds: int = DEFAULT_SEEDS, duration: float = DEFAULT_DURATION,
                 quiet: bool = False, parameters: str | None = None) -> dict:
    """The stored or cached exposure for ``condition`` under the parameter set
    ``parameters``, computed (and cached) if need be."""
    check_conditions([condition], "--exposure")
    fp = fingerprint(condition, seeds, duration, parameters)
    cached = cache_dir() / f"rho-{condition}-{fp}.json"
    motivation = motivation_of(parameters)
    for path in (SHIPPED / f"{condition}.json", cached):
        data = read_cached(path, fp, lambda d: _problem(d, motivation))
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
    """rho from a JSON file: {"rho": {action: value, ...}} (all 8) or {"rho": [8 values]}."""
    path = Path(path)
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise UsageError(f"{path}: no such file") from None
    except (OSError, UnicodeDecodeError) as err:
        raise UsageError(f"{path}: cannot be read ({err.__class__.__name__})") from None
    except ValueError as err:
        raise UsageError(f"{path}: is not valid JSON ({err})") from None
    rho = data.get("rho") if isinstance(data, dict) else None
    if isinstance(rho, dict):
        unknown = sorted(set(rho) - set(ACTIONS))
        missing = [a for a in ACTIONS if a not in rho]
        if unknown or missing:
            raise UsageError(f"{path}: rho: {'unknown key ' + repr(unknown[0]) if unknown else 'missing ' + missing[0]}"
                             f"; it must give all of {', '.join(ACTIONS)}")
        rho = [rho[a] for a in ACTIONS]
    if (not isinstance(rho, list) or len(rho) != len(ACTIONS)
            or any(isinstance(v, bool) or not isinstance(v, (int, float)) or not 0.0 < v < 1.0 for v in rho)):
        raise UsageError(f"{path}: rho: must be {len(ACTIONS)} numbers in (0, 1), as a list or a mapping "
                         f"by action ({', '.join(ACTIONS)})")
    return [float(v) for v in rho]


def main(argv: Sequence[str] | None = None) -> int:
    parser = ArgumentParser(prog="python -m scenarios.exposure", description=__doc__.splitlines()[0])
    parser.add_argument("conditions", nargs="*", metavar="CONDITION", help=", ".join(CONDITIONS))
    parser.add_argument("--all", action="store_true", help="all three conditions")
    parser.add_argument("--ship", action="store_true", help=f"write into {SHIPPED} (the packaged files)")
    parser.add_argument("--seeds", type=int, default=DEFAULT_SEEDS)
    parser.add_argument("--duration", type=float, default=DEFAULT_DURATION)
    parser.add_argument("--parameters", default=None, metavar="PRESET|FILE",
                        help="parameter set under the layouts' own overrides (a preset name or a YAML file)")
    args = parser.parse_args(argv)
    conditions = list(CONDITIONS) if args.all else args.conditions
    if not conditions:
        raise UsageError(f"name a condition ({', '.join(CONDITIONS)}) or give --all")
    check_conditions(conditions)
    if not 1 <= args.seeds <= MAX_SEEDS:
        raise UsageError(f"--seeds: must be an integer in [1, {MAX_SEEDS}] (got {args.seeds})")
    check_duration(args.duration, "--duration")
    check_parameters(args.parameters)
    if args.ship and args.parameters is not None:
        raise UsageError("--ship writes the packaged exposures, which are those of the packaged parameters: "
                         "drop --parameters or --ship")
    for condition in conditions:
        data = compute(condition, args.seeds, args.duration, parameters=args.parameters)
        path = SHIPPED / f"{condition}.json" if args.ship else \
            cache_dir() / f"rho-{condition}-{data['fingerprint']}.json"
        if not write_cached(path, data):
            return 1
        rho = ", ".join(f"{a} {v:.3f}" for a, v in data["rho"].items())
        print(f"{condition}: a_E {data['a_E']:.2f}, a_Ep {data['a_Ep']:.2f}; rho {rho} -> {path}")
    return 0


if __name__ == "__main__":
    run(main)
