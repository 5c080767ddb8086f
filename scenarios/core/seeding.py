"""Seeds: one root seed per trial, split into independent named streams; seed lists from text.

``numpy.random.SeedSequence(seed).spawn`` gives statistically independent streams, so
the layout drawn for environment ``seed`` does not depend on how many random numbers
the behaviours use, and model NA and model A share the layout of the same seed.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from robot.errors import quote

from .errors import InputError


@dataclass(frozen=True)
class Streams:
    layout: np.random.Generator
    behaviour: np.random.Generator


def streams(seed: int) -> Streams:
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise ValueError(f"seed must be an integer >= 0 (got {seed!r})")
    layout, behaviour = np.random.SeedSequence(seed).spawn(2)
    return Streams(np.random.default_rng(layout), np.random.default_rng(behaviour))


#: Most environment seeds one command may name.
MAX_SEED_COUNT = 100_000
#: The largest seed a command line takes (numpy's classic 32-bit seed range).
MAX_SEED = 2**32 - 1


def parse_seeds(values: Sequence[str], flag: str = "--seeds") -> list[int]:
    """Seeds from ``["0-49"]``, ``["1000", "1003", "1010-1019"]`` or ``["3,5,7"]``: ranges
    (inclusive) and lists, each seed once, in the order given; InputError otherwise."""
    seeds: list[int] = []
    for value in values:
        for part in str(value).split(","):
            part = part.strip()
            lo, sep, hi = part.partition("-")
            try:
                first, last = (int(lo), int(hi)) if sep else (int(part), int(part))
            except ValueError:
                raise InputError(
                    f"{flag}: {quote(part, 80)} is not a seed (a number >= 0) or a range FIRST-LAST"
                ) from None
            if first < 0 or last < first:
                raise InputError(f"{flag}: {quote(part, 80)} must be FIRST-LAST with 0 <= FIRST <= LAST")
            if last > MAX_SEED:
                raise InputError(f"{flag}: {quote(part, 80)}: a seed is at most {MAX_SEED}")
            if last - first + 1 + len(seeds) > MAX_SEED_COUNT:
                raise InputError(f"{flag}: at most {MAX_SEED_COUNT} seeds")
            seeds.extend(range(first, last + 1))
    unique = list(dict.fromkeys(seeds))
    if not unique:
        raise InputError(f"{flag}: name at least one seed")
    return unique
