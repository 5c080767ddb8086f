"""The CBG equations: one forward-Euler integration loop, compiled by numba.

This module is the single source of the contracting basal ganglia model's dynamics
(Girard, Tabareau, Pham, Berthoz & Slotine 2008, Neural Networks 21:628-641, Eqs. 6-14;
the thalamo-cortical part as in ModelDB 124111). `integrate` is compiled by `selection.jit`;
its uncompiled original, ``integrate.py_func``, is the pure-Python path.

Every unit is a locally projected rate neuron (lPDS): with k = dt / tau,

    x <- clip(x + k * (-x + input(previous outputs)), 0, u)

and the update is synchronous: each right-hand side reads the previous step's values of all
populations (BG and thalamo-cortical alike). Channels only interact through the sums
Σ STN, Σ GPe, Σ FC, Σ TH, Σ S and the two shared units FS and TRN, so each channel can be
updated in place once those are taken from the previous step.
"""

from __future__ import annotations

from .jit import kernel
from .numerics import clip

#: Parameter vector layout: `CBGParams.vector()` lists these fields in this order.
PARAMETERS = (
    "dt",
    "gamma",
    "w_s_d",
    "w_s_fs",
    "w_fc_d",
    "w_fc_fs",
    "w_fc_stn",
    "w_gpe_d",
    "w_gpe_fs",
    "w_fs_d",
    "w_d1_gpe",
    "w_d2_gpe",
    "w_d1_gpi",
    "w_stn_gpe",
    "w_stn_gpi",
    "w_gpe_stn",
    "w_gpe_gpi",
    "w_gpi_th",
    "w_fc_th",
    "w_th_fc",
    "w_fc_trn",
    "w_th_trn",
    "w_trn_th",
    "i_d",
    "i_stn",
    "i_gpe",
    "i_gpi",
    "i_th",
    "tau_d",
    "tau_fs",
    "tau_stn",
    "tau_gpe",
    "tau_gpi",
    "tau_th",
    "tau_trn",
    "tau_fc",
    "u_d",
    "u_fs",
    "u_stn",
    "u_gpe",
    "u_gpi",
    "u_th",
    "u_trn",
    "u_fc",
)
(
    DT,
    GAMMA,
    W_S_D,
    W_S_FS,
    W_FC_D,
    W_FC_FS,
    W_FC_STN,
    W_GPE_D,
    W_GPE_FS,
    W_FS_D,
    W_D1_GPE,
    W_D2_GPE,
    W_D1_GPI,
    W_STN_GPE,
    W_STN_GPI,
    W_GPE_STN,
    W_GPE_GPI,
    W_GPI_TH,
    W_FC_TH,
    W_TH_FC,
    W_FC_TRN,
    W_TH_TRN,
    W_TRN_TH,
    I_D,
    I_STN,
    I_GPE,
    I_GPI,
    I_TH,
    TAU_D,
    TAU_FS,
    TAU_STN,
    TAU_GPE,
    TAU_GPI,
    TAU_TH,
    TAU_TRN,
    TAU_FC,
    U_D,
    U_FS,
    U_STN,
    U_GPE,
    U_GPI,
    U_TH,
    U_TRN,
    U_FC,
) = range(len(PARAMETERS))

#: Rows of the per-channel state array ``x`` (shape (7, N)).
CHANNEL_POPULATIONS = ("D1", "D2", "STN", "GPe", "GPi", "TH", "FC")
D1, D2, STN, GPE, GPI, TH, FC = range(len(CHANNEL_POPULATIONS))

#: Entries of the shared-unit state array ``shared`` (shape (2,)).
SHARED_UNITS = ("FS", "TRN")
FS, TRN = range(len(SHARED_UNITS))


