"""Scenario files: read safely, ``extends:`` resolved, then validated (`robot.scenario_schema`).

A file is read with :class:`robot.strict_yaml.StrictLoader`, a ``yaml.SafeLoader``: a
scenario can never construct objects or run code, and anchors/aliases (alias bombs),
duplicate keys, nesting deeper than 20 levels and files over 1 MB are refused before
anything is built. A file may start from another (``extends:``, at most :data:`MAX_EXTENDS`
files deep, see :func:`load_scenario`). Every error is a
:class:`~robot.errors.ScenarioError` naming the file, the dotted key and what is allowed.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

from . import strict_yaml
from .errors import ScenarioError, quote
from .scenario import Scenario
from .scenario_layers import merged
from .scenario_schema import scenario_from_dict

#: How many files deep ``extends:`` may chain.
MAX_EXTENDS = 8


def load_scenario(path: str | Path) -> Scenario:
    """Read and validate a scenario file; raise :class:`ScenarioError` on any problem.

    A file may start from another: ``extends: OTHER.yaml`` (a path relative to this file's
    folder) takes every key of that scenario, and this file's keys replace them, mappings
    merged key by key (``body: {drive: {model: kinematic}}`` changes that value only), lists
    and other values replaced whole; the name is this file's own (``name:``, else its file
    name). Up to `MAX_EXTENDS` files deep, without cycles."""
    path = Path(path)
    return scenario_from_dict(_read_extended(path, ()), source=str(path), default_name=path.stem)


def _read_extended(path: Path, chain: tuple[Path, ...]) -> Any:
    """The mapping of a scenario file with its ``extends:`` resolved (see `load_scenario`)."""
    data = _read_data(path)
    source = str(chain[0] if chain else path)
    if not isinstance(data, dict) or "extends" not in data:
        return data
    base = data.pop("extends")
    if not isinstance(base, str) or not base.endswith((".yaml", ".yml")):
        raise ScenarioError(
            str(path),
            "extends",
            f"must name a scenario file (.yaml), relative to this file's folder, got {quote(base)}",
        )
    base_path = Path(base) if Path(base).is_absolute() else path.parent / base
    resolved = base_path.resolve()
    if resolved in (p.resolve() for p in (*chain, path)):
        raise ScenarioError(source, "extends", f"{base} extends itself (a cycle of extends:)")
    if len(chain) + 1 >= MAX_EXTENDS:
        raise ScenarioError(source, "extends", f"more than {MAX_EXTENDS} files deep")
    if not base_path.is_file():
        raise ScenarioError(str(path), "extends", f"{base}: no such file")
    parent = _read_extended(base_path, (*chain, path))
    if not isinstance(parent, dict):
        raise ScenarioError(str(base_path), "", "must be a mapping of scenario keys")
    parent = dict(parent)
    parent.pop("name", None)  # the name is the extending file's own
    channels = parent.get("channels")
    if isinstance(channels, str) and not Path(channels).is_absolute():  # a table file, relative to its own file
        parent["channels"] = str(base_path.parent / channels)
    return merged(parent, data)


def _read_data(path: Path) -> Any:
    source = str(path)
    try:
        text = strict_yaml.read_text(path)
    except FileNotFoundError:
        raise ScenarioError(source, "", "no such file") from None
    except strict_yaml.FileTooLarge as err:
        raise ScenarioError(source, "", f"cannot be read: it {err}; a scenario is a few hundred bytes") from None
    except (OSError, UnicodeDecodeError) as err:
        raise ScenarioError(
            source, "", f"cannot be read ({err.__class__.__name__}: {quote(err, 120, plain=True)})"
        ) from None
    try:
        data = strict_yaml.load(text)
    except yaml.YAMLError as err:
        raise ScenarioError(source, "", f"is not valid YAML{strict_yaml.one_line(err)}") from None
    return data
