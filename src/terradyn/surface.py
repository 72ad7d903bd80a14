"""The free surface of the medium: a value that gives the depth of any point.

Every depth in terradyn comes from a surface.  The depth of a point is its
*vertical* distance below the local surface, ``height_at(x[, y]) - z``, where
``z`` is the point's last coordinate (2D points are ``(x, z)``, 3D points
``(x, y, z)``); it is negative above the surface.  RFT stresses use
``max(0, depth)``: a point above the surface carries nothing.  The vertical
(not the surface-normal) distance is the one of the plate experiments the
laws were fitted to (depth below a level free surface); on a slope it is
the depth of the overburden above the point (docs/terrain.md).

Three surfaces implement the same methods (``height_at``, ``depth``,
``normal``):

* :class:`FlatSurface`: the level plane ``z = height``.
* :class:`PlaneSurface`: a plane through ``(0, 0, height)`` sloping down by
  ``slope`` [rad] towards ``downhill_azimuth`` [rad] (the angle of the
  downhill direction from +x, counter-clockwise about +z, in the x-y plane).
* :class:`HeightField`: a regular grid of heights, interpolated bilinearly,
  which craters under an intruding body and piles the displaced volume into
  a berm around it (:meth:`HeightField.update`, a documented mass-conserving
  rule).

The compiled force kernels (:mod:`terradyn.evaluator`) read every surface
through :func:`kernel_terrain` and :func:`terrain_height`: one
implementation of the height of a point, shared with ``height_at``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from terradyn.checks import positive
from terradyn.jit import compiled
from terradyn.memory import check_size

__all__ = [
    "FlatSurface",
    "HeightField",
    "PlaneSurface",
    "as_surface",
    "is_level",
    "kernel_terrain",
    "level_height",
    "posed_corners",
    "terrain_height",
]

# layout of the terrain parameters read by the kernels (kernel_terrain): height gradient
# (0, 1) [-], grid origin (2, 3) [m], grid spacing (4, 5) [m], corner-reach scale (6) [-],
# inverse grid spacing (7, 8) [1/m], highest grid height (9) [m] (+inf for a plane)


# ----------------------------------------------------------------------------------------
# the height of a point: one compiled implementation
# ----------------------------------------------------------------------------------------


@compiled
def terrain_height(x, y, height, terrain, grid):
    """Surface height [m] above the horizontal point ``(x, y)`` [m].

    ``height + terrain[0] x + terrain[1] y``, plus the bilinear
    interpolation of ``grid`` (shape (ny, nx); ``grid[j, i]`` is the height
    at ``(terrain[2] + i terrain[4], terrain[3] + j terrain[5])``) unless it
    is None (a plane).  Outside the grid the height is that of its nearest
    edge (constant extension).  A non-finite coordinate gives NaN.
    """
    h = height + terrain[0] * x + terrain[1] * y
    if grid is None:  # a plane: numba compiles this branch alone for grid None
        return h
    ny, nx = grid.shape[0], grid.shape[1]
    u = (x - terrain[2]) * terrain[7]
    v = (y - terrain[3]) * terrain[8]
    if (u != u) | (v != v):
        return np.nan
    u = min(max(u, 0.0), nx - 1.0)
    v = min(max(v, 0.0), ny - 1.0)
    i = min(int(u), nx - 2)
    j = min(int(v), ny - 2)
    fu, fv = u - i, v - j
    low = (1.0 - fu) * grid[j, i] + fu * grid[j, i + 1]
    high = (1.0 - fu) * grid[j + 1, i] + fu * grid[j + 1, i + 1]
    return h + ((1.0 - fv) * low + fv * high)


@compiled
def _heights_at(xs, ys, height, terrain, grid, out):
    """:func:`terrain_height` at each point of the flat arrays ``xs``, ``ys``."""
    for k in range(xs.shape[0]):
        out[k] = terrain_height(xs[k], ys[k], height, terrain, grid)


@compiled
def _underside(corners, terrain, out):
    """Lowest height of the triangles of ``corners`` (m, p, 3), p = 3 or 4
    (quads split along 0-2), above each grid node, into ``out`` (ny, nx)
    (which holds +inf where nothing is above).  Triangles seen edge-on from
    above are skipped (a closed body's other faces cover their nodes)."""
    ny, nx = out.shape[0], out.shape[1]
    x0, y0, dx, dy = terrain[2], terrain[3], terrain[4], terrain[5]
    p = corners.shape[1]
    for e in range(corners.shape[0]):
        for t in range(p - 2):
            a, b, c = corners[e, 0], corners[e, t + 1], corners[e, t + 2]
            ex1, ey1 = b[0] - a[0], b[1] - a[1]
            ex2, ey2 = c[0] - a[0], c[1] - a[1]
            det = ex1 * ey2 - ex2 * ey1
            scale = (abs(ex1) + abs(ex2) + abs(ey1) + abs(ey2)) ** 2
            if abs(det) <= 1e-12 * scale or scale == 0.0:
                continue
            xmin, xmax = min(a[0], b[0], c[0]), max(a[0], b[0], c[0])
            ymin, ymax = min(a[1], b[1], c[1]), max(a[1], b[1], c[1])
            i0 = max(0, math.ceil((xmin - x0) / dx))
            i1 = min(nx - 1, math.floor((xmax - x0) / dx))
            j0 = max(0, math.ceil((ymin - y0) / dy))
            j1 = min(ny - 1, math.floor((ymax - y0) / dy))
            for j in range(j0, j1 + 1):
                py = y0 + j * dy - a[1]
                for i in range(i0, i1 + 1):
                    px = x0 + i * dx - a[0]
                    s = (px * ey2 - ex2 * py) / det
                    r = (ex1 * py - px * ey1) / det
                    if (s < -1e-12) | (r < -1e-12) | (s + r > 1.0 + 1e-12):
                        continue
                    z = a[2] + s * (b[2] - a[2]) + r * (c[2] - a[2])
                    if z < out[j, i]:
                        out[j, i] = z


@compiled
def _relax_sweeps(soil, free, dx, dy, rise, tolerance, iterations, window):
    """Gauss-Seidel sweeps of the angle-of-repose rule over ``soil`` (ny, nx), in
    place: each pair of ``free`` neighbours (along x, y and both diagonals)
    whose height difference exceeds ``rise`` times their distance by more than
    ``tolerance`` [m] gets its excess halved onto each node (the pair is then
    exactly at the angle; the volume moved stays in the pair).  Alternate
    sweeps run backwards (no drift along the sweep direction).  Only the
    ``window`` (j0, j1, i0, i1, inclusive) of nodes that changed is swept,
    then the nodes moved by the last sweep and their neighbours (a pair can
    only turn steep where a node moved).  Returns the sweeps done
    (``iterations`` when it did not settle)."""
    ny, nx = soil.shape[0], soil.shape[1]
    diagonal = math.sqrt(dx * dx + dy * dy)
    j0, j1 = max(window[0] - 1, 0), min(window[1] + 1, ny - 1)
    i0, i1 = max(window[2] - 1, 0), min(window[3] + 1, nx - 1)
    for sweep in range(iterations):
        moved = False
        mj0, mj1, mi0, mi1 = ny, -1, nx, -1
        backwards = sweep % 2 == 1
        for jj in range(j1 - j0 + 1):
            j = j1 - jj if backwards else j0 + jj
            for ii in range(i1 - i0 + 1):
                i = i1 - ii if backwards else i0 + ii
                if not free[j, i]:
                    continue
                for k in range(4):
                    if k == 0:
                        q, p, distance = j, i + 1, dx
                    elif k == 1:
                        q, p, distance = j + 1, i, dy
                    elif k == 2:
                        q, p, distance = j + 1, i + 1, diagonal
                    else:
                        q, p, distance = j + 1, i - 1, diagonal
                    if q >= ny or p < 0 or p >= nx or not free[q, p]:
                        continue
                    difference = soil[q, p] - soil[j, i]
                    excess = abs(difference) - rise * distance
                    if excess > tolerance:
                        transfer = 0.5 * excess if difference > 0.0 else -0.5 * excess
                        soil[q, p] -= transfer
                        soil[j, i] += transfer
                        moved = True
                        mj0, mj1 = min(mj0, j), max(mj1, q)
                        mi0, mi1 = min(mi0, i, p), max(mi1, i, p)
        if not moved:
            return sweep
        j0, j1 = max(mj0 - 1, 0), min(mj1 + 1, ny - 1)
        i0, i1 = max(mi0 - 1, 0), min(mi1 + 1, nx - 1)
    return iterations


def _evaluate(surface, horizontal):
    """Heights [m] of a kernel-described surface at horizontal points (..., 1 or 2)."""
    horizontal = np.asarray(horizontal, dtype=float)
    shape = horizontal.shape[:-1]
    xs = np.ascontiguousarray(horizontal[..., 0], dtype=float).reshape(-1)
    if horizontal.shape[-1] >= 2:
        ys = np.ascontiguousarray(horizontal[..., 1], dtype=float).reshape(-1)
    else:  # 2D points (x, z): the section y = 0
        ys = np.zeros_like(xs)
    height, terrain, grid = kernel_terrain(surface)
    out = np.empty(xs.shape[0])
    _heights_at(xs, ys, height, terrain, grid, out)
    return out.reshape(shape)


def _normals_from_gradient(gx, gy):
    """Unit upward normals from height gradients ``dh/dx``, ``dh/dy`` [-]."""
    gx, gy = np.broadcast_arrays(np.asarray(gx, dtype=float), np.asarray(gy, dtype=float))
    normal = np.stack([-gx, -gy, np.ones_like(gx)], axis=-1)
    return normal / np.linalg.norm(normal, axis=-1, keepdims=True)


# ----------------------------------------------------------------------------------------
# level and plane surfaces
# ----------------------------------------------------------------------------------------


@dataclass(frozen=True)
class FlatSurface:
    """A level free surface at ``height`` [m] (default 0).

    Examples
    --------
    >>> surface = FlatSurface(height=0.1)
    >>> surface.depth([[0.0, 0.05], [1.0, 0.2]]).tolist()      # (x, z) points [m]
    [0.05, -0.1]
    """

    height: float = 0.0

    def __post_init__(self):
        height = float(self.height)
        if not np.isfinite(height):
            raise ValueError(f"height: expected a finite surface height [m], got {self.height!r}")
        object.__setattr__(self, "height", height)

    def height_at(self, horizontal):
        """Surface height [m] above the points' horizontal coordinates.

        Parameters
        ----------
        horizontal : array_like, shape (..., d - 1)
            ``x`` (2D) or ``(x, y)`` (3D) [m].

        Returns
        -------
        numpy.ndarray, shape (...)
        """
        horizontal = np.asarray(horizontal, dtype=float)
        return np.full(horizontal.shape[:-1], self.height)

    def depth(self, points):
        """Signed depth of points below the surface [m] (negative above).

        Parameters
        ----------
        points : array_like, shape (..., d)
            Points with the vertical coordinate last [m].

        Returns
        -------
        numpy.ndarray, shape (...)
        """
        points = np.asarray(points, dtype=float)
        return self.height - points[..., -1]

    def normal(self, horizontal):
        """Unit upward normal [-] at horizontal points (..., 2): ``(0, 0, 1)``."""
        horizontal = np.asarray(horizontal, dtype=float)
        return np.broadcast_to(np.array([0.0, 0.0, 1.0]), (*horizontal.shape[:-1], 3)).copy()


@dataclass(frozen=True)
class PlaneSurface:
    """A sloping plane free surface.

    Parameters
    ----------
    height : float
        Height of the plane above the horizontal origin ``(0, 0)`` [m].
    slope : float
        Angle between the plane and the horizontal [rad], ``0 <= slope < pi/2``.
    downhill_azimuth : float
        Direction in which the plane descends [rad]: the angle of the
        horizontal downhill unit vector ``(cos a, sin a)`` from +x,
        counter-clockwise about +z.

    Notes
    -----
    ``height_at(x, y) = height - tan(slope) (x cos a + y sin a)``; the
    upward normal is ``(sin(slope) cos a, sin(slope) sin a, cos(slope))``.
    2D points ``(x, z)`` see the section ``y = 0``.  Depths are vertical
    (module notes).

    Examples
    --------
    >>> plane = PlaneSurface(slope=np.radians(45.0))     # downhill towards +x
    >>> plane.height_at([[1.0, 5.0]]).round(12).tolist()
    [-1.0]
    >>> plane.normal([[0.0, 0.0]]).round(6).tolist()
    [[0.707107, 0.0, 0.707107]]
    """

    height: float = 0.0
    slope: float = 0.0
    downhill_azimuth: float = 0.0

    def __post_init__(self):
        for name in ("height", "slope", "downhill_azimuth"):
            value = float(getattr(self, name))
            if not math.isfinite(value):
                unit = "[m]" if name == "height" else "[rad]"
                raise ValueError(f"{name}: expected a finite number {unit}, got {value!r}")
            object.__setattr__(self, name, value)
        if not 0.0 <= self.slope < 0.5 * math.pi:
            raise ValueError(
                f"slope: expected an angle in [0, pi/2) [rad], got {self.slope!r} "
                f"({math.degrees(self.slope):.6g} deg)"
            )

    @property
    def gradient(self):
        """``(dh/dx, dh/dy)`` [-] of the plane."""
        rise = -math.tan(self.slope)
        return rise * math.cos(self.downhill_azimuth), rise * math.sin(self.downhill_azimuth)

    def height_at(self, horizontal):
        """Surface height [m] above horizontal points (..., 2) (or (..., 1), 2D)."""
        horizontal = np.asarray(horizontal, dtype=float)
        gx, gy = self.gradient
        height = self.height + gx * horizontal[..., 0]
        if horizontal.shape[-1] >= 2:
            height = height + gy * horizontal[..., 1]
        return height

    def depth(self, points):
        """Signed vertical depth of points below the plane [m] (negative above)."""
        points = np.asarray(points, dtype=float)
        return self.height_at(points[..., :-1]) - points[..., -1]

    def normal(self, horizontal):
        """Unit upward normal [-] at horizontal points (..., 2), shape (..., 3)."""
        horizontal = np.asarray(horizontal, dtype=float)
        gx, gy = self.gradient
        return _normals_from_gradient(
            np.full(horizontal.shape[:-1], gx), np.full(horizontal.shape[:-1], gy)
        )


# ----------------------------------------------------------------------------------------
# the heightfield
# ----------------------------------------------------------------------------------------

#: sweeps of the angle-of-repose relaxation per :meth:`HeightField.update`
RELAX_ITERATIONS = 2000
#: a slope counts as steeper than the repose angle beyond this fraction of its rise [-]
RELAX_TOLERANCE = 1e-6


def _pair(value, name, unit):
    """Two floats from one number or a pair, or ValueError naming ``name``."""
    try:
        values = np.broadcast_to(np.asarray(value, dtype=float), (2,))
    except (TypeError, ValueError):
        raise ValueError(f"{name}: expected one number or two {unit}, got {value!r}") from None
    return tuple(float(v) for v in values)


class HeightField:
    """A free surface on a regular grid that craters and piles up.

    Parameters
    ----------
    heights : array_like, shape (ny, nx)
        Surface heights at the grid nodes [m]: ``heights[j, i]`` is at
        ``(x, y) = (origin[0] + i spacing[0], origin[1] + j spacing[1])``
        (rows along y, columns along x).  At least 2 x 2 nodes, all finite.
    spacing : float or (float, float)
        Node spacing ``(dx, dy)`` [m] (one number for both).
    origin : (float, float)
        Position of node ``[0, 0]`` [m] (default ``(0, 0)``).
    berm_width : float, optional
        Width of the band around a crater that receives the displaced
        volume [m]; default: the equivalent radius ``sqrt(A / pi)`` of the
        footprint of each update, at least two node spacings.
    repose_angle : float, optional
        Angle of repose [rad] (e.g. ``material.repose_angle``): after each
        update, soil slides down any slope steeper than it between free
        nodes (class notes).  None (default): no sliding.
    release_gap : float
        A node stays under a body (holding its contact height) while the
        body's underside is at most this far above the soil [m] (default 0:
        released as soon as the body lifts), so that a pad rebounding by
        less than the gap keeps the depth of the bed it met.
    memory_budget_gb : float, optional
        The grid's working memory (about 6 arrays of the grid) is checked
        against this budget (:mod:`terradyn.memory`; default the
        environment's).

    Notes
    -----
    **Heights between nodes**: bilinear interpolation; outside the grid the
    nearest edge's height (constant extension).

    **Two surfaces.**  ``heights`` is the *soil* surface, the one whose
    volume is conserved.  Depths (``height_at``, ``depth`` and the force
    kernels) are measured from the *contact* surface ``contact_heights``:
    the soil surface, except at the nodes under a body that occupies them,
    which keep the height they had when the body entered them.  RFT depth
    is the overburden beside an element, not the soil under it (which is
    the body itself): a pad pressed into its own crater keeps the depth of
    the undisturbed bed around it; once it leaves, the crater is seen.

    **The displacement rule** (:meth:`update`): at each node where a body's
    underside is at or below the soil surface the soil surface is lowered to
    the underside (a crater; the hole stays open above the body, no backfill),
    and the body's displaced volume ``sum((soil - underside) dx dy)`` is
    deposited on the nodes under no body within ``berm_width`` of its footprint,
    weighted ``1 - (d - s) / berm_width`` (``d`` the distance to the nearest
    footprint node, ``s`` the smallest spacing: 1 on the first ring).  The
    node-sum volume ``sum(heights) dx dy`` (:meth:`volume`) is conserved to
    rounding; an incompressible bed (no compaction, docs/terrain.md).  With a
    ``repose_angle``, the nodes under no body then relax: each pair of
    neighbours (along x, y and the cell diagonals) steeper than the angle
    moves half its excess height difference downhill, so that the pair is at
    the angle, node after node (Gauss-Seidel sweeps) until no pair is steeper
    (at most :data:`RELAX_ITERATIONS` sweeps per update; the next update
    continues), each move conserving volume.

    **When to update**: the surface changes only at *accepted* steps.  An
    adaptive integrator (``solve_ivp``) evaluates trial states that it may
    reject; an update inside the right-hand side would deposit berms for
    states that never happened (and make the right-hand side depend on the
    call history).  So the force evaluation only reads the surface, and the
    integrator calls :meth:`update` once after each accepted step (a
    fixed-step integrator, or the event loop between solver calls).

    Evaluators built on a heightfield (:class:`terradyn.evaluator.Evaluator`)
    share its arrays and see every update.

    Examples
    --------
    >>> field = HeightField(np.zeros((3, 4)), spacing=0.5)
    >>> field.extent
    (0.0, 1.5, 0.0, 1.0)
    >>> float(field.height_at([0.25, 0.5]))
    0.0
    """

    def __init__(self, heights, *, spacing, origin=(0.0, 0.0), berm_width=None,
                 repose_angle=None, release_gap=0.0, memory_budget_gb=None):  # fmt: skip
        shape = np.shape(heights)
        if len(shape) != 2 or shape[0] < 2 or shape[1] < 2:
            raise ValueError(
                f"heights: expected a grid of shape (ny, nx) with at least 2 x 2 nodes, "
                f"got shape {shape}"
            )
        check_size(
            6 * 8.0 * shape[0] * shape[1], name="heights",
            what=f"a {shape[0]} x {shape[1]} heightfield", budget_gb=memory_budget_gb,
        )  # fmt: skip
        try:
            soil = np.array(heights, dtype=float)
        except (TypeError, ValueError):
            raise ValueError("heights: expected numbers [m]") from None
        bad = ~np.isfinite(soil)
        if bad.any():
            j, i = np.argwhere(bad)[0]
            raise ValueError(
                f"heights: {int(bad.sum())} cells are not finite (NaN or inf), the first at "
                f"row {j}, column {i}; fill or crop them"
            )
        dx, dy = _pair(spacing, "spacing", "[m]")
        dx, dy = positive(dx, "spacing", unit="m"), positive(dy, "spacing", unit="m")
        x0, y0 = _pair(origin, "origin", "[m]")
        if not (math.isfinite(x0) and math.isfinite(y0)):
            raise ValueError(f"origin: expected finite numbers [m], got {origin!r}")
        self.release_gap = positive(release_gap, "release_gap", unit="m", allow_zero=True)
        self.repose_angle = None
        if repose_angle is not None:
            angle = positive(repose_angle, "repose_angle", unit="rad")
            if not angle < 0.5 * math.pi:
                raise ValueError(f"repose_angle: expected an angle in (0, pi/2) [rad], got {angle}")
            self.repose_angle = angle
        self.berm_width = None if berm_width is None else positive(
            berm_width, "berm_width", unit="m"
        )
        self.origin = (x0, y0)
        self.spacing = (dx, dy)
        self._soil = soil
        self._contact = soil.copy()
        self._occupied = np.zeros(soil.shape, dtype=bool)
        self._terrain = np.array([0.0, 0.0, x0, y0, dx, dy, 1.0, 1.0 / dx, 1.0 / dy, 0.0])
        self._rescale()

    # -- grid --------------------------------------------------------------------------

    @property
    def shape(self):
        """``(ny, nx)`` nodes."""
        return self._soil.shape

    @property
    def extent(self):
        """``(xmin, xmax, ymin, ymax)`` of the nodes [m]."""
        (x0, y0), (dx, dy), (ny, nx) = self.origin, self.spacing, self.shape
        return (x0, x0 + (nx - 1) * dx, y0, y0 + (ny - 1) * dy)

    @property
    def heights(self):
        """The soil surface at the nodes [m] (a read-only view)."""
        view = self._soil.view()
        view.setflags(write=False)
        return view

    @property
    def contact_heights(self):
        """The contact surface depths are measured from [m] (read-only; class notes)."""
        view = self._contact.view()
        view.setflags(write=False)
        return view

    @property
    def occupied(self):
        """Nodes under a body at the last :meth:`update` (read-only bool array)."""
        view = self._occupied.view()
        view.setflags(write=False)
        return view

    def max_slope(self):
        """Steepest slope of the contact surface between neighbouring nodes [rad]
        (along x, y or a cell diagonal)."""
        grid, (dx, dy) = self._contact, self.spacing
        steepest = max(
            np.max(np.abs(np.diff(grid, axis=1))) / dx,
            np.max(np.abs(np.diff(grid, axis=0))) / dy,
            np.max(np.abs(grid[1:, 1:] - grid[:-1, :-1])) / math.hypot(dx, dy),
            np.max(np.abs(grid[1:, :-1] - grid[:-1, 1:])) / math.hypot(dx, dy),
        )
        return math.atan(steepest)

    def nodes(self):
        """Node coordinates ``(x (nx,), y (ny,))`` [m]."""
        (x0, y0), (dx, dy), (ny, nx) = self.origin, self.spacing, self.shape
        return x0 + dx * np.arange(nx), y0 + dy * np.arange(ny)

    def volume(self, reference=0.0):
        """Node-sum volume above ``reference`` [m^3]: ``sum(heights - reference) dx dy``."""
        return float(np.sum(self._soil - reference) * self.spacing[0] * self.spacing[1])

    def copy(self):
        """An independent copy (its own arrays, the same settings and state)."""
        other = HeightField.__new__(HeightField)
        other.berm_width, other.origin, other.spacing = self.berm_width, self.origin, self.spacing
        other.repose_angle, other.release_gap = self.repose_angle, self.release_gap
        other._soil, other._contact = self._soil.copy(), self._contact.copy()
        other._occupied, other._terrain = self._occupied.copy(), self._terrain.copy()
        return other

    def __repr__(self):
        ny, nx = self.shape
        return (
            f"HeightField({ny} x {nx} nodes, spacing={self.spacing} m, origin={self.origin} m, "
            f"heights {self._soil.min():.4g}..{self._soil.max():.4g} m)"
        )

    def _rescale(self):
        """The kernels' corner-reach scale ``sqrt(1 + Lx^2 + Ly^2)`` from the
        contact surface's largest node-to-node gradients (a Lipschitz bound of
        the bilinear surface: any corner of an element whose centre is deeper
        than its scaled reach is under the surface)."""
        grid, (dx, dy) = self._contact, self.spacing
        lx = np.max(np.abs(np.diff(grid, axis=1))) / dx
        ly = np.max(np.abs(np.diff(grid, axis=0))) / dy
        self._terrain[6] = math.sqrt(1.0 + lx * lx + ly * ly) * (1.0 + 1e-12)
        self._terrain[9] = grid.max()

    # -- the surface methods -----------------------------------------------------------

    def height_at(self, horizontal):
        """Contact-surface height [m] above horizontal points (..., 2) (class notes)."""
        return _evaluate(self, horizontal)

    def depth(self, points):
        """Signed vertical depth of points (..., 3) below the contact surface [m]."""
        points = np.asarray(points, dtype=float)
        return self.height_at(points[..., :-1]) - points[..., -1]

    def normal(self, horizontal):
        """Unit upward normal [-] of the contact surface at horizontal points (..., 2),
        from central differences over half a spacing."""
        horizontal = np.asarray(horizontal, dtype=float)
        hx, hy = 0.5 * self.spacing[0], 0.5 * self.spacing[1]
        ex, ey = np.array([hx, 0.0]), np.array([0.0, hy])
        gx = (self.height_at(horizontal + ex) - self.height_at(horizontal - ex)) / (2 * hx)
        gy = (self.height_at(horizontal + ey) - self.height_at(horizontal - ey)) / (2 * hy)
        return _normals_from_gradient(gx, gy)

    # -- the displacement rule -----------------------------------------------------------

    def underside(self, corners):
        """Lowest height [m] of a body above each node (+inf where none).

        Parameters
        ----------
        corners : array_like, shape (m, p, 3)
            World-frame corners of the body's faces, p = 3 (triangles) or 4
            (quads), e.g. ``Elements.corners`` turned and moved to the pose.

        Returns
        -------
        numpy.ndarray, shape (ny, nx)
        """
        corners = np.ascontiguousarray(corners, dtype=float)
        if corners.ndim != 3 or corners.shape[1] not in (3, 4) or corners.shape[2] != 3:
            raise ValueError(
                f"corners: expected world-frame face corners of shape (m, 3 or 4, 3) [m], "
                f"got {corners.shape}"
            )
        if not np.isfinite(corners).all():
            raise ValueError("corners: expected finite coordinates [m]")
        out = np.full(self.shape, np.inf)
        _underside(corners, self._terrain, out)
        return out

    def update(self, *bodies):
        """Crater under the bodies and deposit their displaced volume (class notes).

        Call once per *accepted* step (class notes), with **every** body in
        the bed at the step's pose, in one call: a node under none of the
        bodies given is released (its crater becomes visible), so updating
        the pads of a lander one call each would release the others.

        Parameters
        ----------
        *bodies : array_like
            Each body's world-frame face corners, shape (m, p, 3) (see
            :meth:`underside`), or an (ny, nx) array of its underside
            heights [m] (+inf where it is not).

        Returns
        -------
        float
            The volume displaced into the berms at this update [m^3].

        Raises
        ------
        ValueError
            Bad corners, or a footprint that leaves no node for its berm.
        """
        bottoms = []
        for corners in bodies:
            bottom = np.asarray(corners, dtype=float)
            if bottom.shape != self.shape:
                bottom = self.underside(corners)
            elif np.isnan(bottom).any():
                raise ValueError("corners: underside heights must not be NaN")
            bottoms.append(bottom)
        soil, contact = self._soil, self._contact
        under = [bottom <= soil + self.release_gap for bottom in bottoms]
        occupied = np.zeros(self.shape, dtype=bool)
        for mask in under:
            occupied |= mask
        entering = occupied & ~self._occupied
        entry = soil[entering]  # the height each body met there
        before = soil.copy() if self.repose_angle is not None else None
        cell = self.spacing[0] * self.spacing[1]
        displaced = 0.0
        for bottom, mask in zip(bottoms, under, strict=True):  # each body its own berm
            excess = np.where(mask, np.maximum(soil - bottom, 0.0), 0.0)
            volume = float(np.sum(excess) * cell)
            if volume > 0.0:
                weights = self._berm_weights(mask, occupied)
                soil -= excess
                soil += (volume / cell) * weights
                displaced += volume
        free = ~occupied
        if self.repose_angle is not None:  # from the nodes that changed or were released
            self._relax(free, (soil != before) | (self._occupied & free))
        contact[free] = soil[free]
        contact[entering] = entry
        self._occupied[...] = occupied
        self._rescale()
        return displaced

    def _relax(self, free, changed, iterations=RELAX_ITERATIONS):
        """Slide soil down every slope steeper than the repose angle between
        neighbouring free nodes, from the ``changed`` nodes on (class notes;
        :func:`_relax_sweeps`)."""
        rows, columns = np.nonzero(changed)
        if rows.size == 0:
            return
        dx, dy = self.spacing
        rise = math.tan(self.repose_angle)
        window = np.array([rows.min(), rows.max(), columns.min(), columns.max()])
        _relax_sweeps(
            self._soil, free, dx, dy, rise, RELAX_TOLERANCE * rise * min(dx, dy), iterations,
            window,
        )  # fmt: skip

    def _berm_weights(self, footprint, occupied):
        """Weights (ny, nx) summing to 1 over the berm band of one body's
        ``footprint``, on nodes under no body (``occupied``: all of them)."""
        from scipy import ndimage  # only when a body is in the bed

        dx, dy = self.spacing
        distance = ndimage.distance_transform_edt(~footprint, sampling=(dy, dx))
        step = min(dx, dy)
        width = self.berm_width
        if width is None:
            width = max(math.sqrt(np.count_nonzero(footprint) * dx * dy / math.pi), 2.0 * step)
        weights = np.where(
            (~occupied) & (distance <= width + 1e-12 * step),
            1.0 - (distance - step) / width, 0.0,
        )  # fmt: skip
        weights = np.clip(weights, 0.0, None)
        total = weights.sum()
        if not total > 0.0:
            raise ValueError(
                "corners: the body covers the whole heightfield; no node is left for the berm "
                "(use a larger grid)"
            )
        return weights / total


def posed_corners(body, position, orientation=None):
    """World-frame face corners of a body at a pose, for :meth:`HeightField.update`.

    Parameters
    ----------
    body : Elements
        A 3D body with ``corners`` (m, p, 3) in its own frame.
    position : array_like, shape (3,)
        Its frame's origin in the world [m].
    orientation : array_like, shape (3, 3), optional
        Rotation matrix body -> world (or anything with ``as_matrix()``);
        default none.

    Returns
    -------
    numpy.ndarray, shape (m, p, 3)
    """
    corners = getattr(body, "corners", None)
    if corners is None or np.ndim(corners) != 3 or np.shape(corners)[-1] != 3:
        raise ValueError("body: expected a 3D body with face corners (m, p, 3)")
    corners = np.asarray(corners, dtype=float)
    if orientation is not None:
        if hasattr(orientation, "as_matrix"):
            orientation = orientation.as_matrix()
        corners = corners @ np.asarray(orientation, dtype=float).T
    return corners + np.asarray(position, dtype=float)


# ----------------------------------------------------------------------------------------
# surface values
# ----------------------------------------------------------------------------------------


def as_surface(surface):
    """A surface value from a surface, a height [m] or None (the plane z = 0).

    Raises
    ------
    TypeError
        For anything else (the message names the argument).
    """
    if surface is None:
        return FlatSurface()
    if hasattr(surface, "depth") and hasattr(surface, "height_at"):
        return surface
    if isinstance(surface, int | float | np.floating | np.integer):
        if not np.isfinite(surface):
            raise ValueError(f"surface: expected a finite height [m], got {surface!r}")
        return FlatSurface(float(surface))
    raise TypeError(
        f"surface: expected a surface value (e.g. terradyn.surface.FlatSurface) or a height [m], "
        f"got {type(surface).__name__}"
    )


def is_level(surface):
    """True for a level surface (a FlatSurface, a height, None, or a plane of slope 0)."""
    surface = as_surface(surface)
    return isinstance(surface, FlatSurface) or (
        isinstance(surface, PlaneSurface) and surface.slope == 0.0
    )


def level_height(surface):
    """Height [m] of a level surface, the one number the level-only paths need.

    Parameters
    ----------
    surface : FlatSurface, float or None
        Anything :func:`as_surface` accepts (a plane of slope 0 is level).

    Raises
    ------
    ValueError
        For a surface that is not level (the binned paths take depths
        below one height; slopes and heightfields need per-element depths).

    Examples
    --------
    >>> level_height(0.02), level_height(None), level_height(FlatSurface(height=-0.1))
    (0.02, 0.0, -0.1)
    """
    surface = as_surface(surface)
    if not is_level(surface):
        raise ValueError(
            f"surface: this path takes a level surface (terradyn.surface.FlatSurface) "
            f"or a height [m], got {type(surface).__name__}"
        )
    return surface.height


def kernel_terrain(surface):
    """The description of a surface the compiled kernels read.

    A level surface is described as a plane of gradient 0 (so that the
    kernels compile once for both, :mod:`terradyn.jit`; they take their
    one-height branch when told it is level, :func:`is_level`); a
    heightfield adds its grid (a second machine code: the plane's is 1.7
    times faster without the grid branch, measured in
    ``benchmarks/bench_evaluator.py``).

    Returns
    -------
    height : float
        Height at the horizontal origin [m] (of the plane part).
    terrain : numpy.ndarray, shape (10,)
        Height gradient ``(dh/dx, dh/dy)`` [-], grid origin (2) [m], grid
        spacing (2) [m], corner-reach scale [-], inverse spacing (2) [1/m],
        highest grid height [m] (+inf without a grid; see
        :func:`terrain_height`).
    grid : numpy.ndarray, shape (ny, nx), or None
        The heightfield's contact heights [m] (shared, not copied: the
        kernels see its updates); None for a plane or level surface.

    Raises
    ------
    TypeError
        A surface value the kernels do not know.
    """
    surface = as_surface(surface)
    if isinstance(surface, FlatSurface) or is_level(surface):
        return surface.height, _plane_terrain(0.0, 0.0), None
    if isinstance(surface, PlaneSurface):
        gx, gy = surface.gradient
        return surface.height, _plane_terrain(gx, gy), None
    if isinstance(surface, HeightField):
        return 0.0, surface._terrain, surface._contact
    raise TypeError(
        f"surface: the force kernels take a FlatSurface, PlaneSurface or HeightField, "
        f"got {type(surface).__name__}"
    )


def _plane_terrain(gx, gy):
    """The terrain parameters of a plane of gradient ``(gx, gy)`` [-]."""
    scale = math.sqrt(1.0 + gx * gx + gy * gy) * (1.0 + 1e-12)
    return np.array([gx, gy, 0.0, 0.0, 1.0, 1.0, scale, 1.0, 1.0, np.inf])
