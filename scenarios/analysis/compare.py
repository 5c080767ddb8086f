"""Selectors side by side, from the records of one sweep that ran several (``--selectors``).

Per condition, model and selector (the same environments for every selector): the trials,
mean and sd of the survival time, how many survived, mean C_Ep (Ep consumed per second
alive), the mean action shares, the action switches per minute, the consumptive bouts
shorter than 0.5 s (dithering) per trial, and the winner's mean selection efficiency and
distortion (`scenarios.store.metrics`); a two-sample Kolmogorov-Smirnov test of each selector's
survival times and C_Ep against the reference selector's (the CBG when it ran). Writes
``compare.md``, ``compare.csv`` and ``compare_survival.png`` (the cumulative distributions
of the survival times). Analysis from the records alone: imports no simulator.
"""

from __future__ import annotations

import csv
import math
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path

import numpy as np
from scipy.stats import ks_2samp

from .. import in_paper_order
from ..core.published import PUBLISHED
from ..store.files import atomic_path, write_text
from ..store.recorder import load_recording
from ..store.results import EFFECT_NAMES
from .claim_stats import mean_share
from .figures import behaviour_comparison, plt, save

#: Subfolder of recorded trials (one .npz per selector) drawn side by side (Figs. 7-8 style).
TIMECOURSE = "timecourse"
#: The selector the others are tested against, when it ran.
REFERENCE = "cbg"
STATS = ("switches_per_min", "short_consumptive_bouts", "consumptive_bouts", "winner_efficiency", "distortion")


def _order(values: Iterable[str], first: Sequence[str]) -> list[str]:
    values = list(dict.fromkeys(values))
    return [v for v in first if v in values] + sorted(v for v in values if v not in first)


def compare_rows(
    records: Sequence[Mapping], conditions: Sequence[str] = (), selectors: Sequence[str] = ()
) -> list[dict]:
    """One row per (condition, model, selector), in the given orders (then by name)."""
    groups: dict = {}
    for r in records:
        groups.setdefault((r["condition"], r["model"], r["selector"]), []).append(r)
    cond_order = _order((k[0] for k in groups), conditions)
    sel_order = _order((k[2] for k in groups), selectors or (REFERENCE,))
    model_order = _order((k[1] for k in groups), ("NA", "A"))
    rows = []
    for c in cond_order:
        for m in model_order:
            reference = groups.get((c, m, REFERENCE)) or groups.get((c, m, sel_order[0]))
            for sel in sel_order:
                rs = sorted(groups.get((c, m, sel), []), key=lambda r: r["seed"])
                if not rs:
                    continue
                T = np.array([r["survival_time_s"] for r in rs], dtype=float)
                C = np.array([r["ep_consumption_rate"] for r in rs], dtype=float)
                stats = [r.get("selection_stats") or {} for r in rs]
                shares = _mean_shares(rs)
                row = {
                    "condition": c,
                    "model": m,
                    "selector": sel,
                    "trials": len(rs),
                    "survival_mean_s": float(T.mean()),
                    "survival_sd_s": float(T.std(ddof=1)) if len(T) > 1 else 0.0,
                    "survived": int(sum(bool(r["survived"]) for r in rs)),
                    "c_ep_mean": float(C.mean()),
                    "c_ep_sd": float(C.std(ddof=1)) if len(C) > 1 else 0.0,
                    **{k: _mean([s.get(k) for s in stats]) for k in STATS},
                    "shares": shares,
                }
                ref_sel = reference[0]["selector"] if reference else None
                if reference and sel != ref_sel:
                    T0 = np.array([r["survival_time_s"] for r in reference], dtype=float)
                    C0 = np.array([r["ep_consumption_rate"] for r in reference], dtype=float)
                    ks_t, ks_c = ks_2samp(T, T0), ks_2samp(C, C0)
                    row.update(
                        {
                            "vs": ref_sel,
                            "ks_survival_D": float(ks_t.statistic),
                            "ks_survival_p": float(ks_t.pvalue),
                            "ks_c_ep_D": float(ks_c.statistic),
                            "ks_c_ep_p": float(ks_c.pvalue),
                        }
                    )
                rows.append(row)
    return rows


def _mean(values) -> float | None:
    xs = [float(v) for v in values if v is not None]
    return float(np.mean(xs)) if xs else None


