"""The one clipping rule of every model unit, with subnormal numbers flushed to zero.

``clip(v, u)`` is min(max(v, 0), u), except that a value below ``TINY`` (1e-200) becomes
exactly 0. Without that, the state of a unit whose input stays at zero decays
geometrically (x <- (1 - dt/tau) x) into the subnormal range (below about 2.2e-308)
after some minutes of simulated time, and subnormal arithmetic is slow on x86: a 100-step
CBG cycle went from about 4 us to 34 us once some channels had been silent long enough.
No value below 1e-200 can matter to a rate model whose outputs are read to 1e-9.
"""

from __future__ import annotations

from .jit import kernel

TINY = 1e-200


@kernel
def clip(v, u):
    if v < TINY:
        return 0.0
    if v > u:
        return u
    return v


@kernel
def flush(v):
    """``v``, or exactly 0 when |v| < TINY (for unclipped activations such as the GPR's)."""
    if -TINY < v < TINY:
        return 0.0
    return v
