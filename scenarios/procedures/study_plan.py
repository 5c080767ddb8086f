"""A study's plan: a YAML file (its format is in `scenarios.study`, the command line) naming a
base parameter set, the variants as changes to it, and the experiment every variant runs.
`read_plan` and `check_plan` check it whole, with its defaults filled in, before any variant
runs; `variant_parameters` is a variant's complete parameters.
"""

from __future__ import annotations

import copy
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import yaml

from robot.scenario_files import load_scenario
from robot.strict_yaml import load as strict_load
from robot.strict_yaml import read_text
from selection import ParameterError, load_parameters
from selection.parameters import preset_names, resolve_parameter_set

from .. import CONDITIONS, MAX_SEEDS
from ..core.checks import check_conditions, check_duration, check_integer, shorten
from ..core.errors import ConditionsError, InputError
from ..core.seeding import parse_seeds
from .sweep_plan import condition_path, run_settings

PLAN_KEYS = ("base", "conditions", "seeds", "duration_s", "calibrate_seeds", "choice", "variants", "note")


def deep_merge(base: Mapping, changes: Mapping) -> dict:
    """``base`` with ``changes`` applied key by key (mappings merged, anything else replaced)."""
    out = copy.deepcopy(dict(base))
    for key, value in (changes or {}).items():
        if isinstance(value, Mapping) and isinstance(out.get(key), Mapping):
            out[key] = deep_merge(out[key], value)
        else:
            out[key] = copy.deepcopy(value)
    return out


def read_plan(path: Path) -> dict:
    """The plan file, checked whole (`check_plan`): one-line InputError naming the file and the key otherwise."""
    path = Path(path)
    try:
        data = strict_load(read_text(path))
    except FileNotFoundError:
        raise InputError(f"{path}: no such file") from None
    except (OSError, yaml.YAMLError, UnicodeDecodeError) as err:
        raise InputError(f"{path}: cannot read the plan ({err.__class__.__name__})") from None
    return check_plan(data, lambda key: f"{path}: {key}" if key else str(path), path.parent)


def check_plan(data: Any, where: Callable[[str | None], str], folder: Path | None = None) -> dict:
    """A plan's data, every key checked (so that nothing fails once variants have run), with
    its defaults filled in: the conditions' own duration and selector, the base's file. A
    relative ``base:`` file is ``folder``'s (the plan's own folder; None: as given).

    ``where(key)`` is what a message about ``key`` begins with (``where(None)``: about the
    whole plan): the plan file and the key, or the flag a command line made the key from."""
    if not isinstance(data, dict):
        raise InputError(f"{where(None)}: the plan must be a mapping with keys {', '.join(PLAN_KEYS)}")
    unknown = [k for k in data if k not in PLAN_KEYS]
    if unknown:
        raise InputError(f"{where(None)}: unknown key {unknown[0]!r}; allowed: {', '.join(PLAN_KEYS)}")
    for key in ("base", "seeds", "variants"):
        if key not in data:
            raise InputError(f"{where(None)}: missing key {key!r}")
    variants = data["variants"]
    if not isinstance(variants, dict) or not variants:
        raise InputError(f"{where('variants')}: must map variant names to parameter changes")
    for name, changes in variants.items():
        if not isinstance(name, str) or not name.replace("-", "").replace("_", "").isalnum():
            raise InputError(f"{where('variants')}: {name!r} is not a name (letters, digits, - and _)")
        if changes is not None and not isinstance(changes, dict):
            raise InputError(f"{where(f'variants.{name}')}: must be a mapping of parameter changes")
    conditions = data.get("conditions", list(CONDITIONS))
    if not isinstance(conditions, list) or not conditions:
        raise InputError(f"{where('conditions')}: must be a list of conditions ({', '.join(CONDITIONS)})")
    check_conditions(conditions, where("conditions"))
    twice = next((c for i, c in enumerate(conditions) if c in conditions[:i]), None)
    if twice is not None:
        raise InputError(f"{where('conditions')}: {twice!r} is named twice; give each condition once")
    seeds = parse_seeds(seed_texts(data["seeds"], where("seeds")), where("seeds"))
    duration = check_duration(data.get("duration_s"), where("duration_s"))
    try:  # the conditions' own selector: and duration_s: unless the plan sets the duration
        selector, duration = run_settings({c: load_scenario(condition_path(c)) for c in conditions}, None, duration)
    except ConditionsError as err:
        hint = "; duration_s sets one for all" if err.setting == "duration_s" else ""
        raise InputError(f"{where('conditions')}: {err.detail}{hint}") from None
    calibrate = check_integer(data.get("calibrate_seeds", 0), where("calibrate_seeds"), 0, MAX_SEEDS)
    choice = data.get("choice", []) or []
    if not isinstance(choice, list) or any(not isinstance(c, str) or c not in variants for c in choice):
        raise InputError(f"{where('choice')}: must list variant names (of {', '.join(variants)})")
    note = data.get("note", "")
    if note is None:
        note = ""
    if not isinstance(note, str):
        raise InputError(f"{where('note')}: must be text (got {shorten(note)})")
    base = data["base"]
    if not isinstance(base, str) or not base:
        raise InputError(f"{where('base')}: must be a preset name or a parameter file (got {shorten(base)})")
    given = base
    if folder is not None and base not in preset_names() and not Path(base).is_absolute():
        base = str(Path(folder) / base)  # a file beside the plan, wherever the command is run from
    try:
        base = resolve_parameter_set(base)
    except ParameterError:
        looked = f" (looked for {shorten(base, 200)})" if base != given else ""
        raise InputError(
            f"{where('base')}: parameters {shorten(repr(given))}: neither a preset "
            f"({', '.join(preset_names())}) nor an existing .yaml file{looked}"
        ) from None
    variants = {name: changes or {} for name, changes in variants.items()}
    for name, changes in variants.items():  # every variant's parameters, before any runs
        try:
            variant_parameters(base, changes)
        except InputError as err:
            raise InputError(f"{where(f'variants.{name}')}: {err}") from None
    return {
        "base": base,
        "conditions": list(conditions),
        "seeds": seeds,
        "duration_s": duration,
        "selector": selector,
        "calibrate_seeds": calibrate,
        "choice": list(choice),
        "note": note,
        "variants": variants,
    }


def seed_texts(value: Any, flag: str) -> list[str]:
    """A plan's ``seeds:`` as `parse_seeds` takes them: a text (``1000-1009``, ``3,5,7``), one
    seed, or a YAML list of those (``[0, 1]``, ``[1000, 1003-1004]``)."""
    items = value if isinstance(value, list) else [value]
    for v in items:
        if isinstance(v, bool) or not isinstance(v, (int, str)):
            raise InputError(f"{flag}: {shorten(v)} is not a seed (a number >= 0) or a range FIRST-LAST")
    return [str(v) for v in items]


def variant_parameters(base: Path, changes: Mapping) -> dict:
    """The complete parameters of a variant: the packaged defaults, the base, the changes."""
    layered = deep_merge(read_yaml_mapping(base), changes)
    try:
        return load_parameters(overrides=layered).to_dict()
    except ParameterError as err:
        raise InputError(str(err).removeprefix("overrides: ")) from None


def read_yaml_mapping(path: Path) -> dict:
    try:
        data = strict_load(read_text(path)) or {}
    except (OSError, yaml.YAMLError, UnicodeDecodeError) as err:
        raise InputError(f"{path}: cannot read the parameters ({err.__class__.__name__})") from None
    return data if isinstance(data, dict) else {}
