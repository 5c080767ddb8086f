"""What the paper's claims depend on: one-at-a-time changes and a Morris screening.

    python -m scenarios.sensitivity --out results/sensitivity --seeds 1030-1033 \\
        [--base selection/parameters.yaml] [--trajectories 2] [--levels 4] [--calibrate-seeds 4] \\
        [--only oat|morris] [--workers N]

Around a base parameter set (default: the packaged defaults):

- **one at a time** (OAT): every discrete option of `DISCRETE` set, alone, to each of its
  other values;
- **Morris** (SALib's ``morris.sample``/``morris.analyze``, Morris 1991, with Campolongo's
  μ*): the continuous parameters of `FACTORS` over the ranges given there, ``--trajectories``
  trajectories on a ``--levels`` grid, i.e. trajectories × (factors + 1) points.

Every point is a variant of a `scenarios.study` plan (its own folder, parameters, calibrated
a_ref, fingerprinted resumable sweep, claims scorecard), run on the given exploration seeds;
``OUT/plan.yaml`` is that plan. The analysis, from the results alone, writes
``OUT/sensitivity.md`` / ``.json`` and ``OUT/sensitivity.png``: μ* and σ of each outcome per
factor, and for each factor and claim the share of points that pass at each level of the
factor; and the OAT table (each option's verdicts and outcomes beside the base's).
"""

from __future__ import annotations

import json
import math
import os
import sys
import time
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import yaml

from robot.params import is_real
from selection.parameters import PRESETS

from . import CONDITIONS
from .cli import ArgumentParser, UsageError, check_plan_size, run
from .options import add_integer, add_out, add_seed_count, add_seed_list, add_workers
from .procedures.study import (
    check_plan,
    check_variant_folder,
    records_version,
    render_summary,
    run_variant,
    variant_parameters,
    with_versions,
)
from .store.files import atomic_path, repository_name, write_text
from .store.results import JsonlAppender, read_json_object, read_log

#: Discrete options and their values (section, key) -> values; the base's own value is skipped.
DISCRETE = {
    ("saliences", "sleep_input"): ("thresholded", "product"),
    ("motivation", "law"): ("linear", "log", "saturating"),
    ("motivation", "count"): ("appearances", "frames"),
    ("motivation", "normalise"): ("period", "waking_time"),
    ("motivation", "start_at_reference"): (False, True),
    ("arbitration", "idle"): ("stand_still", "wander"),
    ("arbitration", "blend"): ("sum", "mean", "most_disinhibited"),
}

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

#: Outcomes of one point, from its study row (`scenarios.study.summarise_variant`).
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


def factor_changes(values: dict) -> dict:
    """The parameter changes {section: {key: value}} of one point of the factors."""
    changes: dict = {}
    for name, value in values.items():
        target, lo, hi, integer = FACTORS[name]
        section, key, *channels = target.split(".")
        value = int(round(value)) if integer else round(float(value), 6)
        if channels:
            changes.setdefault(section, {}).setdefault(key, {}).update({c: value for c in channels[0].split("+")})
        else:
            changes.setdefault(section, {})[key] = value
    return changes


def oat_variants(base: dict) -> dict:
    """{name: changes}: each discrete option alone at each value other than the base's."""
    out = {"base": {}}
    for (section, key), values in DISCRETE.items():
        for value in values:
            if base[section][key] != value:
                out[f"oat-{key}-{str(value).lower()}"] = {section: {key: value}}
    return out


def morris_problem() -> dict:
    return {"num_vars": len(FACTORS), "names": list(FACTORS), "bounds": [[lo, hi] for _, lo, hi, _ in FACTORS.values()]}


def morris_points(trajectories: int, levels: int, seed: int = 1) -> np.ndarray:
    from SALib.sample import morris

    return morris.sample(morris_problem(), N=trajectories, num_levels=levels, seed=seed)


def most_points(trajectories: int, only: str | None = None) -> int:
    """An upper bound on the points a run has (before the base's values are known): every
    OAT value and the base, and trajectories x (factors + 1) Morris points."""
    oat = 1 + sum(len(values) for values in DISCRETE.values()) if only != "morris" else 0
    return oat + (trajectories * (len(FACTORS) + 1) if only != "oat" else 0)


