"""The sensitivity study's factors and outcomes, and their analysis (issue 9, item 4).

`FACTORS`: the continuous parameters the Morris screening varies (Morris 1991, SALib's
``morris.analyze`` with Campolongo's μ*), each with its range; `OUTCOMES`: what is measured of
each point's study row (`outcomes`). `analyse_morris` gives μ*, μ and σ per factor and outcome,
and per factor, claim and level the share of points that pass; `render` writes
``sensitivity.md`` and `figure` ``sensitivity.png``, from stored results alone.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..store.files import atomic_path

#: Continuous factors: name -> (what it sets, low, high, integer). ρ0 factors set both channels
#: of the pair (E and Ep) at once.
FACTORS = {
    "k_appetitive": ("motivation.k_appetitive", 0.0, 0.3, False),
    "k_sleep": ("motivation.k_sleep", 0.0, 0.3, False),
    "rho_min_appetitive": ("motivation.rho_min", 0.1, 0.5, False),
    "rho_max_sleep": ("motivation.rho_max_sleep", 0.5, 0.9, False),
    "rho0_approach": ("motivation.rho0.ApproachE+ApproachEp", 0.6, 0.9, False),
    "rho0_wander": ("motivation.rho0.WanderE+WanderEp", 0.6, 0.9, False),
    "window_periods": ("motivation.window_periods", 2, 16, True),
    "period_s": ("motivation.period_s", 10.0, 50.0, False),
}


#: Outcomes of one point, from its study row (`scenarios.procedures.study_summary.summarise_variant`).
OUTCOMES = {
    "sleep_ratio_4E1Ep": "Sleep share A / NA in 4E1Ep",
    "c_ep_fall_survivors_4E1Ep": "relative fall of C_Ep over survivors, (NA − A) / NA, 4E1Ep",
    "survival_change_4E1Ep": "survivors A − NA (share of environments), 4E1Ep",
    "idle_A_4E1Ep": "share of time nothing is selected, model A, 4E1Ep",
    "survival_change_1E1Ep": "survivors A − NA (share of environments), 1E1Ep",
    "sleep_change_gap": "Sleep change (A − NA) in 1E4Ep minus that in 4E1Ep",
    "c_ep_fall_1E4Ep": "relative fall of C_Ep, (NA − A) / NA, 1E4Ep (claim (d) wants none)",
}


CLAIM_IDS = ("a", "b", "c", "d")


def morris_problem() -> dict:
    return {"num_vars": len(FACTORS), "names": list(FACTORS), "bounds": [[lo, hi] for _, lo, hi, _ in FACTORS.values()]}


def outcomes(row: dict) -> dict:
    """The `OUTCOMES` of one study row (None where a group is missing)."""

    def group(c, m):
        return row.get(f"{c}_{m}") or {}

    na4, a4 = group("4E1Ep", "NA"), group("4E1Ep", "A")
    na1, a1 = group("1E1Ep", "NA"), group("1E1Ep", "A")
    na14, a14 = group("1E4Ep", "NA"), group("1E4Ep", "A")
    out = {k: None for k in OUTCOMES}
    if na4 and a4:
        out["sleep_ratio_4E1Ep"] = a4["sleep"] / na4["sleep"] if na4["sleep"] > 0 else None
        if na4.get("c_ep_survivors") and a4.get("c_ep_survivors"):
            out["c_ep_fall_survivors_4E1Ep"] = (na4["c_ep_survivors"] - a4["c_ep_survivors"]) / na4["c_ep_survivors"]
        out["survival_change_4E1Ep"] = (a4["survived"] - na4["survived"]) / max(1, a4["n"])
        out["idle_A_4E1Ep"] = a4["idle"]
    if na1 and a1:
        out["survival_change_1E1Ep"] = (a1["survived"] - na1["survived"]) / max(1, a1["n"])
    if na14 and a14 and na14["c_ep"] > 0:
        out["c_ep_fall_1E4Ep"] = (na14["c_ep"] - a14["c_ep"]) / na14["c_ep"]
    if na4 and a4 and na14 and a14:
        out["sleep_change_gap"] = abs(a14["sleep"] - na14["sleep"]) - abs(a4["sleep"] - na4["sleep"])
    return out


def analyse_morris(points: np.ndarray, rows: dict, levels: int) -> dict:
    """μ*, μ and σ per factor and outcome (SALib), and per factor, claim and level the share
    of points that pass."""
    from SALib.analyze import morris

    names = [f"morris-{i:03d}" for i in range(len(points))]
    problem = morris_problem()
    result: dict = {"factors": list(FACTORS), "outcomes": {}, "claims": {}}
    for outcome in OUTCOMES:
        y = np.array([np.nan if rows[n]["outcomes"][outcome] is None else rows[n]["outcomes"][outcome] for n in names])
        if np.isnan(y).any():  # an undefined outcome (e.g. no survivor) is the mean of the others
            y = np.where(np.isnan(y), np.nanmean(y) if np.isfinite(y).any() else 0.0, y)
        si = morris.analyze(problem, points, y, num_levels=levels, print_to_console=False, seed=1)
        result["outcomes"][outcome] = {
            f: {
                "mu_star": float(si["mu_star"][i]),
                "mu": float(si["mu"][i]),
                "sigma": float(si["sigma"][i]),
                "mu_star_conf": float(si["mu_star_conf"][i]),
            }
            for i, f in enumerate(FACTORS)
        }
    for j, factor in enumerate(FACTORS):
        per_level: dict = {}
        for i, n in enumerate(names):
            level = round(float(points[i, j]), 4)
            per_level.setdefault(level, []).append(rows[n]["verdicts"])
        result["claims"][factor] = {
            str(level): {c: float(np.mean([bool(v.get(c)) for v in vs])) for c in CLAIM_IDS} | {"points": len(vs)}
            for level, vs in sorted(per_level.items())
        }
    return result


def render(base_row: dict | None, oat_rows: list[dict], morris: dict | None, meta: dict) -> str:
    lines = [
        "# What the claims depend on (issue 9, item 4)",
        "",
        *([f"Made by project version {meta['version']} (the points' records).", ""] if meta.get("version") else []),
        f"Around the base `{meta['base']}`; exploration seeds {meta['seeds'][0]}..{meta['seeds'][-1]} "
        f"({len(meta['seeds'])} environments per condition and model), 30-min trials, a_ref re-measured "
        f"for every point ({meta['calibrate_seeds']} calibration seeds); {meta['points']} points, "
        f"{meta['trials']} trials; wall time {meta['wall_s'] / 60:.0f} min on this machine over "
        f"{meta.get('invocations', 1)} invocation(s) (runs.jsonl).",
        "",
        "Claims (a)–(d) as `scenarios/analysis/claims.py` scores them; with so few environments per point a "
        "verdict is noisy (a Fisher or KS test on 4 vs 4 runs has little power, so 'not different' passes "
        "easily and 'different, p < 0.001' cannot pass at all): read the outcomes' trends, not single "
        "verdicts.",
        "",
    ]
    lines += [
        "## One at a time",
        "",
        "| variant | (a) | (b) | (c) | (d) | " + " | ".join(OUTCOMES) + " |",
        "|---|---|---|---|---|" + "---|" * len(OUTCOMES),
    ]
    for r in ([base_row] if base_row else []) + oat_rows:
        v = r["verdicts"]
        cells = [("–" if r["outcomes"][o] is None else f"{r['outcomes'][o]:.3g}") for o in OUTCOMES]
        lines.append(
            f"| {r['variant']} | "
            + " | ".join("PASS" if v.get(c) else "fail" for c in CLAIM_IDS)
            + " | "
            + " | ".join(cells)
            + " |"
        )
    lines += ["", "Outcomes: " + "; ".join(f"`{k}`: {v}" for k, v in OUTCOMES.items()) + ".", ""]
    if morris:
        lines += [
            "## Morris screening: μ* (σ) per factor and outcome",
            "",
            "| factor | range | " + " | ".join(OUTCOMES) + " |",
            "|---|---|" + "---|" * len(OUTCOMES),
        ]
        for f, (_target, lo, hi, _) in FACTORS.items():
            cells = [
                f"{morris['outcomes'][o][f]['mu_star']:.3g} ({morris['outcomes'][o][f]['sigma']:.2g})" for o in OUTCOMES
            ]
            lines.append(f"| {f} | {lo:g}–{hi:g} | " + " | ".join(cells) + " |")
        lines += [
            "",
            "## Over which range each claim holds (share of Morris points passing, by level)",
            "",
            "| factor | level | points | (a) | (b) | (c) | (d) |",
            "|---|---|---|---|---|---|---|",
        ]
        for f, levels in morris["claims"].items():
            for level, share in levels.items():
                lines.append(
                    f"| {f} | {float(level):g} | {share['points']} | "
                    + " | ".join(f"{share[c]:.0%}" for c in CLAIM_IDS)
                    + " |"
                )
    return "\n".join(lines) + "\n"


def figure(morris: dict, path: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    n = len(OUTCOMES)
    fig, axes = plt.subplots(2, (n + 1) // 2 + 1, figsize=(4.2 * ((n + 1) // 2 + 1), 7.5))
    axes = axes.ravel()
    for ax, outcome in zip(axes, OUTCOMES):
        data = morris["outcomes"][outcome]
        for f in FACTORS:
            ax.scatter(data[f]["mu_star"], data[f]["sigma"], s=18)
            ax.annotate(f, (data[f]["mu_star"], data[f]["sigma"]), fontsize=7)
        ax.set_title(outcome, fontsize=9)
        ax.set_xlabel("μ*")
        ax.set_ylabel("σ")
    ax = axes[n]
    factors = list(FACTORS)
    for c in CLAIM_IDS:
        share = [np.mean([v[c] for v in morris["claims"][f].values()]) for f in factors]
        ax.plot(range(len(factors)), share, marker="o", label=f"({c})")
    ax.set_xticks(range(len(factors)), factors, rotation=60, fontsize=7)
    ax.set_ylim(-0.05, 1.05)
    ax.set_title("share of Morris points passing each claim", fontsize=9)
    ax.legend(fontsize=7)
    for extra in axes[n + 1 :]:
        extra.axis("off")
    fig.tight_layout()
    with atomic_path(path) as tmp:  # an interrupt leaves the old figure or none, never half of one
        fig.savefig(tmp, dpi=110)
    plt.close(fig)
    return path
