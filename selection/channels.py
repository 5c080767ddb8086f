"""The channel table: every action channel, and everything per-channel derived from it.

A `Channel` is one row of the table (``selection/channels.yaml`` for the survival task of
Coninx, Guillot & Girard): its name, kind, the behaviour it drives, its salience input, the
resource it serves and its colour in figures. A `ChannelTable` is the ordered tuple of rows;
its order is the channel order of every per-channel array. Readers:

- the saliences (`selection.saliences`): s_i from the input form (`selection.inputs`);
- the ρ laws (`selection.motivation`): the appetitive channels of resource X move with
  a_X, the rest channels with all availabilities, the others stay at ρ0;
- the arbitration (`scenarios.cycle.arbitration`): movement = appetitive + avoidance channels,
  consumptive ones act only still and on their resource, a rest channel only alone;
- the repertoire (`behaviours.registry`), the if-then-else rule, the figures' colours.

Kinds (`KINDS`): ``appetitive`` (seek a resource), ``consumptive`` (consume it, standing on
it), ``avoidance``, ``rest``. Behaviours (`BEHAVIOURS`): ``wander``, ``approach``, ``avoid``,
``stop``. Inputs: `selection.inputs.INPUTS`. Resources: those of `selection.inputs.NEEDS`.

`load_channels(path)` reads a table file strictly; `channels_from_data(data, source)` checks a
plain mapping (a scenario's ``channels:``). Every error is one `ParameterError` line naming
the file, the row's key and the allowed values.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from robot.params import is_real

from .inputs import INPUTS, NEEDS
from .params_io import ParameterError, quote, read_yaml
from .params_io import kind as kind_of

#: The packaged table (the eight channels of the paper).
DEFAULT_CHANNEL_FILE = Path(__file__).with_name("channels.yaml")
#: Allowed kinds.
KINDS = ("appetitive", "consumptive", "avoidance", "rest")
#: Allowed behaviours (implemented in `behaviours.registry.BEHAVIOURS`; a test keeps the two equal).
BEHAVIOURS = ("wander", "approach", "avoid", "stop")
#: Behaviours that aim at a resource and so need one.
RESOURCE_BEHAVIOURS = ("approach",)
#: Kinds that serve a resource and so need one (an appetitive channel serves one when its
#: behaviour or input does: an exploration with a constant drive, 2008's Wander, serves none).
RESOURCE_KINDS = ("consumptive",)
#: How a channel's s_i becomes its drive (`selection.saliences`): Konidaris' g(s, ρ) (the
#: default, the adaptive model's), 2008's sigmoid f(gain · s) = tanh(2 · gain · s) (Appendix B:
#: f(x) = 2 / (1 + e^(−4x)) − 1), or s itself (a constant drive such as 2008's Wander).
TRANSFERS = ("g", "f", "identity")
#: Largest gain of the f transfer.
MAX_GAIN = 100.0
#: The columns of a row (``value`` only with ``input: constant``; ``gain`` only with ``transfer: f``).
COLUMNS = ("name", "kind", "behaviour", "input", "resource", "colour", "value", "transfer", "gain")
#: Most channels a table may hold.
MAX_CHANNELS = 64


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


def _colour_ok(value: Any) -> bool:
    return (
        isinstance(value, str)
        and len(value) == 7
        and value[0] == "#"
        and all(ch in "0123456789abcdefABCDEF" for ch in value[1:])
    )


def _row(source: str, i: int, raw: Any, seen: set[str]) -> Channel:
    where = f"{source}: channels[{i}]"
    if not isinstance(raw, Mapping):
        raise ParameterError(f"{where}: must be a mapping with keys {list(COLUMNS)}, got {kind_of(raw)}")
    unknown = [k for k in raw if k not in COLUMNS]
    if unknown:
        raise ParameterError(f"{where}: unknown key {quote(unknown[0], 40)}; allowed: {list(COLUMNS)}")
    missing = [k for k in COLUMNS[:6] if k not in raw]
    if missing:
        raise ParameterError(f"{where}: missing key {missing[0]!r}; required: {list(COLUMNS[:6])}")
    name = raw["name"]
    if not isinstance(name, str) or not name.isidentifier():
        raise ParameterError(f"{where}.name: must be a name (letters, digits, _), got {quote(name)}")
    if name in seen or name == "none":
        raise ParameterError(
            f"{where}.name: {name!r} is {'reserved' if name == 'none' else 'given twice'}; channel names must be unique"
        )
    where = f"{source}: channels[{i}] ({name})"
    for key, allowed in (("kind", KINDS), ("behaviour", BEHAVIOURS), ("input", tuple(INPUTS))):
        if not isinstance(raw[key], str) or raw[key] not in allowed:
            raise ParameterError(f"{where}.{key}: unknown {key} {quote(raw[key], 40)}; allowed: {', '.join(allowed)}")
    resource = raw["resource"]
    if resource is not None and (not isinstance(resource, str) or resource not in NEEDS):
        raise ParameterError(
            f"{where}.resource: unknown resource {quote(resource, 40)}; allowed: {', '.join(NEEDS)} or null"
        )
    needs = [
        why
        for why, yes in (
            (f"kind {raw['kind']}", raw["kind"] in RESOURCE_KINDS),
            (f"behaviour {raw['behaviour']}", raw["behaviour"] in RESOURCE_BEHAVIOURS),
            (f"input {raw['input']}", INPUTS[raw["input"]][1]),
        )
        if yes
    ]
    if needs and resource is None:
        raise ParameterError(f"{where}.resource: {needs[0]} needs a resource; allowed: {', '.join(NEEDS)}")
    if not _colour_ok(raw["colour"]):
        raise ParameterError(f"{where}.colour: must be a colour '#rrggbb', got {quote(raw['colour'])}")
    value = raw.get("value")
    if INPUTS[raw["input"]][2]:
        if not is_real(value) or not 0.0 <= value <= 1.0:
            raise ParameterError(
                f"{where}.value: input {raw['input']} needs a value: a number in [0, 1], got {quote(value)}"
            )
        value = float(value)
    elif "value" in raw:
        raise ParameterError(f"{where}.value: only input constant takes a value (this input is {raw['input']})")
    transfer = raw.get("transfer", "g")
    if not isinstance(transfer, str) or transfer not in TRANSFERS:
        raise ParameterError(
            f"{where}.transfer: unknown transfer {quote(transfer, 40)}; allowed: {', '.join(TRANSFERS)}"
        )
    gain = raw.get("gain", 1.0)
    if "gain" in raw and transfer != "f":
        raise ParameterError(f"{where}.gain: only transfer f takes a gain (this transfer is {transfer})")
    if not is_real(gain) or not 0.0 < gain <= MAX_GAIN:
        raise ParameterError(f"{where}.gain: must be a number in (0, {MAX_GAIN:g}], got {quote(gain)}")
    seen.add(name)
    return Channel(
        name, raw["kind"], raw["behaviour"], raw["input"], resource, raw["colour"], value, transfer, float(gain)
    )


def channels_from_data(data: Any, source: str = "<channels>") -> ChannelTable:
    """A checked `ChannelTable` from plain data: ``{channels: [rows]}`` or the bare list of rows.
    ParameterError (one line: source, key, allowed values) on anything wrong."""
    if isinstance(data, Mapping):
        unknown = [k for k in data if k != "channels"]
        if unknown:
            raise ParameterError(f"{source}: unknown key {quote(unknown[0], 40)}; allowed: ['channels']")
        data = data.get("channels")
    if not isinstance(data, list) or not 1 <= len(data) <= MAX_CHANNELS:
        raise ParameterError(
            f"{source}: channels: must be a list of 1 to {MAX_CHANNELS} rows with keys "
            f"{list(COLUMNS)}, got {kind_of(data)}"
        )
    seen: set[str] = set()
    return ChannelTable(tuple(_row(source, i, raw, seen) for i, raw in enumerate(data)))


def load_channels(path: str | Path) -> ChannelTable:
    """The table in a YAML file (read as parameter files are, `robot.strict_yaml`)."""
    return channels_from_data(read_yaml(Path(path)), str(path))


#: The survival task's eight channels (selection/channels.yaml; the packaged file is read with plain
#: yaml.safe_load, because `import selection` must load no robot module but robot.percept).
DEFAULT_CHANNELS: ChannelTable = channels_from_data(
    yaml.safe_load(DEFAULT_CHANNEL_FILE.read_text(encoding="utf-8")), str(DEFAULT_CHANNEL_FILE)
)
