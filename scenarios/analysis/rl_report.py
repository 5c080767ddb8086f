"""The benchmark's report (`scenarios.cycle.gym_benchmarks`): the table of every policy's scores
on held-out seeds, and the learning curves of the trained ones against the reference scores.

A row (`summarise`): task, policy, episodes, the mean score (survival time, s) with its 95 %
interval (Student's t over episodes), the episodes survived to the end and the mean share of
steps in which Sleep took effect. A learning curve (`learning_curve`): every training episode's
score against the environment steps done when it ended, from Stable-Baselines3's Monitor logs
(``monitor/*.monitor.csv``: one file per environment, merged by wall time; a training resumed from
its checkpoint at step N logs in ``monitor/from-N/``, `monitor_folder`).
"""

from __future__ import annotations

import csv
import json
import math
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path

import numpy as np
from scipy import stats

from .figures import plt, save


def t_half_width(values) -> float:
    """The half-width of the 95 % interval of the mean of ``values`` (Student's t, n - 1 degrees
    of freedom); NaN for fewer than two."""
    v = np.asarray(values, float)
    n = len(v)
    return float(stats.t.ppf(0.975, n - 1) * v.std(ddof=1) / math.sqrt(n)) if n > 1 else math.nan


def summarise(records: Iterable[Mapping]) -> list[dict]:
    """One row per (task, policy), in the order they first appear."""
    groups: dict[tuple[str, str], list[Mapping]] = {}
    for r in records:
        groups.setdefault((r["task"], r["policy"]), []).append(r)
    rows = []
    for (task, policy), rs in groups.items():
        scores = np.array([r["score_s"] for r in rs], float)
        n = len(scores)
        rows.append(
            {
                "task": task,
                "policy": policy,
                "episodes": n,
                "mean_s": float(scores.mean()),
                "half_width_s": t_half_width(scores),
                "survived": sum(bool(r["survived"]) for r in rs),
                "sleep_share": float(np.mean([r["sleep_share"] for r in rs])),
                "seeds": f"{min(r['seed'] for r in rs)}-{max(r['seed'] for r in rs)}",
            }
        )
    return rows


def table_markdown(rows: Sequence[Mapping]) -> str:
    """The rows as a Markdown table."""
    lines = [
        "| task | policy | episodes (seeds) | mean score (s), 95 % interval | survived | Sleep share |",
        "|---|---|---|---|---|---|",
    ]
    for r in rows:
        task = r["task"].split("/")[-1]
        interval = (
            f"{r['mean_s']:.1f} ± {r['half_width_s']:.1f}"
            if not math.isnan(r["half_width_s"])
            else f"{r['mean_s']:.1f}"
        )
        lines.append(
            f"| {task} | {r['policy']} | {r['episodes']} ({r['seeds']}) | {interval} | "
            f"{r['survived']}/{r['episodes']} | {100 * r['sleep_share']:.1f} % |"
        )
    return "\n".join(lines) + "\n"


def across_seeds(runs: Iterable[tuple[Mapping, Mapping]]) -> list[dict]:
    """The learned policies' rows over training seeds: ``runs`` holds (a training's manifest,
    its `summarise` row on the held-out episodes); the trainings of one task, algorithm, budget
    and environment with two seeds or more give one row each: the seeds, the mean of their mean
    scores with its 95 % interval (Student's t over the seeds), the seeds' lowest and highest
    mean, and the episodes survived of all."""
    groups: dict[tuple, list[tuple[Mapping, Mapping]]] = {}
    for manifest, row in runs:
        key = (manifest["task"], manifest["algorithm"], manifest.get("steps"), repr(manifest.get("env")))
        groups.setdefault(key, []).append((manifest, row))
    out = []
    for (task, algorithm, steps, _), members in groups.items():
        if len(members) < 2:
            continue
        means = np.array([row["mean_s"] for _, row in members], float)
        out.append(
            {
                "task": task,
                "policy": f"{algorithm} ({steps} steps)",
                "training_seeds": sorted(int(m["seed"]) for m, _ in members),
                "mean_s": float(means.mean()),
                "half_width_s": t_half_width(means),
                "lowest_s": float(means.min()),
                "highest_s": float(means.max()),
                "survived": sum(row["survived"] for _, row in members),
                "episodes": sum(row["episodes"] for _, row in members),
            }
        )
    return out


