"""The RL benchmark's episodes, reference policies, report and command line (scenarios.rl,
scenarios.procedures.rl_episodes, scenarios.cycle.gym_policies, scenarios.analysis.rl_report);
no learning library needed (tests/test_sb3.py has those)."""

import json
import math

import numpy as np
import pytest

from scenarios import rl
from scenarios.analysis.rl_report import (
    across_seeds,
    learning_curve,
    monitor_folder,
    seeds_markdown,
    summarise,
    table_markdown,
)
from scenarios.cli import run
from scenarios.cycle.gym_benchmarks import BENCHMARKS
from scenarios.procedures.rl_episodes import EPISODES, Episode, play, play_all
from scenarios.store.result_files import read_log

SHORT = "AdaptiveMotivation/SurvivalShort-v0"


def test_a_reference_episode_is_a_complete_record_and_the_same_every_time():
    a = play(Episode(SHORT, "always-sleep", 4))
    b = play(Episode(SHORT, "always-sleep", 4))
    assert {k: v for k, v in a.items() if k != "wall_s"} == {k: v for k, v in b.items() if k != "wall_s"}
    assert a["sleep_share"] == 1.0 and not a["survived"]
    # always-Sleep lives E / 0.0035 s from its drawn start: the score is that survival time
    assert a["score_s"] == pytest.approx(a["start"]["E"] / 0.0035, abs=0.11)
    assert 0.3 <= a["start"]["E"] <= 0.7 and a["env"] == {"action_mode": "discrete"}
    assert a["task_settings"] == {"scenario": "1E1Ep", "duration_s": 300.0, "E": (0.3, 0.7), "Ep": (0.0, 1.0)}
    assert a["steps"] == math.ceil(a["score_s"] / 0.1 - 1e-9) and "environment" in a and "version" in a


def test_the_random_policy_draws_from_the_episodes_seed():
    a, b, c = (play(Episode(SHORT, "random", s)) for s in (5, 5, 6))
    assert a["score_s"] == b["score_s"] and a["sleep_share"] == b["sleep_share"]
    assert (a["score_s"], a["sleep_share"]) != (c["score_s"], c["sleep_share"])


def test_play_all_resumes_and_loses_no_finished_episode(tmp_path, monkeypatch):
    episodes = [Episode(SHORT, "always-sleep", s) for s in range(3)]
    first = play_all(episodes[:2], tmp_path, workers=1)
    assert len(first) == 2 and len(read_log(tmp_path / EPISODES)) == 2
    calls = []

    def player(episode):
        calls.append(episode.seed)
        if episode.seed == 2:
            raise RuntimeError("crashed")
        return play(episode)

    with pytest.raises(RuntimeError, match="crashed"):
        play_all([*episodes, Episode(SHORT, "random", 0)], tmp_path, workers=1, player=player)
    assert calls == [2, 0]  # the two recorded episodes were not played again
    assert [(r["policy"], r["seed"]) for r in read_log(tmp_path / EPISODES)] == [
        ("always-sleep", 0),
        ("always-sleep", 1),
        ("random", 0),  # finished beside the crash, and kept
    ]


def test_summarise_gives_the_mean_its_t_interval_and_the_survivors():
    records = [
        {"task": SHORT, "policy": "p", "seed": s, "score_s": x, "survived": x == 300.0, "sleep_share": 0.5}
        for s, x in enumerate([300.0, 100.0, 200.0, 300.0])
    ]
    (row,) = summarise(records)
    scores = np.array([300.0, 100.0, 200.0, 300.0])
    half = 3.182446305284263 * scores.std(ddof=1) / 2  # t(0.975, 3) s / sqrt(4)
    assert row["mean_s"] == 225.0 and row["half_width_s"] == pytest.approx(half)
    assert row["survived"] == 2 and row["seeds"] == "0-3"
    assert "| SurvivalShort-v0 | p | 4 (0-3) | 225.0 ± 152.3 | 2/4 | 50.0 % |" in table_markdown([row])


