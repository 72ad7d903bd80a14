"""A 2D profile extruded into a prism.

The 2D body lives in the x-z plane (:mod:`terradyn.geometry`); the prism
spans ``y`` from ``-width/2`` to ``+width/2`` of the profile's out-of-plane
width.  Each 2D element becomes ``n_width`` flat strips with the 2D normal
``(n_x, 0, n_z)``; a closed outline also gets its two end caps (normals
``-y`` and ``+y``), each one element at the outline's centroid with the
outline's area.  A cap is exact for a fully submerged cap and approximate
while the surface cuts it (it only meets the medium in motion along ``y``).

Corners: each strip is a rectangle (``p = 4``, counter-clockwise seen from
outside); a cap, a polygon of many sides, gets four of its outline's points
(the lowest, rightmost, highest and leftmost, in that order), so that the
body's lowest point is exact.
"""

from __future__ import annotations

import numpy as np

from terradyn.geometry.elements import Elements

__all__ = ["extrude"]


def _centroid_and_area(start, end):
    cross = start[:, 0] * end[:, 1] - end[:, 0] * start[:, 1]
    area = 0.5 * cross.sum()
    centroid = ((start + end) * cross[:, None]).sum(axis=0) / (6.0 * area)
    return centroid, abs(area)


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
    >>> square = td.geometry.outline([[0, 0], [1, 0], [1, 1], [0, 1]], width=2.0)
    >>> prism = extrude(square)
    >>> prism.count, float(prism.areas.sum())      # 4 sides of 1 x 2, two caps of 1
    (6, 10.0)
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
        centroid, area = _centroid_and_area(start, end)
        cap_centres = np.array(
            [[centroid[0], -width / 2, centroid[1]], [centroid[0], width / 2, centroid[1]]]
        )
        centres = np.vstack([centres, cap_centres])
        normals = np.vstack([normals, [[0.0, -1.0, 0.0], [0.0, 1.0, 0.0]]])
        areas = np.concatenate([areas, [area, area]])
        extremes = start[
            [np.argmin(start[:, 1]), np.argmax(start[:, 0]), np.argmax(start[:, 1]),
             np.argmin(start[:, 0])]
        ]  # fmt: skip
        cap_corners = np.stack(
            [
                np.column_stack([extremes[:, 0], np.full(4, y_side), extremes[:, 1]])
                for y_side in (-width / 2, width / 2)
            ]
        )
        corners = np.concatenate([corners, cap_corners])
    return Elements(centres, normals, areas, closed=closed, corners=corners)


def _kind(value):
    if isinstance(value, Elements):
        return f"{value.dimension}D Elements"
    return type(value).__name__
