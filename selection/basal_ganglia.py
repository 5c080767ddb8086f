"""What the CBG and the GPR share: input checks, the rest level and the readout.

A basal ganglia model here is a kernel (`selection.cbg_kernel` or `selection.gpr_kernel`)
plus a parameter dataclass. This base class owns the state arrays, validates inputs,
integrates ``n_steps`` Euler steps of ``dt`` in one kernel call, and reads the result out
as in Girard et al. 2008, §4 and Eq. 17:

- rest level: the GPi output after 1 s (`REST_S`: 1000 steps of 1 ms, 500 of 2 ms ...)
  with zero saliences, from the zero state; computed once per (model, parameters, N) and
  cached;
- channel i is active (selected) when GPi_i < rest level;
- efficiency e_i = max(0, 1 − GPi_i / rest level).

Because the rest level is read after 1 s, the CBG's GPi keeps creeping down a little after
that under zero input: a few seconds into all-zero saliences every channel lies 1e-10 to
1e-9 below the rest level, so all count as active with efficiencies below 1e-7 (the GPR
approaches its rest level from below and shows no such effect).
"""

from __future__ import annotations

import operator
from abc import ABC, abstractmethod
from collections.abc import Callable, Mapping
from dataclasses import fields, replace
from functools import cache
from typing import ClassVar

import numpy as np

from robot.param_spec import param
from robot.param_values import is_real
from robot.params import Params
from robot.percept import Percept

from .decision import Decision, check_vector, trusted_decision

#: Duration of the rest-level run (s): `rest_steps` Euler steps of the model's dt.
REST_S = 1.0


def rest_steps(dt: float) -> int:
    """Euler steps of ``dt`` in the rest-level run of `REST_S` (1000 at dt = 1 ms)."""
    return max(1, round(REST_S / dt))


def weight(value: float, source: str = "2008", doc: str = ""):
    """A connection weight w_<from>_<to> or the dopamine level: a finite number >= 0."""
    return param(value, ge=0, le=100, source=source, doc=doc)


def bias(value: float, source: str = "2008", doc: str = ""):
    """A constant input i_* (any sign)."""
    return param(value, ge=-100, le=100, source=source, doc=doc)


def time_constant(value: float, source: str = "2008", doc: str = ""):
    """A time constant tau_* or the Euler step dt, s: > 0."""
    return param(value, gt=0, le=10, source=source, doc=doc)


def upper_bound(value: float, source: str = "2008", doc: str = ""):
    """The upper bound u_* (or y_max) of a state kept in [0, u]: > 0."""
    return param(value, gt=0, le=100, source=source, doc=doc)


class KernelParams(Params):
    """Base of the kernels' frozen parameter dataclasses: declared values, the kernel's vector.

    A subclass sets `layout` to its kernel's PARAMETERS tuple and declares exactly those
    fields, each with `weight`, `bias`, `time_constant` or `upper_bound` (`robot.params`):
    every value is checked on construction against its declared bounds.
    """

    layout: ClassVar[tuple[str, ...]]

    def _check(self) -> None:
        names = tuple(f.name for f in fields(self))
        if set(names) != set(self.layout):
            raise TypeError(f"{type(self).__name__} fields {names} do not match the kernel layout {self.layout}")

    def vector(self) -> np.ndarray:
        """The parameters as the float64 vector the kernel reads, in `layout` order."""
        return np.array([float(getattr(self, name)) for name in self.layout], dtype=np.float64)


@cache
def _rest_level(model: type, params, n_channels: int) -> float:
    """GPi output after `REST_S` of zero salience from the zero state (channel 0)."""
    return float(model(n_channels, params=params).step(np.zeros(n_channels), rest_steps(params.dt))[0])


