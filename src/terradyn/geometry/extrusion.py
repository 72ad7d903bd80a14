"""A 2D profile extruded into a prism.

The 2D body lives in the x-z plane (:mod:`terradyn.geometry`); the prism
spans ``y`` from ``-width/2`` to ``+width/2`` of the profile's out-of-plane
width.  Each 2D element becomes ``n_width`` flat strips with the 2D normal
``(n_x, 0, n_z)``; a closed outline also gets its two end caps (normals
``-y``, then ``+y``), each cut into true triangles of the outline's own
points (a constrained Delaunay triangulation, so that non-convex outlines
are exact too): their areas sum to the outline's area, and their corners
are the cap's true shape (for the lowest point, shadowing and clipping).
Caps only meet the medium in motion with a part along ``y``; motion in the
x-z plane never makes them lead.

Corners: each strip is a rectangle (``p = 4``, counter-clockwise seen from
outside); a cap triangle has ``p = 4`` as well, its three corners
(counter-clockwise seen from outside) with the last one repeated.
"""

from __future__ import annotations

import numpy as np

from terradyn.geometry.elements import Elements

__all__ = ["extrude"]


def _cap_triangles(points):
    """Triangles ``(m, 3, 2)`` of the simple polygon ``points`` (x, z), cut at
    its own vertices (shapely's constrained Delaunay triangulation)."""
    import shapely

    polygon = shapely.Polygon(points)
    if not polygon.is_valid:
        raise ValueError(
            "profile: the outline crosses itself; its end caps cannot be triangulated "
            f"({shapely.is_valid_reason(polygon)}); use caps=False"
        )
    parts = shapely.get_parts(shapely.constrained_delaunay_triangles(polygon))
    rings = shapely.get_coordinates(shapely.get_exterior_ring(parts)).reshape(len(parts), 4, 2)
    return rings[:, :3]


def _caps(start, width):
    """Both end caps as triangles: centroids, normals, areas and corners
    ``(p = 4)`` wound counter-clockwise seen from outside."""
    triangles = _cap_triangles(start)  # (m, 3, 2) in (x, z)
    a, b, c = triangles[:, 0], triangles[:, 1], triangles[:, 2]
    # (b - a) x (c - a) of points (x, y, z) has the y component -(cross in (x, z))
    cross = (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0])
    keep = cross != 0.0
    triangles, cross = triangles[keep], cross[keep]
    m = len(triangles)
    centroid = triangles.mean(axis=1)  # (m, 2)
    area = 0.5 * np.abs(cross)
    parts = []
    for side, y_side in ((-1.0, -width / 2), (1.0, width / 2)):
        # outward normal (0, side, 0): its y component of (b - a) x (c - a) is -cross
        wound = np.where((-cross * side > 0)[:, None, None], triangles, triangles[:, [0, 2, 1]])
        points = np.stack(
            [wound[..., 0], np.full((m, 3), y_side), wound[..., 1]], axis=-1
        )  # (m, 3, 3)
        parts.append((
            np.column_stack([centroid[:, 0], np.full(m, y_side), centroid[:, 1]]),
            np.tile([0.0, side, 0.0], (m, 1)),
            area,
            np.concatenate([points, points[:, 2:]], axis=1),
        ))  # fmt: skip
    return tuple(np.concatenate(values) for values in zip(*parts, strict=True))


def extrude(profile, *, n_width=1, caps=True):
    """A prism: the 2D ``profile`` extruded along y over its width.

    Parameters
    ----------
    profile : terradyn.geometry.Elements
        A single 2D body; its ``width`` is the prism's length along y [m].
    n_width : int, optional
        Strips across the width per 2D element.
    caps : bool, optional
        Close a closed outline with its two end caps (default); ignored for
        an open (two-sided) profile, which stays an open thin shell.

    Returns
    -------
    Elements
        3D; ``closed`` follows the profile (an open profile gives an open
        two-sided shell).

    Examples
    --------
    >>> import terradyn as td
    >>> square = td.geometry.outline([[0, 0], [1, 0], [1, 1], [0, 1]], width=2.0,
    ...                              element_size=float("inf"))   # one element per side
    >>> prism = extrude(square)
    >>> prism.count, float(prism.areas.sum())  # 4 sides of 1 x 2, two caps of 2 triangles
    (8, 10.0)
    """
    if not isinstance(profile, Elements) or profile.dimension != 2:
        raise TypeError(f"profile: expected 2D terradyn.geometry.Elements, got {_kind(profile)}")
    if profile.batch_shape != ():
        raise ValueError(f"profile: expected a single body, got batch {profile.batch_shape}")
    if isinstance(n_width, bool) or int(n_width) != n_width or int(n_width) < 1:
        raise ValueError(f"n_width: expected an integer >= 1, got {n_width!r}")
    n_width = int(n_width)
    keep = profile.areas > 0
    centres2, normals2, areas2 = (
        profile.centres[keep],
        profile.normals[keep],
        profile.areas[keep],
    )
    width = profile.width
    edges = np.arange(n_width + 1) / n_width * width - width / 2
    y = (np.arange(n_width) + 0.5) / n_width * width - width / 2
    count = len(areas2)
    centres = np.stack(
        [
            np.broadcast_to(centres2[:, None, 0], (count, n_width)),
            np.broadcast_to(y, (count, n_width)),
            np.broadcast_to(centres2[:, None, 1], (count, n_width)),
        ],
        axis=-1,
    ).reshape(-1, 3)
    normals = np.repeat(
        np.stack([normals2[:, 0], np.zeros(count), normals2[:, 1]], axis=-1), n_width, axis=0
    )
    areas = np.repeat(areas2 / n_width, n_width)
    start, end = (point[keep] for point in profile.endpoints())

    def lifted(points, y_side):  # (x, z) points at y -> (count, n_width, 3)
        return np.stack(
            [
                np.broadcast_to(points[:, None, 0], (count, n_width)),
                np.broadcast_to(y_side, (count, n_width)),
                np.broadcast_to(points[:, None, 1], (count, n_width)),
            ],
            axis=-1,
        )

    low, high = edges[:-1], edges[1:]
    corners = np.stack(
        [lifted(start, low), lifted(start, high), lifted(end, high), lifted(end, low)], axis=2
    ).reshape(-1, 4, 3)
    closed = profile.closed
    if closed and caps:
        cap_centres, cap_normals, cap_areas, cap_corners = _caps(start, width)
        centres = np.vstack([centres, cap_centres])
        normals = np.vstack([normals, cap_normals])
        areas = np.concatenate([areas, cap_areas])
        corners = np.concatenate([corners, cap_corners])
    return Elements(centres, normals, areas, closed=closed, corners=corners)


def _kind(value):
    if isinstance(value, Elements):
        return f"{value.dimension}D Elements"
    return type(value).__name__
