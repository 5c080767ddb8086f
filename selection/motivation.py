"""Adaptive motivation: resource availabilities from sightings, and the linear ρ laws.

Coninx, Guillot & Girard, §2.2: "On each period of 25 seconds, we count the number of times
each type of resource appears in its field of view. A moving average of the last counts is
then used as a measure of the availability of each resource a_Ep and a_E." The ρ of the
appetitive actions decreases linearly with the availability of their resource, ρ_Sleep
grows linearly with both, and ρ of ReloadE, ReloadEp and AvoidObstacle stays fixed. The channel
sets come from the channel table (`selection.channels`): the appetitive channels of resource X
follow a_X, the rest channels (Sleep) all availabilities, the consumptive and avoidance
channels keep ρ0; the resources are the table's, in its order (E, Ep).

Our choices (all in parameters.yaml, section ``motivation``; the paper prints none of them):

- what is counted (``count``): ``appearances`` (default) adds max(n_t − n_(t−1), 0) each
  decision cycle, n_t being the number of blobs of that colour in this frame, i.e. the
  rising edges of the blob count (n before the first observation is 0); ``frames`` adds 1
  for each cycle in which the colour is seen;
- per what (``normalise``): ``period``, the count of the period as it is; ``waking_time``,
  the count scaled to a whole period of waking time, count · period / (time not asleep in
  the period), so that a robot that sleeps does not read its own sleep as scarcity (a
  period slept through is left out of the average);
- a_X is the mean count over the last ``window_periods`` completed periods (fewer at the
  start); before the first period completes a_X equals the reference a_ref_X. With
  ``start_at_reference`` the window starts full of a_ref_X instead, so that the first
  periods move a_X by 1/window each, as later ones do;
- the laws, with x_X = a_X / a_ref_X the availability relative to the reference and
  φ(x) the law's form (``law``):

      linear      φ(x) = x − 1                 [the paper's word: "linearly"]
      log         φ(x) = ln(max(x, 1e-3))      (equal steps for equal ratios)
      saturating  φ(x) = tanh(x − 1)           (linear near the reference, bounded by ±1)

      ρ_i = clip(ρ0_i − k_appetitive · φ(x_X), rho_min, rho_max)        i appetitive, of resource X
      ρ_i = clip(ρ0_i + k_sleep · Σ_X φ(x_X), rho_min_sleep, rho_max_sleep)   i rest (Sleep: φ(x_E) + φ(x_Ep))

  and ρ is recomputed whenever a period completes.

Model NA is ``AdaptiveMotivation(adaptive=False)``: ρ stays at its initial values while the
availabilities are still measured. Everything is deterministic.
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from robot.params import context, param
from robot.percept import NOT_SEEN, Percept

from .actions import ACTIONS
from .channels import DEFAULT_CHANNELS, ChannelTable
from .params_io import ParameterError, SectionParams

#: Allowed values of `MotivationParams.count`.
COUNT_MODES = ("appearances", "frames")
#: Allowed values of `MotivationParams.normalise`.
NORMALISE_MODES = ("period", "waking_time")
#: Allowed values of `MotivationParams.law`, each φ(x) of x = a / a_ref (module docstring).
LAWS = ("linear", "log", "saturating")
#: The log law's floor of a / a_ref (no sighting at all would be ln 0).
LOG_FLOOR = 1e-3
#: The kind of the channels whose ρ the adaptation moves with their resource's availability.
APPETITIVE = "appetitive"
#: The kind of the channels whose ρ grows with every availability (Sleep).
REST = "rest"
#: The kinds whose ρ never moves (seed §2.2: ReloadE, ReloadEp, AvoidObstacle).
FIXED = ("consumptive", "avoidance")
STATE_VERSION = 2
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

    ``channels`` is the channel table rho0 follows (not a parameter). Checked on construction: rho0 holds one finite number per channel in (0, 1), the
    appetitive ones within [rho_min, rho_max] and Sleep's within [rho_min_sleep,
    rho_max_sleep], each range with 0 < min < max < 1; period_s in [`MIN_PERIOD_S`,
    `MAX_PERIOD_S`]; window_periods an integer in [1, `MAX_WINDOW_PERIODS`]; count one of
    `COUNT_MODES`, normalise one of `NORMALISE_MODES`, law one of `LAWS`,
    start_at_reference a bool; a_ref_E and a_ref_Ep in `A_REF_RANGE`; k_appetitive and
    k_sleep finite and >= 0.
    """

    section = "motivation"

    rho0: tuple = param(
        channels=ACTIONS,
        table="channels",
        gt=0,
        lt=1,
        source="ours",
        doc="initial ρ_i of g(s_i, ρ_i), chosen so that model NA survives in 1E1Ep",
    )
    period_s: float = param(ge=MIN_PERIOD_S, le=MAX_PERIOD_S, source="seed", doc="s, the counting period (25 s)")
    window_periods: int = param(
        kind=int, ge=1, le=MAX_WINDOW_PERIODS, source="ours", doc="K, the moving-average length"
    )
    count: str = param(choices=COUNT_MODES, source="ours", doc="what is counted as a sighting")
    normalise: str = param(choices=NORMALISE_MODES, source="ours", doc="per period, or per period of waking time")
    start_at_reference: bool = param(kind=bool, source="ours", doc="start the window full of a_ref")
    a_ref_E: float = param(
        ge=A_REF_RANGE[0],
        le=A_REF_RANGE[1],
        source="measured",
        doc="reference availability of E, sightings per period (scenarios.calibrate)",
    )
    a_ref_Ep: float = param(
        ge=A_REF_RANGE[0],
        le=A_REF_RANGE[1],
        source="measured",
        doc="reference availability of Ep, sightings per period (scenarios.calibrate)",
    )
    law: str = param(choices=LAWS, source="ours", doc="the form φ of the ρ laws")
    k_appetitive: float = param(
        ge=0, le=100, source="ours", doc="slope of the appetitive ρ laws (>= 0: the seed fixes the direction)"
    )
    k_sleep: float = param(
        ge=0, le=100, source="ours", doc="slope of ρ_Sleep's law (>= 0: the seed fixes the direction)"
    )
    rho_min: float = param(gt=0, lt=1, source="ours", doc="lower bound of the appetitive ρ")
    rho_max: float = param(gt=0, lt=1, source="ours", doc="upper bound of the appetitive ρ")
    rho_min_sleep: float = param(gt=0, lt=1, source="ours", doc="lower bound of ρ_Sleep")
    rho_max_sleep: float = param(gt=0, lt=1, source="ours", doc="upper bound of ρ_Sleep")
    channels: ChannelTable = context(DEFAULT_CHANNELS, doc="the channel table rho0 follows")

    def _check(self) -> None:
        for lo, hi in (("rho_min", "rho_max"), ("rho_min_sleep", "rho_max_sleep")):
            if not getattr(self, lo) < getattr(self, hi):
                raise ParameterError(
                    f"must be > {lo} ({getattr(self, lo)!r}): 0 < {lo} < {hi} < 1 is required, "
                    f"got {getattr(self, hi)!r}",
                    hi,
                )
        for c, value in zip(self.channels, self.rho0):
            if c.kind == APPETITIVE and c.resource is not None and not self.rho_min <= value <= self.rho_max:
                raise ParameterError(
                    f"must lie within [rho_min, rho_max] = [{self.rho_min}, {self.rho_max}], got {value!r}",
                    f"rho0.{c.name}",
                )
            if c.kind == REST and not self.rho_min_sleep <= value <= self.rho_max_sleep:
                raise ParameterError(
                    f"must lie within [rho_min_sleep, rho_max_sleep] = [{self.rho_min_sleep}, "
                    f"{self.rho_max_sleep}], got {value!r}",
                    f"rho0.{c.name}",
                )
        unknown = [r for r in self.channels.resources if not hasattr(self, f"a_ref_{r}")]
        if unknown:
            raise ParameterError(
                f"no reference availability a_ref_{unknown[0]} for resource {unknown[0]!r} of the "
                "channel table; known: a_ref_E, a_ref_Ep",
                "channels",
            )

    def reference(self, resource: str) -> float:
        """a_ref_X of resource X (a_ref_E, a_ref_Ep)."""
        return getattr(self, f"a_ref_{resource}")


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