class BasalGangliaModel(ABC):
    """Base of `CBG` and `GPR`; a subclass supplies the kernel, the state and the readouts."""

    #: Name of the selector in `selection.SELECTORS`.
    name: ClassVar[str]
    #: The compiled kernel: integrate(n_steps, s_bg, s_fc, p, *state).
    kernel: ClassVar[Callable]
    #: Named parameter sets; the first one is the default (``config=None``).
    configurations: ClassVar[Mapping[str, object]]

    def __init__(
        self,
        n_channels: int = 8,
        config=None,
        *,
        params=None,
        steps_per_decision: int = 100,
        jit: bool | None = None,
        activity_margin: float = 1e-3,
        dt: float | None = None,
    ) -> None:
        """n_channels: N >= 1. config: a configuration name (None: the first of
        `configurations`) or a parameter object.
        params: a parameter object (alternative to config). steps_per_decision: Euler steps
        run by `decide`. dt: the Euler step (s), replacing the parameters' ``dt`` (None:
        keep it); a decision integrates steps_per_decision · dt seconds, so a loop passes
        its declared clocks here (`robot.clocks.Clocks`: cbg_dt, cbg_steps_per_decision).
        jit: False runs the uncompiled kernel (``kernel.py_func``); None or True the
        compiled one (when numba is enabled, see `selection.jit`).
        activity_margin: a channel is active when GPi < rest · (1 − margin), i.e. when its
        efficiency exceeds the margin. The rest level is read after 1 s and the GPi keeps
        creeping down for a while after that (by 1e-10 to 1e-9 under zero saliences): with
        no margin every channel of an idle model would count as selected, and Sleep could
        never be "the only active action". 1e-3 of the rest level is far below any
        disinhibition that moves the robot. 0 gives the spec's strict GPi < rest."""
        self.n_channels = operator.index(n_channels)
        if self.n_channels < 1:
            raise ValueError(f"n_channels must be >= 1, got {n_channels}")
        self.params = self._resolve_params(config, params)
        if dt is not None:
            if not is_real(dt):
                raise ValueError(f"dt must be a number of seconds, got {dt!r}")
            self.params = replace(self.params, dt=float(dt))
        self.steps_per_decision = self._check_steps(steps_per_decision, "steps_per_decision")
        self._p = self.params.vector()
        self._integrate = self.kernel.py_func if jit is False else self.kernel
        if not 0.0 <= activity_margin < 1.0:
            raise ValueError(f"activity_margin must lie in [0, 1), got {activity_margin!r}")
        self.activity_margin = float(activity_margin)
        self._rest: float | None = None
        self._readout: tuple[np.ndarray, ...] | None = None  # `decide_trusted`'s constants
        self.reset()

    @classmethod
    def _resolve_params(cls, config, params):
        params_type = type(next(iter(cls.configurations.values())))
        if params is not None:
            if not isinstance(params, params_type):
                raise ValueError(f"params must be a {params_type.__name__}, got {type(params).__name__}")
            return params
        if config is None:
            return next(iter(cls.configurations.values()))
        if isinstance(config, params_type):
            return config
        if isinstance(config, str) and config in cls.configurations:
            return cls.configurations[config]
        raise ValueError(
            f"unknown {cls.__name__} configuration {config!r}; allowed: {sorted(cls.configurations)} "
            f"or a {params_type.__name__}"
        )

    @staticmethod
    def _check_steps(n_steps, name: str) -> int:
        if isinstance(n_steps, bool):
            raise ValueError(f"{name} must be a non-negative integer, got {n_steps!r}")
        try:
            steps = operator.index(n_steps)
        except TypeError:
            raise ValueError(f"{name} must be a non-negative integer, got {n_steps!r}") from None
        if steps < 0:
            raise ValueError(f"{name} must be a non-negative integer, got {n_steps}")
        return steps

    # -- subclass hooks ------------------------------------------------------------------
    @abstractmethod
    def _zero_state(self) -> tuple:
        """Fresh all-zero state arrays, in the order the kernel takes them."""

    @abstractmethod
    def _gpi(self) -> np.ndarray:
        """View of the GPi output in the state arrays."""

    @abstractmethod
    def _fc(self) -> np.ndarray:
        """View of the FC value fed back to the saliences and recorded."""

    # -- dynamics --------------------------------------------------------------------------
    def reset(self) -> None:
        """Back to the all-zero state."""
        self._state = self._zero_state()

    def step(self, saliences, n_steps: int = 100, fc_input=None) -> np.ndarray:
        """Integrate `n_steps` Euler steps of dt (params.dt, 1 ms by default) with the saliences
        held; return GPi.

        saliences: the salience vector S seen by the basal ganglia. fc_input: the salience
        input of the frontal cortex, by default the same vector (see
        `selection.saliences` for when the two differ). The state carries over between calls.
        """
        steps = self._check_steps(n_steps, "n_steps")
        s_bg = check_vector("saliences", saliences, self.n_channels)
        s_fc = s_bg if fc_input is None else check_vector("fc_input", fc_input, self.n_channels)
        self._integrate(steps, s_bg, s_fc, self._p, *self._state)
        return self._gpi().copy()

    # -- readout ---------------------------------------------------------------------------
    @property
    def gpi(self) -> np.ndarray:
        """GPi/SNr output per channel (a copy)."""
        return self._gpi().copy()

    @property
    def fc(self) -> np.ndarray:
        """Frontal cortex value per channel (a copy)."""
        return self._fc().copy()

    @property
    def rest_level(self) -> float:
        """GPi after 1 s of zero salience from the zero state (cached per params and N)."""
        if self._rest is None:
            self._rest = _rest_level(type(self), self.params, self.n_channels)
        return self._rest

    def efficiencies(self) -> np.ndarray:
        """e_i = max(0, 1 − GPi_i / rest level) (Girard et al. 2008, Eq. 17)."""
        return self._efficiencies(self._gpi())

    def active(self) -> np.ndarray:
        """Channels whose GPi output is below the rest level (disinhibited), by more than
        `activity_margin` of it."""
        return self._active(self._gpi())

    def _efficiencies(self, gpi: np.ndarray) -> np.ndarray:
        rest = self.rest_level
        if rest <= 0.0:
            raise ValueError(f"{type(self).__name__}: the rest level is {rest}; efficiencies are undefined")
        return np.maximum(0.0, 1.0 - gpi / rest)

    def _active(self, gpi: np.ndarray) -> np.ndarray:
        return gpi < self.rest_level * (1.0 - self.activity_margin)

    # -- selector interface ------------------------------------------------------------------
    def decide(self, saliences, percept: Percept | None = None, fc_input=None) -> Decision:
        """Run `steps_per_decision` steps on the saliences and read the result out.

        The percept is not used: the basal ganglia see the world only through the saliences.
        """
        s_bg = check_vector("saliences", saliences, self.n_channels)
        s_fc = s_bg if fc_input is None else check_vector("fc_input", fc_input, self.n_channels)
        return self.decide_trusted(s_bg, s_fc)

    def decide_trusted(self, s_bg: np.ndarray, s_fc: np.ndarray) -> Decision:
        """`decide` for the loop, whose saliences are valid by construction: ``s_bg`` and
        ``s_fc`` must be contiguous float64 vectors of `n_channels` finite values (what
        `selection.saliences.saliences_trusted` returns; pass ``s_bg`` twice when the frontal
        cortex sees the same vector). It skips `check_vector` and the step count's check
        (`steps_per_decision` was checked on construction), and reads the rest level and the
        activity threshold cached on the first call, computed as `_efficiencies` and `_active`
        compute them: the same operations on the same values, so the same bits (the scalars
        are held as 0-d float64 arrays, which NumPy combines with a vector faster than Python
        floats, with the same float64 arithmetic)."""
        self._integrate(self.steps_per_decision, s_bg, s_fc, self._p, *self._state)
        gpi = self._gpi().copy()
        readout = self._readout
        if readout is None:
            readout = self._readout = self._readout_constants()
        zero, one, rest, threshold = readout
        return trusted_decision(gpi, np.maximum(zero, one - gpi / rest), gpi < threshold)

    def _readout_constants(self) -> tuple[np.ndarray, ...]:
        """0, 1, the rest level and the activity threshold as 0-d float64 arrays (`decide_trusted`)."""
        rest = self.rest_level
        if rest <= 0.0:
            raise ValueError(f"{type(self).__name__}: the rest level is {rest}; efficiencies are undefined")
        return tuple(np.array(v, dtype=np.float64) for v in (0.0, 1.0, rest, rest * (1.0 - self.activity_margin)))

    @property
    def feedback(self) -> np.ndarray:
        """FC per channel: the FC_i of the persistence term c_i·FC_i."""
        return self.fc

    def feedback_view(self) -> np.ndarray:
        """`feedback` without the copy, for the loop: a read-only view of the model's own FC
        state, valid until the next `decide` (the loop reads it only to compute the saliences
        that it then hands to `decide`)."""
        view = self._fc().view()
        view.setflags(write=False)
        return view

    def __repr__(self) -> str:
        return f"{type(self).__name__}(n_channels={self.n_channels}, params={self.params!r})"