def morris_variants(points: np.ndarray) -> dict:
    return {f"morris-{i:03d}": factor_changes(dict(zip(FACTORS, row))) for i, row in enumerate(points)}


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


def main(argv: Sequence[str] | None = None) -> int:
    parser = ArgumentParser(prog="python -m scenarios.sensitivity", description=__doc__.splitlines()[0])
    add_out(parser, "output folder (plan.yaml, one subfolder per point, sensitivity.md)", required=True)
    parser.add_argument(
        "--base",
        default=str(Path(__file__).resolve().parents[1] / "selection" / "parameters.yaml"),
        help="the parameter set varied around (preset name or YAML file; default: the packaged one)",
    )
    add_seed_list(parser, ["1030-1033"], help="exploration seeds (1000 and up; default 1030-1033)")
    add_integer(parser, "--trajectories", 1, 100, 2, "Morris trajectories (default 2)")
    add_integer(parser, "--levels", 2, 20, 4, "Morris grid levels (default 4)")
    add_seed_count(parser, 4, "--calibrate-seeds", lo=0, help="a_ref calibration seeds per point, 0: the base's")
    parser.add_argument("--only", choices=("oat", "morris"), default=None)
    add_workers(parser)
    parser.add_argument("--quiet", action="store_true")
    parser.add_argument(
        "--report",
        action="store_true",
        help="run nothing: rebuild sensitivity.md from OUT/sensitivity.json and the points' records",
    )
    args = parser.parse_args(argv)
    if args.report:
        return rebuild(Path(args.out))
    try:
        import SALib  # noqa: F401  (an optional extra)
    except ImportError:
        raise UsageError("the Morris screening needs SALib: pip install '.[sensitivity]'") from None
    seeds = args.seeds
    if min(seeds) < 1000:
        raise UsageError("--seeds: the sensitivity study runs on exploration seeds only (1000 and up)")
    points = most_points(args.trajectories, args.only)
    check_plan_size(
        points * (len(seeds) * 2 * len(CONDITIONS) + args.calibrate_seeds),
        "--seeds, --trajectories, --calibrate-seeds",
        f"up to {points} points x ({len(seeds)} seeds x 2 models x {len(CONDITIONS)} conditions "
        f"+ {args.calibrate_seeds} calibration seeds)",
    )
    out = Path(args.out)
    seed_text = ",".join(str(s) for s in seeds)
    # the plan is checked whole before anything is written; what the flags gave is named by the flag
    where = plan_places(out / "plan.yaml")
    probe = check_plan(plan_data(args.base, seed_text, args.calibrate_seeds, {"base": {}}), where, Path.cwd())
    base_params = variant_parameters(probe["base"], {})
    points = morris_points(args.trajectories, args.levels)
    variants = {}
    if args.only != "morris":
        variants.update(oat_variants(base_params))
    if args.only != "oat":
        variants.update(morris_variants(points))
    plan = check_plan(plan_data(args.base, seed_text, args.calibrate_seeds, variants), where, Path.cwd())
    for name in variants:  # a point's folder made with other seeds is refused before anything runs
        check_variant_folder(out / name, plan)
    out.mkdir(parents=True, exist_ok=True)
    write_plan(out, plan)
    np.savetxt(out / "morris_points.csv", points, delimiter=",", header=",".join(FACTORS), comments="")
    started = time.time()
    rows = {}
    for i, name in enumerate(variants):
        print(f"point {i + 1}/{len(variants)}: {name}", file=sys.stderr, flush=True)
        row = run_variant(out, name, plan, args.workers, not args.quiet, log=lambda m: None)
        row["outcomes"] = outcomes(row)
        rows[name] = row
    wall = time.time() - started
    morris = analyse_morris(points, rows, args.levels) if args.only != "oat" else None
    trials = len(variants) * len(seeds) * 2 * len(CONDITIONS)
    ran = sum(r.get("trials_run") or 0 for r in rows.values())
    with JsonlAppender(out / "runs.jsonl") as log:  # one line per invocation: what ran, how long it took
        log.append(
            {
                "argv": list(sys.argv[1:] if argv is None else argv),
                "trials_run": ran,
                "wall_s": wall,
                "finished": time.strftime("%Y-%m-%dT%H:%M:%S%z"),
            }
        )
    runs = [
        r
        for r in read_log(out / "runs.jsonl")  # every invocation's line that holds both numbers
        if all(is_real(r.get(k)) and math.isfinite(r[k]) for k in ("wall_s", "trials_run"))
    ]
    meta = {
        "base": repository_name(args.base),
        "seeds": seeds,
        "calibrate_seeds": args.calibrate_seeds,
        "points": len(variants),
        "trials": trials,
        "wall_s": sum(r["wall_s"] for r in runs),
        "trials_run": sum(r["trials_run"] for r in runs),
        "invocations": len(runs),
        "trajectories": args.trajectories,
        "levels": args.levels,
        "version": records_version([{"version": r.get("version")} for r in rows.values()]),
    }
    oat_rows = [r for n, r in rows.items() if n.startswith("oat-")]
    write_text(
        out / "sensitivity.json",
        json.dumps({"meta": meta, "rows": rows, "morris": morris}, indent=1, default=str) + "\n",
    )
    write_text(out / "sensitivity.md", render(rows.get("base"), oat_rows, morris, meta))
    write_text(out / "summary.md", render_summary(plan, list(rows.values())))
    if morris:
        figure(morris, out / "sensitivity.png")
    print(f"{out / 'sensitivity.md'} ({wall / 60:.1f} min, {trials} trials)")
    return 0


