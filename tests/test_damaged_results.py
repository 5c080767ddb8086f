"""A damaged results file is one line and exit 2, never a traceback: every reader of results.jsonl,
manifest.json, errors.jsonl, runs.jsonl, claims.json and the files repath rewrites, given a
folder in place of the file, bytes that are not UTF-8, a JSON list instead of an object, or a
file cut short. Nothing is written, no trial runs."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from scenarios import experiment, migrate, repath, study, verify
from scenarios import report as report_cli  # the command lines
from scenarios.analysis import report
from scenarios.cli import run
from scenarios.core.errors import ResultsFileError
from scenarios.procedures.sweep_folder import write_manifest
from scenarios.procedures.sweep_plan import make_plan
from scenarios.store.result_files import JsonlAppender, read_log, read_manifest

#: What a damaged JSON file can hold instead of its content (None: a folder in its place).
DAMAGE = {
    "a folder": None,
    "not UTF-8": b'{"settings": {}, "fingerprints": ["\xff\xfe"]}\n',
    "a list": b"[1, 2, 3]\n",
    "cut short": b'{"settings": {"seeds": [0, 1',
    "empty": b"",
    "deeply nested": b"[" * 100_000,
}


def damage(path: Path, how: str) -> None:
    if path.is_dir():
        path.rmdir()
    elif path.exists():
        path.unlink()
    if DAMAGE[how] is None:
        path.mkdir()
    else:
        path.write_bytes(DAMAGE[how])


def tree(folder: Path) -> dict[str, bytes | None]:
    return {str(p.relative_to(folder)): (p.read_bytes() if p.is_file() else None) for p in sorted(folder.rglob("*"))}


def no_work(monkeypatch):
    def refuse(*args, **kwargs):
        raise AssertionError("work started although a results file was damaged")

    from scenarios.procedures import sweep

    monkeypatch.setattr(sweep, "run_one", refuse)
    monkeypatch.setattr(sweep, "_guarded", refuse)
    monkeypatch.setattr(study, "run_variant", refuse)
    monkeypatch.setattr(report, "build_report", refuse)


def one_line(main, argv, capsys, *words) -> str:
    with pytest.raises(SystemExit) as exc:
        run(main, [str(a) for a in argv])
    out, err = capsys.readouterr()
    lines = err.strip().splitlines()
    assert exc.value.code == 2 and len(lines) == 1 and "Traceback" not in err, (exc.value.code, err)
    assert lines[0].startswith("error: ") and all(w in lines[0] for w in words), lines[0]
    return lines[0]


TINY = ["--conditions", "1E1Ep", "--seeds", "0", "--duration", "5", "--models", "NA", "--quiet", "--no-report"]


@pytest.mark.parametrize("how", sorted(DAMAGE))
def test_experiment_refuses_a_damaged_manifest_in_one_line(how, tmp_path, capsys, monkeypatch):
    no_work(monkeypatch)
    damage(tmp_path / "manifest.json", how)
    before = tree(tmp_path)
    one_line(experiment.main, [*TINY, "--out", tmp_path], capsys, "manifest.json", "--fresh")
    assert tree(tmp_path) == {**before, ".lock": b""}  # the lock file is left, empty: nothing else


@pytest.mark.parametrize(
    "shape", ['{"settings": {}, "fingerprints": [[1]]}', '{"settings": [], "fingerprints": []}', '{"fingerprints": []}']
)
def test_a_manifest_of_the_wrong_shape_is_refused_naming_what_is_wrong(shape, tmp_path):
    (tmp_path / "manifest.json").write_text(shape)
    with pytest.raises(ResultsFileError, match="manifest.json: .*not a sweep manifest"):
        read_manifest(tmp_path)


@pytest.mark.parametrize("name", ["results.jsonl", "errors.jsonl"])
def test_experiment_refuses_a_folder_in_place_of_its_results_or_errors_file(name, tmp_path, capsys, monkeypatch):
    no_work(monkeypatch)
    write_manifest(tmp_path, make_plan(["1E1Ep"], [0], "cbg", 5.0, models=["NA"]))
    (tmp_path / name).mkdir()
    before = tree(tmp_path)
    one_line(experiment.main, [*TINY, "--out", tmp_path], capsys, name, "a folder")
    assert tree(tmp_path) == {**before, ".lock": b""}


@pytest.mark.parametrize("main", [report_cli.main, verify.main], ids=["report", "verify"])
@pytest.mark.parametrize("how", ["a folder", "not UTF-8", "a list", "cut short"])
def test_report_and_verify_refuse_a_damaged_manifest_in_one_line(main, how, tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(report, "build_report", report.build_report)  # the real one: it reads the manifest
    (tmp_path / "results.jsonl").write_text("")
    damage(tmp_path / "manifest.json", how)
    before = tree(tmp_path)
    one_line(main, [tmp_path], capsys, "manifest.json")
    assert tree(tmp_path) == before


#: A results.jsonl of the old kind (no fingerprints), damaged in one line.
BAD_LINES = {
    "torn": b'{"condition": "1E1Ep", "seed": 0, "model": "NA"',
    "not UTF-8": b'{"condition": "1E1Ep\xff", "seed": 0}',
    "a list": b'[{"condition": "1E1Ep"}]',
    "a condition that is a list": b'{"condition": ["1E1Ep"], "seed": 0, "model": "NA", "selector": "cbg", '
    b'"duration_s": 5}',
    "a duration that is text": b'{"condition": "1E1Ep", "seed": 0, "model": "NA", "selector": "cbg", '
    b'"duration_s": "long"}',
    "parameters that are a list": b'{"condition": "1E1Ep", "seed": 0, "model": "NA", "selector": "cbg", '
    b'"duration_s": 5, "parameters": []}',
}


@pytest.mark.parametrize("how", sorted(BAD_LINES))
def test_migrate_refuses_a_damaged_results_file_naming_its_line_and_changes_nothing(how, tmp_path, capsys):
    (tmp_path / "results.jsonl").write_bytes(BAD_LINES[how] + (b"" if how == "torn" else b"\n"))
    before = tree(tmp_path)
    one_line(
        migrate.main,
        [tmp_path, "--conditions", "1E1Ep", "--environments", 1, "--duration", 5],
        capsys,
        "results.jsonl",
        "line 1",
    )
    assert tree(tmp_path) == before


@pytest.mark.parametrize("how", sorted(DAMAGE))
def test_a_damaged_study_row_is_left_out_and_a_damaged_summary_is_refused(how, tmp_path, capsys, monkeypatch):
    """A study reads an earlier variant through its fingerprinted row.json (scenarios.procedures.study):
    a damaged one is a stale row (the variant is left out of the summary, named in a warning, its
    trials reused when it is run again), never a traceback; ``--report`` on a damaged summary.json
    is one line and exit 2, nothing written."""
    from scenarios.procedures.study import ROW, reused_row

    no_work(monkeypatch)
    (tmp_path / "earlier").mkdir()
    damage(tmp_path / "earlier" / ROW, how)
    assert reused_row(tmp_path / "earlier", "any") is None
    warned = capsys.readouterr().err
    # a folder or a list is no row of ours (silently recomputed); a damaged file is named
    assert "Traceback" not in warned and (how in ("a folder", "a list") or "row.json" in warned)
    plan = tmp_path / "plan.yaml"
    plan.write_text("base: v0.2-table1\nseeds: '1000'\nvariants: {earlier: {}, now: {}}\n")
    out = tmp_path / "out"
    out.mkdir()
    damage(out / "summary.json", how)
    before = tree(out)
    one_line(study.main, [plan, "--out", out, "--report"], capsys, "summary.json", "no summary to rebuild")
    assert tree(out) == before


def test_repath_refuses_a_file_that_is_not_utf8_and_rewrites_none(tmp_path, capsys):
    good = tmp_path / "a.md"
    good.write_text("see /home/someone/project/scenarios/layouts/1E1Ep.yaml\n")
    (tmp_path / "b.json").write_bytes(b'{"x": "\xff"}')
    before = tree(tmp_path)
    one_line(repath.main, [tmp_path], capsys, "b.json", "not UTF-8")
    assert tree(tmp_path) == before


def test_logs_skip_their_damaged_lines_and_refuse_a_folder_in_their_place(tmp_path):
    log = tmp_path / "runs.jsonl"
    log.write_bytes(b'{"wall_s": 1}\n[1]\n\xff\xfe\n{"wall_s": 2}\n{"wall_s"')
    assert read_log(log) == [{"wall_s": 1}, {"wall_s": 2}]
    assert read_log(tmp_path / "none.jsonl") == []
    log.unlink()
    log.mkdir()
    with pytest.raises(ResultsFileError, match="runs.jsonl: a folder"):
        read_log(log)
    with pytest.raises(ResultsFileError, match="runs.jsonl: a folder"):
        JsonlAppender(log)


def test_an_experiment_folder_whose_manifest_was_cut_short_names_the_remedy(tmp_path):
    write_manifest(tmp_path, make_plan(["1E1Ep"], [0], "cbg", 5.0, models=["NA"]))
    text = (tmp_path / "manifest.json").read_text()
    (tmp_path / "manifest.json").write_text(text[: len(text) // 2])
    with pytest.raises(ResultsFileError) as err:
        read_manifest(tmp_path)
    assert "cut short" in str(err.value) and "--fresh" in str(err.value) and "\n" not in str(err.value)
    json.loads(text)  # the whole one was fine
