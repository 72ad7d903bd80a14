"""3D shadowing: a leading element with another part of the same body in front
of it, along its own direction of motion, is screened and carries no stress.

This is the 3D counterpart of :mod:`terradyn.shadowing` (2D rule) and of the
parallel-ray kernel :func:`terradyn.shadowing.screened_translation`.

The rule
--------
A ray leaves the centroid ``o`` of each leading element along its unit
direction of motion ``d``.  The element is screened when the ray meets a
triangle of the same body (any triangle, submerged or not) that

* is not owned by the element itself (``owner[k] != i``: a quad split into
  two triangles, or a curved face cut into several, never screens itself),
* has a non-zero area (zero-area triangles are padding),
* is not parallel to the ray: ``|d . n_k| > PARALLEL_TOLERANCE`` with ``n_k``
  the triangle's unit normal (:mod:`terradyn.conventions`), so the coplanar
  triangles of a flat plate moving in its own plane never screen one another,
* is met at a distance ``t > eps_t = 1e-9 * size`` beyond the centroid,
  ``size`` being the largest extent along x, y or z of the corners of the
  non-degenerate triangles [m],
* is met inside or on its boundary: the barycentric coordinates of the hit
  point each lie in ``[-1e-9, 1 + 1e-9]``, so a ray exactly through an edge or
  a vertex counts as a hit (as the vertex rule of 2D).

One triangle test (:func:`_meets`) serves both entry points, on the same
per-triangle data, so :func:`screened_translation_3d` returns bit for bit what
:func:`screened_3d` returns for the same single direction.

The test
--------
With ``e1 = b - a``, ``e2 = c - a``, ``N = e1 x e2`` (``|N|`` twice the area),
``denom = d . N`` and ``w = o - a``::

    t = -(w . N) / denom,   u = d . (w x e2) / denom,   v = d . (e1 x w) / denom

(Cramer's rule for ``o + t d = a + u e1 + v e2``), and the third barycentric
coordinate is ``1 - u - v``.  The parallel test is ``|denom| <= tol |N|``.

Parallel rays (translation)
---------------------------
When every element moves along one ``d``, projecting along ``d`` onto the
plane spanned by ``p, q`` (``p, q, d`` orthonormal) turns each ray into a
point and each triangle into a 2D triangle; projection along ``d`` keeps
barycentric coordinates, so a ray can meet a triangle only if its point lies
in the triangle's projected bounding box.  The ray points are binned into a
uniform 2D grid; each obstacle triangle visits only the grid cells its box
covers and runs the exact test on the rays there whose point lies in its box.
The boxes are widened by the barycentric tolerance and by a bound of the
rounding of the 3D test (which grows as ``1 / |d . n_k|`` for triangles seen
nearly edge-on), so the candidates always include every pair that the exact
test accepts: the acceleration changes the cost, never the answer.  Memory is
``O(n + m)``: nothing of size ``n x m`` is built.

On a closed body (``closed=True``; triangles wound counter-clockwise seen from
outside) only triangles with ``n_k . d <= PARALLEL_TOLERANCE`` (that do not
lead) are obstacles: a ray that leaves a closed body can be stopped only
where it enters the body again, on a face with ``n . d < 0``; it meets an
exiting face (or an edge or vertex of one) only after, or together with, such
an entry.  This is the argument of :mod:`terradyn.shadowing` for 2D.  On
an open (two-sided) shell every triangle is an obstacle.

General rays
------------
With one direction per element (a rotation, or any motion), there is no
common projection; :func:`screened_3d` runs the exact test on every
(ray, triangle) pair in one compiled loop, ``O(n m)`` time and ``O(n + m)``
memory.
"""

from __future__ import annotations

import math

import numpy as np

from terradyn.conventions import PARALLEL_TOLERANCE
from terradyn.jit import compiled

__all__ = [
    "body_size",
    "element_triangles",
    "screened_3d",
    "screened_translation_3d",
    "triangle_frames",
]

#: barycentric tolerance: a hit within it of an edge or a vertex counts [-]
BARYCENTRIC_TOLERANCE = 1e-9
#: the ray starts this fraction of the body's size beyond the centroid [-]
START_TOLERANCE = 1e-9


