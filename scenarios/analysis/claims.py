"""The paper's claims as a scorecard: for each claim, its statistics, thresholds and pass/fail.

``python -m scenarios.report DIR`` writes ``claims.md`` and ``claims.json`` beside
``table1.md``. The criteria were fixed before any exploration (issue 9) and are
implemented here exactly; they are not to be tuned to the results:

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

Beside them, effect sizes against the paper's (reported, not targeted).

Every computation is a pure function of a list of trial records (as
``scenarios.analysis.report.planned_records`` returns them) and a dict of choice-map summaries
keyed by exposure label. This module imports numpy and scipy only (no simulator).
"""

from __future__ import annotations

import json
import math
from collections.abc import Iterable, Sequence

import numpy as np
from scipy.stats import fisher_exact, ks_2samp

ORDER = ("1E1Ep", "4E1Ep", "1E4Ep")  # the paper's conditions (scenarios.CONDITIONS)
CHOICE_MAPS = ("1E1Ep", "4E1Ep", "1E4Ep")  # the maps (e) compares; rho0 is only shown
REPORTED_SEEDS = range(0, 50)
EXPLORATION_SEED_MIN = 1000

ALPHA = 0.05  # "not significantly different": p > ALPHA
STRONG = 0.001  # (c): KS p < STRONG
AVAIL_TOLERANCE = 0.20  # (b): relative distance of a_E, a_Ep from their reference
SHARE_TOLERANCE = 0.03  # (b): absolute distance of an action share, A vs NA
SLEEP_RATIO = 2.0  # (c): Sleep share under A at least twice NA's
SPLIT_MAX = 0.10  # (e): share of cells whose answer differs in the mirror image

PAPER_EFFECTS = {
    "sleep_ratio_4E1Ep": 0.500 / 0.174,
    "c_ep_relative_fall_4E1Ep": (0.0060 - 0.0050) / 0.0060,
    "ks_d_c_ep_4E1Ep": 0.86,
    "ks_d_c_ep_1E4Ep": 0.2,
}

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


# ----------------------------------------------------------------------------- statistics


def _finite(x) -> float | None:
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


def _values(rs: Sequence[dict], key: str) -> list[float]:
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
        "value": _finite(value) if not isinstance(value, list) else value,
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


def _claim(cid: str, checks: list[dict], passed: bool | None, note: str) -> dict:
    return {"id": cid, "claim": CLAIMS[cid], "checks": checks, "pass": passed, "note": note}


# ----------------------------------------------------------------------------- the claims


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
        return _claim("a", checks, None, "not testable: no condition holds both models")
    failed = [c for c, v in zip(conditions_with_both(g), verdicts) if not v]
    notes.append("every condition passes" if not failed else "fails in " + ", ".join(failed))
    return _claim("a", checks, all(verdicts), "; ".join(notes))


