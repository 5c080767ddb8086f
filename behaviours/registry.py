"""The behaviours by the name a channel table's ``behaviour`` column gives.

Each entry makes the wheel-command function of one channel, ``make(channel, shared) ->
Callable[[Percept], Command]``, where ``shared`` holds the states every channel of that
behaviour shares (`Shared`): one `Wander` for all wander channels (WanderE and WanderEp get
the same command in the same cycle, and the random stream is drawn once per cycle), one
`Avoid` for the avoidance channels. Approach aims at the channel's resource; stop stands
still (consumption and rest act on the metabolism, not the wheels).

The names are `selection.channels.BEHAVIOURS` (a test keeps the two equal); this package does
not import the selection package.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from robot.percept import Percept

from .approach import approach
from .avoid import Avoid
from .command import Command
from .params import BehaviourParams
from .stop import stop
from .wander import Wander


@dataclass(frozen=True)
class Shared:
    """The behaviour states shared by the channels of one repertoire."""

    params: BehaviourParams
    wander: Wander
    avoid: Avoid


def _approach(channel: Any, shared: Shared) -> Callable[[Percept], Command]:
    target, p = channel.resource, shared.params
    return lambda percept: approach(percept, target, p)


#: behaviour name -> make(channel, shared).
BEHAVIOURS: dict[str, Callable[[Any, Shared], Callable[[Percept], Command]]] = {
    "wander": lambda channel, shared: shared.wander,
    "approach": _approach,
    "avoid": lambda channel, shared: shared.avoid,
    "stop": lambda channel, shared: stop,
}