def element_triangles(corners, normals, areas):
    """The obstacle triangles of a body's elements, wound along their normals.

    A triangle (``p = 3``) is its own obstacle; a quad (``p = 4``, corners in
    order around it) is split into ``(0, 1, 2)`` and ``(0, 2, 3)``, both
    owned by the element (a quad with a repeated last corner is a triangle
    plus a zero-area one).  Each triangle is wound so that ``(b - a) x (c -
    a)`` points along its element's normal, as :func:`screened_translation_3d`
    needs on closed bodies; padding (zero area) gives zero-area triangles,
    which never screen.

    Parameters
    ----------
    corners : numpy.ndarray, shape (n, p, 3)
        Corner points of each element [m], ``p`` = 3 or 4.
    normals : numpy.ndarray, shape (n, 3)
        Unit normals of the elements [-].
    areas : numpy.ndarray, shape (n,)
        Element areas [m^2]; 0 marks padding.

    Returns
    -------
    triangles : numpy.ndarray, shape (m, 3, 3)
        [m]; ``m = n`` for triangles, ``2 n`` for quads.
    owner : numpy.ndarray of int64, shape (m,)
        The element of each triangle.

    Examples
    --------
    >>> square = np.array([[[0, 0, 0], [0, 1, 0], [1, 1, 0], [1, 0, 0]]], dtype=float)
    >>> triangles, owner = element_triangles(square, [[0, 0, 1.0]], [1.0])
    >>> owner.tolist(), np.cross(*(triangles[:, 1:] - triangles[:, :1]).transpose(1, 0, 2))[:, 2]
    ([0, 0], array([1., 1.]))
    """
    corners = np.asarray(corners, dtype=float)
    normals = np.asarray(normals, dtype=float)
    n, p = corners.shape[:2]
    if corners.ndim != 3 or corners.shape[2] != 3 or p not in (3, 4):
        raise ValueError(f"corners: expected shape (n, 3 or 4, 3), got {corners.shape}")
    if p == 3:
        triangles = corners.copy()
        owner = np.arange(n, dtype=np.int64)
    else:
        triangles = np.concatenate([corners[:, [0, 1, 2]], corners[:, [0, 2, 3]]])
        owner = np.tile(np.arange(n, dtype=np.int64), 2)
    cross = np.cross(triangles[:, 1] - triangles[:, 0], triangles[:, 2] - triangles[:, 0])
    backward = np.einsum("ij,ij->i", cross, normals[owner]) < 0
    triangles[backward] = triangles[backward][:, [0, 2, 1]]
    padding = ~(np.asarray(areas)[owner] > 0)
    triangles[padding] = 0.0
    return triangles, owner


def _as_inputs(centres, triangles, owner, leading):
    centres = np.ascontiguousarray(centres, dtype=float)
    if centres.ndim != 2 or centres.shape[1] != 3:
        raise ValueError(f"centres: expected shape (n, 3), got {centres.shape}")
    n = centres.shape[0]
    triangles = np.ascontiguousarray(triangles, dtype=float)
    if triangles.ndim != 3 or triangles.shape[1:] != (3, 3):
        raise ValueError(f"triangles: expected shape (m, 3, 3), got {triangles.shape}")
    m = triangles.shape[0]
    owner_in = np.asarray(owner)
    if owner_in.shape != (m,):
        raise ValueError(f"owner: expected shape ({m},) (one per triangle), got {owner_in.shape}")
    if m and not np.issubdtype(owner_in.dtype, np.integer):
        raise TypeError(f"owner: expected integer element indices, got dtype {owner_in.dtype}")
    owner = np.ascontiguousarray(owner_in, dtype=np.int64)
    leading_in = np.asarray(leading)
    if leading_in.shape != (n,):
        raise ValueError(f"leading: expected shape ({n},), got {leading_in.shape}")
    if leading_in.dtype != bool:
        raise TypeError(f"leading: expected a bool array, got dtype {leading_in.dtype}")
    return centres, triangles, owner, np.ascontiguousarray(leading_in)


