"""The paper's claims and their criteria: for each claim, its checks, thresholds and pass/fail.

``python -m scenarios.report DIR`` writes ``claims.md`` and ``claims.json`` beside
``table1.md``. The criteria were fixed before any exploration (issue 9) and are
implemented exactly (here; (e) in `scenarios.analysis.choice_claim`); they are not to be tuned
to the results:

(a) survival unchanged by adaptation, in every condition holding both models: survivors
    NA vs A (Fisher's exact test on survived/died x NA/A, two-sided, pass if p > 0.05)
    and the unsuccessful runs' survival durations (two-sample KS, pass if p > 0.05). If a
    model has no unsuccessful run the KS part is not testable, and the condition passes
    on the Fisher part alone.
(b) 1E1Ep stable: survival times and C_Ep NA vs A (KS, p > 0.05 each); mean final a_E and
    a_Ep under A within 20 % of the reference a_ref_E / a_ref_Ep; every action share
    (``none`` included) under A within 3 percentage points of NA's.
(c) 4E1Ep: Sleep share under A at least twice NA's; C_Ep lower under A (mean) with KS
    p < 0.001, over all trials and over survivors only (both must pass, so that a robot
    starving early cannot pass for an economical one).
(d) 1E4Ep: Sleep's change A - NA smaller (in magnitude) than in 4E1Ep (not testable
    without 4E1Ep); C_Ep NA vs A not different (KS p > 0.05).
(e) choice maps: the share of cells choosing E lower after 4E1Ep and higher after 1E4Ep
    than after 1E1Ep, and each map used has been run in the arena and its mirror image
    with at most 10 % of the cells answering differently (``split_share`` <= 0.10). A map
    without ``split_share`` fails (e) with "maps not mirrored"; a missing map makes (e)
    not testable.

This module holds the criteria (their thresholds and the claims' words) and scores (a)-(d)
from trial records; (e) is scored from the choice maps by `scenarios.analysis.choice_claim`,
with the thresholds here. The statistics are `scenarios.analysis.claim_stats`'s; the effect
sizes beside the paper's (reported, not targeted) are `scenarios.analysis.effect_sizes`'s;
`scenarios.analysis.scorecard` puts them in one card and `scenarios.analysis.scorecard_render`
writes it. Every computation is a pure function of a list of trial records (as
``scenarios.analysis.records.planned_records`` returns them). This module imports numpy and
scipy only (no simulator).
"""

from __future__ import annotations

import math
from collections.abc import Iterable

import numpy as np

from .claim_stats import (
    check,
    combine,
    conditions_with_both,
    fisher_survival,
    groups,
    ks,
    mean_share,
    share_keys,
    values_of,
)

CHOICE_MAPS = ("1E1Ep", "4E1Ep", "1E4Ep")  # the maps (e) compares; rho0 is only shown

ALPHA = 0.05  # "not significantly different": p > ALPHA
STRONG = 0.001  # (c): KS p < STRONG
AVAIL_TOLERANCE = 0.20  # (b): relative distance of a_E, a_Ep from their reference
SHARE_TOLERANCE = 0.03  # (b): absolute distance of an action share, A vs NA
SLEEP_RATIO = 2.0  # (c): Sleep share under A at least twice NA's
SPLIT_MAX = 0.10  # (e): share of cells whose answer differs in the mirror image

CLAIMS = {
    "a": "Motivational adaptation does not modify the agent's survival performances: in all resource settings "
    "the number of successful runs is quite similar, and the unsuccessful runs' survival durations are not "
    "significantly different (KS).",
    "b": "Stability (1E1Ep): a_E and a_Ep remain very close to their initial values, the behavioural allocation "
    "is similar to the one without adaptation, and survival times and energy consumption rates are not "
    "significantly different.",
    "c": "4E1Ep: Sleep is used much more often with adaptation (50.0 % vs 17.4 %), which results in a "
    "significantly lower energy consumption (KS D = 0.86, p < 0.001).",
    "d": "1E4Ep: Sleep activation is not significantly modified (31.5 % vs 28.7 %); energy consumption is not "
    "affected (KS D = 0.2, p = 0.24).",
    "e": "Choice test (Fig. 6): the choice boundary shifts towards the less abundant resource (after 4E1Ep the "
    "robot prefers Ep, after 1E4Ep it prefers E).",
}


