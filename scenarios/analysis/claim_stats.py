"""The statistics the paper's claims are scored with, and the checks they are scored in.

- records grouped by (condition, model) (`groups`) and the conditions run with both models;
- Fisher's exact test on survived/died x NA/A (`fisher_survival`, two-sided,
  ``scipy.stats.fisher_exact``) and the two-sample two-sided Kolmogorov-Smirnov test (`ks`,
  ``scipy.stats.ks_2samp``), the tests of claims (a)-(d) (`scenarios.analysis.claims`);
- mean action shares (`mean_share`, `share_keys`);
- a check (`check`): one criterion's statistic, value, threshold and pass/fail (None: not
  testable), and how checks combine into a claim's verdict (`combine`).

Pure functions of trial records (as `scenarios.analysis.records.planned_records` returns them);
numpy and scipy only (no simulator).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence

import numpy as np
from scipy.stats import fisher_exact, ks_2samp

ORDER = ("1E1Ep", "4E1Ep", "1E4Ep")  # the paper's conditions (scenarios.CONDITIONS)


def finite(x) -> float | None:
    """A float for JSON: None for a missing, infinite or NaN value."""
    if x is None:
        return None
    x = float(x)
    return x if math.isfinite(x) else None


def groups(records: Iterable[dict]) -> dict:
    """{(condition, model): [records, by seed]}."""
    out: dict = {}
    for r in records:
        out.setdefault((r["condition"], r["model"]), []).append(r)
    for rs in out.values():
        rs.sort(key=lambda r: r["seed"])
    return out


def conditions_with_both(g: dict) -> list[str]:
    present = {c for c, m in g if (c, "NA") in g and (c, "A") in g}
    return [c for c in ORDER if c in present] + sorted(present - set(ORDER))


def fisher_survival(na: Sequence[dict], a: Sequence[dict]) -> tuple[list[list[int]], float]:
    """The 2x2 table [[survived NA, died NA], [survived A, died A]] and its two-sided Fisher p."""
    table = [[sum(bool(r["survived"]) for r in rs), sum(not r["survived"] for r in rs)] for rs in (na, a)]
    return table, float(fisher_exact(table, alternative="two-sided")[1])


def ks(x: Sequence[float], y: Sequence[float]) -> tuple[float, float] | None:
    """Two-sample two-sided KS (D, p), or None when a sample is empty."""
    if len(x) < 1 or len(y) < 1:
        return None
    res = ks_2samp(np.asarray(x, float), np.asarray(y, float))
    return float(res.statistic), float(res.pvalue)


def values_of(rs: Sequence[dict], key: str) -> list[float]:
    """The value of ``key`` in each record, as floats."""
    return [float(r[key]) for r in rs]


def mean_share(rs: Sequence[dict], action: str) -> float:
    """The mean over trials of one action's share (0 for a trial whose record lacks it)."""
    return float(np.mean([r["action_share"].get(action, 0.0) for r in rs]))


def share_keys(*sets: Sequence[dict]) -> list[str]:
    keys: list[str] = []
    for rs in sets:
        for r in rs:
            keys += [k for k in r["action_share"] if k not in keys]
    return sorted(k for k in keys if k != "none") + (["none"] if "none" in keys else [])


def check(name: str, statistic: str, value, threshold: str, passed: bool | None, detail: str = "") -> dict:
    out = {
        "name": name,
        "statistic": statistic,
        "value": finite(value) if not isinstance(value, list) else value,
        "threshold": threshold,
        "pass": None if passed is None else bool(passed),
    }
    if detail:
        out["detail"] = detail
    return out


def combine(checks: Sequence[dict]) -> bool | None:
    """False if any check fails, else None if any is not testable, else True."""
    results = [c["pass"] for c in checks]
    if any(p is False for p in results):
        return False
    if any(p is None for p in results) or not results:
        return None
    return True