@compiled
def _frames_loop(triangles, first, edge1, edge2, normal, double_area):
    """Fill the per-triangle data of :func:`triangle_frames`; return the body
    size of :func:`body_size` (compiled: one pass)."""
    low = np.full(3, np.inf)
    high = np.full(3, -np.inf)
    for k in range(triangles.shape[0]):
        for axis in range(3):
            first[k, axis] = triangles[k, 0, axis]
            edge1[k, axis] = triangles[k, 1, axis] - triangles[k, 0, axis]
            edge2[k, axis] = triangles[k, 2, axis] - triangles[k, 0, axis]
        ax, ay, az = edge1[k, 0], edge1[k, 1], edge1[k, 2]
        bx, by, bz = edge2[k, 0], edge2[k, 1], edge2[k, 2]
        nx, ny, nz = ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx
        normal[k, 0], normal[k, 1], normal[k, 2] = nx, ny, nz
        double_area[k] = math.sqrt(nx * nx + ny * ny + nz * nz)
        if double_area[k] > 0.0:
            for corner in range(3):
                for axis in range(3):
                    value = triangles[k, corner, axis]
                    low[axis] = min(low[axis], value)
                    high[axis] = max(high[axis], value)
    size = 0.0
    for axis in range(3):
        size = max(size, high[axis] - low[axis])
    return size


def _frames_and_size(triangles):
    triangles = np.ascontiguousarray(triangles, dtype=float)
    m = triangles.shape[0]
    first, edge1, edge2, normal = (np.empty((m, 3)) for _ in range(4))
    double_area = np.empty(m)
    size = _frames_loop(triangles, first, edge1, edge2, normal, double_area)
    return (first, edge1, edge2, normal, double_area), float(size)


def triangle_frames(triangles):
    """Per-triangle data of the ray test.

    Parameters
    ----------
    triangles : numpy.ndarray, shape (m, 3, 3)
        Corner points ``a, b, c`` of each triangle [m].

    Returns
    -------
    first : numpy.ndarray, shape (m, 3)
        Corner ``a`` [m].
    edge1, edge2 : numpy.ndarray, shape (m, 3)
        ``b - a`` and ``c - a`` [m].
    normal : numpy.ndarray, shape (m, 3)
        ``edge1 x edge2`` [m^2]: twice the area times the unit normal
        (outward when wound counter-clockwise seen from outside).
    double_area : numpy.ndarray, shape (m,)
        ``|normal|`` [m^2]; 0 marks padding.
    """
    return _frames_and_size(triangles)[0]


def body_size(triangles):
    """Largest extent along x, y or z of the corners of the triangles of
    non-zero area [m] (0 when there are none): the length scale of ``eps_t``.

    Parameters
    ----------
    triangles : numpy.ndarray, shape (m, 3, 3)
        [m].

    Returns
    -------
    float
    """
    return _frames_and_size(triangles)[1]


def _unit(vectors):
    norm = np.sqrt(np.einsum("...i,...i->...", vectors, vectors))
    return vectors / np.where(norm > 0, norm, 1.0)[..., None]


@compiled
def _meets(ox, oy, oz, dx, dy, dz, first, edge1, edge2, normal, double_area, k, eps_t):
    """Whether the ray ``o + t d`` (``d`` unit) meets triangle ``k`` at
    ``t > eps_t`` (module notes: the one exact test)."""
    scale = double_area[k]
    nx, ny, nz = normal[k, 0], normal[k, 1], normal[k, 2]
    denom = dx * nx + dy * ny + dz * nz
    if not abs(denom) > PARALLEL_TOLERANCE * scale:  # parallel, or padding (scale 0)
        return False
    wx, wy, wz = ox - first[k, 0], oy - first[k, 1], oz - first[k, 2]
    t = -(wx * nx + wy * ny + wz * nz) / denom
    if not t > eps_t:
        return False
    ax, ay, az = edge1[k, 0], edge1[k, 1], edge1[k, 2]
    bx, by, bz = edge2[k, 0], edge2[k, 1], edge2[k, 2]
    # u = d . (w x e2) / denom, v = d . (e1 x w) / denom
    u = (dx * (wy * bz - wz * by) + dy * (wz * bx - wx * bz) + dz * (wx * by - wy * bx)) / denom
    v = (dx * (ay * wz - az * wy) + dy * (az * wx - ax * wz) + dz * (ax * wy - ay * wx)) / denom
    s = 1.0 - u - v
    low, high = -BARYCENTRIC_TOLERANCE, 1.0 + BARYCENTRIC_TOLERANCE
    return (u >= low) & (u <= high) & (v >= low) & (v <= high) & (s >= low) & (s <= high)