def _ks_check(name: str, x, y, *, different: bool = False, detail: str = "") -> dict:
    v = ks(x, y)
    if v is None:
        return check(
            name,
            "KS p",
            None,
            "p < 0.001" if different else "p > 0.05",
            None,
            (detail + "; " if detail else "") + f"not testable: n = {len(x)} and {len(y)}",
        )
    d, p = v
    passed = p < STRONG if different else p > ALPHA
    return check(
        name,
        "KS p",
        p,
        "p < 0.001" if different else "p > 0.05",
        passed,
        (detail + "; " if detail else "") + f"D = {d:.3f}, n = {len(x)} and {len(y)}",
    )


def claim_result(cid: str, checks: list[dict], passed: bool | None, note: str) -> dict:
    """A claim's entry in the scorecard: its words (`CLAIMS`), its checks, its verdict and a note."""
    return {"id": cid, "claim": CLAIMS[cid], "checks": checks, "pass": passed, "note": note}


def claim_a(records: Iterable[dict]) -> dict:
    g = groups(records)
    checks: list[dict] = []
    verdicts: list[bool] = []
    notes: list[str] = []
    for c in conditions_with_both(g):
        na, a = g[(c, "NA")], g[(c, "A")]
        table, p = fisher_survival(na, a)
        fisher = check(
            f"{c}: survivors NA vs A (Fisher exact, two-sided)",
            "Fisher p",
            p,
            "p > 0.05",
            p > ALPHA,
            f"survived/died NA {table[0][0]}/{table[0][1]}, A {table[1][0]}/{table[1][1]}",
        )
        died_na = [float(r["survival_time_s"]) for r in na if not r["survived"]]
        died_a = [float(r["survival_time_s"]) for r in a if not r["survived"]]
        unsuccessful = _ks_check(f"{c}: survival durations of the unsuccessful runs NA vs A", died_na, died_a)
        checks += [fisher, unsuccessful]
        if unsuccessful["pass"] is None:
            notes.append(
                f"{c}: KS part not testable (unsuccessful runs NA {len(died_na)}, A {len(died_a)}); the "
                "condition passes on the Fisher part alone"
            )
            verdicts.append(fisher["pass"])
        else:
            verdicts.append(fisher["pass"] and unsuccessful["pass"])
    if not verdicts:
        return claim_result("a", checks, None, "not testable: no condition holds both models")
    failed = [c for c, v in zip(conditions_with_both(g), verdicts) if not v]
    notes.append("every condition passes" if not failed else "fails in " + ", ".join(failed))
    return claim_result("a", checks, all(verdicts), "; ".join(notes))


def claim_b(records: Iterable[dict]) -> dict:
    g = groups(records)
    if ("1E1Ep", "NA") not in g or ("1E1Ep", "A") not in g:
        return claim_result("b", [], None, "not testable: 1E1Ep not run with both models")
    na, a = g[("1E1Ep", "NA")], g[("1E1Ep", "A")]
    checks = [
        _ks_check("survival times NA vs A", values_of(na, "survival_time_s"), values_of(a, "survival_time_s")),
        _ks_check("C_Ep NA vs A", values_of(na, "ep_consumption_rate"), values_of(a, "ep_consumption_rate")),
    ]
    for res in ("E", "Ep"):
        final = float(np.mean([r["final"][f"a_{res}"] for r in a]))
        ref = float(np.mean([r["parameters"]["selection"]["motivation"][f"a_ref_{res}"] for r in a]))
        rel = abs(final - ref) / ref if ref else math.inf
        checks.append(
            check(
                f"a_{res} under A vs its reference",
                f"|mean a_{res} - a_ref_{res}| / a_ref_{res}",
                rel,
                "<= 0.20",
                rel <= AVAIL_TOLERANCE + 1e-12,
                f"mean final a_{res} {final:.4f}, a_ref_{res} {ref:.4f}",
            )
        )
    for action in share_keys(na, a):
        s_na, s_a = mean_share(na, action), mean_share(a, action)
        diff = abs(s_a - s_na)
        checks.append(
            check(
                f"{action} share A vs NA",
                "|share A - share NA|",
                diff,
                "<= 0.03 (3 points)",
                diff <= SHARE_TOLERANCE + 1e-12,
                f"NA {s_na:.1%}, A {s_a:.1%}",
            )
        )
    passed = combine(checks)
    failing = [c["name"] for c in checks if c["pass"] is False]
    return claim_result(
        "b",
        checks,
        passed,
        "all checks pass" if passed else ("fails: " + "; ".join(failing) if failing else "a check is not testable"),
    )