@kernel
def integrate(n_steps, s_bg, s_fc, p, x, shared):
    """Advance the CBG state (`x`, `shared`, modified in place) by `n_steps` Euler steps.

    s_bg: saliences S_i seen by the striatum (D1, D2, FS); s_fc: the salience input of FC
    (usually the same vector); p: parameter vector in `PARAMETERS` order.

    Populations (Girard et al. 2008; Σ runs over channels j):

    - D1_i  (Eq. 6):  (1+γ)(w_FC→D FC_i − w_GPe→D GPe_i + w_S→D S_i) − w_FS→D FS + I_D
    - D2_i  (Eq. 7):  (1−γ)(w_FC→D FC_i − w_GPe→D GPe_i + w_S→D S_i) − w_FS→D FS + I_D
    - FS    (Eq. 8):  Σ_j (w_FC→FS FC_j − w_GPe→FS GPe_j + w_S→FS S_j)
    - STN_i (Eq. 9):  w_FC→STN FC_i − w_GPe→STN Σ_j GPe_j + I_STN
    - GPe_i (Eq. 10): −w_D1→GPe D1_i − w_D2→GPe D2_i + w_STN→GPe Σ_j STN_j + I_GPe
    - GPi_i (Eq. 11): −w_D1→GPi D1_i + w_STN→GPi Σ_j STN_j − w_GPe→GPi Σ_j GPe_j + I_GPi
      (the printed Eq. 11 puts STN_i inside the sum; the sum runs over all channels)
    - TH_i  (Eq. 12): w_FC→TH FC_i − w_TRN→TH TRN − w_GPi→TH GPi_i + I_TH
    - FC_i  (Eq. 13): S_i + w_TH→FC TH_i
    - TRN   (Eq. 14): Σ_i (w_FC→TRN FC_i + w_TH→TRN TH_i)
    """
    n = s_bg.shape[0]
    dt = p[DT]
    gamma = p[GAMMA]
    w_s_d = p[W_S_D]
    w_s_fs = p[W_S_FS]
    w_fc_d = p[W_FC_D]
    w_fc_fs = p[W_FC_FS]
    w_fc_stn = p[W_FC_STN]
    w_gpe_d = p[W_GPE_D]
    w_gpe_fs = p[W_GPE_FS]
    w_fs_d = p[W_FS_D]
    w_d1_gpe = p[W_D1_GPE]
    w_d2_gpe = p[W_D2_GPE]
    w_d1_gpi = p[W_D1_GPI]
    w_stn_gpe = p[W_STN_GPE]
    w_stn_gpi = p[W_STN_GPI]
    w_gpe_stn = p[W_GPE_STN]
    w_gpe_gpi = p[W_GPE_GPI]
    w_gpi_th = p[W_GPI_TH]
    w_fc_th = p[W_FC_TH]
    w_th_fc = p[W_TH_FC]
    w_fc_trn = p[W_FC_TRN]
    w_th_trn = p[W_TH_TRN]
    w_trn_th = p[W_TRN_TH]
    i_d = p[I_D]
    i_stn = p[I_STN]
    i_gpe = p[I_GPE]
    i_gpi = p[I_GPI]
    i_th = p[I_TH]
    k_d = dt / p[TAU_D]
    k_fs = dt / p[TAU_FS]
    k_stn = dt / p[TAU_STN]
    k_gpe = dt / p[TAU_GPE]
    k_gpi = dt / p[TAU_GPI]
    k_th = dt / p[TAU_TH]
    k_trn = dt / p[TAU_TRN]
    k_fc = dt / p[TAU_FC]
    u_d = p[U_D]
    u_fs = p[U_FS]
    u_stn = p[U_STN]
    u_gpe = p[U_GPE]
    u_gpi = p[U_GPI]
    u_th = p[U_TH]
    u_trn = p[U_TRN]
    u_fc = p[U_FC]

    sum_s = 0.0
    for i in range(n):
        sum_s += s_bg[i]

    for _ in range(n_steps):
        # Previous step's sums and shared units.
        sum_stn = 0.0
        sum_gpe = 0.0
        sum_th = 0.0
        sum_fc = 0.0
        for i in range(n):
            sum_stn += x[STN, i]
            sum_gpe += x[GPE, i]
            sum_th += x[TH, i]
            sum_fc += x[FC, i]
        fs = shared[FS]
        trn = shared[TRN]

        # Eq. 8 (FS) and Eq. 14 (TRN): one unit each.
        new_fs = fs + k_fs * (-fs + w_fc_fs * sum_fc - w_gpe_fs * sum_gpe + w_s_fs * sum_s)
        new_trn = trn + k_trn * (-trn + w_fc_trn * sum_fc + w_th_trn * sum_th)

        for i in range(n):
            d1 = x[D1, i]
            d2 = x[D2, i]
            stn = x[STN, i]
            gpe = x[GPE, i]
            gpi = x[GPI, i]
            th = x[TH, i]
            fc = x[FC, i]
            cortical = w_fc_d * fc - w_gpe_d * gpe + w_s_d * s_bg[i]
            # Eqs. 6, 7: striatal D1 and D2 medium spiny neurons.
            v = d1 + k_d * (-d1 + (1.0 + gamma) * cortical - w_fs_d * fs + i_d)
            x[D1, i] = clip(v, u_d)
            v = d2 + k_d * (-d2 + (1.0 - gamma) * cortical - w_fs_d * fs + i_d)
            x[D2, i] = clip(v, u_d)
            # Eq. 9: STN.
            v = stn + k_stn * (-stn + w_fc_stn * fc - w_gpe_stn * sum_gpe + i_stn)
            x[STN, i] = clip(v, u_stn)
            # Eq. 10: GPe.
            v = gpe + k_gpe * (-gpe - w_d1_gpe * d1 - w_d2_gpe * d2 + w_stn_gpe * sum_stn + i_gpe)
            x[GPE, i] = clip(v, u_gpe)
            # Eq. 11: GPi/SNr, the output.
            v = gpi + k_gpi * (-gpi - w_d1_gpi * d1 + w_stn_gpi * sum_stn - w_gpe_gpi * sum_gpe + i_gpi)
            x[GPI, i] = clip(v, u_gpi)
            # Eq. 12: thalamus.
            v = th + k_th * (-th + w_fc_th * fc - w_trn_th * trn - w_gpi_th * gpi + i_th)
            x[TH, i] = clip(v, u_th)
            # Eq. 13: frontal cortex.
            v = fc + k_fc * (-fc + s_fc[i] + w_th_fc * th)
            x[FC, i] = clip(v, u_fc)

        shared[FS] = clip(new_fs, u_fs)
        shared[TRN] = clip(new_trn, u_trn)