def test_across_seeds_averages_the_training_seeds_means():
    def run(seed, scores, algorithm="ppo", steps=1000):
        manifest = {"task": SHORT, "algorithm": algorithm, "steps": steps, "seed": seed, "env": {"flatten": True}}
        records = [
            {
                "task": SHORT,
                "policy": f"{algorithm} s{seed}",
                "seed": s,
                "score_s": x,
                "survived": x == 300.0,
                "sleep_share": 0.0,
            }
            for s, x in enumerate(scores)
        ]
        (row,) = summarise(records)
        return manifest, row

    runs = [run(0, [100.0, 200.0]), run(1, [300.0, 300.0]), run(2, [200.0, 100.0]), run(0, [50.0, 50.0], "dqn")]
    (row,) = across_seeds(runs)  # dqn has one seed: no row
    means = np.array([150.0, 300.0, 150.0])
    assert row["policy"] == "ppo (1000 steps)" and row["training_seeds"] == [0, 1, 2]
    assert row["mean_s"] == pytest.approx(200.0)
    assert row["half_width_s"] == pytest.approx(4.302652729911275 * means.std(ddof=1) / np.sqrt(3))  # t(0.975, 2)
    assert (row["lowest_s"], row["highest_s"], row["survived"], row["episodes"]) == (150.0, 300.0, 2, 6)
    text = seeds_markdown([row])
    assert (
        "## Across training seeds" in text
        and "| SurvivalShort-v0 | ppo (1000 steps) | 0, 1, 2 | 200.0 ± 215.1 | 150.0–300.0 | 2/6 |" in text
    )
    assert seeds_markdown([]) == "" and across_seeds(runs[:1] + runs[3:]) == []
    assert across_seeds([run(0, [1.0]), run(1, [2.0], steps=2000)]) == []  # another budget is another policy


def test_the_learning_curve_merges_the_monitor_logs_by_time(tmp_path):
    monitor = tmp_path / "monitor"
    monitor.mkdir()
    (monitor / "0.monitor.csv").write_text('#{"t_start": 0}\nr,l,t\n10.0,100,1.0\n30.0,300,3.0\n')
    (monitor / "1.monitor.csv").write_text('#{"t_start": 0}\nr,l,t\n20.0,200,2.0\n')
    steps, scores = learning_curve(tmp_path)
    assert steps.tolist() == [100, 300, 600] and scores.tolist() == [10.0, 20.0, 30.0]


def test_a_resumed_training_keeps_the_episodes_before_its_checkpoint(tmp_path):
    """Segment 0 ran to step 700, but the training resumed from its checkpoint at step 400 and
    logged in monitor/from-400: the episode that ended at 700 was run again and is dropped; the
    files of one segment merge by wall time (t_start + t), not by t alone."""
    first, resumed = monitor_folder(tmp_path, 0), monitor_folder(tmp_path, 400)
    assert first == tmp_path / "monitor" and resumed == tmp_path / "monitor" / "from-400"
    resumed.mkdir(parents=True)
    (first / "0.monitor.csv").write_text('#{"t_start": 0}\nr,l,t\n10.0,100,2.0\n30.0,200,20.0\n')
    (first / "1.monitor.csv").write_text('#{"t_start": 10}\nr,l,t\n20.0,100,1.0\n99.0,300,30.0\n')
    (resumed / "0.monitor.csv").write_text('#{"t_start": 5000}\nr,l,t\n40.0,200,1.0\n50.0,100,2.0\n')
    steps, scores = learning_curve(tmp_path)
    assert steps.tolist() == [100, 200, 400, 600, 700] and scores.tolist() == [10.0, 20.0, 30.0, 40.0, 50.0]