def claim_c(records: Iterable[dict]) -> dict:
    g = groups(records)
    if ("4E1Ep", "NA") not in g or ("4E1Ep", "A") not in g:
        return claim_result("c", [], None, "not testable: 4E1Ep not run with both models")
    na, a = g[("4E1Ep", "NA")], g[("4E1Ep", "A")]
    s_na, s_a = mean_share(na, "Sleep"), mean_share(a, "Sleep")
    ratio = s_a / s_na if s_na > 0 else (math.inf if s_a > 0 else math.nan)
    checks = [
        check(
            "Sleep share A / NA",
            "Sleep share A / Sleep share NA",
            ratio,
            ">= 2",
            s_a >= SLEEP_RATIO * s_na and s_a > 0,
            f"NA {s_na:.1%}, A {s_a:.1%}",
        )
    ]
    for label, sub_na, sub_a in (
        ("all trials", na, a),
        ("survivors only", [r for r in na if r["survived"]], [r for r in a if r["survived"]]),
    ):
        c_na, c_a = values_of(sub_na, "ep_consumption_rate"), values_of(sub_a, "ep_consumption_rate")
        if c_na and c_a:
            m_na, m_a = float(np.mean(c_na)), float(np.mean(c_a))
            checks.append(
                check(
                    f"C_Ep lower under A ({label})",
                    "mean C_Ep A - mean C_Ep NA",
                    m_a - m_na,
                    "< 0",
                    m_a < m_na,
                    f"NA {m_na:.5f}, A {m_a:.5f}",
                )
            )
        else:
            checks.append(
                check(
                    f"C_Ep lower under A ({label})",
                    "mean C_Ep A - mean C_Ep NA",
                    None,
                    "< 0",
                    None,
                    f"not testable: n = {len(c_na)} and {len(c_a)}",
                )
            )
        checks.append(_ks_check(f"C_Ep NA vs A ({label})", c_na, c_a, different=True))
    passed = combine(checks)
    failing = [c["name"] for c in checks if c["pass"] is False]
    note = (
        "all checks pass"
        if passed
        else "fails: " + "; ".join(failing)
        if failing
        else "not testable: a model has no survivor, and the survivors-only part must pass too"
    )
    return claim_result("c", checks, passed, note)


def sleep_change(g: dict, condition: str) -> float | None:
    if (condition, "NA") not in g or (condition, "A") not in g:
        return None
    return mean_share(g[(condition, "A")], "Sleep") - mean_share(g[(condition, "NA")], "Sleep")


def claim_d(records: Iterable[dict]) -> dict:
    g = groups(records)
    if ("1E4Ep", "NA") not in g or ("1E4Ep", "A") not in g:
        return claim_result("d", [], None, "not testable: 1E4Ep not run with both models")
    d_ep, d_e = sleep_change(g, "1E4Ep"), sleep_change(g, "4E1Ep")
    if d_e is None:
        sleep = check(
            "Sleep change (A - NA) in 1E4Ep smaller than in 4E1Ep",
            "|change 1E4Ep| - |change 4E1Ep|",
            None,
            "< 0",
            None,
            f"not testable: 4E1Ep not run with both models; 1E4Ep change {100 * d_ep:+.1f} points",
        )
    else:
        sleep = check(
            "Sleep change (A - NA) in 1E4Ep smaller than in 4E1Ep",
            "|change 1E4Ep| - |change 4E1Ep|",
            abs(d_ep) - abs(d_e),
            "< 0",
            abs(d_ep) < abs(d_e),
            f"1E4Ep {100 * d_ep:+.1f} points, 4E1Ep {100 * d_e:+.1f} points",
        )
    na, a = g[("1E4Ep", "NA")], g[("1E4Ep", "A")]
    checks = [
        sleep,
        _ks_check("C_Ep NA vs A", values_of(na, "ep_consumption_rate"), values_of(a, "ep_consumption_rate")),
    ]
    passed = combine(checks)
    failing = [c["name"] for c in checks if c["pass"] is False]
    note = (
        "all checks pass" if passed else "fails: " + "; ".join(failing) if failing else "not testable: needs 4E1Ep too"
    )
    return claim_result("d", checks, passed, note + " (the Sleep change is compared in magnitude)")
