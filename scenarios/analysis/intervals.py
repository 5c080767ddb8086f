"""95 % intervals for the tables and figures beside the paper (numpy only).

- `wilson`: the Wilson score interval of a share k / n (survivor counts; it stays inside
  [0, 1] and is not empty at k = 0 or k = n, unlike the normal approximation);
- `mean_half_width`: the normal-approximation half-width 1.96 sd / √n of a mean over n
  environments (sd with ddof = 1; 0 for a single value).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

Z95 = 1.959963984540054  # the standard normal's 97.5 % point


def wilson(k: int, n: int, z: float = Z95) -> tuple[float, float]:
    """The Wilson score interval of the share ``k / n`` (NaN, NaN for n = 0)."""
    if n == 0:
        return (math.nan, math.nan)
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return max(0.0, centre - half), min(1.0, centre + half)


def mean_half_width(values: Sequence[float], z: float = Z95) -> float:
    """``z`` sd / √n of ``values`` (the half-width of the mean's 95 % interval); 0 for fewer than two."""
    v = np.asarray(values, float)
    return float(z * v.std(ddof=1) / math.sqrt(len(v))) if len(v) > 1 else 0.0
