"""Seeds: one root seed per trial, split into independent named streams.

``numpy.random.SeedSequence(seed).spawn`` gives statistically independent streams, so
the layout drawn for environment ``seed`` does not depend on how many random numbers
the behaviours use, and model NA and model A share the layout of the same seed.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Streams:
    layout: np.random.Generator
    behaviour: np.random.Generator


def streams(seed: int) -> Streams:
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise ValueError(f"seed must be an integer >= 0 (got {seed!r})")
    layout, behaviour = np.random.SeedSequence(seed).spawn(2)
    return Streams(np.random.default_rng(layout), np.random.default_rng(behaviour))
