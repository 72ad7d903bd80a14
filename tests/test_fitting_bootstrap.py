"""The bootstrap draws only valid repeats, wherever the NaN padding sits."""

from __future__ import annotations

import numpy as np

import terradyn as td


def table_with(first_cell):
    beta = np.radians([-60, -30, 0, 30, 60, 90] * 2)
    gamma = np.radians([45] * 6 + [90] * 6)
    ax, az = td.materials.get("li2013-generic").alpha(beta, gamma)
    spread = np.array([0.99, 1.0, 1.01])
    repeats = {"alpha_x": ax[:, None] * spread, "alpha_z": az[:, None] * spread}
    for name in repeats:
        repeats[name][0] = first_cell(repeats[name][0])
    return td.fitting.AlphaTable(beta, gamma, repeats)


def test_nan_padding_in_front_gives_the_same_intervals_as_trailing_padding():
    # cell 0 with two repeats, once as [a, b, nan] and once as [nan, a, b]
    trailing = table_with(lambda row: np.array([row[0], row[2], np.nan]))
    leading = table_with(lambda row: np.array([np.nan, row[0], row[2]]))
    assert trailing.trial_count[0] == leading.trial_count[0] == 2
    fits = [td.fitting.fit_law(t, "li2013", bootstrap=200, seed=4) for t in (trailing, leading)]
    assert np.isfinite(fits[1].bootstrap).all()
    np.testing.assert_array_equal(fits[0].bootstrap, fits[1].bootstrap)
    for term in fits[0].terms:
        low, high = fits[1].confidence_intervals[term]
        assert np.isfinite(low) and np.isfinite(high) and low <= high
        assert fits[0].confidence_intervals[term] == (low, high)