def test_the_command_line_plays_the_reference_and_reports(tmp_path, capsys):
    out = tmp_path / "reference"
    with pytest.raises(SystemExit) as exc:
        run(rl.main, ["reference", "--policies", "always-sleep", "--seeds", "0-1", "--workers", "1", "--out", str(out)])
    assert exc.value.code == 0
    assert "| SurvivalShort-v0 | always-sleep | 2 (0-1) |" in capsys.readouterr().out
    with pytest.raises(SystemExit) as exc:
        run(rl.main, ["report", "--reference", str(out), "--out", str(tmp_path / "report")])
    assert exc.value.code == 0
    assert (tmp_path / "report" / "benchmark.md").read_text().count("always-sleep") == 1
    assert not (tmp_path / "report" / "learning-SurvivalShort-v0.png").exists()  # nothing trained
    learned = tmp_path / "ppo"  # what train and evaluate leave, made by hand
    (learned / "monitor").mkdir(parents=True)
    (learned / "monitor" / "0.monitor.csv").write_text("#{}\nr,l,t\n50.0,500,1.0\n70.0,700,2.0\n")
    (learned / "manifest.json").write_text(json.dumps({"task": SHORT, "algorithm": "ppo", "seed": 0}))
    record = {**read_log(out / EPISODES)[0], "policy": "ppo (1200 steps, seed 0)", "score_s": 99.0}
    (learned / EPISODES).write_text(json.dumps(record) + "\n")
    with pytest.raises(SystemExit) as exc:
        run(rl.main, ["report", "--reference", str(out), "--learned", str(learned), "--out", str(tmp_path / "report")])
    table = (tmp_path / "report" / "benchmark.md").read_text()
    assert exc.value.code == 0 and table.index("always-sleep") < table.index(
        "| ppo (1200 steps, seed 0) | 1 (0-0) | 99.0 |"
    )
    assert (tmp_path / "report" / "learning-SurvivalShort-v0.png").stat().st_size > 0


@pytest.mark.parametrize(
    "argv, needle",
    [
        (["reference", "--task", "Nope-v0", "--out", "x"], "--task: 'Nope-v0' is not a benchmark task; allowed: "),
        (["reference", "--policies", "greedy", "--out", "x"], "argument --policies: invalid choice: 'greedy'"),
        (["reference", "--seeds", "5-1", "--out", "x"], "--seeds"),
        (["train", "--task", "SurvivalShort-v0", "--algorithm", "a2c", "--steps", "5", "--out", "x"], "--algorithm"),
        (["train", "--task", "SurvivalShort-v0", "--algorithm", "ppo", "--steps", "0", "--out", "x"], "--steps"),
        (["report", "--reference", "nowhere", "--out", "x"], "no episode recorded"),
    ],
)
def test_bad_flags_are_one_line_errors_with_exit_2(argv, needle, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(SystemExit) as exc:
        run(rl.main, argv)
    err = capsys.readouterr().err
    assert exc.value.code == 2 and needle in err and len(err.strip().splitlines()) == 1 and "Traceback" not in err
    assert not (tmp_path / "x").exists()  # nothing half-written


def test_every_benchmark_names_its_task_in_full():
    for task in BENCHMARKS.values():
        assert task.max_episode_steps == round(task.duration_s * 10) and task.about
        assert json.dumps(task.task())  # the record's env keywords are JSON


def test_without_stable_baselines3_train_is_a_one_line_error_and_reference_still_runs(tmp_path):
    import subprocess
    import sys
    from pathlib import Path

    script = (
        "import sys; sys.modules['stable_baselines3'] = None\n"  # as if the .[rl] extra were not installed
        "from scenarios import rl; from scenarios.cli import run\n"
        "run(rl.main, sys.argv[1:])\n"
    )
    root = Path(__file__).resolve().parents[1]
    argv = ["train", "--task", "SurvivalShort-v0", "--algorithm", "ppo", "--steps", "9", "--out", str(tmp_path / "t")]
    done = subprocess.run([sys.executable, "-c", script, *argv], capture_output=True, text=True, cwd=root, timeout=120)
    assert done.returncode == 2 and done.stderr.strip().splitlines() == [
        "error: training and evaluating need Stable-Baselines3: pip install '.[rl]' (import of stable_baselines3 halted; None in sys.modules)"
    ], done.stderr
    ref = ["reference", "--policies", "always-sleep", "--seeds", "0", "--workers", "1", "--out", str(tmp_path / "r")]
    done = subprocess.run([sys.executable, "-c", script, *ref], capture_output=True, text=True, cwd=root, timeout=120)
    assert done.returncode == 0 and "always-sleep" in done.stdout, done.stderr