@compiled
def _brute_force(centres, directions, rays, owner, first, edge1, edge2, normal, area, eps_t, out):
    """Every (ray, triangle) pair through :func:`_meets` (compiled)."""
    for r in range(rays.shape[0]):
        i = rays[r]
        ox, oy, oz = centres[i, 0], centres[i, 1], centres[i, 2]
        dx, dy, dz = directions[i, 0], directions[i, 1], directions[i, 2]
        for k in range(owner.shape[0]):
            if owner[k] != i and _meets(
                ox, oy, oz, dx, dy, dz, first, edge1, edge2, normal, area, k, eps_t
            ):
                out[i] = True
                break


@compiled
def _grid_pass(
    centres,
    d,
    rays,
    points,
    order,
    cell_start,
    grid,
    obstacles,
    low,
    high,
    owner,
    first,
    edge1,
    edge2,
    normal,
    area,
    eps_t,
    out,
):
    """Each obstacle triangle against the rays whose projected point lies in
    its (widened) projected box, found through the grid of ray points."""
    x0, y0, cell, nx, ny = grid[0], grid[1], grid[2], int(grid[3]), int(grid[4])
    dx, dy, dz = d[0], d[1], d[2]
    for c in range(obstacles.shape[0]):
        k = obstacles[c]
        lx, ly, hx, hy = low[c, 0], low[c, 1], high[c, 0], high[c, 1]
        fx0, fx1 = (lx - x0) / cell, (hx - x0) / cell
        fy0, fy1 = (ly - y0) / cell, (hy - y0) / cell
        if not ((fx1 >= 0.0) & (fy1 >= 0.0) & (fx0 < nx) & (fy0 < ny)):
            continue  # the box misses every ray (or is NaN)
        ix0, iy0 = max(0, math.floor(fx0)), max(0, math.floor(fy0))
        ix1, iy1 = min(nx - 1, math.floor(fx1)), min(ny - 1, math.floor(fy1))
        for ix in range(ix0, ix1 + 1):
            for iy in range(iy0, iy1 + 1):
                bucket = ix * ny + iy
                for slot in range(cell_start[bucket], cell_start[bucket + 1]):
                    r = order[slot]
                    i = rays[r]
                    if out[i] or owner[k] == i:
                        continue
                    px, py = points[r, 0], points[r, 1]
                    if px < lx or px > hx or py < ly or py > hy:
                        continue
                    if _meets(
                        centres[i, 0],
                        centres[i, 1],
                        centres[i, 2],
                        dx,
                        dy,
                        dz,
                        first,
                        edge1,
                        edge2,
                        normal,
                        area,
                        k,
                        eps_t,
                    ):
                        out[i] = True


def screened_3d(centres, triangles, owner, directions, leading):
    """Which leading elements are screened by another part of their body
    (general rays: one direction per element; exact, ``O(n m)``).

    Parameters
    ----------
    centres : numpy.ndarray, shape (n, 3)
        Element centroids: the rays' origins [m].
    triangles : numpy.ndarray, shape (m, 3, 3)
        Corner points of the obstacle triangles [m]: every face of the body
        (submerged or not); zero-area triangles are padding and never screen.
    owner : numpy.ndarray of int, shape (m,)
        Index of the element each triangle belongs to; an element is never
        screened by its own triangles.
    directions : numpy.ndarray, shape (n, 3) or (3,)
        Direction of motion of each element [-] (normalised here; a zero
        direction, an element at rest, is never screened).
    leading : numpy.ndarray of bool, shape (n,)
        Elements that lead; only these cast rays.

    Returns
    -------
    numpy.ndarray of bool, shape (n,)
        Screened (always within ``leading``).

    Examples
    --------
    Two parallel unit squares one above the other, moving down: the upper one
    is screened by the lower one.

    >>> square = np.array([[[0, 0, 0], [1, 0, 0], [1, 1, 0]], [[0, 0, 0], [1, 1, 0], [0, 1, 0]]])
    >>> triangles = np.concatenate([square, square + [0, 0, 1]]).astype(float)
    >>> centres = np.array([[0.5, 0.5, 0.0], [0.5, 0.5, 1.0]])
    >>> screened_3d(centres, triangles, [0, 0, 1, 1], [0, 0, -1], np.array([True, True]))
    array([False,  True])
    """
    centres, triangles, owner, leading = _as_inputs(centres, triangles, owner, leading)
    n = centres.shape[0]
    directions = np.asarray(directions, dtype=float)
    if directions.shape not in ((3,), (n, 3)):
        raise ValueError(f"directions: expected shape (3,) or ({n}, 3), got {directions.shape}")
    directions = np.ascontiguousarray(np.broadcast_to(_unit(directions), (n, 3)))
    out = np.zeros(n, dtype=bool)
    if n == 0 or triangles.shape[0] == 0:
        return out
    frames, size = _frames_and_size(triangles)
    eps_t = START_TOLERANCE * size
    rays = np.flatnonzero(leading).astype(np.int64)
    _brute_force(centres, directions, rays, owner, *frames, eps_t, out)
    return out


