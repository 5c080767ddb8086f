"""Calibration: the reference availabilities of the adaptive motivation.

    python -m scenarios.calibrate [--seeds 20] [--duration 1800] [--write]

Runs model NA (rho frozen at rho0) in the reference condition (1 E, 1 Ep) for ``--seeds``
environments, counts resource sightings per 25 s period exactly as the adaptive
motivation does, and prints the mean count per period of each resource type: the
reference availabilities a_ref_E and a_ref_Ep that the rho laws compare against
(Coninx et al. §2.2: "we associate them to the measured a_Ep and a_E values"). With
``--write`` the two numbers are written into ``selection/parameters.yaml`` in place.

A measurement is cached under the fingerprint of everything that decides it (the 1E1Ep
scenario, the selection parameters except the references it measures and the rho laws'
keys, which model NA never reads (`NOT_READ`), the behaviour and body parameters, seeds,
duration, project version): the same command reuses it, any change of those recomputes it.
``--parameters`` calibrates the reference robot of another parameter set (and ``--write``
writes into that file).
"""

from __future__ import annotations

import json
import re
import sys
from pathlib import Path
from typing import Sequence

import numpy as np

from robot.scenario import load_scenario
from selection.motivation import period_availabilities
from selection.parameters import resolve_parameter_set
from selection.params_io import DEFAULT_PARAMETER_FILE

from .cache import cache_dir, read_cached, write_cached
from .cli import ArgumentParser, UsageError, check_duration, check_parameters, run
from .files import write_text
from .fingerprint import digest
from .parallel import run_all
from .exposure import motivation_of
from .sweep import condition_path, condition_settings, make_plan, run_one

SEED_OFFSET = 100_000  # calibration seeds never coincide with the experiments' 0..N-1


MAX_SEEDS = 1000
REFERENCE = "1E1Ep"


#: Motivation keys a calibration never reads: its own outputs (a_ref_E, a_ref_Ep), and what
#: only turns availabilities into rho, which model NA never does (rho stays at rho0). The
#: period, what is counted and how it is normalised do decide the measurement.
NOT_READ = ("a_ref_E", "a_ref_Ep", "law", "k_appetitive", "k_sleep", "rho_min", "rho_max", "rho_min_sleep",
            "rho_max_sleep", "window_periods", "start_at_reference")


def fingerprint(seeds: int, duration: float, parameters: str | None = None) -> str:
    """Digest of what decides a calibration (the motivation keys of `NOT_READ` left out)."""
    cond = condition_settings(load_scenario(condition_path(REFERENCE)), "cbg", duration, parameters)
    for key in NOT_READ:
        cond["selection"]["motivation"].pop(key)
    return digest({"kind": "calibration", "model": "NA", "condition": cond,
                   "seeds": [SEED_OFFSET + k for k in range(seeds)]})


def measure(seeds: int, duration: float, workers: int | None = None, reuse: bool = True,
            parameters: str | None = None) -> dict:
    """The reference availabilities under the parameter set ``parameters``: cached under
    their fingerprint, computed if need be."""
    fp = fingerprint(seeds, duration, parameters)
    path = cache_dir() / f"calibration-{fp}.json"
    cached = read_cached(path, fp) if reuse else None
    if cached is not None:
        return {**cached, "reused": str(path)}
    values = _measure(seeds, duration, workers, parameters)
    values["fingerprint"] = fp
    values["parameter_set"] = parameters
    write_cached(path, values)
    return values


def _measure(seeds: int, duration: float, workers: int | None, parameters: str | None = None) -> dict:
    keys = [k for k in make_plan([REFERENCE], [SEED_OFFSET + k for k in range(seeds)], "cbg", duration,
                                 parameters).keys if k.model == "NA"]
    results = run_all(run_one, keys, workers)
    motivation = motivation_of(parameters)
    counts = np.array([c for r in results
                       for c in period_availabilities(motivation, r["period_counts"], r["period_awake_s"])], dtype=float)
    if counts.size == 0:
        raise UsageError("no 25 s period completed; use a longer --duration")
    return {"a_ref_E": float(counts[:, 0].mean()), "a_ref_Ep": float(counts[:, 1].mean()),
            "periods": int(len(counts)), "sd_E": float(counts[:, 0].std()), "sd_Ep": float(counts[:, 1].std()),
            "seeds": [SEED_OFFSET + k for k in range(seeds)], "duration_s": duration,
            "survived": int(sum(r["survived"] for r in results))}


def write_references(values: dict, path: Path = DEFAULT_PARAMETER_FILE) -> None:
    text = path.read_text(encoding="utf-8")
    for key in ("a_ref_E", "a_ref_Ep"):
        text, n = re.subn(rf"^(\s*{key}:\s*)[-+0-9.eE]+", rf"\g<1>{values[key]:.4f}", text, count=1, flags=re.M)
        if n != 1:
            raise RuntimeError(f"{path}: no line '{key}: <number>' to replace")
    write_text(path, text)


def main(argv: Sequence[str] | None = None) -> int:
    parser = ArgumentParser(prog="python -m scenarios.calibrate", description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=20)
    parser.add_argument("--duration", type=float, default=1800.0)
    parser.add_argument("--workers", type=int, default=None)
    parser.add_argument("--write", action="store_true",
                        help="write the values into selection/parameters.yaml (or into the --parameters file)")
    parser.add_argument("--parameters", default=None, metavar="PRESET|FILE",
                        help="calibrate the reference robot of this parameter set (a preset name or a YAML file)")
    args = parser.parse_args(argv)
    if not 1 <= args.seeds <= MAX_SEEDS:
        raise UsageError(f"--seeds: must be an integer in [1, {MAX_SEEDS}] (got {args.seeds})")
    check_duration(args.duration, "--duration")
    if args.workers is not None and args.workers < 1:
        raise UsageError(f"--workers: must be an integer >= 1 (got {args.workers})")
    check_parameters(args.parameters)
    values = measure(args.seeds, args.duration, args.workers, parameters=args.parameters)
    print(json.dumps(values if len(values["seeds"]) <= 5 else {**values, "seeds": "%d..%d" % (
        values["seeds"][0], values["seeds"][-1])}, indent=1))
    if args.write:
        target = DEFAULT_PARAMETER_FILE if args.parameters is None else resolve_parameter_set(args.parameters)
        write_references(values, target)
        print(f"wrote a_ref_E = {values['a_ref_E']:.4f}, a_ref_Ep = {values['a_ref_Ep']:.4f} "
              f"into {target}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    run(main)
