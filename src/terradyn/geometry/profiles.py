"""2D profiles from points: open polylines, closed outlines, splines.

Orientation rule: a closed outline may be given clockwise or counter-clockwise;
it is traversed counter-clockwise (a reversed copy is used when needed, the
caller's array is never modified), so that normals, taken to the right of the
direction of travel, point out of the body.  An open polyline is a thin
two-sided plate; its normals point to the right of the direction of travel
and only matter for drawing.
"""

from __future__ import annotations

import numpy as np

from terradyn.geometry.elements import Elements, segment_corners

__all__ = [
    "outline",
    "polyline",
    "resample_points",
    "signed_area",
    "spline",
    "validate_points",
]


def _check_width(width):
    try:
        width = float(width)
    except (TypeError, ValueError):
        raise TypeError(f"width: expected a number [m], got {width!r}") from None
    if not np.isfinite(width) or width <= 0:
        raise ValueError(f"width: expected a positive out-of-plane width [m], got {width}")
    return width


def validate_points(points, *, closed, name="points"):
    """Check a point list and return it as a float array of shape (n, 2).

    A closed outline given with its first point repeated at the end loses the
    repeat (it names the same vertex).

    Raises
    ------
    ValueError
        For a wrong shape, fewer than 2 points (3 for a closed outline),
        non-finite coordinates, or zero-length segments; the message gives the
        indices concerned.
    """
    array = np.array(points, dtype=float)
    if array.ndim != 2 or array.shape[1] != 2:
        raise ValueError(f"{name}: expected an (n, 2) array of (x, z) [m], got shape {array.shape}")
    bad = np.flatnonzero(~np.isfinite(array).all(axis=1))
    if bad.size:
        raise ValueError(f"{name}: non-finite coordinates at point indices {bad.tolist()[:10]}")
    if closed and len(array) > 1 and np.array_equal(array[0], array[-1]):
        array = array[:-1]
    minimum = 3 if closed else 2
    if len(array) < minimum:
        kind = "closed outline" if closed else "polyline"
        raise ValueError(f"{name}: a {kind} needs at least {minimum} points, got {len(array)}")
    following = np.roll(array, -1, axis=0) if closed else array[1:]
    lengths = np.hypot(*(following - array[: len(following)]).T)
    zero = np.flatnonzero(lengths == 0)
    if zero.size:
        pairs = [(int(i), int((i + 1) % len(array))) for i in zero[:10]]
        raise ValueError(f"{name}: zero-length segments between points {pairs}")
    return array


def signed_area(points):
    """Shoelace area of a closed polygon [m^2]; positive when counter-clockwise."""
    x, z = np.asarray(points, dtype=float).T
    return 0.5 * float(np.sum(x * np.roll(z, -1) - np.roll(x, -1) * z))


def _crossing_pairs(points, *, closed):
    """Index pairs (i, j) of non-adjacent segments that touch or cross."""
    start = points
    end = np.roll(points, -1, axis=0)
    if not closed:
        start, end = start[:-1], end[:-1]
    count = len(start)
    d = end - start

    def cross(a, b):
        return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]

    # orientation of the endpoints of segment j relative to segment i, and back
    r1 = cross(d[:, None], start[None, :] - start[:, None])
    r2 = cross(d[:, None], end[None, :] - start[:, None])
    s1 = r1.T  # orientation of start_i relative to segment j
    s2 = cross(d[None, :], end[:, None] - start[None, :])
    proper = (np.sign(r1) * np.sign(r2) <= 0) & (np.sign(s1) * np.sign(s2) <= 0)
    # collinear disjoint segments pass the sign test: require overlapping boxes
    low, high = np.minimum(start, end), np.maximum(start, end)
    boxes = np.all((low[:, None] <= high[None, :]) & (low[None, :] <= high[:, None]), axis=-1)
    i, j = np.triu_indices(count, k=2)
    hit = proper[i, j] & boxes[i, j]
    if closed:
        hit &= ~((i == 0) & (j == count - 1))  # first and last segments share a vertex
    return list(zip(i[hit].tolist(), j[hit].tolist(), strict=False))


def _elements_from_vertices(vertices, *, closed, width):
    following = np.roll(vertices, -1, axis=0) if closed else vertices[1:]
    start = vertices[: len(following)]
    delta = following - start
    lengths = np.hypot(delta[:, 0], delta[:, 1])
    tangents = delta / lengths[:, None]
    normals = np.stack([tangents[:, 1], -tangents[:, 0]], axis=-1)
    centres = (start + following) / 2
    return Elements(
        centres,
        normals,
        lengths * width,
        closed=closed,
        corners=segment_corners(centres, normals, lengths),
        width=width,
    )


