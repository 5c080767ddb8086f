"""Selectors by name: ``make_selector("cbg")``, ``make_selector("ite")`` ...; their parameters
from a mapping (`selector_settings`, for a scenario's ``selectors:`` key)."""

from __future__ import annotations

from collections.abc import Mapping
from types import MappingProxyType
from typing import Any

from robot.param_values import ParameterError, described

from .basal_ganglia import BasalGangliaModel
from .cbg import CBG
from .gpr import GPR
from .if_then_else import IfThenElse, IfThenElseParams
from .winner_take_all import WTA, WTAParams

#: Every selector class by its name.
SELECTORS = MappingProxyType({cls.name: cls for cls in (CBG, GPR, WTA, IfThenElse)})


def make_selector(name: str, n_channels: int = 8, **params):
    """A new selector `name` (one of `SELECTORS`) with N channels and its own keyword parameters.

    cbg/gpr take config=, params=, dt= (the Euler step, default the params' 1 ms),
    steps_per_decision=, jit=; wta takes threshold=; ite takes params= or single thresholds. Unknown names or keywords raise ValueError.
    """
    if name not in SELECTORS:
        raise ValueError(f"unknown selector {name!r}; allowed: {sorted(SELECTORS)}")
    try:
        return SELECTORS[name](n_channels, **params)
    except TypeError as exc:
        raise ValueError(f"bad parameters for selector {name!r}: {exc}") from None


def selector_settings(name: str, overrides: Mapping[str, Any] | None) -> dict[str, Any]:
    """The keyword arguments of `make_selector` for selector ``name`` from a mapping of its
    parameters (None or {}: the defaults, i.e. no keyword). For the basal ganglia models the
    mapping may name a configuration (``config: paper``, `CBG_CONFIGURATIONS`) and change any
    of its `CBGParams` / `GPRParams` values; for ``ite`` the `IfThenElseParams` thresholds;
    for ``wta`` its ``threshold``. Unknown keys or bad values: ParameterError naming
    ``NAME.KEY`` and what is allowed."""
    if name not in SELECTORS:
        raise ParameterError(f"unknown selector; allowed: {', '.join(sorted(SELECTORS))}", name)
    if not overrides:
        return {}
    if not isinstance(overrides, Mapping):
        raise ParameterError(f"must be a mapping of {name}'s parameters, got {described(overrides)}", name)
    cls = SELECTORS[name]
    if issubclass(cls, BasalGangliaModel):
        changes = dict(overrides)
        if "dt" in changes:
            raise ParameterError("is the loop's clock: set body.clocks.cbg_dt in the scenario instead", "dt", name)
        config = changes.pop("config", None)
        if config is not None and config not in cls.configurations:
            raise ParameterError(f"unknown configuration; allowed: {', '.join(cls.configurations)}", "config", name)
        base = cls.configurations[config] if config is not None else next(iter(cls.configurations.values()))
        return {"params": type(base).from_mapping(changes, base=base, root=name)}
    if cls is IfThenElse:
        return {"params": IfThenElseParams.from_mapping(overrides, root=name)}
    return {"threshold": WTAParams.from_mapping(overrides, root=name).threshold}
