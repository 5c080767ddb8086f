"""Published results the project reproduces, as data (each with where it is printed)."""

from __future__ import annotations

#: Girard et al. 2008, §5.2 (../shared/spec/girard2008-task.md): 20 layouts, one trial per
#: layout and selector, 15-min cap. Survival in s; C_Ep is the Ep extracted per second.
GIRARD2008 = {
    "condition": "girard2008",
    "layouts": 20,
    "selectors": {
        "cbg": {"survival_mean_s": 687.0, "survival_sd_s": 244.0, "c_ep_mean": 0.93e-2, "c_ep_sd": 0.30e-3},
        "ite": {"survival_mean_s": 737.0, "survival_sd_s": 218.0, "c_ep_mean": 1.17e-2, "c_ep_sd": 1.17e-3},
    },
    "ks_survival": {"D": 0.2, "p": 0.771},
    "source": "Girard, Tabareau, Pham, Berthoz & Slotine 2008, Neural Networks 21, §5.2",
}

#: Published values by condition name.
PUBLISHED = {GIRARD2008["condition"]: GIRARD2008}
