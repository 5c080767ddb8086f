"""The GPR equations: one forward-Euler integration loop, compiled by numba.

The Gurney-Prescott-Redgrave basal ganglia model with its thalamo-cortical loop, as
parameterised in the reference code of Girard et al. 2008 (ModelDB 124111, the version of
Prescott et al. 2006, Neural Networks 19:31-61). Single source of the GPR dynamics:
`integrate` is compiled by `selection.jit`; ``integrate.py_func`` is the pure-Python path.

Every unit is a leaky integrator with activation a and output y = clip(a + I, 0, y_max)
(the bias I acts on the output). With k = dt / tau, one synchronous Euler step is

    a <- a + k * (-a + input(previous outputs y))
    y <- clip(a + I, 0, y_max)

except that the FC value fed to the BG is FC's activation a (unclipped), as in the
reference code; the thalamus and TRN read FC's output y. Channels only interact through
Σ STN and Σ TRN (taken from the previous step), so each channel is updated in place.
"""

from __future__ import annotations

from .jit import kernel
from .numerics import clip, flush

#: Parameter vector layout: `GPRParams.vector()` lists these fields in this order.
PARAMETERS = (
    "dt",
    "tau",
    "gamma",
    "y_max",
    "w_fc_d",
    "w_s_d",
    "w_fc_stn",
    "w_s_stn",
    "w_gpe_stn",
    "w_stn_gpe",
    "w_d2_gpe",
    "w_stn_gpi",
    "w_gpe_gpi",
    "w_d1_gpi",
    "w_fc_th",
    "w_trn_th",
    "w_trn_th_self",
    "w_gpi_th",
    "w_th_fc",
    "w_fc_trn",
    "w_th_trn",
    "w_gpi_trn",
    "i_d",
    "i_stn",
    "i_gpe",
    "i_gpi",
    "i_th",
    "i_fc",
    "i_trn",
)
(
    DT,
    TAU,
    GAMMA,
    Y_MAX,
    W_FC_D,
    W_S_D,
    W_FC_STN,
    W_S_STN,
    W_GPE_STN,
    W_STN_GPE,
    W_D2_GPE,
    W_STN_GPI,
    W_GPE_GPI,
    W_D1_GPI,
    W_FC_TH,
    W_TRN_TH,
    W_TRN_TH_SELF,
    W_GPI_TH,
    W_TH_FC,
    W_FC_TRN,
    W_TH_TRN,
    W_GPI_TRN,
    I_D,
    I_STN,
    I_GPE,
    I_GPI,
    I_TH,
    I_FC,
    I_TRN,
) = range(len(PARAMETERS))

#: Rows of the activation array ``a`` and the output array ``y`` (both shape (8, N)).
UNITS = ("D1", "D2", "STN", "GPe", "GPi", "TH", "FC", "TRN")
D1, D2, STN, GPE, GPI, TH, FC, TRN = range(len(UNITS))


