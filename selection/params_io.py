"""Parameter dataclasses from YAML: strict loading, partial overrides, clear errors.

The packaged defaults are `selection/parameters.yaml`. A parameter class (`SectionParams`
subclass, a frozen dataclass) maps one top-level section of that file; fields listed in
`per_channel` are given per action name (`selection.ACTIONS`) in YAML and held as tuples in
channel order. Unknown keys, unknown channels or missing keys raise `ParameterError`, which
names the section, the key and the allowed keys.
"""

from __future__ import annotations

import math
from dataclasses import fields, replace
from functools import lru_cache
from pathlib import Path
from typing import Any, ClassVar, Mapping, Optional

import yaml

from .actions import ACTIONS

#: The packaged parameter file.
DEFAULT_PARAMETER_FILE = Path(__file__).with_name("parameters.yaml")


class ParameterError(ValueError):
    """A parameter file or override names an unknown key, misses one, or has a bad value."""


def read_yaml(path: Path) -> dict:
    """The mapping in a YAML file (safe_load); ParameterError naming the file otherwise."""
    try:
        data = yaml.safe_load(Path(path).read_text())
    except (OSError, yaml.YAMLError) as exc:
        raise ParameterError(f"{path}: cannot read parameters: {exc}") from None
    if data is None:
        return {}
    if not isinstance(data, dict):
        raise ParameterError(f"{path}: the top level must be a mapping, got {type(data).__name__}")
    return data


@lru_cache(maxsize=None)
def _packaged() -> dict:
    return read_yaml(DEFAULT_PARAMETER_FILE)


def packaged_section(section: str) -> dict:
    """A copy of one section of the packaged parameters.yaml."""
    data = _packaged()
    if section not in data:
        raise ParameterError(f"{DEFAULT_PARAMETER_FILE}: missing section {section!r}")
    return dict(data[section])


def finite_number(section: str, key: str, value: Any) -> float:
    """`value` as a float; ParameterError unless it is a finite real number."""
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ParameterError(f"{section}.{key} must be a finite number, got {value!r}")
    return float(value)


class SectionParams:
    """Mixin of the frozen dataclasses loaded from one section of parameters.yaml."""

    section: ClassVar[str]
    per_channel: ClassVar[frozenset[str]] = frozenset()

    @classmethod
    def allowed_keys(cls) -> list[str]:
        return [f.name for f in fields(cls)]

    @classmethod
    def default(cls):
        """The packaged defaults (selection/parameters.yaml)."""
        return _default(cls)

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]):
        """The packaged defaults with the keys of `data` overridden (a partial mapping is fine)."""
        return cls.default().override(data)

    @classmethod
    def from_complete_dict(cls, data: Mapping[str, Any]):
        """Build from a mapping that gives every key (and every channel of per-channel keys)."""
        missing = [key for key in cls.allowed_keys() if key not in data]
        if missing:
            raise ParameterError(f"{cls.section}: missing keys {missing}; required: {cls.allowed_keys()}")
        cls._check_known(data)
        values = {}
        for key, value in data.items():
            if key in cls.per_channel:
                if not isinstance(value, Mapping) or set(value) != set(ACTIONS):
                    raise ParameterError(
                        f"{cls.section}.{key} must map every action to a number; allowed and required: {list(ACTIONS)}"
                    )
                value = tuple(finite_number(cls.section, f"{key}.{name}", value[name]) for name in ACTIONS)
            values[key] = value
        return cls(**values)

    @classmethod
    def _check_known(cls, data: Mapping[str, Any]) -> None:
        if not isinstance(data, Mapping):
            raise ParameterError(f"{cls.section} must be a mapping, got {type(data).__name__}")
        for key in data:
            if key not in cls.allowed_keys():
                raise ParameterError(f"unknown key {key!r} in {cls.section}; allowed: {cls.allowed_keys()}")

    def override(self, changes: Optional[Mapping[str, Any]] = None, **keywords):
        """A copy with some keys changed; per-channel keys take a partial {action: value} mapping."""
        merged = {**(changes or {}), **keywords}
        self._check_known(merged)
        updates = {}
        for key, value in merged.items():
            if key in self.per_channel:
                current = list(getattr(self, key))
                if isinstance(value, Mapping):
                    for name, number in value.items():
                        if name not in ACTIONS:
                            raise ParameterError(
                                f"unknown action {name!r} in {self.section}.{key}; allowed: {list(ACTIONS)}"
                            )
                        current[ACTIONS.index(name)] = finite_number(self.section, f"{key}.{name}", number)
                else:
                    numbers = list(value)
                    if len(numbers) != len(ACTIONS):
                        raise ParameterError(
                            f"{self.section}.{key} needs {len(ACTIONS)} values (one per action {list(ACTIONS)}), "
                            f"got {len(numbers)}"
                        )
                    current = [finite_number(self.section, f"{key}[{i}]", x) for i, x in enumerate(numbers)]
                value = tuple(current)
            updates[key] = value
        return replace(self, **updates)

    def to_dict(self) -> dict:
        """Plain data (per-channel keys as {action: value}), as in parameters.yaml."""
        out = {}
        for key in self.allowed_keys():
            value = getattr(self, key)
            out[key] = dict(zip(ACTIONS, value)) if key in self.per_channel else value
        return out


@lru_cache(maxsize=None)
def _default(cls):
    return cls.from_complete_dict(packaged_section(cls.section))
