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