def _mean_shares(rs: Sequence[Mapping]) -> dict[str, float]:
    names = _order((a for r in rs for a in r["action_share"]), EFFECT_NAMES)  # the packaged table's order first
    names = [a for a in names if a != "none"] + (["none"] if "none" in names else [])
    return {a: mean_share(rs, a) for a in names}


def _f(x, fmt: str) -> str:
    return "–" if x is None or (isinstance(x, float) and math.isnan(x)) else fmt.format(x)


def render_markdown(rows: Sequence[dict], title: str = "Selectors compared", version: str | None = None) -> str:
    """compare.md: which code made it, the main table, the action shares, and how to read them."""
    made = (
        [
            f"Made by project version {version} (manifest.json); `python -m scenarios.verify FOLDER` reruns a "
            "sample of its trials with that version's code.",
            "",
        ]
        if version
        else []
    )
    lines = [
        f"# {title}",
        "",
        *made,
        "Every selector ran on the same environments (seeds). T: survival time (s); C_Ep: Ep consumed per "
        "second alive; switches: changes of the action that took effect per minute; dithering: consumptive "
        "bouts shorter than 0.5 s per trial (of all consumptive bouts); e_w: the winner's mean selection "
        "efficiency (Girard et al. 2008, Eq. 17) and distortion: the strongest competitor's efficiency relative "
        "to the winner's (our reading, `scenarios/store/metrics.py`), both 0 for selectors without a GPi. KS: "
        "two-sample Kolmogorov-Smirnov test against the reference selector.",
        "",
        "| condition | model | selector | n | T mean (sd) | survived | C_Ep mean (sd) | switches/min | dithering "
        "| e_w | distortion | KS T vs ref (D, p) | KS C_Ep vs ref (D, p) |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        ks_t = f"{r['ks_survival_D']:.2f}, {r['ks_survival_p']:.3g}" if "ks_survival_D" in r else "(reference)"
        ks_c = f"{r['ks_c_ep_D']:.2f}, {r['ks_c_ep_p']:.3g}" if "ks_c_ep_D" in r else "(reference)"
        dither = f"{_f(r['short_consumptive_bouts'], '{:.1f}')} of {_f(r['consumptive_bouts'], '{:.1f}')}"
        lines.append(
            f"| {r['condition']} | {r['model']} | {r['selector']} | {r['trials']} | "
            f"{r['survival_mean_s']:.0f} ({r['survival_sd_s']:.0f}) | {r['survived']}/{r['trials']} | "
            f"{r['c_ep_mean']:.5f} ({r['c_ep_sd']:.5f}) | {_f(r['switches_per_min'], '{:.1f}')} | {dither} | "
            f"{_f(r['winner_efficiency'], '{:.2f}')} | {_f(r['distortion'], '{:.2f}')} | {ks_t} | {ks_c} |"
        )
    lines += _published(rows)
    names = list(dict.fromkeys(a for r in rows for a in r["shares"]))
    lines += [
        "",
        "## Action shares (share of cycles in which each action took effect)",
        "",
        "| condition | model | selector | " + " | ".join(names) + " |",
        "|---|---|---|" + "---|" * len(names),
    ]
    for r in rows:
        lines.append(
            f"| {r['condition']} | {r['model']} | {r['selector']} | "
            + " | ".join(f"{r['shares'].get(a, 0.0):.1%}" for a in names)
            + " |"
        )
    return "\n".join(lines) + "\n"


def _published(rows: Sequence[dict]) -> list[str]:
    """The published values beside ours, for the conditions that have some (`scenarios.core.published`)."""
    lines = []
    for condition in dict.fromkeys(r["condition"] for r in rows):
        pub = PUBLISHED.get(condition)
        if pub is None:
            continue
        ours = {r["selector"]: r for r in rows if r["condition"] == condition and r["model"] == "NA"}
        lines += [
            "",
            f"## Beside the published values ({pub['source']}, {pub['layouts']} layouts)",
            "",
            "| selector | T mean (sd), published | T mean (sd), ours | C_Ep mean (sd), published | "
            "C_Ep mean (sd), ours | n (ours) |",
            "|---|---|---|---|---|---|",
        ]
        for sel, p in pub["selectors"].items():
            r = ours.get(sel)
            mine_t = f"{r['survival_mean_s']:.0f} ({r['survival_sd_s']:.0f})" if r else "not run"
            mine_c = f"{r['c_ep_mean']:.5f} ({r['c_ep_sd']:.5f})" if r else "not run"
            lines.append(
                f"| {sel} | {p['survival_mean_s']:.0f} ({p['survival_sd_s']:.0f}) | {mine_t} | "
                f"{p['c_ep_mean']:.5f} ({p['c_ep_sd']:.5f}) | {mine_c} | "
                f"{r['trials'] if r else 0} |"
            )
        ks = next((r for r in ours.values() if r["selector"] == "ite" and "ks_survival_D" in r), None)
        lines.append(
            f"\nKS of the survival times, ite against cbg: published D = {pub['ks_survival']['D']}, "
            f"p = {pub['ks_survival']['p']}; ours "
            + (f"D = {ks['ks_survival_D']:.2f}, p = {ks['ks_survival_p']:.3g}." if ks else "not run.")
        )
    return lines


CSV_COLUMNS = (
    "condition",
    "model",
    "selector",
    "trials",
    "survival_mean_s",
    "survival_sd_s",
    "survived",
    "c_ep_mean",
    "c_ep_sd",
    *STATS,
    "vs",
    "ks_survival_D",
    "ks_survival_p",
    "ks_c_ep_D",
    "ks_c_ep_p",
)


def write_csv(path: Path, rows: Sequence[dict]) -> Path:
    names = list(dict.fromkeys(a for r in rows for a in r["shares"]))
    with atomic_path(path) as tmp, open(tmp, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow([*CSV_COLUMNS, *(f"share_{a}" for a in names)])
        for r in rows:
            w.writerow(
                [r.get(k, "") if r.get(k) is not None else "" for k in CSV_COLUMNS]
                + [r["shares"].get(a, 0.0) for a in names]
            )
    return Path(path)


def survival_figure(path: Path, records: Sequence[Mapping], rows: Sequence[dict]) -> Path:
    """Cumulative distributions of the survival times, one panel per condition and model."""
    panels = list(dict.fromkeys((r["condition"], r["model"]) for r in rows))
    selectors = list(dict.fromkeys(r["selector"] for r in rows))
    colours = dict(zip(selectors, ("#000000", "#e6550d", "#3182bd", "#31a354", "#756bb1", "#636363")))
    fig, axes = plt.subplots(1, len(panels), figsize=(4.2 * len(panels), 3.4), squeeze=False)
    for ax, (c, m) in zip(axes[0], panels):
        for sel in selectors:
            T = np.sort(
                [r["survival_time_s"] for r in records if (r["condition"], r["model"], r["selector"]) == (c, m, sel)]
            )
            if T.size:
                ax.step(
                    T,
                    np.arange(1, T.size + 1) / T.size,
                    where="post",
                    color=colours.get(sel, "k"),
                    label=f"{sel} (n={T.size})",
                )
        ax.set_title(f"{c}, model {m}")
        ax.set_xlabel("survival time (s)")
        ax.set_ylabel("cumulative share of trials")
        ax.legend(fontsize=8, loc="upper left")
    return save(fig, path)


def write_comparison(
    out: Path, records: Sequence[Mapping], settings: Mapping, prefix: str = "compare", title: str = "Selectors compared"
) -> list[Path]:
    """``<prefix>.md``, ``<prefix>.csv`` and ``<prefix>_survival.png`` of a sweep's records."""
    out = Path(out)
    conditions = in_paper_order(settings.get("conditions", {}))  # a manifest sorts its keys
    rows = compare_rows(records, conditions, settings.get("selectors", ()))
    paths = [
        write_text(out / f"{prefix}.md", render_markdown(rows, title, settings.get("version"))),
        write_csv(out / f"{prefix}.csv", rows),
        survival_figure(out / f"{prefix}_survival.png", records, rows),
    ]
    recordings = sorted((out / TIMECOURSE).glob("*.npz")) if (out / TIMECOURSE).is_dir() else []
    if recordings:  # one recorded trial per selector (scenarios.survival --record), drawn side by side
        recs = {p.stem: load_recording(p) for p in recordings}
        consumptive = "ReloadOnE" if "ReloadOnE" in recs[recordings[0].stem]["actions"] else "ReloadE"
        seed = recs[recordings[0].stem]["meta"].get("seed")
        paths.append(behaviour_comparison(recs, out / f"{prefix}_timecourse.png", consumptive, f"layout seed {seed}"))
    return paths
