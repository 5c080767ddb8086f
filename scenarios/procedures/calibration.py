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
from collections.abc import Callable
from pathlib import Path

import numpy as np

from robot.scenario_files import load_scenario
from selection import ParameterError, SelectionParameters, load_parameters
from selection.motivation_params import A_REF_RANGE
from selection.params_io import DEFAULT_PARAMETER_FILE
from selection.rho_laws import period_availabilities

from ..core.errors import InputError
from ..cycle.settings import resolve, scenario_channels
from ..store.cache import cache_dir, read_cached, write_cached
from ..store.files import atomic_path
from ..store.fingerprint import digest
from .conditions import motivation_of, run_condition
from .runs import discard
from .sweep_plan import condition_path, own_settings

SEED_OFFSET = 100_000  # calibration seeds never coincide with the experiments' 0..N-1
REFERENCE = "1E1Ep"

#: Motivation keys a calibration never reads: its own outputs (a_ref_E, a_ref_Ep), and what
#: only turns availabilities into rho, which model NA never does (rho stays at rho0). The
#: period, what is counted and how it is normalised do decide the measurement.
NOT_READ = (
    "a_ref_E",
    "a_ref_Ep",
    "law",
    "k_appetitive",
    "k_sleep",
    "rho_min",
    "rho_max",
    "rho_min_sleep",
    "rho_max_sleep",
    "window_periods",
    "start_at_reference",
)


def seeds_of(n: int) -> list[int]:
    return [SEED_OFFSET + k for k in range(n)]


def fingerprint(
    seeds: int,
    duration: float | None = None,
    parameters: str | None = None,
    reference: str = REFERENCE,
    selector: str | None = None,
) -> str:
    """Digest of what decides a calibration (the motivation keys of `NOT_READ` left out);
    ``reference``: the reference condition (a shipped name or a scenario file; its content
    counts); ``duration`` and ``selector``: None for the reference's own (`own_settings`)."""
    selector, duration = own_settings(reference, selector, duration)
    cond = resolve(load_scenario(condition_path(reference)), parameters, selector, duration).content()
    for key in NOT_READ:
        cond["selection"]["motivation"].pop(key)
    return digest({"kind": "calibration", "model": "NA", "condition": cond, "seeds": seeds_of(seeds)})


def measure(
    seeds: int,
    duration: float | None = None,
    workers: int | None = None,
    reuse: bool = True,
    parameters: str | None = None,
    reference: str = REFERENCE,
    selector: str | None = None,
) -> dict:
    """The reference availabilities under the parameter set ``parameters``: cached under
    their fingerprint, computed if need be. ``duration`` and ``selector``: None for the
    reference scenario's own ``duration_s:`` and ``selector:`` (else cbg). While it is computed,
    each finished trial is kept (`scenarios.procedures.runs`, beside the cache file) so that an
    interrupted calibration resumes; with ``reuse`` False nothing stored is read."""
    selector, duration = own_settings(reference, selector, duration)
    fp = fingerprint(seeds, duration, parameters, reference, selector)
    path = cache_dir() / f"calibration-{fp}.json"
    cached = read_cached(path, fp) if reuse else None
    if cached is not None:
        return {**cached, "reused": str(path)}
    keep = cache_dir() / f"calibration-{fp}.runs.jsonl" if reuse else None
    values = _measure(seeds, duration, workers, parameters, reference, selector, keep)
    values["fingerprint"] = fp
    values["parameter_set"] = parameters
    if write_cached(path, values):
        discard(keep)
    return values


def _measure(
    seeds: int,
    duration: float,
    workers: int | None,
    parameters: str | None = None,
    reference: str = REFERENCE,
    selector: str = "cbg",
    keep: Path | None = None,
) -> dict:
    results = run_condition(reference, seeds_of(seeds), "NA", duration, parameters, selector, workers, keep)
    motivation = motivation_of(parameters)
    counts = np.array(
        [c for r in results for c in period_availabilities(motivation, r.period_counts, r.period_awake_s)], dtype=float
    )
    if counts.size == 0:
        raise InputError(f"no {motivation.period_s:g} s period completed in {duration:g} s; use a longer duration")
    return {
        "a_ref_E": float(counts[:, 0].mean()),
        "a_ref_Ep": float(counts[:, 1].mean()),
        "periods": int(len(counts)),
        "sd_E": float(counts[:, 0].std()),
        "sd_Ep": float(counts[:, 1].std()),
        "seeds": seeds_of(seeds),
        "duration_s": duration,
        "reference": reference,
        "selector": selector,
        "survived": int(sum(r.survived for r in results)),
    }


