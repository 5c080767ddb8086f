"""How a selector selected, from a trial's recorded signals (numpy only: no simulator).

Per trial, from the recorder's ``effect`` (the channel that took effect each cycle, -1 for
none), ``efficiencies`` and ``gpi``:

- ``switches_per_min``: changes of the channel that took effect ("none" counts as a state)
  per minute of recorded time;
- ``consumptive_bouts`` / ``short_consumptive_bouts``: maximal runs of cycles in which one
  consumptive channel (ReloadE, ReloadEp) took effect, and those shorter than
  `SHORT_BOUT_S` (0.5 s): the dithering of Girard et al. 2008, Figs. 7-8;
- ``winner_efficiency``: the mean, over the cycles in which a channel took effect, of that
  channel's efficiency e_w = max(0, 1 − GPi_w / rest) (Girard et al. 2008, Eq. 17);
- ``distortion``: the mean over the same cycles of the largest efficiency among the other
  channels divided by e_w (0: a clean selection, 1: a competitor as disinhibited as the
  winner). This is our reading: 2008's Eqs. 18-19 are not in the specification we work
  from (../shared/spec/cbg.md prints Eq. 17 only); we report the competitor's relative
  disinhibition, the quantity those equations are about.

Selectors without a GPi (winner-take-all, the if-then-else rule) have no efficiency and no
distortion to speak of: both are reported as 0.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

#: A consumptive bout shorter than this is dithering (s).
SHORT_BOUT_S = 0.5


def runs(values: np.ndarray) -> list[tuple[int, int, int]]:
    """(value, start, length) of every maximal run of equal values."""
    if values.size == 0:
        return []
    edges = np.flatnonzero(np.diff(values)) + 1
    starts = np.concatenate(([0], edges))
    lengths = np.diff(np.concatenate((starts, [values.size])))
    return [(int(values[s]), int(s), int(n)) for s, n in zip(starts, lengths)]


def selection_stats(
    effect: np.ndarray, efficiencies: np.ndarray, gpi: np.ndarray | None, consumptive: Sequence[int], dt: float
) -> dict[str, float | int]:
    """The module docstring's statistics of one trial (``effect``: int per cycle, -1 for none;
    ``efficiencies``: cycles x channels; ``gpi``: the same, or None / all NaN for a selector
    without one; ``consumptive``: the indices of the consumptive channels; ``dt``: s per cycle)."""
    effect = np.asarray(effect, dtype=np.int64)
    n = effect.size
    minutes = n * dt / 60.0
    switches = int(np.count_nonzero(np.diff(effect))) if n > 1 else 0
    bouts = [length for value, _, length in runs(effect) if value in set(consumptive)]
    short = sum(1 for length in bouts if length * dt < SHORT_BOUT_S - 1e-9)
    has_gpi = gpi is not None and np.size(gpi) > 0 and bool(np.isfinite(gpi).any())
    winner_e = distortion = 0.0
    chosen = np.flatnonzero(effect >= 0)
    if has_gpi and chosen.size:
        e = np.asarray(efficiencies, dtype=np.float64)[chosen]
        w = effect[chosen]
        e_w = e[np.arange(chosen.size), w]
        others = e.copy()
        others[np.arange(chosen.size), w] = -np.inf
        competitor = others.max(axis=1) if e.shape[1] > 1 else np.zeros(chosen.size)
        winner_e = float(e_w.mean())
        positive = e_w > 0
        distortion = float(np.mean(np.clip(competitor[positive] / e_w[positive], 0.0, None))) if positive.any() else 0.0
    return {
        "switches_per_min": switches / minutes if minutes > 0 else 0.0,
        "consumptive_bouts": len(bouts),
        "short_consumptive_bouts": short,
        "winner_efficiency": winner_e,
        "distortion": distortion,
    }
