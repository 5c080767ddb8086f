"""The channels of a channel table mapped onto their behaviours (`behaviours.registry`).

Channel names and behaviours come from the table (`selection.channels.ChannelTable`, or
anything iterable of rows with ``name``, ``behaviour`` and ``resource``); this package does
not import the selection package. Movement channels (the table's appetitive and avoidance
kinds) produce wheel commands that the arbitration blends; the consumptive and rest
channels drive ``stop``.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from robot.percept import Percept

from .avoid import Avoid
from .command import Command
from .params import BehaviourParams
from .registry import BEHAVIOURS, Shared
from .wander import Wander


class Repertoire:
    """One wander state shared by every wander channel, one avoidance state, and the stateless
    behaviours, for the channels of ``channels`` (e.g. ``selection.channels.DEFAULT_CHANNELS``)."""

    def __init__(
        self, rng: np.random.Generator, params: BehaviourParams | None = None, dt: float = 0.1, *, channels: Any
    ):
        self.params = p = params or BehaviourParams()
        self.channels = channels
        self.wander = Wander(rng, p, dt)
        self.avoid = Avoid(p, dt)
        shared = Shared(p, self.wander, self.avoid)
        #: the behaviour of each channel, in channel order
        self.by_index: tuple[Callable[[Percept], Command], ...] = tuple(
            BEHAVIOURS[c.behaviour](c, shared) for c in channels
        )
        self._by_action = dict(zip((c.name for c in channels), self.by_index))

    @property
    def actions(self) -> tuple[str, ...]:
        return tuple(self._by_action)

    def command(self, action: str, percept: Percept) -> Command:
        try:
            behaviour = self._by_action[action]
        except KeyError:
            raise ValueError(f"unknown action {action!r}; allowed: {', '.join(self._by_action)}") from None
        return behaviour(percept)
