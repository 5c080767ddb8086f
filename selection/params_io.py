"""The selection's parameter groups from YAML: the packaged defaults, partial overrides.

The packaged defaults are `selection/parameters.yaml`, one top-level section per group. A
group (`SectionParams` subclass, a frozen dataclass of `robot.params.Params`) declares its
fields with `robot.param_spec.param` (bounds, allowed values, provenance) and gets its
defaults from its section of that file, where every value's source is commented. Fields
declared per channel follow the group's ``channels`` context, the
`selection.channels.ChannelTable` in use (the packaged table by default; it is not a
parameter: not settable, not in `to_dict`): they are given per channel name in YAML and
held as tuples in channel order. Reading is `robot.params.Params.from_mapping`, the one
reader of the project: unknown keys or channels, missing keys and bad values raise
`ParameterError` (`robot.param_values`), one line naming the key path and what is allowed.
Files are read with `robot.strict_yaml` (no anchors, aliases, duplicate keys or deep
nesting). These robot modules import nothing but PyYAML: ``import selection`` still loads no
simulator.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import fields
from functools import cache
from pathlib import Path
from typing import Any, ClassVar

import yaml

from robot import strict_yaml
from robot.errors import quote
from robot.param_values import ParameterError
from robot.params import Params, spec_of

#: The packaged parameter file.
DEFAULT_PARAMETER_FILE = Path(__file__).with_name("parameters.yaml")

__all__ = [
    "DEFAULT_PARAMETER_FILE",
    "SectionParams",
    "packaged_section",
    "read_yaml",
]


def read_yaml(path: Path) -> dict:
    """The mapping in a YAML file (`robot.strict_yaml`, as scenario files); ParameterError naming the file otherwise.

    Anchors, aliases, merge keys, duplicate keys, nesting deeper than
    `strict_yaml.MAX_DEPTH` and files over `strict_yaml.MAX_FILE_BYTES` are refused, each
    with the line; every message is one line.
    """
    try:
        data = strict_yaml.load(strict_yaml.read_text(path))
    except yaml.YAMLError as exc:
        raise ParameterError(f"{path}: cannot read parameters: not valid YAML{strict_yaml.one_line(exc)}") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ParameterError(
            f"{path}: cannot read parameters: {exc.__class__.__name__}: {quote(exc, 120, plain=True)}"
        ) from None
    if data is None:
        return {}
    if not isinstance(data, dict):
        raise ParameterError(f"{path}: the top level must be a mapping, got {type(data).__name__}")
    return data


@cache
def _packaged() -> dict:
    return read_yaml(DEFAULT_PARAMETER_FILE)


def packaged_section(section: str) -> dict:
    """A copy of one section of the packaged parameters.yaml."""
    data = _packaged()
    if section not in data:
        raise ParameterError(f"{DEFAULT_PARAMETER_FILE}: missing section {section!r}")
    return dict(data[section])


class SectionParams(Params):
    """Base of the groups loaded from one section of parameters.yaml (``section`` names it)."""

    section: ClassVar[str]

    def __init_subclass__(cls, **kwargs):
        super().__init_subclass__(**kwargs)
        cls.group = cls.section

    @classmethod
    def allowed_keys(cls) -> list[str]:
        return cls.settable()

    @classmethod
    def _table(cls, channels=None):
        """``channels``, else the class's default table (None for a class without per-channel keys)."""
        declared = {f.name: f for f in fields(cls)}.get("channels")
        if declared is None:
            return None
        return declared.default if channels is None else channels

    @property
    def channel_names(self) -> tuple[str, ...]:
        """The names the per-channel keys follow, in channel order."""
        table = getattr(self, "channels", None)
        return () if table is None else table.names

    @classmethod
    def default(cls, channels=None):
        """The packaged defaults (selection/parameters.yaml), for the packaged channel table or
        ``channels`` (a table whose channels are not all in the file needs `from_complete_dict`)."""
        return _default(cls, cls._table(channels))

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]):
        """The packaged defaults with the keys of `data` overridden (a partial mapping is fine)."""
        return cls.default().override(data)

    @classmethod
    def from_complete_dict(cls, data: Mapping[str, Any], channels=None):
        """Build from a mapping that gives every key and, for per-channel keys, every channel of
        the packaged table or of ``channels`` (channels of the mapping not in the table are left out)."""
        table = cls._table(channels)
        if table is None:
            return cls.from_mapping(data, complete=True)
        names = set(table.names)
        if isinstance(data, Mapping):
            data = {
                k: (
                    {n: x for n, x in v.items() if n in names}
                    if k in cls.per_channel_keys() and isinstance(v, Mapping)
                    else v
                )
                for k, v in data.items()
            }
        return cls.from_mapping(data, complete=True, context={"channels": table})

    @classmethod
    def per_channel_keys(cls) -> frozenset[str]:
        """The keys given per channel."""
        return frozenset(
            key
            for key, spec in ((f.name, spec_of(f)) for f in fields(cls))
            if spec is not None and spec.channels is not None
        )

    def override(self, changes: Mapping[str, Any] | None = None, **keywords):
        """A copy with some keys changed; per-channel keys take a partial {channel: value} mapping
        or a list of one number per channel (`robot.params.Params.from_mapping`). None is no change."""
        if changes is not None and not isinstance(changes, Mapping):
            return type(self).from_mapping(changes, base=self)  # refused, naming the section
        return type(self).from_mapping({**(changes or {}), **keywords}, base=self)


@cache
def _default(cls, channels=None):
    return cls.from_complete_dict(packaged_section(cls.section), channels)
