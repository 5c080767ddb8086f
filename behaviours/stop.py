"""ReloadE, ReloadEp and Sleep: the body stands still (their effect is on the metabolism)."""

from __future__ import annotations

from robot.percept import Percept

from .command import STOP, Command


def stop(percept: Percept) -> Command:
    return STOP