def claim_b(records: Iterable[dict]) -> dict:
    g = groups(records)
    if ("1E1Ep", "NA") not in g or ("1E1Ep", "A") not in g:
        return _claim("b", [], None, "not testable: 1E1Ep not run with both models")
    na, a = g[("1E1Ep", "NA")], g[("1E1Ep", "A")]
    checks = [
        _ks_check("survival times NA vs A", _values(na, "survival_time_s"), _values(a, "survival_time_s")),
        _ks_check("C_Ep NA vs A", _values(na, "ep_consumption_rate"), _values(a, "ep_consumption_rate")),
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
    return _claim(
        "b",
        checks,
        passed,
        "all checks pass" if passed else ("fails: " + "; ".join(failing) if failing else "a check is not testable"),
    )


def claim_c(records: Iterable[dict]) -> dict:
    g = groups(records)
    if ("4E1Ep", "NA") not in g or ("4E1Ep", "A") not in g:
        return _claim("c", [], None, "not testable: 4E1Ep not run with both models")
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
        c_na, c_a = _values(sub_na, "ep_consumption_rate"), _values(sub_a, "ep_consumption_rate")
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
    return _claim("c", checks, passed, note)


def sleep_change(g: dict, condition: str) -> float | None:
    if (condition, "NA") not in g or (condition, "A") not in g:
        return None
    return mean_share(g[(condition, "A")], "Sleep") - mean_share(g[(condition, "NA")], "Sleep")


def claim_d(records: Iterable[dict]) -> dict:
    g = groups(records)
    if ("1E4Ep", "NA") not in g or ("1E4Ep", "A") not in g:
        return _claim("d", [], None, "not testable: 1E4Ep not run with both models")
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
    checks = [sleep, _ks_check("C_Ep NA vs A", _values(na, "ep_consumption_rate"), _values(a, "ep_consumption_rate"))]
    passed = combine(checks)
    failing = [c["name"] for c in checks if c["pass"] is False]
    note = (
        "all checks pass" if passed else "fails: " + "; ".join(failing) if failing else "not testable: needs 4E1Ep too"
    )
    return _claim("d", checks, passed, note + " (the Sleep change is compared in magnitude)")


def mirrored_share_e(summary: dict) -> float | None:
    """The E share of the mirror-image map, if the summary carries one."""
    mirror = summary.get("mirror")
    if isinstance(mirror, dict) and "share_E" in mirror:
        return float(mirror["share_E"])
    if "share_E_mirrored" in summary:
        return float(summary["share_E_mirrored"])
    return None


def claim_e(choice: dict) -> dict:
    """``choice``: {exposure label: choice-map summary (share_E, ..., optionally split_share)}."""
    missing = [m for m in CHOICE_MAPS if m not in choice]
    if missing:
        return _claim("e", [], None, "not testable: choice maps missing: " + ", ".join(missing))
    e = {m: float(choice[m]["share_E"]) for m in CHOICE_MAPS}
    checks = [
        check(
            "E share after 4E1Ep lower than after 1E1Ep",
            "share_E(4E1Ep) - share_E(1E1Ep)",
            e["4E1Ep"] - e["1E1Ep"],
            "< 0",
            e["4E1Ep"] < e["1E1Ep"],
            f"4E1Ep {e['4E1Ep']:.1%}, 1E1Ep {e['1E1Ep']:.1%}",
        ),
        check(
            "E share after 1E4Ep higher than after 1E1Ep",
            "share_E(1E4Ep) - share_E(1E1Ep)",
            e["1E4Ep"] - e["1E1Ep"],
            "> 0",
            e["1E4Ep"] > e["1E1Ep"],
            f"1E4Ep {e['1E4Ep']:.1%}, 1E1Ep {e['1E1Ep']:.1%}",
        ),
    ]
    unmirrored = []
    for m in CHOICE_MAPS:
        split = choice[m].get("split_share")
        mirrored = mirrored_share_e(choice[m])
        extra = "" if mirrored is None else f"; E share of the mirrored map {mirrored:.1%}"
        if split is None:
            unmirrored.append(m)
            checks.append(
                check(
                    f"map {m} survives mirroring",
                    "split_share",
                    None,
                    "<= 0.10",
                    False,
                    "maps not mirrored: the map was not run in the arena's mirror image" + extra,
                )
            )
        else:
            split = float(split)
            checks.append(
                check(
                    f"map {m} survives mirroring",
                    "split_share",
                    split,
                    "<= 0.10",
                    split <= SPLIT_MAX + 1e-12,
                    f"{split:.1%} of the cells answer differently in the mirror image" + extra,
                )
            )
    if "rho0" in choice:
        split = choice["rho0"].get("split_share")
        rho0 = f"; rho0 (shown, not used): E share {float(choice['rho0']['share_E']):.1%}" + (
            "" if split is None else f", split share {float(split):.1%}"
        )
    else:
        rho0 = ""
    passed = combine(checks)
    if unmirrored:
        note = (
            "FAIL: maps not mirrored (" + ", ".join(unmirrored) + "); a choice is a choice only if it survives "
            "mirroring, and the criterion requires it"
        )
        directions = [c["pass"] for c in checks[:2]]
        note += "; the directions " + ("hold" if all(directions) else "do not hold") + " in the unmirrored maps"
    else:
        failing = [c["name"] for c in checks if c["pass"] is False]
        note = "all checks pass" if passed else "fails: " + "; ".join(failing)
    return _claim("e", checks, passed, note + rho0)


def effect_sizes(records: Iterable[dict]) -> dict:
    """Effect sizes beside the paper's: reported, not targeted."""
    g = groups(records)
    out = {}

    def entry(ours, paper, what):
        return {"ours": _finite(ours), "paper": paper, "what": what}

    if ("4E1Ep", "NA") in g and ("4E1Ep", "A") in g:
        na, a = g[("4E1Ep", "NA")], g[("4E1Ep", "A")]
        s_na, s_a = mean_share(na, "Sleep"), mean_share(a, "Sleep")
        c_na, c_a = (
            float(np.mean(_values(na, "ep_consumption_rate"))),
            float(np.mean(_values(a, "ep_consumption_rate"))),
        )
        k = ks(_values(na, "ep_consumption_rate"), _values(a, "ep_consumption_rate"))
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
        k = ks(_values(g[("1E4Ep", "NA")], "ep_consumption_rate"), _values(g[("1E4Ep", "A")], "ep_consumption_rate"))
        out["ks_d_c_ep_1E4Ep"] = entry(
            None if k is None else k[0], PAPER_EFFECTS["ks_d_c_ep_1E4Ep"], "KS D of C_Ep NA vs A in 1E4Ep"
        )
    return out


def seed_set(seeds: Iterable[int]) -> str:
    """Which seed set: the reported seeds (0-49), exploration seeds (>= 1000), or another set."""
    seeds = set(int(s) for s in seeds)
    if not seeds:
        return "no seeds"
    if seeds <= set(REPORTED_SEEDS):
        return "reported"
    if min(seeds) >= EXPLORATION_SEED_MIN:
        return "exploration"
    return "mixed" if seeds & set(REPORTED_SEEDS) else "other"


def settings_summary(settings: dict | None, records: Sequence[dict]) -> dict:
    settings = settings or {}
    used = sorted({int(r["seed"]) for r in records})
    planned = [int(s) for s in settings.get("seeds", used)]
    return {
        "selector": settings.get("selector"),
        "duration_s": settings.get("duration_s"),
        "seeds": planned,
        "seeds_in_records": used,
        "seed_set": seed_set(planned),
        "version": settings.get("version"),
        "trials": len(records),
    }


def scorecard(records: Sequence[dict], choice: dict | None = None, settings: dict | None = None) -> dict:
    """Every claim's checks and verdict, the effect sizes, and the folder's planned settings."""
    records = list(records)
    claims = [claim_a(records), claim_b(records), claim_c(records), claim_d(records), claim_e(choice or {})]
    return {"claims": claims, "effect_sizes": effect_sizes(records), "settings": settings_summary(settings, records)}


# ----------------------------------------------------------------------------- rendering


def verdict(passed: bool | None) -> str:
    return "NOT TESTABLE" if passed is None else "PASS" if passed else "FAIL"


def _fmt(v) -> str:
    if v is None:
        return "n/a"
    if isinstance(v, list):
        return json.dumps(v)
    v = float(v)
    if v != 0 and abs(v) < 0.001:
        return f"{v:.2e}"
    return f"{v:.4g}"


def _seed_words(summary: dict) -> str:
    kind = summary["seed_set"]
    seeds = summary["seeds"]
    span = f"{min(seeds)}..{max(seeds)}" if seeds else "none"
    if kind == "reported":
        return f"**Warning: seeds {span} are the REPORTED seeds (0–49), not exploration seeds (>= 1000).**"
    if kind == "exploration":
        return f"**Seeds {span}: EXPLORATION seeds (>= 1000), not the reported set (0–49).**"
    if kind == "mixed":
        return f"**Seeds {span}: a MIX that includes reported seeds (0–49) with others.**"
    return f"**Seeds {span}: neither the reported set (0–49) nor the exploration set (>= 1000).**"


def _cell(text) -> str:
    """Text for a Markdown table cell (a literal | would end the cell)."""
    return str(text).replace("|", "\\|")


def summary_table(card: dict) -> str:
    """The one-line-per-claim PASS/FAIL table (also printed by the report)."""
    lines = ["| claim | verdict | note |", "|---|---|---|"]
    for c in card["claims"]:
        lines.append(f"| ({c['id']}) | {verdict(c['pass'])} | {_cell(c['note'])} |")
    return "\n".join(lines)


def render_markdown(card: dict) -> str:
    s = card["settings"]
    duration = "?" if s["duration_s"] is None else f"{s['duration_s']:g}"
    md = [
        "# The paper's claims, scored",
        "",
        _seed_words(s),
        "",
        f"Planned settings (manifest.json): selector {s['selector']}, duration {duration} s, "
        f"{len(s['seeds'])} seeds, project version {s['version']}; {s['trials']} trials counted "
        f"from {len(s['seeds_in_records'])} seeds.",
        "",
        "The criteria were fixed before any exploration (issue 9; `scenarios/analysis/claims.py`): KS is the two-sample "
        "two-sided `scipy.stats.ks_2samp`, Fisher the two-sided `scipy.stats.fisher_exact`.",
        "",
        "## Summary",
        "",
        summary_table(card),
        "",
    ]
    for c in card["claims"]:
        md += [f"## ({c['id']}) {verdict(c['pass'])}", "", f"> {c['claim']}", ""]
        if c["checks"]:
            md += ["| check | statistic | value | threshold | result | detail |", "|---|---|---|---|---|---|"]
            for k in c["checks"]:
                md.append(
                    f"| {_cell(k['name'])} | {_cell(k['statistic'])} | {_fmt(k['value'])} | "
                    f"{_cell(k['threshold'])} | {verdict(k['pass'])} | {_cell(k.get('detail', ''))} |"
                )
            md.append("")
        md += [f"Note: {c['note']}.", ""]
    md += [
        "## Effect sizes beside the paper's (reported, not targeted)",
        "",
        "| effect | ours | paper |",
        "|---|---|---|",
    ]
    for e in card["effect_sizes"].values():
        md.append(f"| {e['what']} | {_fmt(e['ours'])} | {_fmt(e['paper'])} |")
    if not card["effect_sizes"]:
        md.append("| (4E1Ep and 1E4Ep not run) | n/a | n/a |")
    return "\n".join(md) + "\n"


def render_json(card: dict) -> str:
    return json.dumps(card, indent=1, allow_nan=False) + "\n"