def resample_points(points, count, *, closed):
    """Vertices that cut a polyline into ``count`` elements.

    When the polyline has no more segments than ``count`` (a polygon), its
    vertices are kept and each segment is split into equal parts, the counts
    shared out in proportion to segment length (at least one each), so
    corners stay sharp and elements are as equal as the sides allow.  When it
    has more segments (a densely sampled curve), points are placed at equal
    arc length along it, and elements are chords of equal arc.

    Parameters
    ----------
    points : array_like, shape (n, 2)
        Validated vertices [m].
    count : int
        Number of elements wanted.
    closed : bool
        Whether the polyline closes on itself.

    Returns
    -------
    numpy.ndarray
        ``(count, 2)`` vertices for a closed outline, ``(count + 1, 2)`` for
        an open one.
    """
    count = int(count)
    if count < (3 if closed else 1):
        raise ValueError(f"n_elements: expected at least {3 if closed else 1}, got {count}")
    points = np.asarray(points, dtype=float)
    path = np.vstack([points, points[:1]]) if closed else points
    steps = np.hypot(*np.diff(path, axis=0).T)
    if len(steps) <= count:
        share = steps / steps.sum() * (count - len(steps))
        pieces = 1 + np.floor(share).astype(int)
        remainder = count - pieces.sum()
        pieces[np.argsort(share - np.floor(share))[::-1][:remainder]] += 1
        fractions = np.concatenate(
            [np.arange(p) / p + i for i, p in enumerate(pieces)] + [[len(steps)]]
        )
        segment = np.minimum(fractions.astype(int), len(steps) - 1)
        local = (fractions - segment)[:, None]
        vertices = path[segment] * (1 - local) + path[segment + 1] * local
        return vertices[:-1] if closed else vertices
    arc = np.concatenate([[0.0], np.cumsum(steps)])
    targets = np.linspace(0.0, arc[-1], count + 1)
    if closed:
        targets = targets[:-1]
    return np.stack([np.interp(targets, arc, path[:, 0]), np.interp(targets, arc, path[:, 1])], -1)


def polyline(points, *, width, n_elements=None):
    """An open, thin (two-sided) profile through ``points``.

    Parameters
    ----------
    points : array_like, shape (n, 2)
        Vertices (x, z) [m], n >= 2.
    width : float
        Out-of-plane width [m].
    n_elements : int, optional
        Resample to this many elements of equal arc length; default one
        element per segment.

    Returns
    -------
    Elements

    Examples
    --------
    >>> body = polyline([[0.0, 0.0], [0.02, 0.0]], width=0.01, n_elements=4)
    >>> body.count, round(float(body.areas.sum()), 6)
    (4, 0.0002)
    """
    width = _check_width(width)
    vertices = validate_points(points, closed=False)
    if n_elements is not None:
        vertices = resample_points(vertices, n_elements, closed=False)
    return _elements_from_vertices(vertices, closed=False, width=width)


def outline(points, *, width, n_elements=None):
    """A closed body bounded by the polygon through ``points``.

    Parameters
    ----------
    points : array_like, shape (n, 2)
        Vertices (x, z) [m], n >= 3, either orientation; a repeated closing
        point is accepted.
    width : float
        Out-of-plane width [m].
    n_elements : int, optional
        Resample to this many elements of equal arc length.

    Returns
    -------
    Elements
        Counter-clockwise, normals outward.

    Raises
    ------
    ValueError
        For bad points (see :func:`validate_points`), a polygon of zero area,
        or a self-intersecting outline (the message names the segments).

    Examples
    --------
    >>> square = outline([[0, 0], [0, 1], [1, 1], [1, 0]], width=1.0)   # clockwise in
    >>> (square.normals[0] + 0.0).tolist()                            # bottom edge: down
    [0.0, -1.0]
    """
    width = _check_width(width)
    vertices = validate_points(points, closed=True)
    crossings = _crossing_pairs(vertices, closed=True)
    if crossings:
        raise ValueError(
            "points: the outline intersects itself; crossing segments (segment i runs from "
            f"point i to point i + 1) {crossings[:10]}"
        )
    area = signed_area(vertices)
    if area == 0:
        raise ValueError("points: the outline encloses no area")
    if area < 0:  # reverse, keeping the first point first
        vertices = np.roll(vertices[::-1], 1, axis=0)
    if n_elements is not None:
        vertices = resample_points(vertices, n_elements, closed=True)
    return _elements_from_vertices(vertices, closed=True, width=width)


def spline(control_points, *, width, closed=False, n_elements=64, method="cubic"):
    """A smooth profile through control points, cut into equal elements.

    Parameters
    ----------
    control_points : array_like, shape (n, 2)
        Points the curve passes through (x, z) [m].
    width : float
        Out-of-plane width [m].
    closed : bool, optional
        Closed outline (periodic cubic spline) or open thin profile.
    n_elements : int, optional
        Number of elements of equal arc length.
    method : {"cubic", "pchip"}, optional
        Parametric interpolant over chord length, open profiles only for
        ``"pchip"`` (shape-preserving: no overshoot between control points).

    Returns
    -------
    Elements
    """
    from scipy.interpolate import CubicSpline, PchipInterpolator  # on first use only

    methods = ("cubic", "pchip")
    if method not in methods:
        raise ValueError(f"method: expected one of {list(methods)}, got {method!r}")
    if closed and method == "pchip":
        raise ValueError("method: 'pchip' is for open profiles; use 'cubic' for closed=True")
    width = _check_width(width)
    points = validate_points(control_points, closed=closed, name="control_points")
    if closed:
        points = np.vstack([points, points[:1]])
    chord = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(points, axis=0).T))])

    if closed:
        curve = CubicSpline(chord, points, bc_type="periodic")
    elif method == "pchip":
        curve = PchipInterpolator(chord, points)
    else:
        curve = CubicSpline(chord, points, bc_type="natural")
    dense = curve(np.linspace(0.0, chord[-1], 64 * int(n_elements) + 1))
    if closed:
        # resample first: the all-pairs crossing test of outline() then sees n_elements
        # segments, not the 64 x n_elements of the dense curve (O(n^2) time and memory)
        vertices = resample_points(dense[:-1], n_elements, closed=True)
        return outline(vertices, width=width)
    return polyline(dense, width=width, n_elements=n_elements)
