"""``table1.md`` and ``table1.csv``: Table 1 reproduced (Coninx et al., Table 1 and §3).

Per condition and model: trials, mean survival time, mean C_Ep, survivors, Sleep share and
idle share, with the paper's Table 1 values beside ours (in brackets); the 95 % intervals
(`scenarios.analysis.table1_intervals`); two-sample Kolmogorov-Smirnov D and p between NA and
A for the survival times, the durations of the unsuccessful runs and C_Ep, beside the paper's;
every action's share; and the E shares of the experiment's choice maps (Fig. 6), with their
real grid (`scenarios.analysis.choice_maps`). The header states the folder's planned settings
(selector, duration, seeds, version, parameter digests). The rows are
`scenarios.analysis.table1_rows`'s.
"""

from __future__ import annotations

import csv
from collections.abc import Sequence
from pathlib import Path

from ..store.files import atomic_path, write_text
from ..store.fingerprint import digest
from .choice_maps import grid_text
from .table1_intervals import interval_table
from .table1_rows import PAPER_KS, paper_rows


def _paper(value, fmt="{}") -> str:
    return "–" if value is None else fmt.format(value)


def _fmt_ks(v) -> str:
    if v is None:
        return "n/a"
    d, p = v
    return f"D = {d:.2f}, p = {p:.3g}" if p >= 0.001 else f"D = {d:.2f}, p < 0.001"


def seed_text(seeds: Sequence[int]) -> str:
    """``0..49`` for a run of consecutive seeds, else the list."""
    seeds = sorted(seeds)
    if seeds and seeds == list(range(seeds[0], seeds[-1] + 1)) and len(seeds) > 2:
        return f"{seeds[0]}..{seeds[-1]}"
    return ", ".join(map(str, seeds))


def settings_line(settings: dict) -> str:
    """The folder's planned settings in one sentence (from its manifest)."""
    conditions = ", ".join(f"{c} (parameters {digest(v)})" for c, v in settings["conditions"].items())
    return (
        f"Planned settings (manifest.json): selector {settings['selector']}, duration {settings['duration_s']:g} s, "
        f"seeds {seed_text(settings['seeds'])}, models {' and '.join(settings['models'])}, project version "
        f"{settings['version']}; conditions {conditions}. Only trials with these fingerprints are counted."
    )


def write_tables(out: Path, rows: dict, ks_results: dict, choice: list[dict], settings: dict) -> list[Path]:
    header = [
        "condition",
        "model",
        "trials",
        "mean_T_survival_s",
        "mean_C_Ep",
        "n_survived",
        "sleep_share",
        "idle_share",
        "mean_final_a_E",
        "mean_final_a_Ep",
        "paper_mean_T_survival_s",
        "paper_mean_C_Ep",
        "paper_n_survived_of_50",
        "paper_sleep_share",
    ]
    lines = []
    for c, m, r, p in paper_rows(rows):
        lines.append(
            [
                c,
                m,
                r["trials"],
                f"{r['T'].mean():.1f}",
                f"{r['C'].mean():.5f}",
                int(r["survived"].sum()),
                f"{r['sleep']:.3f}",
                f"{r['none']:.3f}",
                f"{r['a_E']:.2f}",
                f"{r['a_Ep']:.2f}",
                *("" if p[k] is None else p[k] for k in ("T", "C", "n", "sleep")),
            ]
        )
    with atomic_path(out / "table1.csv") as tmp, open(tmp, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(header)
        w.writerows(lines)
        for c, t in ks_results.items():
            for name in ("survival", "unsuccessful", "C_Ep"):
                v = t[name]
                w.writerow(
                    [
                        c,
                        f"KS NA vs A: {name}",
                        "",
                        "" if v is None else f"{v[0]:.4f}",
                        "" if v is None else f"{v[1]:.4g}",
                    ]
                )

    any_row = next(iter(rows.values()))
    md = [
        "# Table 1, reproduced",
        "",
        settings_line(settings),
        "",
        f"Selector {any_row['selector'].upper()}, trials of at most {any_row['duration']:g} s; each row's "
        "environments are seeds "
        f"{min(any_row['seeds'])}..{max(any_row['seeds'])}, run with model NA (rho frozen) and model A (rho "
        "adapts) on the same layouts. Paper values (Coninx et al., Table 1 and §3) in brackets; the paper ran "
        "50 environments per condition.",
        "",
        "| resources | model | trials | ⟨T_survival⟩ (s) | ⟨C_Ep⟩ (Ep/s) | n_survival | Sleep share | idle share |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for c, m, r, p in paper_rows(rows):
        ps = "" if p["sleep"] is None else f" [{p['sleep']:.1%}]"
        pn = "" if p["n"] is None else f" [{p['n']}/50]"
        md.append(
            f"| {c} | {m} | {r['trials']} | {r['T'].mean():.1f} [{_paper(p['T'])}] | {r['C'].mean():.4f} "
            f"[{_paper(p['C'])}] | {int(r['survived'].sum())}/{r['trials']}{pn} | {r['sleep']:.1%}{ps} | "
            f"{r['none']:.1%} |"
        )
    md += [
        "",
        "Idle share: the time no channel was selected (the robot stands still at the waking rate); "
        "the paper reports none.",
        "",
        *interval_table(rows),
        "",
        "## Kolmogorov–Smirnov tests, NA vs A (two-sample, two-sided, scipy.stats.ks_2samp)",
        "",
        "| resources | survival times | survival times of the unsuccessful runs (n NA, n A) | C_Ep |",
        "|---|---|---|---|",
    ]
    for c, t in ks_results.items():
        ps = PAPER_KS.get((c, "survival"))
        pc = PAPER_KS.get((c, "C_Ep"))
        paper_s = f" [D = {ps[0]}, p = {ps[1]}]" if ps else ""
        paper_c = f" [D = {pc[0]}, p {'<' if pc[1] <= 0.001 else '='} {pc[1]}]" if pc else ""
        n_na, n_a = t["n_unsuccessful"]
        md.append(
            f"| {c} | {_fmt_ks(t['survival'])}{paper_s} | {_fmt_ks(t['unsuccessful'])} ({n_na}, {n_a}) | "
            f"{_fmt_ks(t['C_Ep'])}{paper_c} |"
        )
    md += [
        "",
        "The paper reports the survival-time test only for 1E1Ep and, for the unsuccessful runs, only "
        "that none differed significantly.",
        "",
        "## Action shares (mean share of the time each action took effect)",
        "",
        "| resources | model | " + " | ".join(any_row["shares"]) + " |",
        "|---|---|" + "---|" * len(any_row["shares"]),
    ]
    for c, m, r, _ in paper_rows(rows):
        md.append(f"| {c} | {m} | " + " | ".join(f"{v:.1%}" for v in r["shares"].values()) + " |")
    if choice:
        grids = list(dict.fromkeys(grid_text(s) for s in choice))
        md += [
            "",
            "## Behavioural choice test (Fig. 6)",
            "",
            f"Share of the {' / '.join(grids)} in which the robot chose each resource, by exposure "
            "(rho0 is the initial rho, before any exposure).",
            "",
            "| exposure | E chosen | Ep chosen | none |",
            "|---|---|---|---|",
        ]
        for s in choice:
            md.append(f"| {s['exposure']} | {s['share_E']:.0%} | {s['share_Ep']:.0%} | {s['share_none']:.0%} |")
    return [out / "table1.csv", write_text(out / "table1.md", "\n".join(md) + "\n")]
