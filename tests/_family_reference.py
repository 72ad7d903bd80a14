"""Per-shape reference of the footpad-family geometry: the construction of
``terradyn.design.families`` as it was before it was vectorised (one shape at
a time, on :class:`scipy.interpolate.PchipInterpolator`), kept here so that the
batched NumPy construction can be checked against it.

Nothing here calls terradyn's geometry: scipy builds and evaluates the spline,
and :func:`numpy.searchsorted` finds each target on one row.
"""

from __future__ import annotations

import numpy as np
from scipy.interpolate import PchipInterpolator

DENSE_PER_ELEMENT = 4


def bottom_vertices(knots, heights, n_elements):
    """Bottom curve of one shape, ``(n_elements + 1, 2)`` [m].

    ``knots`` (m,) and ``heights`` (m,) are the control points incl. the ends
    (heights <= 0, the ends 0).  Nearly equal arc length along the PCHIP curve:
    dense sampling uniform in x, arc length of that polyline, linear
    interpolation of the x of each equal-arc target, z the spline's value.
    """
    length = float(knots[-1])
    spline = PchipInterpolator(knots, heights)
    dense_x = np.linspace(0.0, length, DENSE_PER_ELEMENT * n_elements + 1)
    dense_z = spline(dense_x)
    steps = np.hypot(np.diff(dense_x), np.diff(dense_z))
    arc = np.concatenate([[0.0], np.cumsum(steps)])
    targets = arc[-1] * np.linspace(0.0, 1.0, n_elements + 1)
    position = np.clip(np.searchsorted(arc, targets, side="right") - 1, 0, len(arc) - 2)
    fraction = (targets - arc[position]) / (arc[position + 1] - arc[position])
    x = dense_x[position] + fraction * (dense_x[position + 1] - dense_x[position])
    x[0], x[-1] = 0.0, length
    z = spline(x)
    z[0], z[-1] = 0.0, 0.0
    return np.stack([x, z], axis=-1)


def outline_elements(knots, heights, n_elements, top_elements):
    """Centres (n, 2), outward normals (n, 2) and lengths (n,) of one closed
    outline: the bottom curve, then the top edge back from x = length to 0."""
    bottom = bottom_vertices(knots, heights, n_elements)
    length = float(knots[-1])
    top_x = np.linspace(length, 0.0, top_elements + 1)[1:-1]
    vertices = np.concatenate([bottom, np.stack([top_x, np.zeros_like(top_x)], -1)])
    following = np.roll(vertices, -1, axis=0)
    delta = following - vertices
    lengths = np.hypot(delta[:, 0], delta[:, 1])
    tangents = delta / lengths[:, None]
    normals = np.stack([tangents[:, 1], -tangents[:, 0]], axis=-1)
    return (vertices + following) / 2, normals, lengths