def unseen_resources(reference: str = REFERENCE) -> list[str]:
    """The resources the reference robot's availabilities are measured for (its channel table's)
    that the reference world holds none of: their a_ref would be 0, which no parameter file
    may hold (`write_references` refuses it; the command line refuses it before measuring)."""
    scenario = load_scenario(condition_path(reference))
    held = {r.type for r in scenario.resources.placed} | {
        t for t, n in scenario.resources.random_counts.items() if n > 0
    }
    return [r for r in scenario_channels(scenario).resources if r not in held]


#: The keys `write_references` replaces.
REFERENCE_KEYS = ("a_ref_E", "a_ref_Ep")


def reference_text(value: float) -> str:
    """How a measured reference is written: four decimals, or four significant digits when
    four decimals would move it by more than 0.1 % (a small reference never rounds to 0),
    with a mantissa of the form YAML reads as a number ("3.000e-05"; "3e-05" is a string)."""
    text = f"{value:.4f}"
    if value == 0 or abs(float(text) - value) > 1e-3 * abs(value):
        text = f"{value:.4g}"
        if "e" in text:
            text = f"{value:.3e}"
    return text


def _replaced(text: str, values: dict, path: Path) -> str:
    for key in REFERENCE_KEYS:
        text, n = re.subn(
            rf"^(\s*{key}:\s*)[-+0-9.eE]+",
            lambda m: m.group(1) + reference_text(values[key]),
            text,
            count=1,
            flags=re.M,
        )
        if n != 1:
            raise InputError(f"{path}: no line '{key}: <number>' to replace")
    return text


def check_references_file(path: Path) -> None:
    """Refuse, before anything is measured, a parameter file `write_references` could not
    update: unreadable, or without a line ``a_ref_E: <number>`` and ``a_ref_Ep: <number>``."""
    try:
        text = Path(path).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as err:
        raise InputError(f"{path}: cannot be read ({err.__class__.__name__})") from None
    _replaced(text, {key: 1.0 for key in REFERENCE_KEYS}, path)


def write_parameter_file(
    path: Path, text: str, why: str = "", check: Callable[[SelectionParameters], str | None] = lambda loaded: None
) -> SelectionParameters:
    """Replace the parameter file ``path`` with ``text`` only if ``text`` is a valid one: it is
    written beside ``path`` first and loaded back through the loader every command uses
    (`selection.load_parameters`), and ``check(loaded)`` must find nothing wrong, so that no
    command is left with a file it refuses. InputError otherwise (one line naming ``path``,
    ``why`` it was written and what is wrong), with the old file untouched. Returns what the
    new file loads as."""
    path = Path(path)
    why = f"{why}: " if why else ""
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8")
        try:
            loaded = load_parameters(tmp)
        except ParameterError as err:
            detail = str(err).replace(str(tmp), str(path))
            raise InputError(f"{path}: not written: {why}not a valid parameter file ({detail})") from None
        problem = check(loaded)
        if problem is not None:
            raise InputError(f"{path}: not written: {why}{problem}")
    return loaded


def write_references(values: dict, path: Path = DEFAULT_PARAMETER_FILE) -> None:
    """Write a_ref_E and a_ref_Ep into a parameter file in place (its other lines untouched).

    The new file replaces the old one only if it loads and holds the written references
    (`write_parameter_file`). A measurement that cannot make a valid file (a reference world
    in which a resource was never seen gives a_ref = 0) is refused with InputError, one line,
    and nothing is written."""
    path = Path(path)
    written = {key: float(reference_text(values[key])) for key in REFERENCE_KEYS}
    for key in REFERENCE_KEYS:  # the usual cause, said in the project's words before any file is touched
        if not A_REF_RANGE[0] <= written[key] <= A_REF_RANGE[1]:
            raise InputError(
                f"{path}: not written: the measured {key} = {values[key]:.4g} lies outside "
                f"[{A_REF_RANGE[0]:g}, {A_REF_RANGE[1]:g}] (the reference world "
                f"{values.get('reference', REFERENCE)} must show every resource)"
            )
    text = _replaced(path.read_text(encoding="utf-8"), values, path)

    def holds_them(loaded: SelectionParameters) -> str | None:
        read_back = {key: getattr(loaded.motivation, key) for key in REFERENCE_KEYS}
        return None if read_back == written else (f"the file read back gives {read_back}, not the measured {written}")

    write_parameter_file(
        path, text, "the measured " + ", ".join(f"{key} = {values[key]:.4g}" for key in REFERENCE_KEYS), holds_them
    )
