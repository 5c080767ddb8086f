"""Selectors by name: ``make_selector("cbg")``, ``make_selector("ite")`` ..."""

from __future__ import annotations

from types import MappingProxyType

from .cbg import CBG
from .gpr import GPR
from .if_then_else import IfThenElse
from .winner_take_all import WTA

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