class AdaptiveMotivation:
    """Availabilities of E and Ep resources and the ρ_i they imply.

    ``m = AdaptiveMotivation(params, adaptive=True)``; once per decision cycle
    ``m.observe(percept, dt=0.1)``; read ``m.rho`` (one per channel of ``params.channels``) and
    ``m.availability`` (one per resource of the table: a_E, a_Ep). ``adaptive=False`` is model NA (ρ frozen at rho0). `set_rho` sets (and by
    default freezes) ρ, as the choice test does after an exposure run; `export_state` /
    `import_state` move the whole state as plain JSON-able data.
    """

    def __init__(self, params: MotivationParams | None = None, adaptive: bool = True) -> None:
        self.params = MotivationParams.default() if params is None else params
        self._initial_adaptive = bool(adaptive)
        self.resources = self.params.channels.resources
        self.reset()

    def reset(self) -> None:
        """Back to the start: ρ = rho0, no sightings, availabilities at the references."""
        self.adaptive = self._initial_adaptive
        self._set_rho_array(np.array(self.params.rho0, dtype=np.float64))
        self._elapsed = 0.0
        self._periods = 0
        self._counts = {r: 0 for r in self.resources}
        self._awake_s = 0.0
        self._previous_blobs = {r: 0 for r in self.resources}
        k = self.params.window_periods
        self._history = {
            r: deque([self.params.reference(r)] * k if self.params.start_at_reference else [], maxlen=k)
            for r in self.resources
        }
        self._update_availability()
        #: every completed period's sighting counts, one per resource (n_E, n_Ep), for calibration and reports
        self.period_counts: list[tuple[int, int]] = []
        #: every completed period's time not asleep (s), for ``normalise: waking_time``
        self.period_awake_s: list[float] = []

    # -- observation -------------------------------------------------------------------------
    def observe(self, percept: Percept, dt: float = 0.1, awake: bool = True) -> None:
        """Count this cycle's sightings; close the period when `period_s` has elapsed.

        `awake` is False for a cycle in which Sleep took effect (used by ``normalise:
        waking_time``)."""
        if not (isinstance(dt, (int, float)) and math.isfinite(dt) and dt > 0):
            raise ValueError(f"dt must be a finite number of seconds > 0, got {dt!r}")
        appearances = self.params.count == "appearances"
        counts, previous, views = self._counts, self._previous_blobs, percept.views
        for r in self.resources:
            view = views.get(r, NOT_SEEN)
            count = view.count
            if count < 0:
                raise ValueError(f"percept blob count of {r} must be >= 0, got {count!r}")
            if appearances:
                counts[r] += max(int(count) - previous[r], 0)
            else:
                counts[r] += int(bool(view.seen))
            previous[r] = int(count)
        self._elapsed += dt
        if awake:
            self._awake_s += dt
        period = self.params.period_s
        while self._elapsed >= period * (1.0 - 1e-9):
            self._elapsed = max(self._elapsed - period, 0.0)
            self._close_period()

    def _close_period(self) -> None:
        self.period_counts.append(tuple(self._counts[r] for r in self.resources))
        awake = min(self._awake_s, self.params.period_s)
        self.period_awake_s.append(awake)
        for r in self.resources:
            if self.params.normalise == "period":
                self._history[r].append(self._counts[r])
            elif awake > 1e-9:  # waking_time: per period of waking time; a period slept through is left out
                self._history[r].append(self._counts[r] * self.params.period_s / awake)
            self._counts[r] = 0
        self._awake_s = 0.0
        self._periods += 1
        self._update_availability()
        if self.adaptive:
            self._set_rho_array(rho_laws(self.params, *self.availability))

    def _update_availability(self) -> None:
        """Recompute `availability` (called whenever the history changes)."""
        self._availability = tuple(
            sum(self._history[r]) / len(self._history[r]) if self._history[r] else self.params.reference(r)
            for r in self.resources
        )

    def _set_rho_array(self, rho: np.ndarray) -> None:
        rho.setflags(write=False)  # `rho_array` hands it out without a copy
        self._rho = rho

    # -- readout ------------------------------------------------------------------------------
    @property
    def rho(self) -> np.ndarray:
        """ρ per channel (a copy), in channel order."""
        return self._rho.copy()

    @property
    def rho_array(self) -> np.ndarray:
        """ρ per channel, read-only and without a copy: a new array object whenever ρ changes
        (a completed period, `set_rho`, `reset`, `import_state`), so a reader may cache what it
        derives from ρ for as long as ``rho_array`` is the same object."""
        return self._rho

    @property
    def availability(self) -> tuple[float, ...]:
        """One per resource of the table ((a_E, a_Ep)): mean counts of the last completed periods, or the
        references before any (kept up to date as the history changes, not recomputed at each read)."""
        return self._availability

    @property
    def periods_completed(self) -> int:
        return self._periods

    # -- control --------------------------------------------------------------------------------
    def set_rho(self, rho, freeze: bool = True) -> None:
        """Set ρ (one value in (0, 1) per channel): a mapping {channel name: value}, which
        crosses by name (`ChannelTable.by_name`; what a caller from outside the table gives),
        or the values in this table's channel order (the state's own form, `import_state`);
        with freeze (default) ρ no longer adapts."""
        if isinstance(rho, Mapping):
            rho = self.params.channels.by_name(rho, "rho")
        values = np.array(rho, dtype=np.float64)
        n = len(self.params.channels)
        if values.shape != (n,) or not ((values > 0) & (values < 1)).all():
            raise ValueError(f"rho must be {n} values in the open interval (0, 1), got {rho!r}")
        self._set_rho_array(values)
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
            "awake_s": self._awake_s,
            "previous_blobs": dict(self._previous_blobs),
            "history": {r: list(self._history[r]) for r in self.resources},
        }

    def import_state(self, state: Mapping) -> None:
        """Restore a state from `export_state` (same parameters); ValueError if it does not fit."""
        expected = set(self.export_state())
        if not isinstance(state, Mapping) or set(state) != expected:
            raise ValueError(f"motivation state must have exactly the keys {sorted(expected)}")
        if state["version"] != STATE_VERSION:
            raise ValueError(f"motivation state version {state['version']!r} is not {STATE_VERSION}")
        history = {r: [float(c) for c in state["history"][r]] for r in self.resources}
        if any(len(h) > self.params.window_periods for h in history.values()):
            raise ValueError(f"motivation state history is longer than window_periods={self.params.window_periods}")
        self.set_rho(state["rho"], freeze=False)
        self.adaptive = bool(state["adaptive"])
        self._elapsed = float(state["elapsed_s"])
        self._periods = int(state["periods_completed"])
        self._counts = {r: int(state["counts"][r]) for r in self.resources}
        self._awake_s = float(state["awake_s"])
        self._previous_blobs = {r: int(state["previous_blobs"][r]) for r in self.resources}
        self._history = {r: deque(history[r], maxlen=self.params.window_periods) for r in self.resources}
        self._update_availability()
