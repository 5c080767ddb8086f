"""A parameter set's robot settings: the ``body:`` and ``behaviour:`` a set may hold beside the
selection's sections (`selection.parameters.ROBOT_SECTIONS`), laid under a scenario's own.

The selection sections of a set are read by `selection.load_parameters`; this module reads the
other two, so that a named preset (``--parameters coninx2011-fit``) can carry a whole robot:
its drive, camera and speeds as well as its weights. The layers are, bottom to top: the
declared defaults, the parameter set, the scenario file's own keys, the ``--body`` flag
(`robot.scenario.under_settings`, `robot.scenario.with_drive`).
"""

from __future__ import annotations

from robot.scenario import Scenario, under_settings
from selection.parameters import ROBOT_SECTIONS, resolve_parameter_set
from selection.params_io import read_yaml


def scenario_under_set(scenario: Scenario, parameters: str | None = None) -> Scenario:
    """``scenario`` with the ``body:`` and ``behaviour:`` of the parameter set ``parameters``
    (a preset name or a YAML file) under its own; as it is without a set, or for a set
    without them. A bad set raises ParameterError, a bad value in those groups ScenarioError,
    each naming the set's file."""
    if parameters is None:
        return scenario
    path = resolve_parameter_set(parameters)
    data = read_yaml(path)
    return under_settings(scenario, {k: data[k] for k in ROBOT_SECTIONS if k in data}, str(path))
