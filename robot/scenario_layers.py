"""The layers of a scenario's settings: a parameter set's under the file's, a drive model over both.

:func:`merged` is the one rule by which layers combine (``extends:``, a parameter set's
layers): the top's keys over the base's, mappings merged key by key. :func:`under_settings`
lays the scenario's own ``body:`` (`Scenario.given`) over a parameter set's, over the
declared defaults, as the selection parameters are layered; :func:`with_drive` imposes a
drive model as the scenario's own key (the ``--drive`` and ``--body`` flags).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import replace
from typing import Any

from .body_params import BodyParams
from .errors import ScenarioError
from .scenario import Scenario
from .scenario_reader import Reader


def merged(base: dict, top: dict) -> dict:
    """``top``'s keys over ``base``'s, mappings merged key by key (``extends:``, the parameter sets' layers)."""
    out = dict(base)
    for key, value in top.items():
        out[key] = merged(out[key], value) if isinstance(value, dict) and isinstance(out.get(key), dict) else value
    return out


def with_drive(scenario: Scenario, model: str | None) -> Scenario:
    """``scenario`` with the drive model ``model`` (`robot.body_params.DRIVE_MODELS`; None: as it is).

    The model counts as the scenario's own key: a parameter set's drive (`under_settings`) does not replace it."""
    if model is None:
        return scenario
    body = scenario.body
    given = merged(dict(scenario.given), {"body": {"drive": {"model": model}}})
    return replace(scenario, body=replace(body, drive=replace(body.drive, model=model)), given=given)


#: The group of the body's settings a parameter set may give (`under_settings`); its ``behaviour:`` is
#: laid under the scenario's by the mind's side (`scenarios.core.parameter_sets`).
SETTING_GROUPS = {"body": BodyParams}


def under_settings(scenario: Scenario, settings: Mapping[str, Any], source: str) -> Scenario:
    """``scenario`` with its ``body:`` laid over that of ``settings`` (a parameter set's
    groups, read from the file ``source``), over the declared defaults.

    The layers are those of the selection parameters: the defaults, then the parameter set,
    then the scenario's own keys (and a ``--body`` flag, `with_drive`). A key of ``settings``
    outside `SETTING_GROUPS`, or a bad value in them, raises ScenarioError naming ``source``."""
    unknown = [key for key in settings if key not in SETTING_GROUPS]
    if unknown:
        raise ScenarioError(
            source, str(unknown[0]), f"not a group of robot settings; allowed: {', '.join(SETTING_GROUPS)}"
        )
    if not any(settings.values()):
        return scenario
    groups = {}
    for name, cls in SETTING_GROUPS.items():
        layer = settings.get(name) or {}
        Reader(source, {name: layer}, "", (name,)).group(name, cls)  # the set's own values, checked alone
        own = scenario.given.get(name) or {}
        data = merged(layer, own) if isinstance(layer, dict) and isinstance(own, dict) else own
        groups[name] = Reader(scenario.source, {name: data}, "", (name,)).group(name, cls)
    return replace(scenario, **groups)
