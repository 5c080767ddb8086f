"""The robot's settings beside the selection's: a scenario's ``behaviour:`` resolved into the
behaviours' parameters (`behaviour_of`), and a parameter set's ``body:`` and ``behaviour:``
(`selection.parameters.ROBOT_SECTIONS`) laid under a scenario's own (`scenario_under_set`).

`robot.scenario` keeps a scenario's ``behaviour:`` as the file gives it, as it keeps
``selection:``: the body does not read the mind's parameters. The selection sections of a set
are read by `selection.load_parameters`; this module reads the other two, so that a named
preset (``--parameters coninx2011-fit``) can carry a whole robot: its drive, camera and speeds
as well as its weights. The layers are, bottom to top: the declared defaults, the parameter
set, the scenario file's own keys, the ``--body`` flag (`robot.scenario_layers.under_settings`,
`robot.scenario_layers.with_drive`).
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any

from behaviours.params import BehaviourParams
from robot.errors import ScenarioError
from robot.param_values import ParameterError
from robot.scenario import Scenario
from robot.scenario_layers import merged, under_settings
from selection.parameters import resolve_parameter_set
from selection.params_io import read_yaml


def behaviour_params(data: Any, source: str) -> BehaviourParams:
    """The behaviours' parameters from a ``behaviour:`` mapping over their declared defaults;
    ScenarioError naming ``source`` and the key otherwise."""
    try:
        return BehaviourParams.from_mapping(data, root="behaviour")
    except ParameterError as err:
        raise ScenarioError(source, err.path, err.detail) from None


def behaviour_of(scenario: Scenario) -> BehaviourParams:
    """The behaviours' parameters of ``scenario``: its ``behaviour:`` over the declared defaults."""
    return behaviour_params(scenario.behaviour, scenario.source)


def scenario_under_set(scenario: Scenario, parameters: str | None = None) -> Scenario:
    """``scenario`` with the ``body:`` and ``behaviour:`` of the parameter set ``parameters``
    (a preset name or a YAML file) under its own; as it is without a set, or for a set
    without them. A bad set raises ParameterError, a bad value in those groups ScenarioError,
    each naming the set's file."""
    if parameters is None:
        return scenario
    path = resolve_parameter_set(parameters)
    data = read_yaml(path)
    out = under_settings(scenario, {"body": data["body"]} if "body" in data else {}, str(path))
    if data.get("behaviour"):
        layer = data["behaviour"]
        behaviour_params(layer, str(path))  # the set's own values, checked alone
        out = replace(out, behaviour=merged(layer, dict(scenario.behaviour)))
    return out
