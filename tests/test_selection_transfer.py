"""Transfer functions: g(s, ρ) = 1 − (1 − s)^tan(ρπ/2) and the 2008 sigmoid f."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from selection import f, g

unit = st.floats(min_value=0.0, max_value=1.0)
rho_open = st.floats(min_value=1e-6, max_value=1.0 - 1e-6)
inner = st.floats(min_value=1e-6, max_value=1.0 - 1e-6)


@given(unit)
def test_g_is_the_identity_at_rho_one_half(s):
    assert g(s, 0.5) == pytest.approx(s, abs=1e-12)


@given(rho_open)
def test_g_fixes_zero_and_one(rho):
    assert g(0.0, rho) == 0.0
    assert g(1.0, rho) == 1.0


@given(unit, unit, rho_open)
def test_g_is_monotone_in_s(a, b, rho):
    low, high = min(a, b), max(a, b)
    assert g(low, rho) <= g(high, rho)


@given(inner, st.floats(min_value=0.51, max_value=1.0 - 1e-6))
def test_g_is_above_the_diagonal_for_rho_above_one_half(s, rho):
    assert g(s, rho) > s


@given(inner, st.floats(min_value=1e-6, max_value=0.49))
def test_g_is_below_the_diagonal_for_rho_below_one_half(s, rho):
    assert g(s, rho) < s


@settings(max_examples=50)
@given(st.lists(unit, min_size=1, max_size=8), rho_open)
def test_g_on_arrays_matches_g_on_scalars(values, rho):
    result = g(np.array(values), rho)
    assert isinstance(result, np.ndarray)
    np.testing.assert_array_equal(result, [g(v, rho) for v in values])


def test_g_formula_and_scalar_type():
    value = g(0.3, 0.7)
    assert isinstance(value, float)
    assert value == pytest.approx(1.0 - 0.7 ** math.tan(0.7 * math.pi / 2))
    np.testing.assert_allclose(
        g(0.5, np.array([0.25, 0.5, 0.75])),
        [1 - 0.5 ** math.tan(math.pi / 8), 0.5, 1 - 0.5 ** math.tan(3 * math.pi / 8)],
    )


@pytest.mark.parametrize(
    "s, rho, what",
    [
        (-0.01, 0.5, "s"),
        (1.01, 0.5, "s"),
        (float("nan"), 0.5, "s"),
        (0.5, 0.0, "rho"),
        (0.5, 1.0, "rho"),
        (0.5, -0.2, "rho"),
        (0.5, float("nan"), "rho"),
        (np.array([0.2, 1.5]), 0.5, "s"),
        (0.5, np.array([0.5, 1.0]), "rho"),
    ],
)
def test_g_rejects_values_outside_its_domain(s, rho, what):
    with pytest.raises(ValueError, match=f"g: {what}"):
        g(s, rho)


def test_f_is_the_2008_steep_sigmoid():
    assert f(0.0) == 0.0
    assert f(0.5) == pytest.approx(math.tanh(4.0))
    assert f(0.1, gain=2.0) == pytest.approx(math.tanh(0.2))
    xs = np.linspace(0, 1, 11)
    assert np.all(np.diff(f(xs)) > 0) and np.all(f(xs) < 1.0)
    with pytest.raises(ValueError, match="NaN"):
        f(float("nan"))
    with pytest.raises(ValueError, match="gain"):
        f(0.2, gain=0.0)