def rebuild(out: Path) -> int:
    """sensitivity.md again from OUT/sensitivity.json (rows, Morris indices, meta), nothing run;
    a meta made before it carried the version gets the points' records' version."""
    data = read_json_object(
        out / "sensitivity.json",
        "a sensitivity study",
        {"rows": dict, "meta": dict},
        "no study to rebuild: run the sensitivity study",
    )
    rows, morris, meta = data["rows"], data.get("morris"), data["meta"]
    if not meta.get("version"):
        rows = dict(zip(rows, with_versions(list(rows.values()), out)))
        meta = {
            **meta,
            "base": repository_name(meta["base"]),
            "version": records_version([{"version": r["version"]} for r in rows.values()]),
        }
    write_text(out / "sensitivity.json", json.dumps({**data, "meta": meta, "rows": rows}, indent=1, default=str) + "\n")
    oat_rows = [r for n, r in rows.items() if n.startswith("oat-")]
    write_text(out / "sensitivity.md", render(rows.get("base"), oat_rows, morris, meta))
    print(out / "sensitivity.md")
    return 0


#: The flags a sensitivity study makes its plan's keys from, named in messages about those keys.
PLAN_FLAGS = {"base": "--base", "seeds": "--seeds", "calibrate_seeds": "--calibrate-seeds"}


def plan_places(path: Path):
    """What a message about a key of the plan begins with: the flag it came from, else the plan file's key."""
    return lambda key: PLAN_FLAGS.get(key) or (f"{path}: {key}" if key else str(path))


def plan_data(base: str, seeds: str, calibrate_seeds: int, variants: dict) -> dict:
    """The study plan (`scenarios.study`) of the sensitivity study's points."""
    return {
        "base": base,
        "conditions": list(CONDITIONS),
        "seeds": seeds,
        "duration_s": 1800.0,
        "calibrate_seeds": calibrate_seeds,
        "choice": [],
        "note": "Written by scenarios.sensitivity: the one-at-a-time variants and the Morris points.",
        "variants": variants,
    }


def write_plan(out: Path, plan: dict) -> Path:
    """``OUT/plan.yaml``: the checked plan as a study plan of its own (its base a preset's
    name, or the file relative to OUT, as a plan's ``base:`` is read)."""
    base = plan["base"]
    name = base.stem if base.parent.resolve() == PRESETS.resolve() else os.path.relpath(base.resolve(), out.resolve())
    data = plan_data(name, ",".join(map(str, plan["seeds"])), plan["calibrate_seeds"], plan["variants"])
    return write_text(out / "plan.yaml", yaml.safe_dump(data, sort_keys=False))


if __name__ == "__main__":
    run(main)
