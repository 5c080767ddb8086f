"""Every Table 1 that the README or a manual page quotes is the committed results' own: each row of
a table headed ``| resources | model |`` is checked, to the digits it prints, against
``table1.csv`` of the results folder the text names just before it (ours and the paper's
values in brackets). A result made again (a new default, a rerun folder) then fails here
until the pages quoting it are brought up to date."""

import csv
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").rglob("*.md"))]
FOLDER = re.compile(r"results/([A-Za-z0-9_.-]+)")
NUMBER = re.compile(r"-?\d+(?:\.\d+)?")

#: A quoted column's header -> (table1.csv's column, the paper's column, as a percentage)
COLUMNS = {
    "trials": ("trials", None, False),
    "⟨T_survival⟩ (s)": ("mean_T_survival_s", "paper_mean_T_survival_s", False),
    "⟨C_Ep⟩ (Ep/s)": ("mean_C_Ep", "paper_mean_C_Ep", False),
    "n_survival": ("n_survived", "paper_n_survived_of_50", False),
    "Sleep": ("sleep_share", "paper_sleep_share", True),
    "Sleep share": ("sleep_share", "paper_sleep_share", True),
    "idle": ("idle_share", None, True),
    "idle share": ("idle_share", None, True),
}


def quoted_tables():
    """(page, line number, results folder, header, rows) of every quoted Table 1."""
    for page in PAGES:
        lines = page.read_text().splitlines()
        for i, line in enumerate(lines):
            if not line.startswith("| resources | model |"):
                continue
            named = [m.group(1) for text in lines[max(0, i - 12) : i] for m in FOLDER.finditer(text)]
            folders = [f for f in named if (ROOT / "results" / f / "table1.csv").is_file()]
            header = [c.strip() for c in line.strip("|").split("|")]
            rows = []
            for row in lines[i + 2 :]:
                if not row.startswith("|"):
                    break
                rows.append([c.strip() for c in row.strip("|").split("|")])
            yield page.relative_to(ROOT), i + 1, folders[-1] if folders else None, header, rows


TABLES = list(quoted_tables())


def decimals(text: str) -> int:
    return len(text.split(".")[1]) if "." in text else 0


def agrees(quoted: str, stored: str, percent: bool) -> bool:
    """``quoted`` (as printed on the page) is ``stored`` (table1.csv's, itself rounded) to the
    digits both print: the same number where the page prints no fewer digits than the file,
    else within both roundings."""
    scale = 100 if percent else 1
    value, csv_value = float(quoted), float(stored) * scale
    q, s = decimals(quoted), decimals(stored) - (2 if percent else 0)
    if q >= s:
        return abs(value - csv_value) <= 1e-9 * max(1.0, abs(value))
    return abs(value - csv_value) <= 0.5 * 10**-q + 0.5 * 10**-s + 1e-12


def test_the_pages_quote_tables():
    assert len(TABLES) >= 3  # the README's headline, the experiments page, the own-arena guide
    assert any(page == Path("README.md") for page, *_ in TABLES)


@pytest.mark.parametrize("page, line, folder, header, rows", TABLES, ids=[f"{t[0]}:{t[1]}" for t in TABLES])
def test_a_quoted_table_is_its_results_folder(page, line, folder, header, rows):
    assert folder, f"{page}:{line}: no results/<folder> with a table1.csv named in the lines before the table"
    with open(ROOT / "results" / folder / "table1.csv", newline="") as fh:
        stored = {(r["condition"], r["model"]): r for r in csv.DictReader(fh)}
    assert rows, f"{page}:{line}: an empty table"
    for cells in rows:
        key = (cells[0], cells[1])
        assert key in stored, f"{page}:{line}: {key} is not a row of results/{folder}/table1.csv"
        row = stored[key]
        for name, cell in zip(header[2:], cells[2:], strict=True):
            ours_col, paper_col, percent = COLUMNS[name]
            ours, _, paper = cell.partition("[")
            numbers = NUMBER.findall(ours)
            assert numbers, f"{page}:{line}: {key} {name}: no number in {cell!r}"
            assert agrees(numbers[0], row[ours_col], percent), (
                f"{page}:{line}: {key} {name} reads {numbers[0]}, results/{folder}/table1.csv has {row[ours_col]}"
            )
            if name == "n_survival":  # k/n
                assert int(numbers[1]) == int(row["trials"]), (
                    f"{page}:{line}: {key}: {cell!r} is not of {row['trials']}"
                )
            if paper:
                assert paper_col and row[paper_col], f"{page}:{line}: {key} {name}: the paper has no value here"
                got = NUMBER.findall(paper)[0]
                assert agrees(got, row[paper_col], percent), (
                    f"{page}:{line}: {key} {name}: the paper's value reads {got}, table1.csv has {row[paper_col]}"
                )


def test_the_rl_benchmark_quoted_is_its_report():
    """results/rl/README.md's table is benchmark.md's (`python -m scenarios.rl report` writes it), row for row."""
    report = (ROOT / "results" / "rl" / "benchmark.md").read_text().splitlines()
    quoted = [
        line
        for line in (ROOT / "results" / "rl" / "README.md").read_text().splitlines()
        if line.startswith("| Survival")
    ]
    assert quoted == [line for line in report if line.startswith("| Survival")]


def _table_at(lines: list[str], header: str) -> list[str]:
    start = next((i for i, line in enumerate(lines) if line.startswith(header)), None)
    if start is None:
        return []
    table = []
    for line in lines[start:]:
        if not line.startswith("|"):
            break
        table.append(line)
    return table


def test_the_ten_best_quoted_are_their_report():
    """The parameters page's table of the ten best settings is results/fit/ten-best.md's, row for
    row, and every spread or range of theirs the README or that page states is the report's line."""
    report = (ROOT / "results" / "fit" / "ten-best.md").read_text().splitlines()
    page = (ROOT / "docs" / "results" / "parameters.md").read_text().splitlines()
    table = _table_at(report, "| rank | evaluation |")
    assert len(table) == 2 + 10 and _table_at(page, "| rank | evaluation |") == table
    stated = [
        line.strip()
        for text in (ROOT / "README.md", ROOT / "docs" / "results" / "parameters.md")
        for line in text.read_text().splitlines()
        if line.strip().startswith(("Spread: (a)", "Effect sizes across the settings:"))
    ]
    assert len(stated) >= 2 and all(line in report for line in stated)
