"""Effect sizes beside the paper's (Coninx et al., Table 1 and §3): reported, not targeted.

The Sleep share ratio A / NA and the relative fall of the mean C_Ep in 4E1Ep (paper 50.0 /
17.4 and (0.0060 - 0.0050) / 0.0060), and the KS D of C_Ep NA vs A in 4E1Ep (paper 0.86)
and 1E4Ep (paper 0.2). They sit beside the claims' verdicts in the scorecard
(`scenarios.analysis.scorecard`) and decide none of them. A pure function of trial records
(numpy and scipy only, no simulator).
"""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np

from .claim_stats import finite, groups, ks, mean_share, values_of

PAPER_EFFECTS = {
    "sleep_ratio_4E1Ep": 0.500 / 0.174,
    "c_ep_relative_fall_4E1Ep": (0.0060 - 0.0050) / 0.0060,
    "ks_d_c_ep_4E1Ep": 0.86,
    "ks_d_c_ep_1E4Ep": 0.2,
}


def effect_sizes(records: Iterable[dict]) -> dict:
    """Effect sizes beside the paper's: reported, not targeted."""
    g = groups(records)
    out = {}

    def entry(ours, paper, what):
        return {"ours": finite(ours), "paper": paper, "what": what}

    if ("4E1Ep", "NA") in g and ("4E1Ep", "A") in g:
        na, a = g[("4E1Ep", "NA")], g[("4E1Ep", "A")]
        s_na, s_a = mean_share(na, "Sleep"), mean_share(a, "Sleep")
        c_na, c_a = (
            float(np.mean(values_of(na, "ep_consumption_rate"))),
            float(np.mean(values_of(a, "ep_consumption_rate"))),
        )
        k = ks(values_of(na, "ep_consumption_rate"), values_of(a, "ep_consumption_rate"))
        out["sleep_ratio_4E1Ep"] = entry(
            s_a / s_na if s_na > 0 else None,
            PAPER_EFFECTS["sleep_ratio_4E1Ep"],
            "Sleep share A / NA in 4E1Ep (paper 50.0 / 17.4)",
        )
        out["c_ep_relative_fall_4E1Ep"] = entry(
            (c_na - c_a) / c_na if c_na else None,
            PAPER_EFFECTS["c_ep_relative_fall_4E1Ep"],
            "relative fall of mean C_Ep, (NA - A) / NA, in 4E1Ep (paper (0.0060 - 0.0050) / 0.0060)",
        )
        out["ks_d_c_ep_4E1Ep"] = entry(
            None if k is None else k[0], PAPER_EFFECTS["ks_d_c_ep_4E1Ep"], "KS D of C_Ep NA vs A in 4E1Ep"
        )
    if ("1E4Ep", "NA") in g and ("1E4Ep", "A") in g:
        k = ks(
            values_of(g[("1E4Ep", "NA")], "ep_consumption_rate"), values_of(g[("1E4Ep", "A")], "ep_consumption_rate")
        )
        out["ks_d_c_ep_1E4Ep"] = entry(
            None if k is None else k[0], PAPER_EFFECTS["ks_d_c_ep_1E4Ep"], "KS D of C_Ep NA vs A in 1E4Ep"
        )
    return out
