"""Figures from recordings and results (matplotlib, off-screen Agg backend)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from selection.channels import DEFAULT_CHANNELS  # noqa: E402

from .. import in_paper_order  # noqa: E402
from ..core.colours import FALLBACK_COLOURS, NONE_COLOUR, channel_colour  # noqa: E402,F401 (re-exported)
from ..store.files import atomic_path  # noqa: E402
from ..store.results import MODELS  # noqa: E402

#: What a figure can be written as (matplotlib picks the format from the suffix).
FIGURE_SUFFIXES = (".png", ".pdf", ".svg")


def save(fig, path: str | Path) -> Path:
    """Write a figure atomically (a temporary file, then renamed) and close it."""
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=120, bbox_inches="tight")
    plt.close(fig)
    return Path(path)


def reload_window(
    rec: Mapping, consumptive: str, E_above: float = 0.9, before_s: float = 8.0, after_s: float = 12.0
) -> tuple[float, float]:
    """The window (s) around the first cycle in which ``consumptive`` took effect with E above
    ``E_above`` (the robot at the E resource nearly full: where 2008's Figs. 7-8 look), else
    the trial's first minute."""
    actions = list(rec["actions"])
    t, effect, E = rec["time_s"], rec["effect"], rec["E"]
    hits = np.flatnonzero((effect == actions.index(consumptive)) & (E > E_above)) if consumptive in actions else []
    if len(hits) == 0:
        return float(t[0]), float(min(t[-1], t[0] + before_s + after_s))
    centre = float(t[hits[0]])
    return max(float(t[0]), centre - before_s), min(float(t[-1]), centre + after_s)


def behaviour_comparison(
    recs: Mapping[str, Mapping], path: str | Path, consumptive: str = "ReloadOnE", title: str = ""
) -> Path:
    """Girard et al. 2008, Figs. 7-8 style: for each recording (label -> recording), E and Ep and
    the action that took effect, around the first reload at E with E > 0.9 (`reload_window`)."""
    labels = list(recs)
    fig, axes = plt.subplots(
        2 * len(labels), 1, figsize=(10, 3.1 * len(labels)), gridspec_kw={"height_ratios": [1.2, 1.6] * len(labels)}
    )
    for k, label in enumerate(labels):
        rec = recs[label]
        lo, hi = reload_window(rec, consumptive)
        t = rec["time_s"]
        keep = (t >= lo) & (t <= hi)
        ax = axes[2 * k]
        ax.plot(t[keep], rec["E"][keep], color="#cb181d", label="E")
        ax.plot(t[keep], rec["Ep"][keep], color="#2171b5", label="Ep")
        ax.set_ylim(-0.02, 1.02)
        ax.set_ylabel("inner state")
        ax.set_title(f"{label}: {lo:.0f}-{hi:.0f} s" + (f" ({title})" if title else ""), fontsize=9)
        ax.legend(loc="lower right", ncol=2, fontsize=7)
        ax = axes[2 * k + 1]
        names = [*rec["actions"], "none"]
        effect = np.where(rec["effect"] < 0, len(rec["actions"]), rec["effect"])
        palette = plt.get_cmap("tab10").colors  # a channel the packaged table lacks: one colour per row
        for j, name in enumerate(names):
            mask = keep & (effect == j)
            colour = channel_colour(name) if name in DEFAULT_CHANNELS.names or name == "none" else palette[j % 10]
            if mask.any():
                ax.scatter(t[mask], np.full(mask.sum(), j), s=6, marker="|", color=colour)
        ax.set_yticks(range(len(names)), names, fontsize=7)
        ax.set_xlim(lo, hi)
        ax.set_ylabel("took effect")
    axes[-1].set_xlabel("time (s)")
    fig.tight_layout()
    return save(fig, path)


def time_course(rec: Mapping, path: str | Path, title: str = "") -> Path:
    """E and Ep, the action that took effect, GPi per channel and rho over one trial."""
    t, actions = rec["time_s"], list(rec["actions"])
    fig, axes = plt.subplots(4, 1, figsize=(11, 9), sharex=True, gridspec_kw={"height_ratios": [2, 1.2, 2.5, 2]})
    ax = axes[0]
    ax.plot(t, rec["E"], color="#cb181d", label="E")
    ax.plot(t, rec["Ep"], color="#2171b5", label="Ep")
    ax.set_ylim(-0.02, 1.02)
    ax.set_ylabel("inner state")
    ax.legend(loc="upper right", ncol=2, fontsize=8)
    ax.set_title(title)

    ax = axes[1]
    names = [*actions, "none"]
    effect = np.where(rec["effect"] < 0, len(actions), rec["effect"])
    for k, name in enumerate(names):
        mask = effect == k
        if mask.any():
            ax.scatter(t[mask], np.full(mask.sum(), k), s=4, marker="|", color=channel_colour(name))
    ax.set_yticks(range(len(names)), names, fontsize=7)
    ax.set_ylabel("took effect")

    ax = axes[2]
    gpi = rec["gpi"]
    if np.isfinite(gpi).any():
        for k, name in enumerate(actions):
            ax.plot(t, gpi[:, k], lw=0.8, color=channel_colour(name), label=name)
        ax.set_ylabel("GPi output")
        ax.legend(loc="upper right", ncol=4, fontsize=7)
    else:
        ax.text(0.5, 0.5, "selector without GPi", ha="center", transform=ax.transAxes)

    ax = axes[3]
    for k, name in enumerate(actions):
        ax.plot(t, rec["rho"][:, k], lw=1.0, color=channel_colour(name), label=name)
    ax.set_ylabel("rho")
    ax.set_xlabel("time (s)")
    ax.set_ylim(0, 1)
    return save(fig, path)


def choice_map(
    E_values: Sequence[float], Ep_values: Sequence[float], chosen: np.ndarray, path: str | Path, title: str = ""
) -> Path:
    """Fig. 6 style: the resource chosen for each initial (E, Ep); chosen[i_ep, i_e] in {E, Ep, none}."""
    code = {"E": 0, "Ep": 1, "none": 2}
    grid = np.vectorize(code.get)(np.asarray(chosen, dtype=object)).astype(float)
    from matplotlib.colors import ListedColormap

    cmap = ListedColormap([channel_colour("ApproachE"), channel_colour("ApproachEp"), "#f0f0f0"])
    fig, ax = plt.subplots(figsize=(5, 4.5))
    de = (E_values[1] - E_values[0]) / 2 if len(E_values) > 1 else 0.05
    dp = (Ep_values[1] - Ep_values[0]) / 2 if len(Ep_values) > 1 else 0.05
    ax.imshow(
        grid,
        origin="lower",
        cmap=cmap,
        vmin=0,
        vmax=2,
        aspect="auto",
        extent=(E_values[0] - de, E_values[-1] + de, Ep_values[0] - dp, Ep_values[-1] + dp),
    )
    ax.set_xlabel("initial E")
    ax.set_ylabel("initial Ep")
    ax.set_title(title)
    from matplotlib.patches import Patch

    ax.legend(
        handles=[
            Patch(color=cmap(0), label="E chosen"),
            Patch(color=cmap(1), label="Ep chosen"),
            Patch(color=cmap(2), label="none"),
        ],
        loc="upper left",
        bbox_to_anchor=(1.01, 1),
        fontsize=8,
    )
    return save(fig, path)


#: The arrays `time_course` reads, with the number of columns each row has (None: 1-d).
RECORDING_ARRAYS = {"time_s": None, "E": None, "Ep": None, "effect": None, "gpi": "actions", "rho": "actions"}


def check_recording(rec: Mapping, source: str) -> Mapping:
    """Refuse a recording `time_course` cannot draw: missing arrays, wrong shapes or types,
    a ``meta`` that is not a JSON object. Raises ValueError naming ``source`` and the key."""
    missing = [k for k in ("actions", "meta", *RECORDING_ARRAYS) if k not in rec]
    if missing:
        raise ValueError(f"{source}: not a trial recording (missing {', '.join(missing)})")
    if not isinstance(rec["meta"], Mapping):
        raise ValueError(f"{source}: not a trial recording (meta is not a JSON object)")
    actions = list(rec["actions"])
    if not actions or len(actions) > 64:
        raise ValueError(f"{source}: not a trial recording (actions: {len(actions)} names)")
    n = None
    for key, cols in RECORDING_ARRAYS.items():
        a = np.asarray(rec[key])
        if a.dtype.kind not in "biuf":
            raise ValueError(f"{source}: not a trial recording ({key} is not numeric)")
        shape = (a.shape[0],) if cols is None else (a.shape[0] if a.ndim else 0, len(actions))
        if a.ndim != (1 if cols is None else 2) or a.shape != shape:
            raise ValueError(f"{source}: not a trial recording ({key} has shape {a.shape})")
        if n is not None and a.shape[0] != n:
            raise ValueError(f"{source}: not a trial recording ({key} has {a.shape[0]} rows, time_s {n})")
        n = a.shape[0]
    return rec


def table1_figures(out: Path, rows: Mapping) -> list[Path]:
    """Table 1's figures from its rows ((condition, model) -> survival times T, C_Ep C, action shares):
    survival.png and consumption.png (cumulative distributions, NA against A), action_shares.png."""
    paths = []
    conditions = in_paper_order(c for c, _ in rows)
    for name, key, label in (
        ("survival.png", "T", "survival time (s)"),
        ("consumption.png", "C", "C_Ep (Ep consumed per second alive)"),
    ):
        fig, axes = plt.subplots(1, len(conditions), figsize=(4.2 * len(conditions), 3.4), squeeze=False)
        for ax, c in zip(axes[0], conditions):
            for m, colour in (("NA", "#636363"), ("A", "#e6550d")):
                if (c, m) not in rows:
                    continue
                v = np.sort(rows[(c, m)][key])
                ax.step(v, np.arange(1, len(v) + 1) / len(v), where="post", color=colour, label=f"{m} (n={len(v)})")
            ax.set_title(c)
            ax.set_xlabel(label)
            ax.set_ylabel("cumulative share of trials")
            ax.legend(fontsize=8, loc="upper left")
        paths.append(save(fig, out / name))
    fig, ax = plt.subplots(figsize=(9, 3.8))
    keys = [(c, m) for c in conditions for m in MODELS if (c, m) in rows]
    actions = list(rows[keys[0]]["shares"])
    x = np.arange(len(keys))
    bottom = np.zeros(len(keys))
    for a in actions:
        v = np.array([rows[k]["shares"][a] for k in keys])
        ax.bar(x, v, bottom=bottom, color=channel_colour(a), label=a, width=0.7)
        bottom += v
    ax.set_xticks(x, [f"{c}\n{m}" for c, m in keys])
    ax.set_ylabel("share of time")
    ax.legend(fontsize=7, ncol=1, loc="upper left", bbox_to_anchor=(1.01, 1))
    paths.append(save(fig, out / "action_shares.png"))
    return paths
