"""One resolution step: a scenario, a parameter set and a command's flags -> `Settings`.

Every value a condition's trials use is resolved here, once, and nowhere else::

    settings = resolve(scenario, parameters="coninx2011-fit", selector=None, duration_s=None)
    settings.selection      SelectionParameters   defaults < set < scenario ``selection:``
    settings.behaviour      BehaviourParams       defaults < set < scenario ``behaviour:`` < config
    settings.body           BodyParams            defaults < set < scenario ``body:`` < ``drive`` < config
    settings.selector       "cbg", ...            flag < scenario ``selector:`` < "cbg"
    settings.content()      what the fingerprint covers (`scenarios.store.fingerprint.digest` of it)
    settings.sources        {dotted key: where its value came from}, for every key not a default

The layers, bottom to top: the declared defaults, the parameter set (``--parameters``: a preset
name or a YAML file), the scenario file's own keys, the command's flags (``--selector``,
``--duration``, ``--drive``) and, last, parameter objects a program hands over whole
(`TrialConfig` ``behaviour``/``body``). `scenarios.cycle.trial.build` reads only a `Settings`;
a sweep's fingerprint is the digest of `Settings.content`; its manifest stores the content and
the sources. A bad value is refused here, before a PyBullet client exists: a ScenarioError
naming the scenario file and key, a ParameterError naming the parameter set's file, a
ValueError for a flag.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from typing import Any

from behaviours.params import BehaviourParams
from robot.body import BodyParams
from robot.errors import ScenarioError, quote
from robot.param_values import is_real
from robot.scenario import Scenario
from robot.scenario_layers import with_drive
from robot.scenario_schema import MAX_DURATION_S
from selection import SELECTORS, ParameterError, load_parameters
from selection.channel_table import ChannelTable
from selection.channels import DEFAULT_CHANNELS, channels_from_data, load_channels
from selection.parameters import ROBOT_SECTIONS, SelectionParameters, resolve_parameter_set
from selection.params_io import read_yaml
from selection.plugins import SelectorError, is_plugin, load_plugin, plugin_identity
from selection.registry import selector_settings

from ..core.parameter_sets import behaviour_of, scenario_under_set
from ..core.version import __version__
from ..store.files import repository_name
from ..store.fingerprint import digest, plain

DEFAULT_SELECTOR = "cbg"
#: The resources of the body (its metabolism's reserves), which a trial's table must serve.
BODY_RESOURCES = ("E", "Ep")
#: The source of a value no layer sets.
DEFAULT = "default"


class FrozenMapping(dict):
    """A dict that refuses every change; unlike `types.MappingProxyType` it pickles (a
    `TrialConfig` goes to worker processes, a Gymnasium env may be copied)."""

    def _refuse(self, *args, **kwargs):
        raise TypeError("a Settings mapping is frozen")

    __setitem__ = __delitem__ = __ior__ = clear = pop = popitem = setdefault = update = _refuse

    def __reduce__(self):
        return (type(self), (dict(self),))


@dataclass(frozen=True)
class Settings:
    """Every value shared by the trials of one condition, resolved and checked (`resolve`).

    ``scenario``: the scenario with the parameter set's ``body:`` and ``behaviour:`` laid under
    its own; ``parameter_set``: the set's name as given (None: the packaged defaults);
    ``selector_settings``: the selector's own keyword arguments (the scenario's ``selectors:``);
    ``sources``: dotted key -> the layer that set it (`DEFAULT` for the keys it omits)."""

    scenario: Scenario
    selector: str
    duration_s: float
    selection: SelectionParameters
    behaviour: BehaviourParams
    body: BodyParams
    selector_settings: Mapping[str, Any] = field(default_factory=dict)
    parameter_set: str | None = None
    sources: Mapping[str, str] = field(default_factory=dict, compare=False)

    @property
    def channels(self) -> ChannelTable:
        return self.selection.channels

    def content(self) -> dict:
        """Everything of the condition that decides a trial's outcome, as plain data: the
        fingerprint's input (`scenarios.store.fingerprint`). The parameter set enters through
        the values it gives, not by its name; a plug-in selector through its import path and
        version."""
        data = {
            "scenario": scenario_content(self.scenario),
            "selection": self.selection.to_dict(),
            "behaviour": plain(self.behaviour),
            "body": plain(self.body),
            "selector": self.selector,
            "duration_s": float(self.duration_s),
            "version": __version__,
        }
        if is_plugin(self.selector):
            data["selector_identity"] = plugin_identity(self.selector)
        return data

    @property
    def fingerprint(self) -> str:
        """The digest of `content`: one condition's part of every trial fingerprint."""
        return digest(self.content())

    def source_of(self, key: str) -> str:
        """Where the value at dotted ``key`` (e.g. ``body.senses.camera.far``) came from: the
        layer that set it or a group above it, else `DEFAULT`."""
        parts = key.split(".")
        for n in range(len(parts), 0, -1):
            found = self.sources.get(".".join(parts[:n]))
            if found is not None:
                return found
        return DEFAULT


