"""`load_parameters`: the saliences, motivation and arbitration parameters, from parameters.yaml,
an optional parameter set (a named preset or a YAML file) and overrides.

Per-channel values (weights, persistence, rho0) follow a channel table (`selection.channels`,
the packaged one by default): they are matched by channel name. With another table (a
scenario's ``channels:``), a channel the packaged parameters.yaml does not name takes its
values from the layers (the parameter set or the scenario's ``selection:`` overrides, e.g.
``saliences: {weights: {WanderConst: 1.0}}``), which must then give every per-channel key of
it; packaged values of channels not in the table are left out.

Presets are partial parameter files in ``selection/presets/``, named by their file stem
(``resolve_parameter_set("v0.2-table1")``); each says in its header what it is for. A set may
also hold the robot's ``body:`` and ``behaviour:`` (`ROBOT_SECTIONS`); they are not read here
but by the trial (``scenarios/core/parameter_sets.py``), under the scenario's own keys.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from robot.errors import quote
from robot.param_values import ParameterError, kind_of

from .arbitration_params import ArbitrationParams
from .channel_table import ChannelTable
from .channels import DEFAULT_CHANNELS
from .motivation_params import MotivationParams
from .params_io import DEFAULT_PARAMETER_FILE, packaged_section, read_yaml
from .saliences import SalienceParams

SECTIONS = {"saliences": SalienceParams, "motivation": MotivationParams, "arbitration": ArbitrationParams}
#: Sections a parameter set (a file, not the overrides) may hold beside `SECTIONS`: the robot's
#: settings, which the trial lays under the scenario's own (`robot.scenario_layers.under_settings`); not read here.
ROBOT_SECTIONS = ("body", "behaviour")
#: The folder of the named parameter sets.
PRESETS = Path(__file__).with_name("presets")


def preset_names() -> list[str]:
    """The names of the shipped presets (file stems in `PRESETS`)."""
    return sorted(p.stem for p in PRESETS.glob("*.yaml"))


def resolve_parameter_set(value: str | Path) -> Path:
    """The file of a parameter set: a shipped preset's name, or the path of a YAML file."""
    text = str(value)
    if text in preset_names():
        return PRESETS / f"{text}.yaml"
    path = Path(text)
    if path.suffix in (".yaml", ".yml") and path.is_file():
        return path
    raise ParameterError(
        f"parameters {quote(text, 80)}: neither a preset ({', '.join(preset_names())}) nor an existing .yaml file"
    )


@dataclass(frozen=True)
class SelectionParameters:
    """Both sections, as loaded; `to_dict` gives the data to write next to every result."""

    saliences: SalienceParams
    motivation: MotivationParams
    arbitration: ArbitrationParams

    @property
    def channels(self) -> ChannelTable:
        """The channel table the per-channel values follow."""
        return self.saliences.channels

    def to_dict(self) -> dict:
        return {name: getattr(self, name).to_dict() for name in SECTIONS}


def _defaults_for(cls, table: ChannelTable, layers: list) -> Any:
    """The packaged defaults of section class ``cls`` for ``table``: the packaged per-channel
    values of the table's channels, and for a channel the packaged file does not name, the
    value the layers give (the last one wins); ParameterError if none does."""
    if table == DEFAULT_CHANNELS or not cls.per_channel_keys():
        return cls.default(table)
    data = packaged_section(cls.section)
    origin = "overrides"
    for key in sorted(cls.per_channel_keys()):
        packaged = data[key]
        values = {name: packaged[name] for name in table.names if name in packaged}
        for where, layer in layers:
            given = layer.get(cls.section) if isinstance(layer, Mapping) else None
            given = given.get(key) if isinstance(given, Mapping) else None
            if isinstance(given, Mapping):
                new = {n: v for n, v in given.items() if n in table.names and n not in packaged}
                values.update(new)
                origin = where if new else origin
        missing = [name for name in table.names if name not in values]
        if missing:
            raise ParameterError(
                f"{origin}: {cls.section}.{key} has no value for channel {missing[0]!r} of the channel "
                f"table (it is not in {DEFAULT_PARAMETER_FILE.name}); give it, e.g. "
                f"{cls.section}: {{{key}: {{{missing[0]}: ...}}}}"
            )
        data[key] = values
    try:
        return cls.from_complete_dict(data, table)
    except ParameterError as exc:
        raise ParameterError(f"{origin}: {exc}") from None


def load_parameters(
    path: str | Path | None = None,
    overrides: Mapping[str, Mapping[str, Any]] | None = None,
    channels: ChannelTable | None = None,
) -> SelectionParameters:
    """The packaged defaults, then the keys of the YAML file at `path`, then `overrides`, for the
    channel table ``channels`` (the packaged one by default; see the module docstring).

    Both `path` and `overrides` may be partial ({section: {key: value}}; a section given as
    null changes nothing). An unknown section or key, or a value of the wrong type or out of
    range anywhere, raises ParameterError naming it (and the file) and the allowed ones, on
    one line.
    """
    layers = []
    if path is not None:
        data = read_yaml(Path(path))
        layers.append((str(path), {k: v for k, v in data.items() if k not in ROBOT_SECTIONS}))
    if overrides is not None:
        layers.append(("overrides", overrides))
    for origin, data in layers:
        if not isinstance(data, Mapping):
            raise ParameterError(
                f"{origin}: parameters must be a mapping of sections {list(SECTIONS)}, got {kind_of(data)}"
            )
        for section in data:
            if section not in SECTIONS:
                allowed = list(SECTIONS) + (list(ROBOT_SECTIONS) if origin != "overrides" else [])
                raise ParameterError(f"{origin}: unknown section {quote(section, 40)}; allowed: {allowed}")
    table = DEFAULT_CHANNELS if channels is None else channels
    result = {name: _defaults_for(cls, table, layers) for name, cls in SECTIONS.items()}
    for origin, data in layers:
        for section, changes in data.items():
            try:
                result[section] = result[section].override(changes)
            except ParameterError as exc:
                raise ParameterError(f"{origin}: {exc}") from None
    return SelectionParameters(**result)


__all__ = ["DEFAULT_PARAMETER_FILE", "ROBOT_SECTIONS", "ParameterError", "SelectionParameters", "load_parameters"]
