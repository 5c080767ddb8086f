"""The ``motivation`` section of parameters.yaml: `MotivationParams`, every option of the adaptive
motivation checked (`selection.motivation`), and the allowed values and ranges it is checked
against. The paper prints none of these values; parameters.yaml documents each.
"""

from __future__ import annotations

from dataclasses import dataclass

from robot.param_spec import context, param
from robot.param_values import ParameterError

from .actions import ACTIONS
from .channel_table import ChannelTable
from .channels import DEFAULT_CHANNELS
from .params_io import SectionParams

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


#: Shortest `period_s`: one decision cycle (the default ``robot.clocks.Clocks().decision_dt``,
#: 0.1 s; a test keeps the two equal). A shorter period would close several periods per
#: `observe` call (and a tiny one would loop almost without end).
MIN_PERIOD_S = 0.1


#: Longest `period_s`: 24 h, the longest trial a scenario may ask for (robot.scenario_schema.MAX_DURATION_S).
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
