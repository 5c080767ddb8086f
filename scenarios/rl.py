"""Reinforcement learning on the survival benchmark: the reference scores, a learned baseline
(Stable-Baselines3: the ``.[rl]`` extra) and the report that puts them side by side.

    python -m scenarios.rl reference [--task T ...] [--policies P ...] [--seeds 0-49] --out results/rl/reference
    python -m scenarios.rl train --task T --algorithm ppo|dqn --steps N [--seed 0] [--envs 2] [--vector local-first|subproc|dummy] --out DIR
    python -m scenarios.rl evaluate DIR [--seeds 0-49] [--workers N]
    python -m scenarios.rl report --reference DIR ... [--learned DIR ...] --out results/rl

``T``: a benchmark task of `scenarios.cycle.gym_benchmarks` (``SurvivalShort-v0``,
``SurvivalPaper-v0``, with or without ``AdaptiveMotivation/``). ``reference`` plays the
non-learned policies (`scenarios.cycle.gym_policies`) and ``evaluate`` a trained model's greedy
policy, on held-out seeds (never trained on: a training reset draws from 2**20 up), one record
per episode in ``OUT/episodes.jsonl`` (`scenarios.procedures.rl_episodes`), so a stopped run
resumes. ``train`` writes the model, its manifest, the episode logs and checkpoints
(`scenarios.procedures.rl_learned`). ``report`` writes ``OUT/benchmark.md`` (the table) and one
learning-curve figure per task trained on (``OUT/learning-<task>.png``).
"""

from __future__ import annotations

import json
import sys
from collections.abc import Sequence
from pathlib import Path

from .analysis.rl_report import across_seeds, learning_curve, plot_learning, seeds_markdown, summarise, table_markdown
from .cli import ArgumentParser, UsageError, run
from .cycle.gym_benchmarks import BENCHMARKS
from .cycle.gym_policies import REFERENCE_POLICIES
from .options import add_out, add_seed, add_seed_list, add_workers, integer
from .procedures.rl_choices import ALGORITHMS, VECTORS
from .procedures.rl_episodes import EPISODES, Episode, play_all
from .store.files import write_text
from .store.result_files import read_log

try:  # Stable-Baselines3, the .[rl] extra: only train and evaluate need it
    from .procedures import rl_learned
except ImportError as err:  # pragma: no cover - depends on the installation
    rl_learned, MISSING = None, f"training and evaluating need Stable-Baselines3: pip install '.[rl]' ({err})"
else:
    MISSING = None


def task_id(text: str) -> str:
    full = text if "/" in text else f"AdaptiveMotivation/{text}"
    if full not in BENCHMARKS:
        names = ", ".join(t.split("/")[-1] for t in BENCHMARKS)
        raise UsageError(f"--task: {text!r} is not a benchmark task; allowed: {names}")
    return full


def _need_rl() -> None:
    if MISSING:
        raise UsageError(MISSING)


def _progress(record: dict) -> None:
    print(f"{record['policy']:>14} seed {record['seed']:>4}: {record['score_s']:7.1f} s", file=sys.stderr, flush=True)


