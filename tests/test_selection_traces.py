"""CBG and GPR reproduce the reference code's traces (ModelDB 124111) to 1e-9.

The data file lives beside the repository, in ../shared/data/ seen from the repo root.
"""

import json
from pathlib import Path

import numpy as np
import pytest

from selection import CBG, GPR

TRACES = Path(__file__).resolve().parents[1].parent / "shared" / "data" / "cbg_reference_traces.json"
MODELS = {"CBG": CBG, "GPR": GPR}


def _cases():
    if not TRACES.is_file():
        pytest.skip(f"reference traces not found at {TRACES} (expected ../shared/data/ beside the repo)")
    return json.loads(TRACES.read_text())["cases"]


@pytest.fixture(scope="module")
def cases():
    return _cases()


def _case(cases, model, n_channels):
    (case,) = [c for c in cases if c["model"] == model and c["n_channels"] == n_channels]
    return case


@pytest.mark.parametrize("model, n_channels", [("CBG", 6), ("CBG", 8), ("GPR", 6), ("GPR", 8)])
def test_every_gpi_and_fc_value_matches_the_reference(cases, model, n_channels):
    case = _case(cases, model, n_channels)
    assert case["dt"] == 0.001
    bg = MODELS[model](n_channels, config="reference")
    saliences = np.array(case["saliences"])
    assert saliences.shape == (240, n_channels)
    gpi = np.empty_like(saliences)
    fc = np.empty_like(saliences)
    for row, s in enumerate(saliences):
        gpi[row] = bg.step(s, case["steps_per_decision"])
        fc[row] = bg.fc
    np.testing.assert_allclose(gpi, np.array(case["gpi"]), rtol=0, atol=1e-9)
    np.testing.assert_allclose(fc, np.array(case["fc"]), rtol=0, atol=1e-9)


@pytest.mark.parametrize("model, n_channels", [("CBG", 6), ("CBG", 8), ("GPR", 6), ("GPR", 8)])
def test_rest_level_matches_the_reference(cases, model, n_channels):
    case = _case(cases, model, n_channels)
    assert MODELS[model](n_channels, config="reference").rest_level == pytest.approx(case["rest_level"], abs=1e-12)


def test_the_reference_rest_level_depends_on_n(cases):
    assert _case(cases, "CBG", 6)["rest_level"] - _case(cases, "CBG", 8)["rest_level"] > 0.04
