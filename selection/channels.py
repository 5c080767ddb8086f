"""The channel table: every action channel, and everything per-channel derived from it.

A `Channel` is one row of the table (`selection.channel_table`) (``selection/channels.yaml`` for the survival task of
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

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import yaml

from robot.errors import quote
from robot.param_values import ParameterError, is_real, kind_of

from .channel_table import Channel, ChannelTable
from .inputs import INPUTS, NEEDS
from .params_io import read_yaml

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