@kernel
def integrate(n_steps, s_bg, s_fc, p, a, y):
    """Advance the GPR state (activations `a`, outputs `y`, in place) by `n_steps` steps.

    s_bg: saliences S_i seen by the BG (D1, D2, STN); s_fc: the salience input of FC;
    p: parameter vector in `PARAMETERS` order. Activation inputs (Σ over channels j):

    - D1_i:  (1+γ)(w_FC→D FC_i + w_S→D S_i)                         bias I_D
    - D2_i:  (1−γ)(w_FC→D FC_i + w_S→D S_i)                         bias I_D
    - STN_i: w_FC→STN FC_i + w_S→STN S_i − w_GPe→STN GPe_i          bias I_STN
    - GPe_i: w_STN→GPe Σ_j STN_j − w_D2→GPe D2_i                     bias I_GPe
    - GPi_i: w_STN→GPi Σ_j STN_j − w_GPe→GPi GPe_i − w_D1→GPi D1_i   bias I_GPi
    - TH_i:  w_FC→TH FC_i − w_TRN→TH Σ_j TRN_j − (w_TRN→TH,self − w_TRN→TH) TRN_i − w_GPi→TH GPi_i
    - FC_i:  w_TH→FC TH_i + S_i
    - TRN_i: w_FC→TRN FC_i + w_TH→TRN TH_i − w_GPi→TRN GPi_i

    (FC_i in the D1, D2 and STN lines is FC's activation; elsewhere every term is an output.)
    """
    n = s_bg.shape[0]
    k = p[DT] / p[TAU]
    gamma = p[GAMMA]
    y_max = p[Y_MAX]
    w_fc_d = p[W_FC_D]
    w_s_d = p[W_S_D]
    w_fc_stn = p[W_FC_STN]
    w_s_stn = p[W_S_STN]
    w_gpe_stn = p[W_GPE_STN]
    w_stn_gpe = p[W_STN_GPE]
    w_d2_gpe = p[W_D2_GPE]
    w_stn_gpi = p[W_STN_GPI]
    w_gpe_gpi = p[W_GPE_GPI]
    w_d1_gpi = p[W_D1_GPI]
    w_fc_th = p[W_FC_TH]
    w_trn_th = p[W_TRN_TH]
    w_trn_th_self = p[W_TRN_TH_SELF]
    w_gpi_th = p[W_GPI_TH]
    w_th_fc = p[W_TH_FC]
    w_fc_trn = p[W_FC_TRN]
    w_th_trn = p[W_TH_TRN]
    w_gpi_trn = p[W_GPI_TRN]
    i_d = p[I_D]
    i_stn = p[I_STN]
    i_gpe = p[I_GPE]
    i_gpi = p[I_GPI]
    i_th = p[I_TH]
    i_fc = p[I_FC]
    i_trn = p[I_TRN]

    for _ in range(n_steps):
        sum_stn = 0.0
        sum_trn = 0.0
        for i in range(n):
            sum_stn += y[STN, i]
            sum_trn += y[TRN, i]

        for i in range(n):
            fc_a = a[FC, i]
            cortical = w_fc_d * fc_a + w_s_d * s_bg[i]
            a[D1, i] += k * (-a[D1, i] + (1.0 + gamma) * cortical)
            a[D2, i] += k * (-a[D2, i] + (1.0 - gamma) * cortical)
            a[STN, i] += k * (-a[STN, i] + w_fc_stn * fc_a + w_s_stn * s_bg[i] - w_gpe_stn * y[GPE, i])
            a[GPE, i] += k * (-a[GPE, i] + w_stn_gpe * sum_stn - w_d2_gpe * y[D2, i])
            a[GPI, i] += k * (-a[GPI, i] + w_stn_gpi * sum_stn - w_gpe_gpi * y[GPE, i] - w_d1_gpi * y[D1, i])
            a[TH, i] += k * (
                -a[TH, i]
                + w_fc_th * y[FC, i]
                - w_trn_th * sum_trn
                - (w_trn_th_self - w_trn_th) * y[TRN, i]
                - w_gpi_th * y[GPI, i]
            )
            a[FC, i] += k * (-fc_a + w_th_fc * y[TH, i] + s_fc[i])
            a[TRN, i] += k * (-a[TRN, i] + w_fc_trn * y[FC, i] + w_th_trn * y[TH, i] - w_gpi_trn * y[GPI, i])

            for row in range(a.shape[0]):  # subnormals flushed (selection/numerics.py)
                a[row, i] = flush(a[row, i])
            # Outputs y = clip(a + I, 0, y_max), read by the next step.
            y[D1, i] = clip(a[D1, i] + i_d, y_max)
            y[D2, i] = clip(a[D2, i] + i_d, y_max)
            y[STN, i] = clip(a[STN, i] + i_stn, y_max)
            y[GPE, i] = clip(a[GPE, i] + i_gpe, y_max)
            y[GPI, i] = clip(a[GPI, i] + i_gpi, y_max)
            y[TH, i] = clip(a[TH, i] + i_th, y_max)
            y[FC, i] = clip(a[FC, i] + i_fc, y_max)
            y[TRN, i] = clip(a[TRN, i] + i_trn, y_max)
