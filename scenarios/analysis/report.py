"""The report of a survival experiment, rebuilt from ``results.jsonl`` alone.

    python -m scenarios.report results/table1

writes ``table1.md`` and ``table1.csv`` (per condition and model: trials, mean survival
time, mean C_Ep, survivors, Sleep share and idle share, with the paper's Table 1 values
beside ours; two-sample Kolmogorov-Smirnov D and p between NA and A for the survival
times, the durations of the unsuccessful runs and C_Ep) and the figures
``survival.png``, ``consumption.png``, ``action_shares.png``. If ``choice/`` holds
choice maps made for this experiment (``scenarios.experiment --choice``: each carries the
experiment's `choice_key`, the fingerprint of its selector, parameters and grid), their E
shares are tabulated, with their real grid, and scored as claim (e); any other map there is
left out with one warning naming it.
It also writes ``claims.md`` and ``claims.json``: the paper's claims (a)-(e) scored with
criteria fixed before any exploration (`scenarios.analysis.claims`), each check's statistic,
threshold and pass/fail, and the effect sizes beside the paper's.

Only the trials of the folder's planned settings are counted: a record is used when its
fingerprint is one of those in ``manifest.json`` (once, even if the file holds it twice);
lines that are not complete records are skipped and named in one warning. The report's
header states the settings (selector, duration, seeds, version, parameter digests).
"""

from __future__ import annotations

import csv
import json
import math
import sys
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
from scipy.stats import ks_2samp

from .. import CONDITIONS, in_paper_order
from ..store.files import atomic_path, write_text
from ..store.fingerprint import digest
from ..store.results import MANIFEST, MODELS, RESULTS, read_folder, read_manifest
from . import claim_stats, compare, scorecard, scorecard_render
from .figures import table1_figures
from .intervals import mean_half_width, wilson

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
    for key, rs in claim_stats.groups(records).items():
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


def _paper(value, fmt="{}") -> str:
    return "–" if value is None else fmt.format(value)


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


def interval_table(rows: dict) -> list[str]:
    """The main table's values with their 95 % intervals (`scenarios.analysis.intervals`), beside the paper's
    survivor counts with theirs (Wilson, n = 50); the paper gives no sd, so its means have none."""
    md = [
        "## 95 % intervals",
        "",
        "Survivors: the 95 % Wilson interval, as counts (the paper's over its 50 environments in brackets); "
        "means: ± 1.96 sd / √n over the environments.",
        "",
        "| resources | model | n_survival (95 %) | ⟨T_survival⟩ (s) | ⟨C_Ep⟩ (Ep/s) | Sleep share |",
        "|---|---|---|---|---|---|",
    ]
    for c in conditions_of(rows):
        for m in MODELS:
            if (c, m) not in rows:
                continue
            r, p = rows[(c, m)], PAPER.get((c, m), NO_PAPER)
            n, k = r["trials"], int(r["survived"].sum())
            lo, hi = wilson(k, n)
            paper = ""
            if p["n"] is not None:
                plo, phi = wilson(p["n"], 50)
                paper = f" [{p['n']}/50: {plo * 50:.1f}–{phi * 50:.1f}]"
            md.append(
                f"| {c} | {m} | {k}/{n}: {lo * n:.1f}–{hi * n:.1f}{paper} | {r['T'].mean():.1f} ± "
                f"{mean_half_width(r['T']):.1f} | {r['C'].mean():.4f} ± {mean_half_width(r['C']):.4f} | "
                f"{r['sleep']:.1%} ± {mean_half_width(r['sleep_values']):.1%} |"
            )
    return md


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
    for c in conditions_of(rows):
        for m in MODELS:
            if (c, m) not in rows:
                continue
            r, p = rows[(c, m)], PAPER.get((c, m), NO_PAPER)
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
    for c in conditions_of(rows):
        for m in MODELS:
            if (c, m) not in rows:
                continue
            r, p = rows[(c, m)], PAPER.get((c, m), NO_PAPER)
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
    for c in conditions_of(rows):
        for m in MODELS:
            if (c, m) in rows:
                md.append(f"| {c} | {m} | " + " | ".join(f"{v:.1%}" for v in rows[(c, m)]["shares"].values()) + " |")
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


#: The grid of the choice maps an experiment makes (``scenarios.experiment --choice``, a study's
#: ``choice:``), in the shipped arena: what `choice_key` asks of a map.
EXPERIMENT_GRID = {"step": 0.1, "seed": 0, "time_limit_s": 60.0}


def choice_key(settings: Mapping) -> str:
    """The key a choice map must carry (its summary's ``experiment``) for the report of the
    experiment whose planned settings (its manifest's) are ``settings`` to use it: the
    fingerprint of what makes the experiment's maps, i.e. its selector, its parameters (each
    condition's selection parameters, which hold the parameter set's content, and the
    parameter set's name), the project version, the grid (`EXPERIMENT_GRID`) and a drive model
    imposed on it (``--body``)."""
    conditions = settings.get("conditions") or {}
    key = {
        "kind": "choice-maps-of-an-experiment",
        "selector": settings.get("selector"),
        "selectors": settings.get("selectors"),
        "parameter_set": settings.get("parameter_set"),
        "selection": {c: v.get("selection") if isinstance(v, Mapping) else None for c, v in conditions.items()},
        "version": settings.get("version"),
        "grid": EXPERIMENT_GRID,
    }
    if settings.get("drive") is not None:  # a drive model imposed (``--body``): its maps are made with it
        key["drive"] = settings["drive"]
    return digest(key)


