"""The tutorial notebook (docs/tutorial.py, jupytext percent format) runs top to bottom in a
Jupyter kernel (nbclient), on trials of 5 s, and shows what it says it shows."""

from pathlib import Path

import pytest

jupytext = pytest.importorskip("jupytext")
nbclient = pytest.importorskip("nbclient")

ROOT = Path(__file__).resolve().parents[1]


def test_the_tutorial_runs_in_a_kernel(monkeypatch):
    monkeypatch.setenv("TUTORIAL_SECONDS", "5")
    notebook = jupytext.read(ROOT / "docs" / "tutorial.py")
    assert sum(cell.cell_type == "code" for cell in notebook.cells) >= 6
    client = nbclient.NotebookClient(
        notebook, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(ROOT)}}
    )
    client.execute()
    text = "\n".join(o.get("text", "") for c in notebook.cells if c.cell_type == "code" for o in c.outputs)
    images = [o for c in notebook.cells for o in c.get("outputs", []) if "image/png" in o.get("data", {})]
    assert "trials of 5 s" in text and "12 trials" in text and "| (a) |" in text
    assert "Greedy: lived 5.0 s" in text and "a random agent lived" in text
    assert images, "the time course is displayed"
