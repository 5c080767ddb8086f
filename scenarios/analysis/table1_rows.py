"""Table 1's rows: the records of each (condition, model) summarised, the KS tests NA vs A,
and the paper's values beside them (Coninx et al., Table 1 and §3).

`summarise` groups the records by (condition, model) (`scenarios.analysis.claim_stats.groups`)
into one row each: trials, survival times, C_Ep, survivors, the Sleep share, the idle share
(no channel selected), every action's share, the final a_E and a_Ep. `tests`: per condition run
with both models, the two-sample two-sided Kolmogorov-Smirnov D and p (``scipy.stats.ks_2samp``)
between NA and A for the survival times, the durations of the unsuccessful runs and C_Ep.
`PAPER`, `PAPER_KS`: the paper's values (50 environments per condition). The rows are what
``table1.md`` / ``.csv`` (`scenarios.analysis.table1`), its interval section
(`scenarios.analysis.table1_intervals`) and the figures (`scenarios.analysis.figures`) show.
"""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np
from scipy.stats import ks_2samp

from .. import in_paper_order
from ..store.results import MODELS
from .claim_stats import groups

# Coninx et al., Table 1 and §3 (Sleep shares in the text; none given for 1E1Ep)
PAPER = {
    ("1E1Ep", "NA"): {"T": 926.5, "C": 0.0062, "n": 11, "sleep": None},
    ("1E1Ep", "A"): {"T": 1092.0, "C": 0.0062, "n": 18, "sleep": None},
    ("4E1Ep", "NA"): {"T": 1591.4, "C": 0.0060, "n": 37, "sleep": 0.174},
    ("4E1Ep", "A"): {"T": 1504.4, "C": 0.0050, "n": 33, "sleep": 0.500},
    ("1E4Ep", "NA"): {"T": 1559.5, "C": 0.0057, "n": 34, "sleep": 0.287},
    ("1E4Ep", "A"): {"T": 1386.4, "C": 0.0056, "n": 29, "sleep": 0.315},
}
PAPER_KS = {
    ("1E1Ep", "survival"): (0.11, 0.97),
    ("1E1Ep", "C_Ep"): (0.12, 0.84),
    ("4E1Ep", "C_Ep"): (0.86, 0.001),
    ("1E4Ep", "C_Ep"): (0.2, 0.24),
}


def summarise(records: list[dict]) -> dict:
    # The effect names are the records' own (their channel table's names, then "none"), in order.
    effects = list(dict.fromkeys(a for r in records for a in r["action_share"]))
    rows = {}
    for key, rs in groups(records).items():
        T = np.array([r["survival_time_s"] for r in rs])
        rows[key] = {
            "trials": len(rs),
            "T": T,
            "C": np.array([r["ep_consumption_rate"] for r in rs]),
            "survived": np.array([r["survived"] for r in rs]),
            "sleep": float(np.mean([r["action_share"]["Sleep"] for r in rs])),
            "sleep_values": np.array([r["action_share"]["Sleep"] for r in rs], float),
            "none": float(np.mean([r["action_share"]["none"] for r in rs])),
            "shares": {a: float(np.mean([r["action_share"].get(a, 0.0) for r in rs])) for a in effects},
            "a_E": float(np.mean([r["final"]["a_E"] for r in rs])),
            "a_Ep": float(np.mean([r["final"]["a_Ep"] for r in rs])),
            "seeds": [r["seed"] for r in rs],
            "duration": rs[0]["duration_s"],
            "selector": rs[0]["selector"],
        }
    return rows


def ks(a: np.ndarray, b: np.ndarray) -> tuple[float, float] | None:
    if len(a) < 1 or len(b) < 1:
        return None
    res = ks_2samp(a, b)
    return float(res.statistic), float(res.pvalue)


#: What a condition the paper did not run gets in place of the paper's values.
NO_PAPER = {"T": None, "C": None, "n": None, "sleep": None}


def conditions_of(rows) -> list[str]:
    """The conditions of ``rows`` (keys (condition, model)), in the paper's order (`in_paper_order`)."""
    return in_paper_order(c for c, _ in rows)


def paper_rows(rows: dict) -> Iterator[tuple[str, str, dict, dict]]:
    """(condition, model, our row, the paper's values or `NO_PAPER`) of every row of ``rows``, the
    conditions in the paper's order (`conditions_of`), each with its models in `MODELS`' order."""
    for c in conditions_of(rows):
        for m in MODELS:
            if (c, m) in rows:
                yield c, m, rows[(c, m)], PAPER.get((c, m), NO_PAPER)


def tests(rows: dict) -> dict:
    out = {}
    for c in conditions_of(rows):
        if (c, "NA") not in rows or (c, "A") not in rows:
            continue
        na, a = rows[(c, "NA")], rows[(c, "A")]
        out[c] = {
            "survival": ks(na["T"], a["T"]),
            "unsuccessful": ks(na["T"][~na["survived"]], a["T"][~a["survived"]]),
            "C_Ep": ks(na["C"], a["C"]),
            "n_unsuccessful": (int((~na["survived"]).sum()), int((~a["survived"]).sum())),
        }
    return out
