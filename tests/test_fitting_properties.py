"""Property tests: exact data give exact fits; a fit is linear in the data."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

import terradyn as td

finite = st.floats(min_value=-1e3, max_value=1e3, allow_nan=False)
BETA = np.radians(np.tile([-60, -30, 0, 30, 60, 90], 4))
GAMMA = np.radians(np.repeat([0, 30, 60, 90], 6))


@settings(max_examples=40, deadline=None)
@given(slope=finite, intercept=finite, start=st.floats(0, 0.1), count=st.integers(3, 40))
def test_line_through_exact_points(slope, intercept, start, count):
    x = start + np.linspace(0.0, 0.1, count)
    fit = td.fitting.fit_line(x, slope * x + intercept)
    assert np.isclose(fit.slope[0], slope, rtol=1e-9, atol=1e-6)
    assert np.isclose(fit.intercept[0], intercept, rtol=1e-9, atol=1e-6)


@settings(max_examples=25, deadline=None)
@given(st.lists(st.floats(-1.0, 1.0), min_size=18, max_size=18))
def test_full_series_fitted_back_from_its_own_values(values):
    terms = td.laws.FULL_TERMS
    law = td.laws.FourierLaw(terms, np.array(values) * 1e6)
    ax, az = law.alpha(BETA, GAMMA)
    table = td.fitting.AlphaTable(BETA, GAMMA, {"alpha_x": ax, "alpha_z": az})
    fit = td.fitting.fit_law(table, terms, bootstrap=0)
    estimate = np.array([fit.coefficients[t] for t in terms])
    np.testing.assert_allclose(estimate, law.values, atol=1e-6 * 1e6 * 1e-3)


@settings(max_examples=20, deadline=None)
@given(scale=st.floats(0.1, 10.0))
def test_fit_scales_with_the_data(demo_powder, scale):
    law = demo_powder
    ax, az = law.alpha(BETA, GAMMA)
    base = td.fitting.AlphaTable(BETA, GAMMA, {"alpha_x": ax, "alpha_z": az})
    scaled = td.fitting.AlphaTable(BETA, GAMMA, {"alpha_x": scale * ax, "alpha_z": scale * az})
    first = td.fitting.fit_law(base, "li2013", bootstrap=0)
    second = td.fitting.fit_law(scaled, "li2013", bootstrap=0)
    for term in first.terms:
        assert np.isclose(second.coefficients[term], scale * first.coefficients[term],
                          rtol=1e-9, atol=1e-6)  # fmt: skip
    assert np.isclose(second.r_squared, first.r_squared, rtol=1e-9)
