"""Winner-take-all baseline: the highest salience above a small threshold wins.

The comparison selector of Girard et al. 2003/2008: no dynamics, no persistence of its own.
Efficiency is 1 for the winner and 0 for every other channel; when no salience exceeds the
threshold no channel is active. Ties go to the lowest channel index, deterministically.
"""

from __future__ import annotations

import operator
from dataclasses import dataclass

import numpy as np

from robot.param_spec import param
from robot.param_values import finite_number
from robot.params import Params
from robot.percept import Percept

from .decision import Decision, check_vector

#: Default threshold: a salience must exceed it to win.
WTA_THRESHOLD = 0.01


@dataclass(frozen=True)
class WTAParams(Params):
    """The winner-take-all's one parameter (for a scenario's ``selectors: {wta: ...}``)."""

    group = "wta"

    threshold: float = param(WTA_THRESHOLD, ge=0, le=1000, source="ours", doc="a salience must exceed this to win")


class WTA:
    """``WTA(n_channels=8, threshold=0.01)`` with the common selector interface.

    `feedback` is the previous decision's efficiencies (1 for the last winner, 0 else), so
    that the c_i · FC_i persistence term of the saliences rewards the current winner as the
    FC feedback of the basal ganglia models does.
    """

    name = "wta"

    def __init__(self, n_channels: int = 8, threshold: float = WTA_THRESHOLD) -> None:
        self.n_channels = operator.index(n_channels)
        if self.n_channels < 1:
            raise ValueError(f"n_channels must be >= 1, got {n_channels}")
        self.threshold = finite_number(threshold, "threshold")
        self.reset()

    def reset(self) -> None:
        self._efficiencies = np.zeros(self.n_channels)

    def winner(self, saliences) -> int | None:
        """Index of the winning channel, or None when no salience exceeds the threshold."""
        s = check_vector("saliences", saliences, self.n_channels)
        best = int(np.argmax(s))  # first maximum: ties go to the lowest index
        return best if s[best] > self.threshold else None

    def decide(self, saliences, percept: Percept | None = None, fc_input=None) -> Decision:
        """One-hot decision on the winner (the percept and fc_input are not used)."""
        best = self.winner(saliences)
        efficiencies = np.zeros(self.n_channels)
        if best is not None:
            efficiencies[best] = 1.0
        self._efficiencies = efficiencies
        return Decision(gpi=None, efficiencies=efficiencies, active=efficiencies > 0)

    @property
    def feedback(self) -> np.ndarray:
        """The previous decision's efficiencies (zeros after reset)."""
        return self._efficiencies.copy()
