"""The Percept: everything the mind may know about the body and its surroundings.

A `Percept` is the only object that crosses from the simulated body (`robot`) to the
mind (`selection`, `behaviours`). It is a plain frozen dataclass of floats and bools so
that the selection package never needs PyBullet, and so that a hand-made Percept is
enough to test a behaviour or a salience.

Conventions (Girard et al. 2008, §5.1 and Appendix B; survival-task.md, Robot):

- Bearings are in radians in the robot frame, positive to the robot's left
  (counter-clockwise), 0 straight ahead; angular widths are in radians.
- ``see_x`` is true when a blob of resource colour X is in the camera image; ``on_x``
  when that blob spans at least the on-resource width (45 degrees by default).
- ``n_e`` / ``n_ep`` count the separate blobs of each colour in this image: the
  adaptive motivation counts resource *appearances* from them.
- ``ranges`` holds the 16 ray readings in metres (``max_range`` when nothing is hit),
  ray k pointing at angle ``2*pi*(k + 0.5)/16`` from straight ahead, counter-clockwise.
  ``sfl`` / ``sfr`` are the front-left and front-right readings used by the saliences
  (the nearest of the two rays within 45 degrees on each side of the heading).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace


@dataclass(frozen=True)
class Percept:
    """One decision cycle's worth of senses and inner state (all plain numbers)."""

    E: float = 1.0
    Ep: float = 0.0
    see_e: bool = False
    see_ep: bool = False
    on_e: bool = False
    on_ep: bool = False
    bearing_e: float = 0.0
    bearing_ep: float = 0.0
    width_e: float = 0.0
    width_ep: float = 0.0
    n_e: int = 0
    n_ep: int = 0
    sfl: float = 5.0
    sfr: float = 5.0
    ranges: tuple[float, ...] = field(default_factory=lambda: (5.0,) * 16)
    max_range: float = 5.0
    time_s: float = 0.0

    def with_state(self, E: float, Ep: float) -> "Percept":
        """The same senses with another inner state (used by tests and the choice test)."""
        return replace(self, E=E, Ep=Ep)
