"""The channel table's model: `Channel` (one row) and `ChannelTable` (the rows in channel order,
and everything per-channel derived from them); read and checked by `selection.channels`.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np

from robot.errors import quote
from robot.param_values import kind_of

from .inputs import NEEDS


@dataclass(frozen=True)
class Channel:
    """One action channel (a row of the table); ``value`` is the s_i of a ``constant`` input;
    ``transfer`` and ``gain`` shape s_i into the drive (`TRANSFERS`)."""

    name: str
    kind: str
    behaviour: str
    input: str
    resource: str | None
    colour: str
    value: float | None = None
    transfer: str = "g"
    gain: float = 1.0


@dataclass(frozen=True)
class ChannelTable:
    """The channels in channel order.

    ``resources`` are the resource types the channels serve, each once, in the one resource
    order of `selection.inputs.NEEDS` (E, Ep): the order of every per-resource record
    (availabilities, sighting counts), whatever the order of the rows.
    """

    channels: tuple[Channel, ...]

    def __hash__(self) -> int:
        return self._hash

    def __getstate__(self) -> dict:  # cached values stay behind: a str hash differs between processes
        return {"channels": self.channels}

    @cached_property
    def _hash(self) -> int:  # computed once: tables key per-table caches read every cycle
        return hash(self.channels)

    @cached_property
    def resources(self) -> tuple[str, ...]:
        """The resource types served, in the order of `selection.inputs.NEEDS`."""
        served = {c.resource for c in self.channels}
        return tuple(r for r in NEEDS if r in served)

    def __len__(self) -> int:
        return len(self.channels)

    def __iter__(self) -> Iterator[Channel]:
        return iter(self.channels)

    def __getitem__(self, i: int) -> Channel:
        return self.channels[i]

    @cached_property
    def names(self) -> tuple[str, ...]:
        """The channel names in channel order."""
        return tuple(c.name for c in self.channels)

    def index(self, name: str) -> int:
        """The channel index of ``name``; ValueError naming the channels otherwise."""
        try:
            return self.names.index(name)
        except ValueError:
            raise ValueError(f"unknown channel {quote(name, 40)}; channels: {', '.join(self.names)}") from None

    def by_name(self, values: Mapping[str, Any], what: str = "values") -> tuple[Any, ...]:
        """The values of a mapping {channel name: value} in channel order: how a per-channel
        value crosses from a file, an exposure or another table into this one (never by
        position, since two tables may hold the same channels in another order). ValueError,
        one line naming ``what`` and the first channel missing or unknown, otherwise."""
        if not isinstance(values, Mapping):
            raise ValueError(
                f"{what}: must map channel names to values ({', '.join(self.names)}), got {kind_of(values)}"
            )
        unknown = [k for k in values if k not in self.names]
        if unknown:
            raise ValueError(
                f"{what}: unknown channel {quote(unknown[0], 40)}; the channels of the table: {', '.join(self.names)}"
            )
        missing = [n for n in self.names if n not in values]
        if missing:
            raise ValueError(
                f"{what}: missing {missing[0]}; give a value for each channel of the table: {', '.join(self.names)}"
            )
        return tuple(values[n] for n in self.names)

    def mask(
        self,
        kind: str | None = None,
        resource: str | None = None,
        behaviour: str | None = None,
        input: str | None = None,
    ) -> np.ndarray:
        """Boolean array over the channels: those matching every criterion given."""
        return np.array(
            [
                (kind is None or c.kind == kind)
                and (resource is None or c.resource == resource)
                and (behaviour is None or c.behaviour == behaviour)
                and (input is None or c.input == input)
                for c in self.channels
            ],
            dtype=bool,
        )

    def of_kind(self, *kinds: str) -> np.ndarray:
        """Indices (int array, channel order) of the channels of any of ``kinds``."""
        return np.array([i for i, c in enumerate(self.channels) if c.kind in kinds], dtype=np.intp)

    def find(
        self, kind: str, resource: str | None = None, behaviour: str | None = None, input: str | None = None
    ) -> int:
        """The index of the one channel matching; ValueError if none or several do."""
        found = np.flatnonzero(self.mask(kind, resource, behaviour, input))
        if found.size != 1:
            wanted = ", ".join(
                f"{k}={v}"
                for k, v in (("kind", kind), ("resource", resource), ("behaviour", behaviour), ("input", input))
                if v is not None
            )
            raise ValueError(
                f"the channel table has {found.size} channels with {wanted}, not one "
                f"(channels: {', '.join(self.names)})"
            )
        return int(found[0])

    def colour(self, name: str) -> str:
        """The figure colour of channel ``name``."""
        return self.channels[self.index(name)].colour

    def to_list(self) -> list[dict]:
        """The rows as plain data, as in a table file."""
        rows = []
        for c in self.channels:
            row = {
                "name": c.name,
                "kind": c.kind,
                "behaviour": c.behaviour,
                "input": c.input,
                "resource": c.resource,
                "colour": c.colour,
            }
            if c.value is not None:
                row["value"] = c.value
            if c.transfer != "g":
                row["transfer"] = c.transfer
            if c.transfer == "f":
                row["gain"] = c.gain
            rows.append(row)
        return rows