class ReportError(ValueError):
    """The folder cannot be reported on (no manifest, no usable trial, a corrupt file)."""


def planned_records(out: Path, warn=None) -> tuple[dict, list[dict]]:
    """(the folder's planned settings, its valid records of those settings, one per trial)."""
    out = Path(out)
    try:
        manifest = read_manifest(out)
    except ValueError as err:
        raise ReportError(str(err)) from None
    if manifest is None:
        raise ReportError(
            f"{out}: no {MANIFEST} (not a sweep folder, or made before fingerprints: see python -m scenarios.migrate)"
        )
    planned = set(manifest["fingerprints"])
    records = [r for r in read_folder(out, warn) if r["fingerprint"] in planned]
    return manifest["settings"], records


def _choice_summaries(out: Path, settings: Mapping, warn=None) -> list[dict]:
    """The choice maps in ``out/choice/`` made for this experiment: a summary is used only if
    it carries the experiment's `choice_key` (its selector, parameters and grid) and states
    that selector and grid itself; any other
    (a map made by hand with ``choice_test --grid``, another experiment's) is left out with
    one warning naming it."""
    found = []
    key = choice_key(settings)
    for label in ("rho0", *CONDITIONS):
        path = out / "choice" / f"choice_{label}.json"
        if not path.exists():
            continue
        try:
            data = json.loads(path.read_text(encoding="utf-8"))
            float(data["share_E"]), float(data["share_Ep"]), float(data["share_none"]), str(data["exposure"])
            int(data["cells"])
        except (OSError, ValueError, KeyError, TypeError) as err:
            if warn is not None:
                warn(f"warning: {path}: not a choice-map summary ({err.__class__.__name__}); left out of the report")
            continue
        made_here = (
            data.get("experiment") == key
            and data["exposure"] == label
            and data.get("selector") == settings.get("selector")
            and all(data.get(k) == v for k, v in EXPERIMENT_GRID.items())
        )
        if not made_here:
            if warn is not None:
                made = ", ".join(
                    f"{k} {data.get(k)}" for k in ("selector", "parameter_set", "step", "seed", "time_limit_s")
                )
                warn(
                    f"warning: {path}: not made for this experiment (its selector, parameters or grid: {made}; "
                    f"rerun the experiment with --choice to make its maps); left out of the report"
                )
            continue
        found.append(data)
    return found


def merged_conditions(settings: dict) -> list[tuple[str, str]]:
    """Pairs (first, later) of the manifest's conditions with the same settings: their trials
    have the same fingerprints, so the report counts them once, in one row. Plans made now
    refuse such conditions (`scenarios.procedures.sweep.check_distinct`); a folder made before may hold them."""
    first_of: dict[str, str] = {}
    pairs = []
    for condition, cond_settings in settings.get("conditions", {}).items():
        first = first_of.setdefault(digest(cond_settings), condition)
        if first != condition:
            pairs.append((first, condition))
    return pairs


def grid_text(summary: Mapping) -> str:
    """The grid of a choice map in words: "9 × 9 (E, Ep) cells (step 0.1)"."""
    cells = int(summary["cells"])
    side = math.isqrt(cells)
    size = f"{side} × {side}" if side * side == cells else str(cells)
    step = summary.get("step")
    return f"{size} (E, Ep) cells" + ("" if step is None else f" (grid step {float(step):g})")


def build_report(out: Path, warn=lambda m: print(m, file=sys.stderr), echo=print) -> list[Path]:
    """Write table1.md/.csv, the figures and the claims scorecard (claims.md/.json) of a sweep folder
    (of a sweep that ran several selectors: the comparison, `scenarios.analysis.compare`).

    ``echo`` receives the scorecard's PASS/FAIL table (None: silent). ReportError if the folder has
    nothing to report.
    """
    out = Path(out)
    settings, records = planned_records(out, warn)
    if not records:
        raise ReportError(f"{out / RESULTS}: no finished trial of the planned settings to report")
    for first, later in merged_conditions(settings):
        if warn is not None:
            warn(
                f"warning: {out / MANIFEST}: conditions {first!r} and {later!r} have the same settings, so the "
                "same trials: the report counts them once, in one row (rerun them as one condition)"
            )
    if len(settings.get("selectors", ())) > 1:  # several selectors on the same environments: compare them
        return compare.write_comparison(out, records, settings)
    rows = summarise(records)
    ks_results = tests(rows)
    choice = _choice_summaries(out, settings, warn)
    paths = write_tables(out, rows, ks_results, choice, settings)
    paths += table1_figures(out, rows)
    card = scorecard.scorecard(records, {c["exposure"]: c for c in choice}, settings)
    paths += [
        write_text(out / "claims.json", scorecard_render.render_json(card)),
        write_text(out / "claims.md", scorecard_render.render_markdown(card)),
    ]
    if echo is not None:
        echo(scorecard_render.summary_table(card))
    return paths
