"""Adaptive motivation: resource availabilities from sightings, and the linear ρ laws.

Coninx, Guillot & Girard, §2.2: "On each period of 25 seconds, we count the number of times
each type of resource appears in its field of view. A moving average of the last counts is
then used as a measure of the availability of each resource a_Ep and a_E." The ρ of the
appetitive actions decreases linearly with the availability of their resource, ρ_Sleep
grows linearly with both, and ρ of ReloadE, ReloadEp and AvoidObstacle stays fixed.

Our choices (all in parameters.yaml, section ``motivation``):

- what is counted (``count``): ``appearances`` (default) adds max(n_t − n_(t−1), 0) each
  decision cycle, n_t being the number of blobs of that colour in this frame, i.e. the
  rising edges of the blob count (n before the first observation is 0); ``frames`` adds 1
  for each cycle in which the colour is seen;
- a_X is the mean count over the last ``window_periods`` completed periods (fewer at the
  start); before the first period completes a_X equals the reference a_ref_X;
- the laws, with r_X = a_X / a_ref_X − 1 the relative change of availability:

      ρ_WanderX = ρ_ApproachX = clip(ρ0 − k_appetitive · r_X, ρ_min, ρ_max)
      ρ_Sleep = clip(ρ0_Sleep + k_sleep · (r_E + r_Ep), ρ_min, ρ_max)

  and ρ is recomputed whenever a period completes.

Model NA is ``AdaptiveMotivation(adaptive=False)``: ρ stays at its initial values while the
availabilities are still measured. Everything is deterministic.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass
from typing import Mapping, Optional

import numpy as np

from robot.percept import Percept

from .actions import ACTIONS, N_ACTIONS, Action
from .params_io import ParameterError, SectionParams, bounded_number, finite_number, quote

#: Allowed values of `MotivationParams.count`.
COUNT_MODES = ("appearances", "frames")
#: The channels whose ρ the adaptation moves, per resource.
APPETITIVE = {"E": (Action.WanderE, Action.ApproachE), "Ep": (Action.WanderEp, Action.ApproachEp)}
#: The channels whose ρ never moves (seed §2.2).
FIXED = (Action.ReloadE, Action.ReloadEp, Action.AvoidObstacle)
RESOURCES = ("E", "Ep")
STATE_VERSION = 1
#: Shortest `period_s`: one decision cycle (the default ``robot.clocks.Clocks().decision_dt``,
#: 0.1 s; a test keeps the two equal). A shorter period would close several periods per
#: `observe` call (and a tiny one would loop almost without end).
MIN_PERIOD_S = 0.1
#: Longest `period_s`: 24 h, the longest trial a scenario may ask for (robot.scenario.MAX_DURATION_S).
MAX_PERIOD_S = 86_400.0
#: Longest moving-average window, in periods.
MAX_WINDOW_PERIODS = 10_000
#: Range of the reference availabilities a_ref_E, a_ref_Ep (mean sightings per period): below
#: the minimum a / a_ref could overflow to inf (and 0 · inf is NaN in the ρ laws).
A_REF_RANGE = (1e-6, 1e6)


@dataclass(frozen=True)
class MotivationParams(SectionParams):
    """The ``motivation`` section of parameters.yaml (see the module docstring).

    Checked on construction: rho0 holds one finite number per channel within
    [rho_min, rho_max], with 0 < rho_min < rho_max < 1; period_s in [`MIN_PERIOD_S`,
    `MAX_PERIOD_S`]; window_periods an integer in [1, `MAX_WINDOW_PERIODS`]; count one of
    `COUNT_MODES`; a_ref_E and a_ref_Ep in `A_REF_RANGE`; k_appetitive and k_sleep finite
    and >= 0.
    """

    section = "motivation"
    per_channel = frozenset({"rho0"})

    rho0: tuple
    period_s: float
    window_periods: int
    count: str
    a_ref_E: float
    a_ref_Ep: float
    k_appetitive: float
    k_sleep: float
    rho_min: float
    rho_max: float

    def __post_init__(self) -> None:
        for key in ("period_s", "a_ref_E", "a_ref_Ep", "k_appetitive", "k_sleep", "rho_min", "rho_max"):
            finite_number(self.section, key, getattr(self, key))
        if not isinstance(self.rho0, (tuple, list)) or len(self.rho0) != N_ACTIONS:
            shown = len(self.rho0) if isinstance(self.rho0, (tuple, list)) else quote(self.rho0)
            raise ParameterError(f"motivation.rho0 must hold {N_ACTIONS} values, got {shown}")
        rho0 = tuple(finite_number(self.section, f"rho0.{name}", v) for name, v in zip(ACTIONS, self.rho0))
        object.__setattr__(self, "rho0", rho0)
        if self.period_s <= 0:
            raise ParameterError(f"motivation.period_s must be > 0, got {quote(self.period_s)}")
        bounded_number(self.section, "period_s", self.period_s, MIN_PERIOD_S, MAX_PERIOD_S)
        if (isinstance(self.window_periods, bool) or not isinstance(self.window_periods, int)
                or not 1 <= self.window_periods <= MAX_WINDOW_PERIODS):
            raise ParameterError(f"motivation.window_periods must be an integer >= 1 and <= {MAX_WINDOW_PERIODS}, "
                                 f"got {quote(self.window_periods)}")
        if not isinstance(self.count, str) or self.count not in COUNT_MODES:
            raise ParameterError(f"motivation.count must be one of {list(COUNT_MODES)}, got {quote(self.count)}")
        if self.a_ref_E <= 0 or self.a_ref_Ep <= 0:
            raise ParameterError(f"motivation.a_ref_E and a_ref_Ep must be > 0, got {self.a_ref_E!r}, {self.a_ref_Ep!r}")
        for key in ("a_ref_E", "a_ref_Ep"):
            bounded_number(self.section, key, getattr(self, key), *A_REF_RANGE)
        if self.k_appetitive < 0 or self.k_sleep < 0:
            raise ParameterError("motivation.k_appetitive and k_sleep must be >= 0 (the seed fixes the directions)")
        if not 0.0 < self.rho_min < self.rho_max < 1.0:
            raise ParameterError(
                f"motivation needs 0 < rho_min < rho_max < 1, got rho_min={self.rho_min!r}, rho_max={self.rho_max!r}"
            )
        outside = [name for name, v in zip(ACTIONS, rho0) if not self.rho_min <= v <= self.rho_max]
        if outside:
            raise ParameterError(
                f"motivation.rho0 of {outside} lies outside [rho_min, rho_max] = [{self.rho_min}, {self.rho_max}]"
            )

    def reference(self, resource: str) -> float:
        """a_ref_E or a_ref_Ep."""
        return self.a_ref_E if resource == "E" else self.a_ref_Ep


def rho_laws(params: MotivationParams, a_E: float, a_Ep: float) -> np.ndarray:
    """ρ of the eight channels for the availabilities (a_E, a_Ep): the linear laws above."""
    rho = np.array(params.rho0, dtype=np.float64)
    relative = {"E": a_E / params.a_ref_E - 1.0, "Ep": a_Ep / params.a_ref_Ep - 1.0}
    for resource, channels in APPETITIVE.items():
        for channel in channels:
            rho[channel] = params.rho0[channel] - params.k_appetitive * relative[resource]
    rho[Action.Sleep] = params.rho0[Action.Sleep] + params.k_sleep * (relative["E"] + relative["Ep"])
    moving = [c for c in range(N_ACTIONS) if c not in FIXED]
    rho[moving] = np.clip(rho[moving], params.rho_min, params.rho_max)
    return rho


class AdaptiveMotivation:
    """Availabilities of E and Ep resources and the ρ_i they imply.

    ``m = AdaptiveMotivation(params, adaptive=True)``; once per decision cycle
    ``m.observe(percept, dt=0.1)``; read ``m.rho`` (8 values) and ``m.availability``
    (a_E, a_Ep). ``adaptive=False`` is model NA (ρ frozen at rho0). `set_rho` sets (and by
    default freezes) ρ, as the choice test does after an exposure run; `export_state` /
    `import_state` move the whole state as plain JSON-able data.
    """

    def __init__(self, params: Optional[MotivationParams] = None, adaptive: bool = True) -> None:
        self.params = MotivationParams.default() if params is None else params
        self._initial_adaptive = bool(adaptive)
        self.reset()

    def reset(self) -> None:
        """Back to the start: ρ = rho0, no sightings, availabilities at the references."""
        self.adaptive = self._initial_adaptive
        self._rho = np.array(self.params.rho0, dtype=np.float64)
        self._elapsed = 0.0
        self._periods = 0
        self._counts = {r: 0 for r in RESOURCES}
        self._previous_blobs = {r: 0 for r in RESOURCES}
        self._history = {r: deque(maxlen=self.params.window_periods) for r in RESOURCES}
        #: every completed period's sighting counts, (n_E, n_Ep), for calibration and reports
        self.period_counts: list[tuple[int, int]] = []

    # -- observation -------------------------------------------------------------------------
    def observe(self, percept: Percept, dt: float = 0.1) -> None:
        """Count this cycle's sightings; close the period when `period_s` has elapsed."""
        if not (isinstance(dt, (int, float)) and math.isfinite(dt) and dt > 0):
            raise ValueError(f"dt must be a finite number of seconds > 0, got {dt!r}")
        blobs = {"E": percept.n_e, "Ep": percept.n_ep}
        seen = {"E": percept.see_e, "Ep": percept.see_ep}
        for r in RESOURCES:
            if blobs[r] < 0:
                raise ValueError(f"percept blob count of {r} must be >= 0, got {blobs[r]!r}")
            if self.params.count == "appearances":
                self._counts[r] += max(int(blobs[r]) - self._previous_blobs[r], 0)
            else:
                self._counts[r] += int(bool(seen[r]))
            self._previous_blobs[r] = int(blobs[r])
        self._elapsed += dt
        period = self.params.period_s
        while self._elapsed >= period * (1.0 - 1e-9):
            self._elapsed = max(self._elapsed - period, 0.0)
            self._close_period()

    def _close_period(self) -> None:
        self.period_counts.append(tuple(self._counts[r] for r in RESOURCES))
        for r in RESOURCES:
            self._history[r].append(self._counts[r])
            self._counts[r] = 0
        self._periods += 1
        if self.adaptive:
            self._rho = rho_laws(self.params, *self.availability)

    # -- readout ------------------------------------------------------------------------------
    @property
    def rho(self) -> np.ndarray:
        """ρ per channel (a copy), in `ACTIONS` order."""
        return self._rho.copy()

    @property
    def availability(self) -> tuple[float, float]:
        """(a_E, a_Ep): mean counts of the last completed periods, or the references before any."""
        return tuple(
            sum(self._history[r]) / len(self._history[r]) if self._history[r] else self.params.reference(r)
            for r in RESOURCES
        )

    @property
    def periods_completed(self) -> int:
        return self._periods

    # -- control --------------------------------------------------------------------------------
    def set_rho(self, rho, freeze: bool = True) -> None:
        """Set ρ (8 values in (0, 1)); with freeze (default) ρ no longer adapts."""
        values = np.array(rho, dtype=np.float64)
        if values.shape != (N_ACTIONS,) or not ((values > 0) & (values < 1)).all():
            raise ValueError(f"rho must be {N_ACTIONS} values in the open interval (0, 1), got {rho!r}")
        self._rho = values
        if freeze:
            self.adaptive = False

    def export_state(self) -> dict:
        """The whole mutable state as plain data (lists, numbers, bools): json.dumps-able."""
        return {
            "version": STATE_VERSION,
            "adaptive": self.adaptive,
            "rho": [float(v) for v in self._rho],
            "elapsed_s": self._elapsed,
            "periods_completed": self._periods,
            "counts": dict(self._counts),
            "previous_blobs": dict(self._previous_blobs),
            "history": {r: list(self._history[r]) for r in RESOURCES},
        }

    def import_state(self, state: Mapping) -> None:
        """Restore a state from `export_state` (same parameters); ValueError if it does not fit."""
        expected = set(self.export_state())
        if not isinstance(state, Mapping) or set(state) != expected:
            raise ValueError(f"motivation state must have exactly the keys {sorted(expected)}")
        if state["version"] != STATE_VERSION:
            raise ValueError(f"motivation state version {state['version']!r} is not {STATE_VERSION}")
        history = {r: [int(c) for c in state["history"][r]] for r in RESOURCES}
        if any(len(h) > self.params.window_periods for h in history.values()):
            raise ValueError(f"motivation state history is longer than window_periods={self.params.window_periods}")
        self.set_rho(state["rho"], freeze=False)
        self.adaptive = bool(state["adaptive"])
        self._elapsed = float(state["elapsed_s"])
        self._periods = int(state["periods_completed"])
        self._counts = {r: int(state["counts"][r]) for r in RESOURCES}
        self._previous_blobs = {r: int(state["previous_blobs"][r]) for r in RESOURCES}
        self._history = {r: deque(history[r], maxlen=self.params.window_periods) for r in RESOURCES}
