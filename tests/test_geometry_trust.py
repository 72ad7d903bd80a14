"""Geometry you can trust (issue 10): polygon validity through shapely in bounded
memory, default element sampling of user shapes, mesh units, placement on the surface
and plausibility warnings."""

from __future__ import annotations

import tracemalloc

import numpy as np
import pytest

import terradyn as td

G = td.geometry
CM = 0.01


def _circle(count, radius=0.05):
    angles = np.linspace(0.0, 2 * np.pi, count, endpoint=False)
    return radius * np.stack([np.cos(angles), np.sin(angles)], axis=-1)


# ------------------------------------------------------------------ validity (shapely)


def test_a_20k_point_outline_validates_in_bounded_memory():
    # the old all-pairs test held (n, n) arrays: 10k points used 4.8 GB, 20k failed
    points = _circle(20_000)
    tracemalloc.start()
    try:
        body = G.outline(points, width=0.01)
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert body.count >= 20_000
    assert peak < 200e6, f"peak {peak / 1e6:.0f} MB"


def test_a_20k_point_outline_that_crosses_itself_names_the_segments():
    points = _circle(20_000)
    points[10_000] = [0.06, 0.0]  # a spike out of the left side, across the right side
    tracemalloc.start()
    try:
        with pytest.raises(ValueError, match=r"points: the outline intersects itself") as error:
            G.outline(points, width=0.01)
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert "[(0, 9999), (10000, 19999)]" in str(error.value)
    assert peak < 200e6


def test_outline_validity_messages_name_the_problem():
    with pytest.raises(ValueError, match=r"crossing segments .* \[\(0, 3\)\] \(shapely: "):
        G.outline([[0, 0], [2, 0], [2, 2], [1, 2], [1, -1]], width=1)
    # a vertex touching a non-adjacent side (a pinched outline) counts as a crossing
    with pytest.raises(ValueError, match=r"intersects itself; .* \[\(0, 2\), \(0, 3\)\]"):
        G.outline([[0, 0], [2, 0], [2, 2], [1, 0], [0, 2]], width=1)
    with pytest.raises(ValueError, match=r"points: the outline encloses no area"):
        G.outline([[0, 0], [1, 0], [2, 0]], width=1)


def test_a_polyline_that_crosses_or_folds_on_itself_is_refused():
    with pytest.raises(ValueError, match=r"the polyline intersects itself; .* \[\(0, 2\)\]"):
        G.polyline([[0, 0], [1, 0], [1, 1], [0.5, -1]], width=1)
    with pytest.raises(ValueError, match=r"the polyline folds back on itself; .* \[\(0, 1\)\]"):
        G.polyline([[0, 0], [1, 0], [0.5, 0]], width=1)
    G.polyline(_circle(20_000)[:15_000], width=0.01)  # a long simple arc passes


# ------------------------------------------------------- default sampling of user shapes

LAW = td.materials.get("li2013-generic")
TRIANGLE = np.array([[-3.0, 0.0], [0.0, -3.0], [3.0, 0.0]]) * CM  # apex down, 3 corners


def _force_at(body, depth, gamma_deg):
    return td.force_vs_depth(
        body, LAW, intrusion_angle=np.radians(gamma_deg), depths=[depth]
    ).force[0]


@pytest.mark.parametrize("gamma_deg", [90.0, 45.0])
def test_outline_without_n_elements_converges_at_half_a_centimetre(gamma_deg):
    # before: one element per side, the triangle's elements have their centres 1.5 cm
    # above the apex, so nothing is submerged at 0.5 cm and the force was 0
    fine = _force_at(G.outline(TRIANGLE, width=0.01, element_size=1e-5), 0.005, gamma_deg)
    default = _force_at(G.outline(TRIANGLE, width=0.01), 0.005, gamma_deg)
    assert np.linalg.norm(fine) > 0.05
    assert np.linalg.norm(default - fine) < 0.01 * np.linalg.norm(fine)


def test_polyline_without_n_elements_converges_at_half_a_centimetre():
    points = np.array([[0.0, 0.0], [3.0, 3.0]]) * CM  # a 45 deg plate, one segment
    fine = _force_at(G.polyline(points, width=0.01, element_size=1e-5), 0.005, 90.0)
    default = _force_at(G.polyline(points, width=0.01), 0.005, 90.0)
    assert np.linalg.norm(default - fine) < 0.01 * np.linalg.norm(fine)


def test_default_sampling_keeps_every_corner_and_the_documented_size():
    body = G.outline(TRIANGLE, width=0.01)
    # sides 6 cm and 2 x 4.24 cm: 60 + 2 x 43 elements of at most 1 mm
    assert body.count == 60 + 43 + 43
    assert body.lengths.max() <= G.DEFAULT_ELEMENT_SIZE * (1 + 1e-12)
    starts = body.corners[:, 0, :]
    for corner in TRIANGLE:
        assert np.min(np.linalg.norm(starts - corner, axis=1)) < 1e-15
    assert body.total_area == pytest.approx(0.01 * (0.06 + 2 * 0.03 * np.sqrt(2)), rel=1e-12)
    # a small shape gets at least 60 elements; a huge one at most 10 000
    assert G.outline(TRIANGLE / 10, width=0.01).count >= G.DEFAULT_MIN_ELEMENTS
    assert G.polyline([[0.0, 0.0], [1000.0, 0.0]], width=1.0).count == G.DEFAULT_MAX_ELEMENTS
    # points denser than the default are kept as given
    assert G.outline(_circle(500, radius=0.01), width=0.01).count == 500


def test_element_size_and_n_elements_options():
    assert G.outline(TRIANGLE, width=0.01, element_size=np.inf).count == 3
    assert G.outline(TRIANGLE, width=0.01, element_size=0.01).count == 6 + 5 + 5
    assert G.outline(TRIANGLE, width=0.01, n_elements=12).count == 12
    with pytest.raises(ValueError, match=r"n_elements, element_size: give one of them"):
        G.outline(TRIANGLE, width=0.01, n_elements=12, element_size=0.01)
    with pytest.raises(ValueError, match=r"element_size: expected a positive length \[m\]"):
        G.polyline(TRIANGLE, width=0.01, element_size=0.0)
    with pytest.raises(TypeError, match=r"element_size: expected a length \[m\], got 'x'"):
        G.polyline(TRIANGLE, width=0.01, element_size="x")


def test_named_shapes_keep_their_documented_sampling():
    assert G.plate(length=0.03, width=0.01).count == 10
    assert G.wedge(length=0.06, height=0.03, width=0.01).count == 30
    assert G.box(length=0.06, height=0.02, width=0.01).count == 40
    assert G.cylinder(radius=0.015, width=0.01).count == 64
    assert G.arc(radius=0.02, start_angle=0.0, end_angle=1.0, width=0.01).count == 30
    assert G.curved_plate(chord=0.06, sagitta=0.015, width=0.01).count == 30
    assert G.spline([[0, 0], [0.02, -0.01], [0.04, 0]], width=0.01, closed=True).count == 64
