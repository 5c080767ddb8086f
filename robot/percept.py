"""The Percept: everything the mind may know about the body and its surroundings.

A `Percept` is the only object that crosses from the simulated body (`robot`) to the
mind (`selection`, `behaviours`). It is a plain frozen dataclass of floats, bools and
per-resource views so that the selection package never needs PyBullet, and so that a
hand-made Percept is enough to test a behaviour or a salience.

Conventions (Girard et al. 2008, §5.1 and Appendix B; survival-task.md, Robot):

- ``views`` maps each resource type (the keys of the vision's colour bands, "E" and "Ep"
  in the survival task; the channel table's resources) to a `ResourceView`; a resource
  absent from it is not seen (`Percept.view` returns `NOT_SEEN`). Build it once and do
  not mutate it.
- In a view, ``seen`` is true when a blob of that resource's colour is in the camera
  image; ``on`` when that blob spans at least the on-resource width (45 degrees by
  default); ``bearing`` and ``width`` are those of the widest blob (0 when not seen);
  ``count`` is the number of separate blobs of that colour in this image (the adaptive
  motivation counts resource *appearances* from it).
- Bearings are in radians in the robot frame, positive to the robot's left
  (counter-clockwise), 0 straight ahead; angular widths are in radians.
- ``ranges`` holds the 16 ray readings in metres (``max_range`` when nothing is hit),
  ray k pointing at angle ``2*pi*(k + 0.5)/16`` from straight ahead, counter-clockwise.
  ``sfl`` / ``sfr`` are the front-left and front-right readings used by the saliences
  (the nearest of the two rays within 45 degrees on each side of the heading).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from typing import NamedTuple


class ResourceView(NamedTuple):
    """What the camera shows of one resource type in one image."""

    seen: bool = False
    on: bool = False
    bearing: float = 0.0  # rad, + is left, of the widest blob
    width: float = 0.0  # rad, of the widest blob
    count: int = 0  # separate blobs of that colour


#: The view of a resource that is not in the image.
NOT_SEEN = ResourceView()


@dataclass(frozen=True)
class Percept:
    """One decision cycle's worth of senses and inner state (all plain numbers)."""

    E: float = 1.0
    Ep: float = 0.0
    views: Mapping[str, ResourceView] = field(default_factory=dict)
    sfl: float = 5.0
    sfr: float = 5.0
    ranges: tuple[float, ...] = field(default_factory=lambda: (5.0,) * 16)
    max_range: float = 5.0
    time_s: float = 0.0

    def view(self, resource: str) -> ResourceView:
        """The view of resource type ``resource`` (`NOT_SEEN` if absent)."""
        return self.views.get(resource, NOT_SEEN)

    def see(self, resource: str) -> bool:
        """A blob of that resource's colour is in the image."""
        return self.views.get(resource, NOT_SEEN).seen

    def on(self, resource: str) -> bool:
        """The robot is on a resource of that type (its blob spans the on-resource width)."""
        return self.views.get(resource, NOT_SEEN).on

    def with_state(self, E: float, Ep: float) -> Percept:
        """The same senses with another inner state (used by tests and the choice test)."""
        return replace(self, E=E, Ep=Ep)
