"""Named 3D intruders as closed triangle meshes: disk footpad, solid
cylinder, sphere, cone, solid box (the 2D sections ``box`` and ``cylinder``
are in :mod:`terradyn.geometry.primitives`).

Every primitive sits on the z axis with its lowest vertex at ``z = 0``, so a
footpad resting on the free surface needs no offset.  Meshes are built here
(no trimesh needed) and pass through :func:`~terradyn.geometry.from_triangles`,
so they are checked like any file mesh.
"""

from __future__ import annotations

import numpy as np

from terradyn.checks import positive, whole_number
from terradyn.geometry.mesh import from_triangles

__all__ = [
    "box_mesh",
    "cone",
    "disk",
    "revolution_mesh",
    "solid_box",
    "solid_cylinder",
    "sphere",
]


def _count(value, name, minimum):
    return whole_number(value, name, minimum=minimum)


def revolution_mesh(radii, heights, *, n_around=48):
    """Closed triangle mesh of a surface of revolution about the z axis.

    Parameters
    ----------
    radii, heights : array_like, shape (p,)
        The generating profile in the (r, z) half-plane [m], from the bottom
        of the axis (``r = 0``) up the outside to the top of the axis
        (``r = 0``); interior points need ``r > 0``.
    n_around : int
        Vertices per ring.

    Returns
    -------
    vertices : numpy.ndarray, shape (m, 3)
    faces : numpy.ndarray of int, shape (f, 3)
        Wound counter-clockwise seen from outside.
    """
    radii = np.asarray(radii, dtype=float)
    heights = np.asarray(heights, dtype=float)
    n_around = _count(n_around, "n_around", 3)
    if radii.shape != heights.shape or radii.ndim != 1 or radii.size < 3:
        raise ValueError("radii, heights: expected two 1D arrays of the same length >= 3")
    if radii[0] != 0 or radii[-1] != 0 or np.any(radii[1:-1] <= 0):
        raise ValueError("radii: expected 0 at both ends and > 0 in between")
    rings = radii.size - 2
    phi = np.linspace(0.0, 2 * np.pi, n_around, endpoint=False)
    ring_xyz = np.stack(
        [
            radii[1:-1, None] * np.cos(phi),
            radii[1:-1, None] * np.sin(phi),
            np.broadcast_to(heights[1:-1, None], (rings, n_around)),
        ],
        axis=-1,
    ).reshape(-1, 3)
    vertices = np.vstack([[0.0, 0.0, heights[0]], ring_xyz, [0.0, 0.0, heights[-1]]])
    bottom, top = 0, len(vertices) - 1
    j = np.arange(n_around)
    k = (j + 1) % n_around

    def ring(i, index):
        return 1 + i * n_around + index

    fans_bottom = np.stack([np.full(n_around, bottom), ring(0, k), ring(0, j)], axis=-1)
    fans_top = np.stack([ring(rings - 1, j), ring(rings - 1, k), np.full(n_around, top)], -1)
    i = np.arange(rings - 1)[:, None]
    quads_a = np.stack([ring(i, j), ring(i, k), ring(i + 1, k)], axis=-1).reshape(-1, 3)
    quads_b = np.stack([ring(i, j), ring(i + 1, k), ring(i + 1, j)], axis=-1).reshape(-1, 3)
    faces = np.vstack([fans_bottom, quads_a, quads_b, fans_top])
    return vertices, faces


def _segment(start, end, count):
    t = np.linspace(0.0, 1.0, count + 1)
    return np.asarray(start, float) + t[:, None] * (np.asarray(end, float) - start)


def _profile(*pieces):
    points = [pieces[0]] + [piece[1:] for piece in pieces[1:]]
    points = np.vstack(points)
    return points[:, 0], points[:, 1]


def solid_cylinder(*, radius, height, n_around=48, n_radial=4, n_height=4):
    """A closed circular cylinder standing on ``z = 0``.

    Parameters
    ----------
    radius, height : float
        [m].
    n_around : int
        Facets around.
    n_radial : int
        Rings on each end face (finer elements on the footprint).
    n_height : int
        Bands up the side.

    Returns
    -------
    Elements
    """
    radius, height = positive(radius, "radius", unit="m"), positive(height, "height", unit="m")
    n_radial = _count(n_radial, "n_radial", 1)
    n_height = _count(n_height, "n_height", 1)
    r, z = _profile(
        _segment([0.0, 0.0], [radius, 0.0], n_radial),
        _segment([radius, 0.0], [radius, height], n_height),
        _segment([radius, height], [0.0, height], n_radial),
    )
    return from_triangles(*revolution_mesh(r, z, n_around=n_around))