def main(argv: Sequence[str] | None = None) -> int:
    parser = ArgumentParser(prog="python -m scenarios.rl", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True, metavar="reference|train|evaluate|report")
    ref = sub.add_parser("reference", help="the non-learned policies' scores on held-out seeds")
    ref.add_argument(
        "--task", nargs="+", default=["SurvivalShort-v0"], help="benchmark tasks (default SurvivalShort-v0)"
    )
    ref.add_argument("--policies", nargs="+", choices=list(REFERENCE_POLICIES), default=list(REFERENCE_POLICIES))
    add_seed_list(ref, default=["0-49"])
    add_workers(ref)
    add_out(ref, "output folder (episodes.jsonl)", required=True)
    tr = sub.add_parser("train", help="train a learned baseline (Stable-Baselines3)")
    tr.add_argument("--task", required=True, help="the benchmark task")
    tr.add_argument("--algorithm", choices=ALGORITHMS, required=True)
    tr.add_argument("--steps", type=integer(1, 100_000_000), required=True, metavar="N", help="environment steps")
    add_seed(tr, "the training's seed (default 0)")
    tr.add_argument("--envs", type=integer(1, 64), default=2, metavar="N", help="environments (default 2)")
    tr.add_argument("--vector", choices=VECTORS, default="local-first", help="vector env (default local-first)")
    add_out(tr, "output folder (model.zip, manifest.json, monitor/, checkpoints/)", required=True)
    ev = sub.add_parser("evaluate", help="a trained model's greedy policy on held-out seeds")
    ev.add_argument("folder", help="a training's output folder")
    add_seed_list(ev, default=["0-49"])
    add_workers(ev)
    rep = sub.add_parser("report", help="the benchmark table and the learning curves")
    rep.add_argument("--reference", nargs="+", required=True, help="the reference runs' folders")
    rep.add_argument("--learned", nargs="*", default=[], help="evaluated training folders")
    add_out(rep, "output folder (benchmark.md, learning-<task>.png)", required=True)
    args = parser.parse_args(argv)

    if args.command == "reference":
        tasks = [task_id(t) for t in args.task]
        episodes = [Episode(t, p, s) for t in tasks for p in args.policies for s in args.seeds]
        play_all(episodes, Path(args.out), args.workers, progress=_progress)
        print(table_markdown(summarise(read_log(Path(args.out) / EPISODES))), end="")
    elif args.command == "train":
        _need_rl()
        command = ["python", "-m", "scenarios.rl", *(sys.argv[1:] if argv is None else argv)]
        manifest = rl_learned.train(
            task_id(args.task), args.algorithm, args.steps, args.seed, args.envs, Path(args.out), args.vector, command
        )
        print(f"{manifest['steps']} steps in {manifest['wall_s']:.0f} s: {Path(args.out) / rl_learned.MODEL}")
    elif args.command == "evaluate":
        _need_rl()
        folder = Path(args.folder)
        try:
            manifest = json.loads((folder / rl_learned.MANIFEST).read_text())
        except (OSError, ValueError) as err:
            raise UsageError(f"{folder}: not a training folder (no readable {rl_learned.MANIFEST}: {err})") from None
        label = f"{manifest['algorithm']} ({manifest['steps']} steps, seed {manifest['seed']})"
        model = str(folder / rl_learned.MODEL)
        episodes = [Episode(manifest["task"], label, s, manifest["env"], model) for s in args.seeds]
        play_all(episodes, folder, args.workers, player=rl_learned.play_learned, progress=_progress)
        print(table_markdown(summarise(read_log(folder / EPISODES))), end="")
    else:
        report([Path(f) for f in args.reference], [Path(f) for f in args.learned], Path(args.out))
    return 0


def report(references: Sequence[Path], learned: Sequence[Path], out: Path) -> None:
    """``out/benchmark.md`` and the learning-curve figures (module docstring)."""
    records = [r for folder in references for r in read_log(folder / EPISODES)]
    if not records:
        raise UsageError(f"{references[0] / EPISODES}: no episode recorded; run python -m scenarios.rl reference first")
    manifests = [json.loads((folder / "manifest.json").read_text()) for folder in learned]  # without SB3 too
    runs = []
    for folder, manifest in zip(learned, manifests, strict=True):
        mine = read_log(folder / EPISODES)
        records += mine
        runs += [(manifest, row) for row in summarise(mine)]
    rows = sorted(summarise(records), key=lambda row: row["task"])  # stable: a task's policies as they came
    out.mkdir(parents=True, exist_ok=True)
    write_text(out / "benchmark.md", table_markdown(rows) + seeds_markdown(across_seeds(runs)))
    for task in dict.fromkeys(r["task"] for r in rows):
        curves = {}
        for folder, manifest in zip(learned, manifests, strict=True):
            if manifest["task"] == task:
                curves[f"{manifest['algorithm']} seed {manifest['seed']}"] = learning_curve(folder)
        if not curves:
            continue  # no training on this task: the table says it all
        references = {r["policy"]: r["mean_s"] for r in rows if r["task"] == task and r["policy"] in REFERENCE_POLICIES}
        name = task.split("/")[-1]
        plot_learning(curves, references, out / f"learning-{name}.png", name)
    print(out / "benchmark.md")


if __name__ == "__main__":
    run(main)
