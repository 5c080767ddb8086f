"""Selectors defined outside the package, as a user would write them (tests/test_plugin_selectors.py)."""

import numpy as np

from selection import Decision

__version__ = "1.2.3"


class Greedy:
    """The manual's example (docs/guides/selectors.md): the highest salience wins, and keeps a little of its lead."""

    def __init__(self, n_channels):
        self.n = n_channels
        self.reset()

    def reset(self):
        self.last = np.zeros(self.n)

    @property
    def feedback(self):
        return self.last

    def decide(self, saliences, percept, fc_input=None):
        winner = int(np.argmax(saliences))
        self.last = np.eye(self.n)[winner] * (saliences[winner] > 0)
        return Decision(None, self.last, self.last > 0)


class WrongShape(Greedy):
    def decide(self, saliences, percept, fc_input=None):
        return Decision(None, np.ones(self.n + 1), np.ones(self.n + 1, dtype=bool))


class ReturnsNaN(Greedy):
    def decide(self, saliences, percept, fc_input=None):
        e = np.full(self.n, np.nan)
        return Decision(None, e, np.zeros(self.n, dtype=bool))


class Raises(Greedy):
    def decide(self, saliences, percept, fc_input=None):
        raise RuntimeError("the model's own bug")


class NotASelector:
    pass


class Scribbler(Greedy):
    """Greedy's decisions, then it writes into everything it was handed (issue 18, item 10)."""

    def decide(self, saliences, percept, fc_input=None):
        decision = super().decide(saliences, percept, fc_input)
        saliences[:] = 0.123
        if fc_input is not None:
            fc_input[:] = 0.5
        percept.views.clear()
        return decision


class KeepsItsKeywords(Greedy):
    """Appends to the list it is given as a keyword (a scenario's ``selectors:`` value)."""

    def __init__(self, n_channels, weights=()):
        super().__init__(n_channels)
        weights.append(99)


class AltersItsDecision(Greedy):
    """A Decision changed after its checks ran: 11 active flags for 8 channels."""

    def decide(self, saliences, percept, fc_input=None):
        decision = super().decide(saliences, percept, fc_input)
        object.__setattr__(decision, "active", np.ones(self.n + 3, dtype=bool))
        return decision


class UncheckedNaN(Greedy):
    """NaN efficiencies through the unchecked constructor of the built-in selectors."""

    def decide(self, saliences, percept, fc_input=None):
        from selection.decision import trusted_decision

        return trusted_decision(None, np.full(self.n, np.nan), np.zeros(self.n, dtype=bool))


class ShortGPi(Greedy):
    def decide(self, saliences, percept, fc_input=None):
        from selection.decision import trusted_decision

        return trusted_decision(np.zeros(3), np.zeros(self.n), np.zeros(self.n, dtype=bool))


class InitRaises(Greedy):
    def __init__(self, n_channels):
        raise RuntimeError("cannot build\nmy model")
