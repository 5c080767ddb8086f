"""Every committed result says which version of the code made it, in its report, and a
rebuilt report (nothing rerun) is the committed one."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
#: report -> the folder whose records made it
REPORTS = {
    "results/table1/table1.md": "results/table1",
    "results/table1-fit/table1.md": "results/table1-fit",
    "results/table1-fit-default-aref/table1.md": "results/table1-fit-default-aref",
    "results/compare/compare.md": "results/compare",
    "results/girard2008/layouts-20/compare.md": "results/girard2008/layouts-20",
    "results/girard2008/layouts-200/compare.md": "results/girard2008/layouts-200",
    "results/pillars/table1.md": "results/pillars",
    "results/table1-v0.2/table1.md": "results/table1-v0.2",
    "results/exploration/stage1/summary.md": "results/exploration/stage1/legacy",
    "results/sensitivity/sensitivity.md": "results/sensitivity/base",
}


def _versions(folder: str) -> set[str]:
    return {
        json.loads(line).get("version")
        for line in (ROOT / folder / "results.jsonl").read_text().splitlines()
        if line.strip()
    }


@pytest.mark.parametrize("report,folder", sorted(REPORTS.items()))
def test_a_committed_report_names_the_version_that_made_it(report, folder):
    versions = _versions(folder)
    assert len(versions) == 1, versions
    assert f"version {versions.pop()}" in (ROOT / report).read_text()


@pytest.mark.parametrize(
    "command,folder,report",
    [
        (
            ["scenarios.study", "results/exploration/plan-stage2.yaml", "--out", "{out}", "--report"],
            "results/exploration/stage1",
            "summary.md",
        ),
        (["scenarios.sensitivity", "--out", "{out}", "--report"], "results/sensitivity", "sensitivity.md"),
    ],
)
def test_a_study_report_is_rebuilt_from_its_folder_alone(tmp_path, command, folder, report):
    out = tmp_path / "copy"
    shutil.copytree(ROOT / folder, out)
    (out / report).unlink()
    done = subprocess.run(
        [sys.executable, "-m", *[a.format(out=out) for a in command]],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert done.returncode == 0, done.stderr
    assert (out / report).read_text() == (ROOT / folder / report).read_text()
