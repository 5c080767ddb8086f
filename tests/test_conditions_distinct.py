"""Conditions are distinct by content and named once (issue 18, item 1).

A condition given twice, under two spellings of one file or as two files with the same content,
would plan the same trials twice and the report would show one row for them: it is refused in one
line naming both, before anything runs."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from robot.scenario_files import load_scenario
from scenarios.core.errors import InputError
from scenarios.procedures.sweep_plan import make_plan
from tests.helpers import refused

REPO = Path(__file__).resolve().parents[1]
LAYOUT = REPO / "scenarios" / "layouts" / "1E1Ep.yaml"


@pytest.fixture
def here(monkeypatch):
    monkeypatch.chdir(REPO)  # the spellings are relative to the checkout


@pytest.mark.parametrize(
    "spellings",
    [
        ["1E1Ep", "scenarios/layouts/1E1Ep.yaml"],
        ["scenarios/layouts/1E1Ep.yaml", "./scenarios/layouts/1E1Ep.yaml"],
        ["1E1Ep", "scenarios/layouts/1E1Ep.yaml", "./scenarios/layouts/1E1Ep.yaml"],
    ],
)
def test_one_layout_under_two_spellings_is_refused_naming_both(here, tmp_path, capsys, spellings):
    out = tmp_path / "X"
    line = refused(
        "experiment",
        ["--conditions", *spellings, "--seeds", "0", "--duration", "5", "--models", "NA", "--out", str(out)],
        capsys,
        "--conditions",
        spellings[0],
        spellings[1],
        "the same scenario file",
    )
    assert "Traceback" not in line
    assert not out.exists()  # refused before anything was written


def test_a_copy_under_another_name_is_refused_not_merged(here, tmp_path, capsys):
    copy = tmp_path / "copy.yaml"
    shutil.copy(LAYOUT, copy)
    out = tmp_path / "X"
    refused(
        "experiment",
        ["--conditions", "1E1Ep", "4E1Ep", "1E4Ep", str(copy), "--seeds", "0", "--duration", "5", "--out", str(out)],
        capsys,
        "--conditions",
        "'1E1Ep'",
        str(copy),
        "same trials",
    )
    assert not out.exists()


def test_a_copy_that_differs_only_in_its_name_is_the_same_condition(tmp_path):
    renamed = tmp_path / "renamed.yaml"
    renamed.write_text(LAYOUT.read_text().replace("name: 1E1Ep", "name: another"))
    assert load_scenario(renamed).name == "another"
    with pytest.raises(InputError, match="same trials"):
        make_plan(["1E1Ep", str(renamed)], [0], duration=5.0)


def test_distinct_files_make_distinct_conditions(tmp_path):
    other = tmp_path / "other.yaml"
    other.write_text(LAYOUT.read_text().replace("  E: 1.0", "  E: 0.9"))
    plan = make_plan(["1E1Ep", str(other)], [0], duration=5.0)
    assert len(set(plan.fingerprints)) == len(plan.fingerprints) == 4


def test_the_library_refuses_it_too():
    with pytest.raises(InputError, match="same scenario file"):
        make_plan(["1E1Ep", str(LAYOUT)], [0, 1], "cbg", 5.0)


def test_a_folder_made_before_the_refusal_says_its_rows_were_merged(tmp_path, capsys):
    """A folder planned before conditions had to be distinct: its report warns that two of them
    are one row."""
    import json

    from scenarios.analysis.report import build_report
    from scenarios.procedures.sweep import run_sweep

    out = tmp_path / "old"
    run_sweep(out, make_plan(["1E1Ep"], [0], "cbg", 2.0, models=["NA"]), workers=1, progress=False)
    manifest = json.loads((out / "manifest.json").read_text())
    conditions = manifest["settings"]["conditions"]
    conditions["scenarios/layouts/1E1Ep.yaml"] = conditions["1E1Ep"]  # as the old make_plan wrote it
    (out / "manifest.json").write_text(json.dumps(manifest))
    capsys.readouterr()
    build_report(out, echo=None)
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1 and "'1E1Ep' and 'scenarios/layouts/1E1Ep.yaml' have the same settings" in err[0], err
