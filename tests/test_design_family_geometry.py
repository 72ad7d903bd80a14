"""The batched footpad geometry against a per-shape construction on scipy's PCHIP."""

import numpy as np
import pytest
from scipy.interpolate import PchipInterpolator

from _family_reference import bottom_vertices, outline_elements
from terradyn.design import FootpadFamily, default_family
from terradyn.design.families import _last_at_most, pchip_coefficients, pchip_slopes

CM = 0.01
TOLERANCE = 1e-12  # [m]


def _edge_case_depths(family):
    """Control depths of the edge cases: all equal, alternating, extremes."""
    top, bottom = family.levels[0], family.levels[-1]
    n = family.n_free
    rows = [
        [top] * n,
        [bottom] * n,
        [family.levels[2]] * n,
        [top if k % 2 else bottom for k in range(n)],
        [bottom if k % 2 else top for k in range(n)],
        [top] * (n - 1) + [bottom],
        [bottom] + [top] * (n - 1),
        [top, bottom, bottom, bottom, top][:n],
        [1e-9, family.depth, 1e-9, family.depth, 1e-9][:n],  # extremes of (0, depth]
        [1e-6, 1e-6 * (1 + 1e-13), 1e-6, 2e-6, 1e-6][:n],  # nearly equal, tiny
    ]
    return np.array(rows)


def _check_against_reference(family, free):
    ours = family.elements_from_depths(free)
    vertices = family.bottom_vertices(free)
    heights = -family.full_control_depths(free)
    for b in range(len(free)):
        expected = bottom_vertices(family.knots, heights[b], family.n_elements)
        np.testing.assert_allclose(vertices[b], expected, rtol=0, atol=TOLERANCE)
        centres, normals, lengths = outline_elements(
            family.knots, heights[b], family.n_elements, family.top_elements
        )
        np.testing.assert_allclose(ours.centres[b], centres, rtol=0, atol=TOLERANCE)
        np.testing.assert_allclose(ours.normals[b], normals, rtol=0, atol=1e-9)
        np.testing.assert_allclose(ours.lengths[b], lengths, rtol=0, atol=TOLERANCE)


def test_default_family_members_match_the_per_shape_construction():
    family = default_family()
    rng = np.random.default_rng(11)
    indices = np.concatenate([[0, 1, 6, 7775], rng.choice(family.size, 300, replace=False)])
    _check_against_reference(family, family.control_depths(indices))


def test_random_and_edge_case_depths_match_the_per_shape_construction():
    family = default_family()
    rng = np.random.default_rng(5)
    random = rng.uniform(1e-4, family.depth, size=(200, family.n_free))
    _check_against_reference(family, np.concatenate([random, _edge_case_depths(family)]))


@pytest.mark.parametrize(
    "family",
    [
        FootpadFamily(columns=(0.03,), levels=(0.01, 0.02)),  # three knots
        FootpadFamily(columns=(0.005, 0.011, 0.04, 0.059), n_elements=37),  # uneven knots
        FootpadFamily(pinned=((0.03, 0.02),), n_elements=9, top_elements=3),
        FootpadFamily(length=2.0, depth=1.0, columns=(0.5, 1.0, 1.5), levels=(0.1, 1.0)),
    ],
)
def test_other_families_match_the_per_shape_construction(family):
    rng = np.random.default_rng(8)
    free = rng.uniform(family.depth * 1e-3, family.depth, size=(60, family.n_free))
    members = family.control_depths(np.arange(min(family.size, 60)))
    _check_against_reference(family, np.concatenate([free, members]))


def test_slopes_and_coefficients_equal_scipys_pchip():
    rng = np.random.default_rng(3)
    knots = np.sort(rng.uniform(0, 1, 7))
    values = np.concatenate(
        [
            rng.normal(size=(100, 7)),
            np.zeros((1, 7)),
            np.tile([0.0, 1.0], 4)[None, :7],  # alternating
            np.array([[0, 1, 1, 1, 2, 2, 3]], dtype=float),  # flats
            np.array([[0, -1, -3, -2, -2, 5, 4]], dtype=float),  # sign changes at the ends
            np.array([[0, 1e-300, 2e-300, 0, -1e300, 1e300, 0]]),  # extremes
        ]
    )
    with np.errstate(over="ignore", invalid="ignore"):
        reference = PchipInterpolator(knots, values.T, axis=0)
        ours = pchip_coefficients(knots, values)
        slopes = pchip_slopes(knots, values)
    for b in range(len(values)):
        with np.errstate(over="ignore", invalid="ignore"):
            expected = PchipInterpolator(knots, values[b])
        np.testing.assert_allclose(ours[:, b], expected.c, rtol=1e-13, atol=0)
        np.testing.assert_array_equal(slopes[b, :-1], expected.c[2])  # slopes at left knots
        scale = np.max(np.abs(slopes[b])) if np.all(np.isfinite(slopes[b])) else np.inf
        np.testing.assert_allclose(
            slopes[b], expected.derivative()(knots), rtol=1e-10, atol=1e-13 * scale
        )
    batched = np.transpose(reference.c, (0, 2, 1))  # (4, B, intervals), as ours
    np.testing.assert_allclose(ours, batched, rtol=1e-13, atol=0)
    # two knots: the straight line
    line = pchip_slopes(np.array([0.0, 2.0]), np.array([[1.0, 5.0]]))
    np.testing.assert_array_equal(line, [[2.0, 2.0]])


def test_row_search_equals_searchsorted_per_row():
    rng = np.random.default_rng(2)
    arcs = np.cumsum(rng.uniform(0, 1e-3, size=(500, 40)), axis=1)
    queries = np.concatenate(
        [rng.uniform(-1e-3, 0.05, size=(500, 30)), arcs[:, ::4], np.nextafter(arcs[:, 1::4], 0)],
        axis=1,
    )
    ties = np.repeat(np.round(rng.uniform(0, 1, size=(50, 10)).cumsum(axis=1), 1), 3, axis=1)
    for rows, values in ((arcs, queries), (ties, np.round(rng.uniform(-1, 6, (50, 40)), 1))):
        found = _last_at_most(rows, values)
        for b in range(len(rows)):
            np.testing.assert_array_equal(
                found[b], np.searchsorted(rows[b], values[b], side="right") - 1
            )


def test_geometry_is_the_same_whatever_the_batch():
    family = default_family()
    indices = np.arange(0, family.size, 7)
    whole = family.elements(indices)
    for part in (indices[:1], indices[5:9], indices[-300:]):
        piece = family.elements(part)
        rows = np.searchsorted(indices, part)
        np.testing.assert_array_equal(piece.centres, whole.centres[rows])
        np.testing.assert_array_equal(piece.normals, whole.normals[rows])
        np.testing.assert_array_equal(piece.lengths, whole.lengths[rows])
