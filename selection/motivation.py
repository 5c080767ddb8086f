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
- the laws: `selection.rho_laws` (linear, log or saturating in a_X / a_ref_X, each group of
  channels clipped to its range), and ρ is recomputed whenever a period completes.

Model NA is ``AdaptiveMotivation(adaptive=False)``: ρ stays at its initial values while the
availabilities are still measured. Everything is deterministic.
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Mapping

import numpy as np

from robot.percept import NOT_SEEN, Percept

from .motivation_params import (
    MotivationParams,
)
from .rho_laws import rho_laws

STATE_VERSION = 2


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
