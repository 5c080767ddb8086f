"""The ρ laws of the adaptive motivation (Coninx, Guillot & Girard, §2.2): ρ of every channel
from the resources' availabilities.

The ρ of the appetitive actions decreases with the availability of their resource, ρ_Sleep
grows with both, and ρ of ReloadE, ReloadEp and AvoidObstacle stays fixed (the channel table's
kinds, `selection.channels`). Our choices (parameters.yaml, section ``motivation``):

With x_X = a_X / a_ref_X the availability relative to the reference and
  φ(x) the law's form (``law``):

      linear      φ(x) = x − 1                 [the paper's word: "linearly"]
      log         φ(x) = ln(max(x, 1e-3))      (equal steps for equal ratios)
      saturating  φ(x) = tanh(x − 1)           (linear near the reference, bounded by ±1)

      ρ_i = clip(ρ0_i − k_appetitive · φ(x_X), rho_min, rho_max)        i appetitive, of resource X
      ρ_i = clip(ρ0_i + k_sleep · Σ_X φ(x_X), rho_min_sleep, rho_max_sleep)   i rest (Sleep: φ(x_E) + φ(x_Ep))

  and ρ is recomputed whenever a period completes.
"""

from __future__ import annotations

import math

import numpy as np

from .motivation_params import APPETITIVE, LAWS, LOG_FLOOR, REST, MotivationParams


def law_form(law: str, x: float) -> float:
    """φ(x) of the ρ laws for x = a / a_ref (module docstring)."""
    if law == "linear":
        return x - 1.0
    if law == "log":
        return math.log(max(x, LOG_FLOOR))
    if law == "saturating":
        return math.tanh(x - 1.0)
    raise ValueError(f"unknown law {law!r}; allowed: {', '.join(LAWS)}")


def rho_bounds(params: MotivationParams) -> list[tuple[float, float]]:
    """The range each channel's ρ can take under the laws: its group's bounds for the
    channels that adapt, (ρ0, ρ0) for the fixed ones."""
    out = []
    for channel, rho0 in zip(params.channels, params.rho0):
        if channel.kind == APPETITIVE and channel.resource is not None:
            out.append((params.rho_min, params.rho_max))
        elif channel.kind == REST:
            out.append((params.rho_min_sleep, params.rho_max_sleep))
        else:
            out.append((rho0, rho0))
    return out


def rho_laws(params: MotivationParams, *availability: float) -> np.ndarray:
    """ρ of the channels for the availabilities, one per resource of the table in its order
    ((a_E, a_Ep) for the packaged table): the laws above."""
    resources = params.channels.resources
    if len(availability) != len(resources):
        raise ValueError(f"rho_laws needs one availability per resource {list(resources)}, got {len(availability)}")
    rho = np.array(params.rho0, dtype=np.float64)
    phi = {r: law_form(params.law, a / params.reference(r)) for r, a in zip(resources, availability)}
    total = None  # Σ φ in the table's resource order (φ_E + φ_Ep), left to right
    for r in resources:
        total = phi[r] if total is None else total + phi[r]
    for i, channel in enumerate(params.channels):
        if channel.kind == APPETITIVE and channel.resource is not None:
            value = params.rho0[i] - params.k_appetitive * phi[channel.resource]
            rho[i] = min(max(value, params.rho_min), params.rho_max)
        elif channel.kind == REST:
            value = params.rho0[i] + params.k_sleep * (0.0 if total is None else total)
            rho[i] = min(max(value, params.rho_min_sleep), params.rho_max_sleep)
    return rho


def period_availabilities(params: MotivationParams, counts, awake_s) -> list[tuple[float, float]]:
    """What each completed period adds to the moving average, (n_E, n_Ep) per period, as
    ``params.normalise`` says: the counts themselves, or scaled to a period of waking time
    (periods slept through left out). The calibration averages these into a_ref."""
    if params.normalise == "period":
        return [(float(e), float(ep)) for e, ep in counts]
    return [(e * params.period_s / a, ep * params.period_s / a) for (e, ep), a in zip(counts, awake_s) if a > 1e-9]
