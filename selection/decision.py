"""What a selector hands the robot loop each decision cycle, and the selector interface.

Every selector (CBG, GPR, WTA, if-then-else) is used the same way by the robot loop:

    sel.reset()
    decision = sel.decide(saliences, percept)   # once per 100 ms decision cycle
    persistence = sel.feedback                  # the FC_i of the c_i·FC_i salience term

A `Decision` carries the GPi output (None for selectors without one), the efficiency of
every channel in [0, 1] (Girard et al. 2008, Eq. 17, for the basal ganglia models) and the
set of active channels.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np

from robot.percept import Percept


def _frozen_copy(values, dtype) -> np.ndarray:
    array = np.array(values, dtype=dtype, copy=True)
    array.setflags(write=False)
    return array


@dataclass(frozen=True, eq=False)
class Decision:
    """One cycle's selection: read-only arrays, one entry per channel.

    gpi: GPi/SNr output (inhibition) per channel, or None (WTA, if-then-else).
    efficiencies: how much each channel is disinhibited, in [0, 1].
    active: which channels are selected (several may be at once for the BG models).
    """

    gpi: np.ndarray | None
    efficiencies: np.ndarray
    active: np.ndarray

    def __post_init__(self) -> None:
        efficiencies = _frozen_copy(self.efficiencies, np.float64)
        active = _frozen_copy(self.active, np.bool_)
        if efficiencies.ndim != 1 or active.shape != efficiencies.shape:
            raise ValueError(
                f"Decision: efficiencies {efficiencies.shape} and active {active.shape} must be "
                "1-D arrays of the same length"
            )
        if not np.all((efficiencies >= 0.0) & (efficiencies <= 1.0)):
            raise ValueError(f"Decision: efficiencies must lie in [0, 1], got {efficiencies}")
        object.__setattr__(self, "efficiencies", efficiencies)
        object.__setattr__(self, "active", active)
        if self.gpi is not None:
            gpi = _frozen_copy(self.gpi, np.float64)
            if gpi.shape != efficiencies.shape:
                raise ValueError(f"Decision: gpi {gpi.shape} and efficiencies {efficiencies.shape} differ in shape")
            object.__setattr__(self, "gpi", gpi)


def trusted_decision(gpi: np.ndarray | None, efficiencies: np.ndarray, active: np.ndarray) -> Decision:
    """A `Decision` from fresh arrays that are valid by construction (the selectors' own
    readouts), made read-only in place: no copies and no checks on the 100 ms hot path."""
    decision = object.__new__(Decision)
    if gpi is not None:
        gpi.setflags(write=False)
    efficiencies.setflags(write=False)
    active.setflags(write=False)
    # The frozen dataclass's fields, set as its own __post_init__ would (object.__setattr__), at once.
    decision.__dict__.update(gpi=gpi, efficiencies=efficiencies, active=active)
    return decision


@runtime_checkable
class Selector(Protocol):
    """The interface the robot loop relies on (see the module docstring)."""

    n_channels: int

    def reset(self) -> None: ...

    def decide(self, saliences: np.ndarray, percept: Percept, fc_input: np.ndarray | None = None) -> Decision: ...

    @property
    def feedback(self) -> np.ndarray: ...


def check_vector(name: str, values, n_channels: int) -> np.ndarray:
    """`values` as a contiguous float64 vector of length `n_channels`, all finite; else ValueError."""
    try:
        array = np.ascontiguousarray(values, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be a vector of {n_channels} numbers: {exc}") from None
    if array.shape != (n_channels,):
        raise ValueError(f"{name} must have shape ({n_channels},), got {array.shape}")
    if not np.isfinite(array).all():
        raise ValueError(f"{name} must be finite (no NaN or inf), got {array}")
    return array