def resolve(
    scenario: Scenario,
    parameters: str | None = None,
    selector: str | None = None,
    duration_s: float | None = None,
    drive: str | None = None,
    behaviour: BehaviourParams | None = None,
    body: BodyParams | None = None,
) -> Settings:
    """The `Settings` of ``scenario`` under the parameter set ``parameters`` and the flags
    ``selector``, ``duration_s`` and ``drive`` (None: the layers below decide), with
    ``behaviour``/``body`` objects replacing those groups whole when given (module docstring)."""
    if duration_s is not None and (not is_real(duration_s) or not 0.0 < duration_s <= MAX_DURATION_S):
        raise ValueError(f"duration_s must be a number in (0, {MAX_DURATION_S:g}] s, got {duration_s!r}")
    own = scenario
    scenario = scenario_under_set(with_drive(scenario, drive), parameters)
    name = selector_of(scenario, selector)
    return Settings(
        scenario=scenario,
        selector=name,
        duration_s=float(scenario.duration_s if duration_s is None else duration_s),
        selection=selection_parameters(scenario, parameters),
        behaviour=behaviour_of(scenario) if behaviour is None else behaviour,
        body=scenario.body if body is None else body,
        selector_settings=FrozenMapping(selector_overrides(scenario, name)),
        parameter_set=parameters,
        sources=FrozenMapping(
            _sources(own, parameters, selector, duration_s, drive, behaviour is not None, body is not None)
        ),
    )


def _leaves(data: Any, prefix: str) -> Iterator[str]:
    """The dotted keys of the leaves of a nested mapping (a list is a leaf)."""
    if isinstance(data, Mapping) and data:
        for key, value in data.items():
            yield from _leaves(value, f"{prefix}.{key}")
    else:
        yield prefix


def _sources(own: Scenario, parameters, selector, duration_s, drive, behaviour: bool, body: bool) -> dict[str, str]:
    """Dotted key -> layer for every key a layer above the defaults sets (the top one wins)."""
    sources: dict[str, str] = {}
    if parameters is not None:
        path = resolve_parameter_set(parameters)
        where = f"parameter set {repository_name(path)}"
        for section, values in read_yaml(path).items():
            prefix = section if section in ROBOT_SECTIONS else f"selection.{section}"
            sources.update(dict.fromkeys(_leaves(values, prefix), where))
    where = f"scenario {repository_name(own.source)}"
    for group, values in (
        ("body", own.given.get("body")),
        ("behaviour", own.behaviour),
        ("selection", own.selection),
    ):
        sources.update(dict.fromkeys(_leaves(values, group), where) if values else {})
    if own.selector is not None:
        sources["selector"] = where
    if own.duration_s != Scenario.__dataclass_fields__["duration_s"].default:
        sources["duration_s"] = where
    flags = {"selector": selector, "duration_s": duration_s, "body.drive.model": drive}
    sources.update({key: "flag" for key, value in flags.items() if value is not None})
    for group, whole in (("behaviour", behaviour), ("body", body)):
        if whole:  # a parameter object handed over whole replaces every layer of its group
            sources = {k: v for k, v in sources.items() if k != group and not k.startswith(group + ".")}
            sources[group] = "config"
    return dict(sorted(sources.items()))


def scenario_content(scenario: Scenario) -> dict:
    """The validated scenario as plain data, without its name and source path; a channel table
    of its own enters as its rows (a table file by its content, not its path), the packaged one
    not at all (so that the fingerprints of scenarios without ``channels:`` are unchanged)."""
    data = plain(scenario)
    for key in ("source", "name", "body", "behaviour", "given"):  # body and behaviour: under their own keys
        data.pop(key, None)
    if data.pop("channels", None) is not None:
        data["channels"] = scenario_channels(scenario).to_list()
    if not data.get("selectors"):  # fingerprinted only when given: older folders keep their fingerprints
        data.pop("selectors", None)
    return data