@compiled
def _obstacle_boxes(triangles, obstacles, denom, p, q, reach, low, high, extent):
    """Projected bounding box of each obstacle, widened (compiled).

    A hit point is an affine combination of the corners with weights
    ``>= -1e-9``, so it lies within ``3e-9`` of the box's extent of it; the
    rounding of the 3D test is bounded by ``1e-13 reach h^2 / |d . N|`` (``h``
    the longest edge, ``N`` the unscaled normal: the barycentric coordinates
    are ratios with ``d . N`` below), and the projections' own rounding by
    ``1e-13 reach``.
    """
    for c in range(obstacles.shape[0]):
        k = obstacles[c]
        lu = lv = np.inf
        hu = hv = -np.inf
        for corner in range(3):
            x, y, z = triangles[k, corner, 0], triangles[k, corner, 1], triangles[k, corner, 2]
            u = x * p[0] + y * p[1] + z * p[2]
            v = x * q[0] + y * q[1] + z * q[2]
            lu, hu, lv, hv = min(lu, u), max(hu, u), min(lv, v), max(hv, v)
        longest = 0.0
        for one, two in ((0, 1), (1, 2), (2, 0)):
            ex = triangles[k, two, 0] - triangles[k, one, 0]
            ey = triangles[k, two, 1] - triangles[k, one, 1]
            ez = triangles[k, two, 2] - triangles[k, one, 2]
            longest = max(longest, ex * ex + ey * ey + ez * ez)
        size = max(hu - lu, hv - lv)
        pad = (
            (4.0 * BARYCENTRIC_TOLERANCE) * size
            + 1e-13 * reach * longest / abs(denom[k])
            + 1e-13 * reach
        )
        low[c, 0], low[c, 1], high[c, 0], high[c, 1] = lu - pad, lv - pad, hu + pad, hv + pad
        extent[c] = size


def _plane_basis(d):
    """Unit ``p, q`` with ``(p, q, d)`` orthonormal."""
    axis = np.zeros(3)
    axis[int(np.argmin(np.abs(d)))] = 1.0
    p = np.cross(d, axis)
    p /= np.linalg.norm(p)
    return p, np.cross(d, p)


def _project(points, p, q):
    # elementwise (no BLAS): the same bits whatever the array sizes
    u = points[..., 0] * p[0] + points[..., 1] * p[1] + points[..., 2] * p[2]
    v = points[..., 0] * q[0] + points[..., 1] * q[1] + points[..., 2] * q[2]
    return np.stack([u, v], axis=-1)


