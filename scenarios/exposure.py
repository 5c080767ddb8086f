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

A stored file is used only if its ``fingerprint`` (a hash of every parameter that shapes
the exposure) matches the current one, so changing a parameter can never silently reuse stale rho.
The fingerprint covers the selection and behaviour parameters, the body (physics, camera,
rays: `robot.body.BodyParams`), the seeds and the duration.
"""

from __future__ import annotations

import hashlib
import json
import os
import sys
from dataclasses import asdict
from pathlib import Path
from typing import Sequence

import numpy as np

from behaviours.params import BehaviourParams
from robot.body import BodyParams
from selection import ACTIONS, load_parameters

from . import CONDITIONS
from .cli import ArgumentParser, UsageError, run
from .files import write_text
from .parallel import run_all
from .experiment import TrialKey, run_one

SHIPPED = Path(__file__).resolve().parent / "rho"
SEED_BASE = 200_000
DEFAULT_SEEDS = 6
DEFAULT_DURATION = 1800.0


def fingerprint(seeds: int, duration: float) -> str:
    data = {"selection": load_parameters().to_dict(), "behaviour": asdict(BehaviourParams()),
            "body": asdict(BodyParams()), "seeds": seeds, "duration": duration, "version": 2}
    return hashlib.sha256(json.dumps(data, sort_keys=True).encode()).hexdigest()[:16]


def cache_dir() -> Path:
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "adaptive-motivation-cbg"


def compute(condition: str, seeds: int = DEFAULT_SEEDS, duration: float = DEFAULT_DURATION,
            workers: int | None = None) -> dict:
    keys = [TrialKey(condition, SEED_BASE + k, "A", "cbg", duration) for k in range(seeds)]
    results = run_all(run_one, keys, workers)
    rho = np.mean([[r["final"]["rho"][a] for a in ACTIONS] for r in results], axis=0)
    return {
        "condition": condition,
        "rho": dict(zip(ACTIONS, map(float, rho))),
        "a_E": float(np.mean([r["final"]["a_E"] for r in results])),
        "a_Ep": float(np.mean([r["final"]["a_Ep"] for r in results])),
        "seeds": [SEED_BASE + k for k in range(seeds)],
        "duration_s": duration,
        "survived": int(sum(r["survived"] for r in results)),
        "fingerprint": fingerprint(seeds, duration),
    }


def _read(path: Path) -> dict | None:
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None


def _write(path: Path, data: dict) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    write_text(path, json.dumps(data, indent=1, sort_keys=True) + "\n")


def exposure_rho(condition: str, seeds: int = DEFAULT_SEEDS, duration: float = DEFAULT_DURATION,
                 quiet: bool = False) -> dict:
    """The stored or cached exposure for ``condition``, computed (and cached) if need be."""
    if condition not in CONDITIONS:
        raise UsageError(f"--exposure: unknown condition {condition!r}; allowed: {', '.join(CONDITIONS)}")
    fp = fingerprint(seeds, duration)
    for path in (SHIPPED / f"{condition}.json", cache_dir() / f"rho-{condition}-{fp}.json"):
        data = _read(path)
        if data is not None and data.get("fingerprint") == fp:
            return data
    if not quiet:
        print(f"exposure to {condition}: running model A in {seeds} environments of {duration:g} s "
              f"(once; cached in {cache_dir()})", file=sys.stderr)
    data = compute(condition, seeds, duration)
    try:
        _write(cache_dir() / f"rho-{condition}-{fp}.json", data)
    except OSError as err:  # a read-only home still gets its answer
        print(f"warning: could not cache the exposure ({err})", file=sys.stderr)
    return data


def rho_for(label: str) -> list[float]:
    """rho in channel order: "rho0" (the initial rho, no exposure) or a condition's exposure."""
    if label == "rho0":
        return list(load_parameters().motivation.rho0)
    return [exposure_rho(label)["rho"][a] for a in ACTIONS]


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
    args = parser.parse_args(argv)
    conditions = list(CONDITIONS) if args.all else args.conditions
    if not conditions:
        raise UsageError(f"name a condition ({', '.join(CONDITIONS)}) or give --all")
    for condition in conditions:
        if condition not in CONDITIONS:
            raise UsageError(f"unknown condition {condition!r}; allowed: {', '.join(CONDITIONS)}")
    if args.seeds < 1 or not args.duration > 0:
        raise UsageError("--seeds must be >= 1 and --duration > 0")
    for condition in conditions:
        data = compute(condition, args.seeds, args.duration)
        path = SHIPPED / f"{condition}.json" if args.ship else \
            cache_dir() / f"rho-{condition}-{data['fingerprint']}.json"
        _write(path, data)
        rho = ", ".join(f"{a} {v:.3f}" for a, v in data["rho"].items())
        print(f"{condition}: a_E {data['a_E']:.2f}, a_Ep {data['a_Ep']:.2f}; rho {rho} -> {path}")
    return 0


if __name__ == "__main__":
    run(main)
