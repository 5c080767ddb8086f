"""Saliences of the channels from a Percept, ρ and the persistence feedback.

Coninx, Guillot & Girard, Eq. 1 with g replacing f (their §2.1), and Girard et al. 2008,
Appendix B for the s_i forms and the weights (divided by 1000):

    salience_i = w_i · g(s_i, ρ_i) + c_i · FC_i

Each channel's input s_i in [0, 1] is the form its row of the channel table names
(`selection.channels`; the forms and their equations, written once: `selection.inputs`).

The frontal cortex receives either the raw salience w_i · g(s_i, ρ_i) (default) or the
full one including c_i · FC_i (`fc_input` in parameters.yaml); `compute_saliences` returns
both vectors so that the loop passes them on: ``selector.decide(full, percept, fc_input=to_fc)``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from robot.param_spec import context, param
from robot.percept import Percept

from .actions import ACTIONS
from .channel_table import ChannelTable
from .channels import DEFAULT_CHANNELS
from .inputs import compile_inputs
from .params_io import SectionParams
from .transfer import g_exponent, g_unchecked, tanh_each

#: Allowed values of `SalienceParams.fc_input`.
FC_INPUT_MODES = ("raw", "full")
#: Allowed values of `SalienceParams.sleep_input`: 2008's thresholded E·Ep, or E·Ep itself.
SLEEP_INPUTS = ("thresholded", "product")


@dataclass(frozen=True)
class SalienceParams(SectionParams):
    """The ``saliences`` section of parameters.yaml (see that file for every value's source).

    channels: the channel table the per-channel values follow (not a parameter); weights: w_i per channel; persistence: c_i per channel; avoid_distance_m: d of the
    AvoidObstacle input (m); sleep_threshold: θ of the Sleep input; sleep_input: "thresholded"
    (2008: zero below E·Ep = θ) or "product" (E·Ep, θ unused); fc_input: "raw" or "full".
    Declared bounds: weights and persistence >= 0 for every channel (a negative weight would
    invert a drive, a negative c_i turn persistence into self-inhibition).
    """

    section = "saliences"

    weights: tuple = param(
        channels=ACTIONS,
        table="channels",
        ge=0,
        le=100,
        source="2008",
        doc="w_i, 2008 Appendix B / 1000; WanderX: 2008's constant Wander, split [ours]",
    )
    persistence: tuple = param(
        channels=ACTIONS,
        table="channels",
        ge=0,
        le=100,
        source="2008",
        doc="c_i, gain of the channel's own FC output in its salience",
    )
    avoid_distance_m: float = param(gt=0, le=100, source="2008", doc="d, m: nearer front readings raise AvoidObstacle")
    sleep_threshold: float = param(ge=0, lt=1, source="2008", doc="θ: with thresholded, Sleep needs E·Ep above this")
    sleep_input: str = param(choices=SLEEP_INPUTS, source="ours", doc="the Sleep input's form")
    fc_input: str = param(choices=FC_INPUT_MODES, source="ours", doc="what the frontal cortex receives")
    channels: ChannelTable = context(DEFAULT_CHANNELS, doc="the channel table weights and persistence follow")

    def _check(self) -> None:
        for key in ("weights", "persistence"):
            values = np.array(getattr(self, key), dtype=np.float64)
            values.setflags(write=False)
            object.__setattr__(self, f"_{key}_array", values)
        # The s_i of every channel as one function of the percept (selection.inputs.compile_inputs).
        object.__setattr__(self, "_inputs", compile_inputs(self.channels, self))
        object.__setattr__(self, "_shaping", shaping_of(self.channels))

    def __getstate__(self) -> dict:  # the compiled inputs are remade on unpickling (a sweep's workers)
        return {k: v for k, v in self.__dict__.items() if k != "_inputs"}

    def __setstate__(self, state: dict) -> None:
        self.__dict__.update(state)
        object.__setattr__(self, "_inputs", compile_inputs(self.channels, self))
        object.__setattr__(self, "_shaping", shaping_of(self.channels))

    @property
    def weight_array(self) -> np.ndarray:
        """w_i as a read-only array in channel order."""
        return self._weights_array

    @property
    def persistence_array(self) -> np.ndarray:
        """c_i as a read-only array in channel order."""
        return self._persistence_array


def shaping_of(channels: ChannelTable):
    """None when every channel's drive is g(s_i, ρ_i) (the packaged table); else the index
    arrays of the g, f and identity channels and the f channels' slopes 2 · gain (`shaped`)."""
    transfers = [c.transfer for c in channels]
    if all(t == "g" for t in transfers):
        return None
    pick = lambda name: np.array([i for i, t in enumerate(transfers) if t == name], dtype=np.intp)  # noqa: E731
    f_idx = pick("f")
    slopes = np.array([2.0 * channels[i].gain for i in f_idx], dtype=np.float64)
    return pick("g"), f_idx, slopes


def shaped(s: np.ndarray, exponent: np.ndarray, shaping) -> np.ndarray:
    """The drive of each channel from its s_i, by the channel's transfer (`selection.channels.TRANSFERS`):
    g(s_i, ρ_i) = 1 − (1 − s_i)^tan(ρ_i π/2); f(gain · s_i) = tanh(2 · gain · s_i), which is Girard et
    al. 2008's 2 / (1 + e^(−4x)) − 1 at x = gain · s_i (Appendix B); identity: s_i itself."""
    g_idx, f_idx, slopes = shaping
    out = s.copy()
    if g_idx.size:
        out[g_idx] = g_unchecked(s[g_idx], exponent[g_idx])
    if f_idx.size:
        out[f_idx] = tanh_each(slopes * s[f_idx])
    return out


def check_percept(percept: Percept) -> None:
    """ValueError unless the percept's inner state and front readings are in range (E, Ep in
    [0, 1], sfl, sfr >= 0; NaN fails): what every salience input form assumes."""
    E, Ep = percept.E, percept.Ep
    if not (0.0 <= E <= 1.0 and 0.0 <= Ep <= 1.0):
        raise ValueError(f"percept E and Ep must lie in [0, 1], got E={E!r}, Ep={Ep!r}")
    if not (percept.sfl >= 0.0 and percept.sfr >= 0.0):
        raise ValueError(f"percept sfl and sfr must be >= 0, got sfl={percept.sfl!r}, sfr={percept.sfr!r}")


def salience_inputs(percept: Percept, params: SalienceParams) -> np.ndarray:
    """The s_i in [0, 1] of the channels of ``params.channels``, in channel order (forms: `selection.inputs`)."""
    check_percept(percept)
    return params._inputs(percept)


def compute_saliences(percept: Percept, rho, feedback, params: SalienceParams | None = None):
    """(saliences_full, saliences_to_fc) for one decision cycle.

    rho: ρ_i per channel, each in (0, 1) (from `AdaptiveMotivation.rho`); feedback: FC_i per
    channel (the selector's `feedback`); params: defaults from parameters.yaml when None.
    saliences_full = w·g(s, ρ) + c·FC goes to the basal ganglia; saliences_to_fc is the raw
    w·g(s, ρ) or the full vector, as `params.fc_input` says.
    """
    p = SalienceParams.default() if params is None else params
    rho = np.asarray(rho, dtype=np.float64)
    feedback = np.asarray(feedback, dtype=np.float64)
    n = len(p.channels)
    if rho.shape != (n,) or feedback.shape != (n,):
        raise ValueError(f"rho and feedback must have shape ({n},), got {rho.shape} and {feedback.shape}")
    if not ((rho > 0.0) & (rho < 1.0)).all():
        raise ValueError(f"rho must lie in the open interval (0, 1), got {rho}")
    if not np.isfinite(feedback).all():
        raise ValueError(f"feedback must be finite, got {feedback}")
    check_percept(percept)
    return saliences_trusted(percept, g_exponent(rho), feedback, p)


def saliences_trusted(percept: Percept, exponent: np.ndarray, feedback: np.ndarray, params: SalienceParams):
    """`compute_saliences` for the loop, with every check already done: ``exponent`` is
    ``g_exponent(rho)`` of a ρ already known to lie in (0, 1) (the motivation's own, computed
    once per change of ρ, not every cycle), ``feedback`` a finite contiguous float64 vector of
    one value per channel (the selector's own FC), and the percept checked (`check_percept`;
    the body's percepts: E and Ep from the metabolism, readings from ray casts). Skipping the
    checks is all it does: the same operations in the same order, so the same bits."""
    shaping = params._shaping
    if shaping is None:  # every channel through g (the packaged table): the one expression
        raw = params._weights_array * g_unchecked(params._inputs(percept), exponent)
    else:
        raw = params._weights_array * shaped(params._inputs(percept), exponent, shaping)
    full = raw + params._persistence_array * feedback
    return full, (raw if params.fc_input == "raw" else full.copy())
