"""The wheel command every behaviour returns: forward speed and turn rate."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Command:
    v: float = 0.0  # m/s, forward positive
    omega: float = 0.0  # rad/s, left (counter-clockwise) positive

    def scaled(self, k: float) -> Command:
        return Command(self.v * k, self.omega * k)

    def __add__(self, other: Command) -> Command:
        return Command(self.v + other.v, self.omega + other.omega)


STOP = Command(0.0, 0.0)