def scenario_channels(scenario: Scenario) -> ChannelTable:
    """The scenario's channel table (``channels:``: rows, or a table file), else the packaged one;
    a bad table is a ScenarioError naming the file, the row's key and the allowed values."""
    given = scenario.channels
    if given is None:
        return DEFAULT_CHANNELS
    try:
        table = load_channels(given) if isinstance(given, str) else channels_from_data(given, scenario.source)
    except ParameterError as err:
        if isinstance(given, str):
            raise ScenarioError(scenario.source, "channels", str(err)) from None
        key, _, detail = str(err).removeprefix(f"{scenario.source}: ").partition(": ")
        raise ScenarioError(scenario.source, key, detail) from None
    if table.resources != BODY_RESOURCES:  # the metabolism, the recorder and the results hold E and Ep
        raise ScenarioError(
            scenario.source,
            "channels",
            f"the table serves the resources {list(table.resources)}; "
            f"the body needs channels of both {', '.join(BODY_RESOURCES)}",
        )
    return table


def selection_parameters(scenario: Scenario, parameters: str | None = None) -> SelectionParameters:
    """The selection parameters: the packaged defaults, then the parameter set ``parameters``
    (a preset name or a YAML file; `selection.resolve_parameter_set`), then the scenario's
    ``selection:`` overrides, for the scenario's channel table. A bad parameter set raises
    ParameterError (naming it), a bad override ScenarioError (naming the scenario file)."""
    path = None if parameters is None else resolve_parameter_set(parameters)
    channels = scenario_channels(scenario)
    try:
        return load_parameters(path, overrides=scenario.selection or None, channels=channels)
    except ParameterError as err:
        if not str(err).startswith("overrides: "):
            raise  # a bad parameter set is its own fault (the message names its file), not the scenario's
        raise ScenarioError(scenario.source, "selection", str(err).removeprefix("overrides: ")) from None


def _unknown_selector(name) -> str:
    return f"unknown selector {quote(name, 80)}; allowed: {', '.join(sorted(SELECTORS))}"


def check_selector(name: str) -> str:
    """``name`` if it is a built-in selector or an importable plug-in (``package.module:Class``,
    `selection.plugins`); ValueError (built-in names) or SelectorError (plug-ins) otherwise."""
    if is_plugin(name):
        load_plugin(name)
        return name
    if name not in SELECTORS:
        raise ValueError(_unknown_selector(name))
    return name


def selector_of(scenario: Scenario, selector: str | None = None) -> str:
    """The selector asked for (a flag or a config), else the scenario's ``selector:``, else
    the CBG. An unknown name given here is a ValueError; one in the scenario a ScenarioError."""
    if selector is not None:
        return check_selector(selector)
    name = scenario.selector or DEFAULT_SELECTOR
    try:
        return check_selector(name)
    except (ValueError, SelectorError) as err:
        raise ScenarioError(scenario.source, "selector", str(err)) from None


def selector_overrides(scenario: Scenario, name: str) -> dict:
    """The keyword arguments of selector ``name`` from the scenario's ``selectors:`` key
    (`selection.registry.selector_settings`); a bad one is a ScenarioError naming the key."""
    given = (scenario.selectors or {}).get(name)
    if is_plugin(name):  # a plug-in's keywords go to its constructor as they are
        if given is not None and not isinstance(given, dict):
            raise ScenarioError(scenario.source, f"selectors.{name}", "must be a mapping of its constructor's keywords")
        return dict(given or {})
    try:
        return selector_settings(name, given)
    except ParameterError as err:
        raise ScenarioError(scenario.source, f"selectors.{err.path}", err.detail) from None


def validate_scenario(scenario: Scenario) -> None:
    """Everything of a loaded scenario that `robot.scenario_schema` cannot check itself: its
    ``channels:`` table, its ``selection:`` and ``behaviour:`` overrides, its ``selector:`` name and every
    selector's parameters under ``selectors:``. Raises ScenarioError (file, key)."""
    resolve(scenario)
    for name in scenario.selectors or {}:
        if not is_plugin(name) and name not in SELECTORS:
            raise ScenarioError(scenario.source, "selectors", _unknown_selector(name))
        selector_overrides(scenario, name)