def screened_translation_3d(centres, triangles, owner, direction, leading, *, closed=True):
    """Which leading elements are screened by another part of their body, for
    a translation along one ``direction`` (parallel rays; grid-accelerated,
    exact).

    Parameters
    ----------
    centres : numpy.ndarray, shape (n, 3)
        Element centroids [m].
    triangles : numpy.ndarray, shape (m, 3, 3)
        Corner points of the body's triangles [m] (all faces; zero-area
        triangles are padding).  With ``closed=True`` they must be wound
        counter-clockwise seen from outside (outward ``(b - a) x (c - a)``).
    owner : numpy.ndarray of int, shape (m,)
        Element index of each triangle.
    direction : numpy.ndarray, shape (3,)
        Direction of motion [-] (normalised here; zero: nothing is screened).
    leading : numpy.ndarray of bool, shape (n,)
        Elements that lead; only these cast rays.
    closed : bool
        Closed body: only triangles that do not lead are tested as obstacles
        (module notes); False (open two-sided shell): every triangle is.

    Returns
    -------
    numpy.ndarray of bool, shape (n,)
        The same as ``screened_3d(centres, triangles, owner, direction,
        leading)``.
    """
    centres, triangles, owner, leading = _as_inputs(centres, triangles, owner, leading)
    n = centres.shape[0]
    direction = np.asarray(direction, dtype=float)
    if direction.shape != (3,):
        raise ValueError(f"direction: expected shape (3,), got {direction.shape}")
    d = np.ascontiguousarray(_unit(direction))
    out = np.zeros(n, dtype=bool)
    rays = np.flatnonzero(leading).astype(np.int64)
    if rays.size == 0 or triangles.shape[0] == 0 or not np.any(d != 0):
        return out
    frames, size = _frames_and_size(triangles)
    normal, double_area = frames[3], frames[4]
    eps_t = START_TOLERANCE * size
    denom = normal[:, 0] * d[0] + normal[:, 1] * d[1] + normal[:, 2] * d[2]
    # a pruning only (_meets decides): drop the faces parallel to the rays, with margin
    # for rounding, and on closed bodies the exiting faces (module notes)
    crossable = np.abs(denom) > (0.5 * PARALLEL_TOLERANCE) * double_area
    if closed:
        crossable &= denom < 0.0
    obstacles = np.flatnonzero(crossable).astype(np.int64)
    if obstacles.size == 0:
        return out
    p, q = _plane_basis(d)
    points = np.ascontiguousarray(_project(centres[rays], p, q))
    reach = size + float(np.abs(points).max()) + float(np.abs(triangles).max())
    low, high = np.empty((obstacles.size, 2)), np.empty((obstacles.size, 2))
    extent = np.empty(obstacles.size)
    _obstacle_boxes(triangles, obstacles, denom, p, q, reach, low, high, extent)
    grid, order, cell_start = _ray_grid(points, np.median(extent))
    _grid_pass(
        centres,
        d,
        rays,
        points,
        order,
        cell_start,
        grid,
        obstacles,
        low,
        high,
        owner,
        *frames,
        eps_t,
        out,
    )
    return out


def _ray_grid(points, typical):
    """Bin the projected ray points into a uniform grid.

    The cell is the larger of the spacing of one ray per cell and the typical
    projected triangle size (so that a triangle covers a few cells), and the
    grid never holds more than ``4 r + 16`` cells.

    Returns
    -------
    grid : numpy.ndarray, shape (5,)
        ``x0, y0, cell, nx, ny``.
    order : numpy.ndarray of int, shape (r,)
        Rays sorted by cell.
    cell_start : numpy.ndarray of int, shape (nx ny + 1,)
        ``order[cell_start[c]:cell_start[c + 1]]`` are the rays of cell ``c``.
    """
    count = points.shape[0]
    origin = points.min(axis=0)
    extent = points.max(axis=0) - origin
    ex, ey = float(extent[0]), float(extent[1])
    spacing = math.sqrt(ex * ey / count) if ex > 0 and ey > 0 else max(ex, ey) / count
    cell = max(spacing, float(typical), max(ex, ey) / (4 * count + 16))
    if not cell > 0 or not math.isfinite(cell):
        cell = 1.0
    nx, ny = int(ex // cell) + 1, int(ey // cell) + 1
    while nx * ny > 4 * count + 16:
        cell *= 2.0
        nx, ny = int(ex // cell) + 1, int(ey // cell) + 1
    ix = np.minimum(((points[:, 0] - origin[0]) // cell).astype(np.int64), nx - 1)
    iy = np.minimum(((points[:, 1] - origin[1]) // cell).astype(np.int64), ny - 1)
    bucket = ix * ny + iy
    order = np.argsort(bucket, kind="stable").astype(np.int64)
    cell_start = np.zeros(nx * ny + 1, dtype=np.int64)
    np.cumsum(np.bincount(bucket, minlength=nx * ny), out=cell_start[1:])
    grid = np.array([origin[0], origin[1], cell, nx, ny], dtype=float)
    return grid, order, cell_start
