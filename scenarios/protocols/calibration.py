"""Calibration: the reference availabilities of the adaptive motivation (Coninx et al. §2.2).

Model NA (rho frozen at rho0) runs in the reference condition (1 E, 1 Ep) for ``seeds``
environments; the resource sightings are counted per 25-s period exactly as the adaptive
motivation does, and the mean count per period of each resource type is the reference
availability a_ref_E, a_ref_Ep that the rho laws compare against ("we associate them to the
measured a_Ep and a_E values").

A measurement is cached under the fingerprint of everything that decides it (the 1E1Ep
scenario, the selection parameters except the references it measures and the rho laws'
keys, which model NA never reads (`NOT_READ`), the behaviour and body parameters, seeds,
duration, project version): the same call reuses it, any change of those recomputes it.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from robot.scenario import load_scenario
from selection.motivation import period_availabilities
from selection.params_io import DEFAULT_PARAMETER_FILE

from ..cache import cache_dir, read_cached, write_cached
from ..errors import InputError
from ..files import write_text
from ..fingerprint import digest
from ..sweep import condition_path, condition_settings, own_settings
from .conditions import motivation_of, run_condition

SEED_OFFSET = 100_000  # calibration seeds never coincide with the experiments' 0..N-1
REFERENCE = "1E1Ep"

#: Motivation keys a calibration never reads: its own outputs (a_ref_E, a_ref_Ep), and what
#: only turns availabilities into rho, which model NA never does (rho stays at rho0). The
#: period, what is counted and how it is normalised do decide the measurement.
NOT_READ = ("a_ref_E", "a_ref_Ep", "law", "k_appetitive", "k_sleep", "rho_min", "rho_max", "rho_min_sleep",
            "rho_max_sleep", "window_periods", "start_at_reference")


def seeds_of(n: int) -> list[int]:
    return [SEED_OFFSET + k for k in range(n)]


def fingerprint(seeds: int, duration: float | None = None, parameters: str | None = None,
                reference: str = REFERENCE, selector: str | None = None) -> str:
    """Digest of what decides a calibration (the motivation keys of `NOT_READ` left out);
    ``reference``: the reference condition (a shipped name or a scenario file; its content
    counts); ``duration`` and ``selector``: None for the reference's own (`own_settings`)."""
    selector, duration = own_settings(reference, selector, duration)
    cond = condition_settings(load_scenario(condition_path(reference)), selector, duration, parameters)
    for key in NOT_READ:
        cond["selection"]["motivation"].pop(key)
    return digest({"kind": "calibration", "model": "NA", "condition": cond, "seeds": seeds_of(seeds)})


def measure(seeds: int, duration: float | None = None, workers: int | None = None, reuse: bool = True,
            parameters: str | None = None, reference: str = REFERENCE, selector: str | None = None) -> dict:
    """The reference availabilities under the parameter set ``parameters``: cached under
    their fingerprint, computed if need be. ``duration`` and ``selector``: None for the
    reference scenario's own ``duration_s:`` and ``selector:`` (else cbg)."""
    selector, duration = own_settings(reference, selector, duration)
    fp = fingerprint(seeds, duration, parameters, reference, selector)
    path = cache_dir() / f"calibration-{fp}.json"
    cached = read_cached(path, fp) if reuse else None
    if cached is not None:
        return {**cached, "reused": str(path)}
    values = _measure(seeds, duration, workers, parameters, reference, selector)
    values["fingerprint"] = fp
    values["parameter_set"] = parameters
    write_cached(path, values)
    return values


def _measure(seeds: int, duration: float, workers: int | None, parameters: str | None = None,
             reference: str = REFERENCE, selector: str = "cbg") -> dict:
    results = run_condition(reference, seeds_of(seeds), "NA", duration, parameters, selector, workers)
    motivation = motivation_of(parameters)
    counts = np.array([c for r in results
                       for c in period_availabilities(motivation, r.period_counts, r.period_awake_s)], dtype=float)
    if counts.size == 0:
        raise InputError(f"no {motivation.period_s:g} s period completed in {duration:g} s; use a longer duration")
    return {"a_ref_E": float(counts[:, 0].mean()), "a_ref_Ep": float(counts[:, 1].mean()),
            "periods": int(len(counts)), "sd_E": float(counts[:, 0].std()), "sd_Ep": float(counts[:, 1].std()),
            "seeds": seeds_of(seeds), "duration_s": duration, "reference": reference, "selector": selector,
            "survived": int(sum(r.survived for r in results))}


def write_references(values: dict, path: Path = DEFAULT_PARAMETER_FILE) -> None:
    """Write a_ref_E and a_ref_Ep into a parameter file in place (its other lines untouched)."""
    text = path.read_text(encoding="utf-8")
    for key in ("a_ref_E", "a_ref_Ep"):
        text, n = re.subn(rf"^(\s*{key}:\s*)[-+0-9.eE]+", rf"\g<1>{values[key]:.4f}", text, count=1, flags=re.M)
        if n != 1:
            raise InputError(f"{path}: no line '{key}: <number>' to replace")
    write_text(path, text)