def seeds_markdown(rows: Sequence[Mapping]) -> str:
    """`across_seeds`' rows as a Markdown section (empty without any)."""
    if not rows:
        return ""
    lines = [
        "",
        "## Across training seeds",
        "",
        "Each training seed's mean score on the held-out episodes; their mean, with its 95 % interval "
        "(Student's t over the training seeds: what another training run would give), and their range.",
        "",
        "| task | policy | training seeds | mean score (s), 95 % interval | seeds' means | survived |",
        "|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r['task'].split('/')[-1]} | {r['policy']} | {', '.join(map(str, r['training_seeds']))} | "
            f"{r['mean_s']:.1f} ± {r['half_width_s']:.1f} | {r['lowest_s']:.1f}–{r['highest_s']:.1f} | "
            f"{r['survived']}/{r['episodes']} |"
        )
    return "\n".join(lines) + "\n"


RESUMED = "from-"  # the prefix of a resumed segment's folder, before its first step


def monitor_folder(out: Path, start: int) -> Path:
    """Where the Monitor logs of a training segment that starts at environment step ``start``
    go: ``OUT/monitor`` from step 0, ``OUT/monitor/from-N`` for a training resumed from its
    checkpoint at step N (Monitor overwrites its files, and a resumed training re-runs the
    episodes after the checkpoint)."""
    root = Path(out) / "monitor"
    return root if start == 0 else root / f"{RESUMED}{start}"


def _segments(folder: Path) -> list[tuple[int, Path]]:
    """(first step, folder) of every segment of a training's logs, in order (`monitor_folder`)."""
    root = monitor_folder(folder, 0)
    names = [(d.name[len(RESUMED) :], d) for d in root.glob(f"{RESUMED}*") if d.is_dir()]
    return [(0, root), *sorted((int(step), d) for step, d in names if step.isdigit())]


def _episodes(folder: Path) -> list[tuple[float, float, int]]:
    """(wall time at the episode's end, score, length) of a segment's episodes, every
    environment's file merged by the time (its header's ``t_start`` plus the row's ``t``)."""
    episodes = []
    for path in sorted(Path(folder).glob("*.monitor.csv")):
        with open(path, newline="") as fh:
            lines = fh.read().splitlines()
        header = json.loads(lines[0][1:] or "{}") if lines and lines[0].startswith("#") else {}
        t0 = float(header.get("t_start", 0.0))
        rows = csv.DictReader(line for line in lines if not line.startswith("#"))
        episodes += [(t0 + float(r["t"]), float(r["r"]), int(r["l"])) for r in rows]
    return sorted(episodes)


def learning_curve(folder: Path) -> tuple[np.ndarray, np.ndarray]:
    """(environment steps at each training episode's end, its score) of a training folder:
    each segment's episodes from its first step on (`monitor_folder`), up to the checkpoint
    the next one resumed from (the episodes after it were run again)."""
    segments = _segments(folder)
    steps, scores = [], []
    for i, (start, path) in enumerate(segments):
        end = segments[i + 1][0] if i + 1 < len(segments) else math.inf
        episodes = _episodes(path)
        at = start + np.cumsum([length for _, _, length in episodes], dtype=np.int64)
        keep = at <= end
        steps += at[keep].tolist()
        scores += [score for (_, score, _), k in zip(episodes, keep, strict=True) if k]
    return np.array(steps, dtype=np.int64), np.array(scores, dtype=float)


def plot_learning(
    curves: Mapping[str, tuple[np.ndarray, np.ndarray]], references: Mapping[str, float], path: Path, title: str
) -> Path:
    """Each curve (label -> steps, scores) as the moving mean of 50 episodes, the reference
    policies' mean scores on held-out seeds as horizontal lines."""
    fig, ax = plt.subplots(figsize=(7.5, 4.2))
    for (label, (steps, scores)), colour in zip(
        curves.items(), ("tab:blue", "tab:cyan", "navy", "tab:olive") * 4, strict=False
    ):
        if len(scores) == 0:
            continue
        k = min(50, len(scores))
        mean = np.convolve(scores, np.ones(k) / k, mode="valid")
        ax.plot(steps[k - 1 :], mean, color=colour, label=f"{label} (training episodes, moving mean of {k})")
    colours = ("tab:grey", "tab:purple", "tab:green", "tab:red", "tab:orange", "tab:brown")
    for (name, value), colour in zip(references.items(), colours * 3, strict=False):
        ax.axhline(value, color=colour, linestyle="--", linewidth=1.2, label=f"{name} (held-out mean, {value:.0f} s)")
    ax.set_xlabel("environment steps (100 ms each)")
    ax.set_ylabel("episode score: survival time (s)")
    ax.set_title(title)
    ax.legend(fontsize=7, loc="center left", bbox_to_anchor=(1.01, 0.5))
    ax.grid(alpha=0.3)
    return save(fig, path)
