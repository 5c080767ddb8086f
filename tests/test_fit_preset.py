"""The shipped preset ``coninx2011-fit`` is the committed fit's answer (issue 20), not a file
edited by hand: `write_preset`, run on the committed study (``results/fit/fit.sqlite3``) and its
validation (``results/fit/validation.json``) and the best's reference availabilities measured on it
(``results/fit/reference.json``), writes it again to the byte, and the parameters it gives the
robot are those of the study's best evaluation, with that reference."""

import json
import re
import shutil
from pathlib import Path

import pytest
import yaml

pytest.importorskip("optuna")

from scenarios.procedures.fit_answer import write_preset  # noqa: E402
from scenarios.procedures.fit_checks import completed, study_of  # noqa: E402
from scenarios.procedures.fit_plan import parameter_set, read_plan  # noqa: E402
from selection.parameters import PRESETS, preset_names  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
FIT = Path("results") / "fit"
PRESET = PRESETS / "coninx2011-fit.yaml"


@pytest.fixture(scope="module")
def committed(tmp_path_factory):
    """A copy of the committed fit (plan, study, validation, the best's reference) under the same relative paths, so
    that reading the study never touches the repository's file."""
    root = tmp_path_factory.mktemp("fit")
    (root / FIT).mkdir(parents=True)
    for name in ("PLAN.yaml", "fit.sqlite3", "validation.json", "reference.json"):
        shutil.copy2(ROOT / FIT / name, root / FIT / name)
    return root


def test_the_preset_is_shipped():
    assert "coninx2011-fit" in preset_names()


def test_write_preset_on_the_committed_study_writes_the_shipped_file(committed, monkeypatch):
    monkeypatch.chdir(committed)
    written = PRESET.read_text()
    command = re.search(r"^# Written by python -m (.+?); not edited by hand", written, re.M).group(1).split()
    assert command[:2] == ["scenarios.fit_check", str(FIT / "PLAN.yaml")] and "preset" in command
    plan = read_plan(FIT / "PLAN.yaml")
    (made,) = write_preset(plan, FIT, committed / "made.yaml", command)
    assert Path(made).read_text() == written


def test_the_preset_gives_the_best_evaluations_setting(committed, monkeypatch):
    monkeypatch.chdir(committed)
    plan = read_plan(FIT / "PLAN.yaml")
    done = completed(study_of(plan, FIT))
    assert len(done) == plan.evaluations  # the answer of the whole budget
    best = done[0]
    reference = json.loads((FIT / "reference.json").read_text())
    assert reference["evaluation"] == best.number and len(reference["seeds"]) == 20
    assert yaml.safe_load(PRESET.read_text()) == parameter_set(plan, best.params, reference)
    assert f"evaluation {best.number}, loss {best.value:.2f}" in PRESET.read_text()
    assert json.loads((FIT / "validation.json").read_text())["evaluation"] == best.number


def test_the_committed_knife_edge_table_is_what_its_committed_trials_give():
    """results/fit/robustness.csv (the ±10 % moves) recounted from robustness-trials.csv, and its
    centre is the fit's best evaluation, trial for trial (trials.csv)."""
    import csv

    table = list(csv.DictReader((ROOT / FIT / "robustness.csv").open()))
    trials = list(csv.DictReader((ROOT / FIT / "robustness-trials.csv").open()))
    conditions = read_plan(ROOT / FIT / "PLAN.yaml").conditions
    assert len(table) == 13 and len(trials) == 13 * 60
    for row in table:
        for c in conditions:
            mine = [t for t in trials if t["folder"] == row["folder"] and t["condition"] == c]
            assert len(mine) == 20
            assert sum(int(t["survived"]) for t in mine) == int(row[f"{c}.survived"])
            mean_T = sum(float(t["survival_time_s"]) for t in mine) / len(mine)
            assert mean_T == pytest.approx(float(row[f"{c}.mean_T_s"]), rel=1e-12)
    centre = next(r for r in table if r["knob"] == "best")["folder"]
    fit_rows = [t for t in csv.DictReader((ROOT / FIT / "trials.csv").open()) if t["folder"] == centre]
    assert sorted(t["fingerprint"] for t in fit_rows) == sorted(
        t["fingerprint"] for t in trials if t["folder"] == centre
    )


def test_the_committed_ten_best_are_the_study_s_and_their_columns_are_their_trials(committed, monkeypatch):
    """results/fit/ten-best.json: its settings are the study's best within the tolerance, in rank
    order, each with a committed parameter file holding its values and the reference measured on it
    (the first: the shipped preset's); every column is recounted from ten-best-trials.csv."""
    import csv

    monkeypatch.chdir(committed)
    data = json.loads((ROOT / FIT / "ten-best.json").read_text())
    plan = read_plan(FIT / "PLAN.yaml")
    done = completed(study_of(plan, FIT))
    chosen = [t for t in done if t.value <= done[0].value + data["tolerance"]][:10]
    assert data["complete"] and data["chosen"] == len(chosen) == len(data["settings"])
    assert set(data["seeds"]).isdisjoint(range(50)) and set(data["seeds"]).isdisjoint(plan.seeds)
    trials = list(csv.DictReader((ROOT / FIT / "ten-best-trials.csv").open()))
    assert len(trials) == len(chosen) * len(plan.conditions) * 2 * len(data["seeds"])
    for entry, trial in zip(data["settings"], chosen, strict=True):
        assert (entry["evaluation"], entry["values"]) == (trial.number, trial.params)
        pset = ROOT / entry["parameter_set"]
        assert yaml.safe_load(pset.read_text()) == parameter_set(plan, trial.params, entry["reference"])
        for key, col in entry["columns"].items():
            condition, model = key.split("/")
            mine = [
                t for t in trials if t["folder"] == pset.stem and t["condition"] == condition and t["model"] == model
            ]
            assert sorted(int(t["seed"]) for t in mine) == data["seeds"]
            assert sum(int(t["survived"]) for t in mine) == col["survivors"]
            mean_T = sum(float(t["survival_time_s"]) for t in mine) / len(mine)
            assert mean_T == pytest.approx(col["T"], rel=1e-12)
            sleep = sum(float(t["sleep_share"]) for t in mine) / len(mine)
            assert sleep == pytest.approx(col["sleep"], rel=1e-12)
    first = data["settings"][0]["reference"]
    assert first == {k: json.loads((FIT / "reference.json").read_text())[k] for k in first}
