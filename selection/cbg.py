"""The contracting basal ganglia model (CBG) of Girard et al. 2008, with its thalamo-cortical loop.

B. Girard, N. Tabareau, Q.C. Pham, A. Berthoz, J.-J. Slotine (2008), "Where neuroscience
and dynamic system theory meet autonomous robotics: a contracting basal ganglia model for
action selection", Neural Networks 21(4):628-641, Eqs. 6-14 and Table 1; the authors'
reference code is ModelDB 124111. The equations live in `selection.cbg_kernel`; this module
holds the parameters (as data) and the model object.

Two named configurations of the one model (cbg.md, "Two configurations"):

- ``"paper"`` (default): BG tau 40 ms (FS and STN 5 ms), TH and TRN 5 ms, FC 80 ms, every
  upper bound 1;
- ``"reference"``: what ModelDB 124111 runs: BG tau 20 ms (FS and STN 5 ms), TH/FC/TRN
  upper bound 2. Steady states are the same; transients differ.

Usage::

    bg = CBG(n_channels=8)
    gpi = bg.step(saliences, n_steps=100)   # 100 Euler steps of 1 ms
    bg = CBG(8, dt=0.002, steps_per_decision=100)   # decide() integrates 100 x 2 ms = 0.2 s
    bg.efficiencies(); bg.active(); bg.fc; bg.rest_level
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from types import MappingProxyType

import numpy as np

from . import cbg_kernel
from .basal_ganglia import BasalGangliaModel, KernelParams, bias, time_constant, upper_bound, weight


@dataclass(frozen=True)
class CBGParams(KernelParams):
    """Every weight, input, time constant (s) and upper bound of the CBG (cbg.md, Table 1).

    Weights are named w_<from>_<to>; i_* are the constant inputs; tau_* the time constants;
    u_* the upper bounds of the [0, u] projection. Defaults: the "paper" configuration.
    """

    group = "cbg"
    layout = cbg_kernel.PARAMETERS

    dt: float = time_constant(0.001, doc="Euler step (s)")
    gamma: float = weight(0.2, doc="dopamine level γ; scales only the bracketed striatal term")
    # Striatum inputs (w_S->D and w_S->FS are in the code only, not in the paper's table).
    w_s_d: float = weight(0.9, "modeldb")
    w_s_fs: float = weight(0.09, "modeldb")
    w_fc_d: float = weight(0.1)
    w_fc_fs: float = weight(0.01)
    w_fc_stn: float = weight(0.58)
    w_gpe_d: float = weight(1.0, doc="channel to channel")
    w_gpe_fs: float = weight(0.05)
    w_fs_d: float = weight(0.5)
    w_d1_gpe: float = weight(0.4)
    w_d2_gpe: float = weight(0.4)
    w_d1_gpi: float = weight(0.4, doc="no D2 -> GPi")
    w_stn_gpe: float = weight(0.7, doc="summed over channels")
    w_stn_gpi: float = weight(0.7, doc="summed over channels")
    w_gpe_stn: float = weight(0.45, doc="summed over channels")
    w_gpe_gpi: float = weight(0.08, doc="summed over channels")
    # Thalamo-cortical loop.
    w_gpi_th: float = weight(0.18)
    w_fc_th: float = weight(0.6)
    w_th_fc: float = weight(0.6)
    w_fc_trn: float = weight(0.35)
    w_th_trn: float = weight(0.35)
    w_trn_th: float = weight(0.35)
    # Constant inputs.
    i_d: float = bias(-0.1, doc="D1 and D2")
    i_stn: float = bias(0.5)
    i_gpe: float = bias(0.1)
    i_gpi: float = bias(0.1)
    i_th: float = bias(0.1, "modeldb", doc="code only; needed to reproduce the paper's numbers")
    # Time constants (s).
    tau_d: float = time_constant(0.040, doc="D1 and D2")
    tau_fs: float = time_constant(0.005)
    tau_stn: float = time_constant(0.005)
    tau_gpe: float = time_constant(0.040)
    tau_gpi: float = time_constant(0.040)
    tau_th: float = time_constant(0.005)
    tau_trn: float = time_constant(0.005)
    tau_fc: float = time_constant(0.080)
    # Upper bounds u of the state, kept in [0, u].
    u_d: float = upper_bound(1.0, doc="D1 and D2")
    u_fs: float = upper_bound(1.0)
    u_stn: float = upper_bound(1.0)
    u_gpe: float = upper_bound(1.0)
    u_gpi: float = upper_bound(1.0)
    u_th: float = upper_bound(1.0)
    u_trn: float = upper_bound(1.0)
    u_fc: float = upper_bound(1.0)


#: The two parameter sets of the one model, by name; "paper" is the default.
CBG_CONFIGURATIONS = MappingProxyType(
    {
        "paper": CBGParams(),
        "reference": replace(CBGParams(), tau_d=0.020, tau_gpe=0.020, tau_gpi=0.020, u_th=2.0, u_trn=2.0, u_fc=2.0),
    }
)


class CBG(BasalGangliaModel):
    """The CBG with N channels: ``CBG(8)``, ``CBG(6, config="reference")``, ``CBG(8, params=p)``.

    State: D1, D2, STN, GPe, GPi, TH, FC (N each) and the shared FS and TRN units, all
    starting at zero. `step` integrates Eqs. 6-14 (see `selection.cbg_kernel.integrate`);
    `fc` reads the FC outputs, which feed the persistence term of the saliences.
    """

    name = "cbg"
    kernel = staticmethod(cbg_kernel.integrate)
    configurations = CBG_CONFIGURATIONS

    def _zero_state(self) -> tuple:
        return (
            np.zeros((len(cbg_kernel.CHANNEL_POPULATIONS), self.n_channels)),
            np.zeros(len(cbg_kernel.SHARED_UNITS)),
        )

    def _gpi(self) -> np.ndarray:
        return self._state[0][cbg_kernel.GPI]

    def _fc(self) -> np.ndarray:
        return self._state[0][cbg_kernel.FC]

    def set_state(self, x: np.ndarray, shared: np.ndarray) -> None:
        """Set the state: `x` (7, N) rows D1, D2, STN, GPe, GPi, TH, FC; `shared` (FS, TRN).

        Values are projected on [0, u] as the model's own states are (contraction tests start
        the model from arbitrary states)."""
        x = np.array(x, dtype=np.float64)
        shared = np.array(shared, dtype=np.float64)
        expected = (len(cbg_kernel.CHANNEL_POPULATIONS), self.n_channels)
        if x.shape != expected or shared.shape != (len(cbg_kernel.SHARED_UNITS),):
            raise ValueError(f"state must have shapes {expected} and (2,), got {x.shape} and {shared.shape}")
        if not (np.isfinite(x).all() and np.isfinite(shared).all()):
            raise ValueError("state must be finite")
        p = self.params
        upper = np.array([p.u_d, p.u_d, p.u_stn, p.u_gpe, p.u_gpi, p.u_th, p.u_fc])[:, None]
        self._state = (np.clip(x, 0.0, upper), np.clip(shared, 0.0, [p.u_fs, p.u_trn]))
