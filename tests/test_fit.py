"""scenarios.fit: the plan's checks, the loss, and a tiny fit that resumes (issue 20)."""

import json
import math
import subprocess
import sys

import pytest

pytest.importorskip("optuna")

from scenarios.core.parameter_sets import behaviour_of
from scenarios.fit import main as fit_command  # noqa: E402
from scenarios.procedures.fit_plan import PlanError, evaluation_files, read_plan  # noqa: E402
from scenarios.procedures.fitting import fit, loss  # noqa: E402

TINY = """name: tiny
conditions: [1E1Ep]
seeds: 3000-3001
duration_s: 5
evaluations: 2
sampler: {seed: 1, startup: 2}
knobs:
  drive: {keys: [body.drive.model], choices: [dynamic, kinematic]}
  sleep_weight: {keys: [selection.saliences.weights.Sleep], low: 0.4, high: 0.8}
  wander: {keys: {behaviour.wander_turn_sigma: 1.0, behaviour.wander_turn_max: 2.0}, low: 0.3, high: 1.2, log: true}
targets:
  1E1Ep: {survivors: 11, T: 926.5, C_Ep: 0.0062}
"""


def plan_file(tmp_path, text=TINY):
    path = tmp_path / "plan.yaml"
    path.write_text(text)
    return path


def test_the_shipped_plan_reads():
    plan = read_plan("results/fit/PLAN.yaml")
    assert plan.evaluations == 80 and len(plan.knobs) == 7 and min(plan.seeds) >= 3000
    assert set(plan.targets) == {"1E1Ep", "4E1Ep", "1E4Ep"}


def test_a_tiny_fit_runs_scores_and_resumes(tmp_path):
    plan = read_plan(plan_file(tmp_path))
    out = tmp_path / "fit"
    study = fit(plan, out, workers=1, progress=False)
    assert len(study.trials) == 2 and (out / "fit.sqlite3").is_file()
    rows = (out / "fit.csv").read_text().splitlines()
    assert len(rows) == 3 and rows[0].split(",")[:4] == ["evaluation", "drive", "sleep_weight", "wander"]
    best = json.loads((out / "best.json").read_text())
    assert math.isfinite(best["best"]["loss"]) and set(best["best"]["z"]) == {
        "1E1Ep.survivors",
        "1E1Ep.T",
        "1E1Ep.C_Ep",
    }
    folders = sorted(p.name for p in (out / "evals").iterdir())
    records = [json.loads(line) for f in folders for line in (out / "evals" / f / "results.jsonl").open()]
    assert len(records) == 4 and {r["model"] for r in records} == {"NA"}  # model A never runs in a fit
    import csv

    trials = list(csv.DictReader((out / "trials.csv").open()))
    assert (
        len(trials) == 4
        and {t["condition"] for t in trials} == {"1E1Ep"}
        and {t["folder"] for t in trials} == set(folders)
    )
    assert sorted(float(t["survival_time_s"]) for t in trials) == sorted(r["survival_time_s"] for r in records)
    import yaml

    from scenarios.procedures.fit_plan import parameter_set

    assert yaml.safe_load((out / "best.yaml").read_text()) == parameter_set(plan, best["best"]["values"])
    again = fit(plan, out, workers=1, progress=False)  # a stopped (here: finished) fit resumes
    assert len(again.trials) == 2 and again.study_name == study.study_name


def test_an_evaluation_file_extends_the_shipped_layout(tmp_path):
    plan = read_plan(plan_file(tmp_path))
    from robot.scenario_files import load_scenario
    from scenarios.cycle.settings import selection_parameters

    (path,) = evaluation_files(plan, tmp_path, {"drive": "kinematic", "sleep_weight": 0.7, "wander": 0.5})
    scenario = load_scenario(path)
    assert scenario.body.drive.model == "kinematic" and behaviour_of(scenario).wander_turn_max == 1.0
    weights = dict(zip(selection_parameters(scenario).channels.names, selection_parameters(scenario).saliences.weights))
    assert weights["Sleep"] == 0.7


