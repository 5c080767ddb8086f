"""The manual (docs/, mkdocs.yml) builds with ``mkdocs build --strict``: a broken link, a
missing page, an anchor that does not exist or a docstring the API reference cannot render
fails here, and so in CI; the README is a front page of at most 200 lines whose links exist."""

import os
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_the_manual_builds_strictly(tmp_path):
    env = {**os.environ, "NO_MKDOCS_2_WARNING": "1"}
    res = subprocess.run(
        [sys.executable, "-m", "mkdocs", "build", "--strict", "--site-dir", str(tmp_path / "site")],
        cwd=ROOT,
        capture_output=True,
        text=True,
        env=env,
        timeout=600,
    )
    assert res.returncode == 0, res.stderr[-3000:]
    assert (tmp_path / "site" / "index.html").is_file()
    api = (tmp_path / "site" / "reference" / "selection" / "index.html").read_text()
    assert "CBGParams" in api and "Girard" in api  # the reference is rendered from the docstrings


def test_every_page_is_in_the_navigation():
    nav = (ROOT / "mkdocs.yml").read_text()
    pages = sorted(str(p.relative_to(ROOT / "docs")) for p in (ROOT / "docs").rglob("*.md"))
    assert pages and [p for p in pages if p not in nav] == []


def test_the_readme_is_a_short_front_page_whose_links_exist():
    text = (ROOT / "README.md").read_text()
    assert len(text.splitlines()) <= 200
    links = re.findall(r"\]\(([^)#]+)(?:#[^)]*)?\)", text)
    local = [link for link in links if not link.startswith(("http://", "https://"))]
    assert local and [link for link in local if not (ROOT / link).exists()] == []
    for command in (
        "pip install -c constraints.txt . && python -m scenarios.choice_test",
        'pip install -c constraints.txt ".[test]" && python -m pytest -q -n 2 --dist loadfile tests',
    ):
        assert command in text
