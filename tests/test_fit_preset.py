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