def test_the_loss_divides_each_misfit_by_its_sampling_error():
    plan = read_plan("results/fit/PLAN.yaml")
    rs = [
        {
            "survived": i < 11,
            "survival_time_s": 926.5 + (60.0 if i % 2 else -60.0),
            "ep_consumption_rate": 0.0062,
            "action_share": {"Sleep": 0.174},
        }
        for i in range(50)
    ]
    by = {"1E1Ep": rs, "4E1Ep": rs, "1E4Ep": rs}
    L, z = loss(plan, by)
    assert z["1E1Ep.survivors"] == pytest.approx(0.0) and z["1E1Ep.T"] == pytest.approx(0.0)
    p = 37 / 50
    assert z["4E1Ep.survivors"] == pytest.approx((11 / 50 - p) / (math.sqrt(p * (1 - p)) * math.sqrt(2 / 50)))
    assert z["1E1Ep.C_Ep"] == pytest.approx(0.0, abs=1e-9) and L == pytest.approx(sum(v * v for v in z.values()))


@pytest.mark.parametrize(
    "change, words",
    [
        ("seeds: 3000-3001", ("seeds: 0-9", "exploration seeds only")),
        ("name: tiny", ("colour: red", "unknown key")),
        ("low: 0.4, high: 0.8", ("low: -0.5, high: 0.8", "Sleep")),
        ("[1E1Ep]", ("[nowhere]", "not a shipped scenario")),
    ],
)
def test_a_bad_plan_is_one_line(tmp_path, change, words):
    new, word = words
    path = plan_file(tmp_path, TINY.replace(change, new, 1))
    with pytest.raises(PlanError) as err:
        read_plan(path)
    assert "\n" not in str(err.value) and word in str(err.value) and str(path) in str(err.value)
    run = subprocess.run(
        [sys.executable, "-m", "scenarios.fit", str(path), "--out", str(tmp_path / "o")], capture_output=True, text=True
    )
    assert run.returncode == 2 and len(run.stderr.splitlines()) == 1 and not (tmp_path / "o").exists()


def test_an_evaluation_cut_short_is_asked_again_with_its_values(tmp_path, capsys):
    import optuna

    plan = read_plan(plan_file(tmp_path, TINY.replace("evaluations: 2", "evaluations: 1")))
    out = tmp_path / "fit"
    out.mkdir()
    study = optuna.create_study(
        study_name=plan.study_name, storage=f"sqlite:///{out / 'fit.sqlite3'}", direction="minimize"
    )
    cut = study.ask(
        {
            "drive": optuna.distributions.CategoricalDistribution(["dynamic", "kinematic"]),
            "sleep_weight": optuna.distributions.FloatDistribution(0.4, 0.8),
            "wander": optuna.distributions.FloatDistribution(0.3, 1.2, log=True),
        }
    )
    params = cut.params  # a kill came here: the trial stays RUNNING in the storage
    done = fit(plan, out, workers=1, progress=False)
    complete = [t for t in done.trials if t.state == optuna.trial.TrialState.COMPLETE]
    assert len(complete) == 1 and complete[0].params == params
    assert done.trials[cut.number].state == optuna.trial.TrialState.FAIL
    # the command, run again, has nothing left to do and counts the complete evaluations only
    assert fit_command([str(tmp_path / "plan.yaml"), "--out", str(out), "--quiet"]) == 0
    assert capsys.readouterr().out.startswith("1 evaluations complete; best 1:")


@pytest.mark.parametrize(
    "change, new, word",
    [
        ("survivors: 11", "survivors: 60", "targets.1E1Ep.survivors"),
        ("sampler: {seed: 1, startup: 2}", "sampler: {seed: 1, warmup: 2}", "sampler"),
        ("choices: [dynamic, kinematic]", "choices: [dynamic, stage]", "body.drive.model"),
    ],
)
def test_more_bad_plans(tmp_path, change, new, word):
    with pytest.raises(PlanError, match=word.replace(".", r"\.")):
        read_plan(plan_file(tmp_path, TINY.replace(change, new, 1)))
