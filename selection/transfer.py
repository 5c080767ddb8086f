"""Transfer functions of the salience computation: the sigmoid f and Konidaris' g(s, ρ).

Coninx, Guillot & Girard, Eq. 1: salience_i = w_i · f(s_i) + p_i, where f is a sigmoid;
the adaptive model replaces f by the family (their Fig. 2, after Konidaris & Barto)

    g(s, ρ) = 1 − (1 − s)^tan(ρπ/2),   s in [0, 1], ρ in (0, 1).

g(s, 0.5) = s (tan(π/4) = 1: no bias); ρ > 0.5 puts g above the diagonal (the drive is
overstressed), ρ < 0.5 below it (understressed); g(0, ρ) = 0 and g(1, ρ) = 1 for every ρ.

f is the steep sigmoid with which Girard et al. 2008 (Appendix B) wrapped some s_i, as
survival-task.md reports it: f(x) = tanh(2 · 4x) = tanh(8x), i.e. f(x) = tanh(gain · x)
with gain 8. It is kept for comparison with the 2008 saliences; the default saliences use g.

Every transcendental here is a scalar `math` call, never a NumPy ufunc: NumPy dispatches
``tan``, ``power`` and ``tanh`` to CPU-specific SIMD kernels (SVML on AVX-512, its own FMA3
``tanh``) whose last bits differ from machine to machine, and a trial is chaotic enough for
one bit to part two trajectories. `math` calls the C library, whose choice of variant the
simulator's processes fix (`scenarios.core.portable`).
"""

from __future__ import annotations

import math

import numpy as np

#: Slope of 2008's sigmoid at 0: tanh(2 · 4x).
F_GAIN_2008 = 8.0


def f(x, gain: float = F_GAIN_2008):
    """The 2008 sigmoid f(x) = tanh(gain · x); scalar in, float out; array in, array out."""
    if not math.isfinite(gain) or gain <= 0:
        raise ValueError(f"f: gain must be a finite number > 0, got {gain!r}")
    values = np.asarray(x, dtype=np.float64)
    if np.isnan(values).any():
        raise ValueError(f"f: x must not be NaN, got {x!r}")
    result = tanh_each(gain * values)
    return float(result) if result.ndim == 0 else result


def tanh_each(values: np.ndarray) -> np.ndarray:
    """tanh of every element (float64), by `math.tanh` (see the module's note on NumPy's ufuncs)."""
    values = np.asarray(values, dtype=np.float64)
    return np.array(list(map(math.tanh, values.ravel().tolist())), np.float64).reshape(values.shape)


_HALF_PI = math.pi / 2.0


def g_exponent(rho):
    """tan(ρπ/2), the exponent of g, element by element (float64 array out, even for a scalar in);
    no domain check (see `g`)."""
    rho = np.asarray(rho, dtype=np.float64)
    tan = math.tan
    return np.array([tan(r * _HALF_PI) for r in rho.ravel().tolist()], np.float64).reshape(rho.shape)


def g_unchecked(s, exponent):
    """1 − (1 − s)^exponent element by element (float64, broadcasting s against the exponent),
    for callers that already hold valid s and tan(ρπ/2)."""
    s, exponent = np.broadcast_arrays(np.asarray(s, dtype=np.float64), np.asarray(exponent, dtype=np.float64))
    pow_ = math.pow
    return np.array(
        [1.0 - pow_(1.0 - si, e) for si, e in zip(s.ravel().tolist(), exponent.ravel().tolist())], np.float64
    ).reshape(s.shape)


def g(s, rho):
    """g(s, ρ) = 1 − (1 − s)^tan(ρπ/2) (Coninx et al., Fig. 2), broadcasting over arrays.

    Raises ValueError unless every s is in [0, 1] and every ρ in the open interval (0, 1)
    (NaN included). Two scalars give a float; otherwise an array.
    """
    s_values = np.asarray(s, dtype=np.float64)
    rho_values = np.asarray(rho, dtype=np.float64)
    if not np.all((s_values >= 0.0) & (s_values <= 1.0)):
        raise ValueError(f"g: s must lie in [0, 1] (no NaN), got {s!r}")
    if not np.all((rho_values > 0.0) & (rho_values < 1.0)):
        raise ValueError(f"g: rho must lie in the open interval (0, 1) (no NaN), got {rho!r}")
    result = g_unchecked(s_values, g_exponent(rho_values))
    return float(result) if result.ndim == 0 else result