def disk(*, diameter, thickness=0.01, n_around=48, n_radial=4):
    """A disk footpad: a flat cylinder of ``diameter`` and ``thickness`` [m].

    Examples
    --------
    >>> pad = disk(diameter=0.2, n_around=64)
    >>> bottom = pad.normals[:, 2] < -0.999
    >>> round(float(pad.areas[bottom].sum()), 6)      # 32 sin(2 pi/64) 0.1^2 [m^2]
    0.031365
    """
    diameter = positive(diameter, "diameter", unit="m")
    return solid_cylinder(
        radius=diameter / 2, height=thickness, n_around=n_around, n_radial=n_radial, n_height=1
    )


def cone(*, radius, height, n_around=48, n_height=8, apex="down"):
    """A closed circular cone; ``apex="down"`` puts the tip at the origin and
    the flat base at ``z = height``, ``"up"`` the base on ``z = 0``.

    Returns
    -------
    Elements
    """
    radius, height = positive(radius, "radius", unit="m"), positive(height, "height", unit="m")
    n_height = _count(n_height, "n_height", 1)
    if apex == "down":
        r, z = _profile(
            _segment([0.0, 0.0], [radius, height], n_height),
            _segment([radius, height], [0.0, height], max(1, n_height // 2)),
        )
    elif apex == "up":
        r, z = _profile(
            _segment([0.0, 0.0], [radius, 0.0], max(1, n_height // 2)),
            _segment([radius, 0.0], [0.0, height], n_height),
        )
    else:
        raise ValueError(f"apex: expected one of ['down', 'up'], got {apex!r}")
    return from_triangles(*revolution_mesh(r, z, n_around=n_around))


def sphere(*, radius, n_around=48, n_rings=24):
    """A closed sphere of ``radius`` resting on ``z = 0`` (centre at ``z = radius``).

    Returns
    -------
    Elements
    """
    radius = positive(radius, "radius", unit="m")
    n_rings = _count(n_rings, "n_rings", 2)
    polar = np.linspace(0.0, np.pi, n_rings + 1)
    r = radius * np.sin(polar)
    r[0] = r[-1] = 0.0
    z = radius * (1 - np.cos(polar))
    return from_triangles(*revolution_mesh(r, z, n_around=n_around))


def _patch(origin, u, v, nu, nv):
    i, j = np.meshgrid(np.arange(nu + 1), np.arange(nv + 1), indexing="ij")
    points = origin + (i / nu)[..., None] * u + (j / nv)[..., None] * v
    index = (i * (nv + 1) + j)[:-1, :-1]
    a, b, c, d = index, index + (nv + 1), index + (nv + 1) + 1, index + 1
    faces = np.concatenate(
        [np.stack([a, b, c], -1).reshape(-1, 3), np.stack([a, c, d], -1).reshape(-1, 3)]
    )
    return points.reshape(-1, 3), faces


def _merge(vertices, faces, size):
    keys = np.round(vertices / (size * 1e-9)).astype(np.int64)
    _, first, inverse = np.unique(keys, axis=0, return_index=True, return_inverse=True)
    return vertices[first], inverse.reshape(-1)[faces]


def box_mesh(*, length, width, height, divisions=(4, 4, 4)):
    """Closed triangle mesh of a box: ``length`` along x, ``width`` along y,
    ``height`` along z, centred on the z axis, bottom on ``z = 0``.

    Returns
    -------
    vertices : numpy.ndarray, shape (m, 3)
    faces : numpy.ndarray of int, shape (f, 3)
    """
    size = np.array([positive(length, "length", unit="m"), positive(width, "width", unit="m"),
                     positive(height, "height", unit="m")])  # fmt: skip
    if len(divisions) != 3:
        raise ValueError(f"divisions: expected three counts (nx, ny, nz), got {divisions!r}")
    nx, ny, nz = (_count(d, "divisions", 1) for d in divisions)
    ex, ey, ez = np.diag(size)
    low = np.array([-size[0] / 2, -size[1] / 2, 0.0])
    patches = [
        (low, ey, ex, ny, nx),  # bottom, -z
        (low + ez, ex, ey, nx, ny),  # top, +z
        (low, ez, ey, nz, ny),  # x = -L/2, -x
        (low + ex, ey, ez, ny, nz),  # x = +L/2, +x
        (low, ex, ez, nx, nz),  # y = -W/2, -y
        (low + ey, ez, ex, nz, nx),  # y = +W/2, +y
    ]
    vertices, faces, offset = [], [], 0
    for origin, u, v, nu, nv in patches:
        points, triangles = _patch(origin, u, v, nu, nv)
        vertices.append(points)
        faces.append(triangles + offset)
        offset += len(points)
    return _merge(np.vstack(vertices), np.vstack(faces), float(size.max()))


def solid_box(*, length, width, height, divisions=(4, 4, 4)):
    """A closed box (see :func:`box_mesh`) as elements.

    Examples
    --------
    >>> body = solid_box(length=0.1, width=0.05, height=0.02, divisions=(2, 2, 1))
    >>> round(float(body.areas.sum()), 6)       # 2 (0.1*0.05 + 0.1*0.02 + 0.05*0.02)
    0.016
    """
    return from_triangles(*box_mesh(length=length, width=width, height=height, divisions=divisions))
