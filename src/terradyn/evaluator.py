"""A pre-built force evaluator for everything that steps (time integrators,
controllers, many parallel environments).

:class:`Evaluator` is built once from a body and a material: the body arrays
are packed into one contiguous table and the law's coefficients, the
cohesive depth and the inertial coefficient are resolved at construction.
Each call then evaluates force and moment for one pose and velocity
(:meth:`Evaluator.evaluate`) or for a batch of poses
(:meth:`Evaluator.evaluate_batch`) with one call into a compiled kernel
(:mod:`terradyn.jit`) and no per-call allocation of body arrays and no scipy
object on the path.

Physics: the rules of the core, to rounding.

* 3D, the 3D-RFT law (:class:`~terradyn.laws.RFT3DLaw`): one compiled
  per-element kernel (:func:`_rft3d_pose`), the only one in terradyn: it also
  serves the steps of :func:`terradyn.simulate` (a motion's steps are a
  batch of poses; it then records the leading set, the submerged area and,
  when asked, the stresses).  A face of a
  closed body leads when ``n . v > WALL_TOLERANCE |v|``, an open shell
  meets the medium with the side facing its motion (an edge-on element,
  ``|n . v| <= WALL_TOLERANCE |v|``, with the mean of its two sides), depth is ``surface_height
  - z`` (the depth of :class:`terradyn.surface.FlatSurface`), each face
  carries its submerged part (:mod:`terradyn.clipping`: the closed forms
  on the depths of its corners, evaluated only for faces whose centre is
  within their corners' reach of the surface; the centroid's depth for a
  face wholly under), a cohesive offset acts as the extra depth
  ``cohesion / vertical_scale`` on the submerged part, and with
  ``inertia=True`` the dynamic-RFT term ``-lambda rho (n . v)^2 n`` is added
  (parameters from :func:`terradyn.medium.medium_parameters`).  The kernel
  makes three passes over the elements: the element rules, listing the
  elements that carry stress in a work table (:data:`_WORK_ROWS`); the law
  on that list in one loop (:func:`terradyn.laws.rft3d_kernel.rft3d_stress_loop`,
  vectorised; an edge-on element lists both its sides); then depth,
  inertia and the sums in the order of the elements, so the force is summed
  in the same order as by one pass (the same numbers without the friction
  cap; ``benchmarks/bench_evaluator.py``, 1,920-face sphere, the one-pass kernel
  and this one run one after the other: ``evaluate`` 64.3 -> 41.3 us, per pose
  of a batch of 1,000 55.5 -> 32.3 us).
* 3D, a 2D Fourier law through the Treers projection
  (:class:`~terradyn.laws.ProjectedLaw` of a
  :class:`~terradyn.laws.fourier.FourierLaw`, bare or in a Material, exact
  types: every preset and fitted law): the same kernel, the law being
  :func:`_projected_stress` per element (any term set, through the
  trig-free harmonic sum :func:`~terradyn.laws.fourier_kernel.fourier_alpha`);
  its own compiled entries (``_projected_*``: single, batch, their level
  variants, steps), compiled only when such a law is used; 3D-RFT's
  compiled code is unchanged (the law is a compile-time branch, as the
  surface's).
* 3D, any other law: the same element rules, compiled,
  then the law's NumPy ``stress_per_depth`` on the leading submerged subset.
* 2D: :func:`terradyn.forces.element_stresses` and
  :func:`terradyn.forces.resultants`: a first-order Fourier law is evaluated
  in one compiled loop (:func:`terradyn.conventions.frame_2d`,
  :func:`terradyn.laws.fourier.first_order_alpha`), any other law through
  :func:`~terradyn.forces.element_stresses` itself.
* No shadowing: the quasi-static leading set is used (as
  ``simulate(..., shadowing=False)``).  No Froude-number warning either: the
  hot path issues none.
* NaN in, NaN out: a pose with a non-finite entry gives NaN force and moment.

Rest rule: an element with ``|v| = 0`` carries exactly 0; the optional
``rest_speed`` ramp is documented once, in docs/threed.md ("The rest rule").

Surfaces: depth is ``height_at(x, y) - z`` of the free surface
(:mod:`terradyn.surface`).  A level surface takes the branch of one height
per pose (as fast as before sloped surfaces existed); a plane or heightfield
evaluates the height above each element centre and, for the faces that
cross the surface, above each corner, in the same kernel
(:func:`terradyn.surface.terrain_height`; the clipping is exact on a plane,
where depth is affine over a face, and linear in the corner depths on a
heightfield).  The cost is measured in ``benchmarks/bench_evaluator.py``.

Batches: ``evaluate_batch`` takes B poses of one body (or of B bodies of a
batched body, pose ``k`` moving body ``k``), optionally with one surface
height per pose (many environments); the cost per pose is that of one
``evaluate`` without the call overhead.  The kernels run in the calling
thread (they release the GIL, so threads can share the work).
"""

from __future__ import annotations

import math

import numpy as np

from terradyn.clipping import clip_element, corner_reach, quad_shares
from terradyn.conventions import VERTICAL_TOLERANCE, WALL_TOLERANCE, frame_2d
from terradyn.forces import _first_order_table, cohesive_depth, element_stresses
from terradyn.jit import compiled
from terradyn.laws.fourier import FourierLaw, first_order_alpha
from terradyn.laws.fourier_kernel import fourier_alpha
from terradyn.laws.projection import ProjectedLaw
from terradyn.laws.rft3d import RFT3DLaw
from terradyn.laws.rft3d_kernel import rft3d_stress_loop
from terradyn.material import Material
from terradyn.medium import medium_parameters
from terradyn.surface import as_surface, is_level, kernel_terrain, terrain_height

__all__ = ["Evaluator"]

#: rows of the work table of :func:`_rft3d_pose`, one column per element that carries
#: stress: facing normal (0..2), unit velocity (3..5), effective depth (6), inertial push
#: (7), area (8), offset from the moment point (9..11), edge-on (12: 1.0 when the next
#: column holds the element's other side, whose rows 0..5 only are used), element index (13)
_WORK_ROWS = 14

#: square of the 3D leading tolerance (the comparison is done on squares)
_TOLERANCE2 = WALL_TOLERANCE * WALL_TOLERANCE

# columns of the packed 3D body table: centre (0..2), normal (3..5), area (6), corner
# reach (7), corner count (8), quad share (9), corners (10..21: up to 4 x 3)
_COLUMNS_3D = 22
# columns of the packed 2D body table: centre (0, 1), normal (2, 3), area (4), corner
# reach (5), segment ends (6..9)
_COLUMNS_2D = 10


# ----------------------------------------------------------------------------------------
# compiled kernels
# ----------------------------------------------------------------------------------------


@compiled
def _not_finite(values):
    """True when any entry of ``values`` (any shape, flattened) is NaN or infinite."""
    total = 0.0
    for value in values.flat:
        total += value * 0.0  # 0 for finite values, NaN otherwise
    return total != total


@compiled
def _leads_3d(dot, speed2, closed):
    """The 3D leading test of :mod:`terradyn.forces`: ``n . v > WALL_TOLERANCE |v|`` on
    squares for a closed body, any motion for an open shell; at rest
    (``|v|^2 = 0``, also by underflow) nothing leads."""
    if closed:
        return (dot > 0.0) & (dot * dot > _TOLERANCE2 * speed2) & (speed2 > 0.0)
    return speed2 > 0.0


@compiled
def _facing(nx, ny, nz, dot, closed):
    """The normal (and ``n . v``) of the face that meets the medium: an open
    shell meets it with the side facing its motion (:mod:`terradyn.forces`)."""
    if not closed and dot < 0.0:
        return -nx, -ny, -nz, -dot
    return nx, ny, nz, dot


# the constant terms of Treers's weights (terradyn.laws.projection), evaluated once
_PLANE_OFFSET = math.atanh(0.973746396532650)
_EDGE_OFFSET = math.tanh(1.60910808139526)


@compiled
def _projected_stress(nx, ny, nz, ux, uy, uz, table, lateral):
    """:meth:`terradyn.laws.projection.ProjectedLaw.stress_per_depth` of one
    element for a Fourier law of harmonic ``table``
    (:func:`terradyn.laws.fourier_kernel.harmonic_table`) and lateral
    coefficient ``lateral`` [N/m^3]: the same frame, ties and Treers weights,
    with the 2D angles taken as the cos and sin of :func:`frame_2d` and the
    trig-free :func:`~terradyn.laws.fourier_kernel.fourier_alpha` (the tests
    hold it to the NumPy form to 1e-12)."""
    horizontal = math.sqrt(nx * nx + ny * ny)
    if horizontal <= VERTICAL_TOLERANCE:  # a horizontal face: e2 from the velocity, or +x
        moving = math.sqrt(ux * ux + uy * uy)
        if moving > VERTICAL_TOLERANCE:
            ex, ey = ux / moving, uy / moving
        else:
            ex, ey = 1.0, 0.0
    else:
        ex, ey = nx / horizontal, ny / horizontal
    v1 = ux * ey - uy * ex  # along e1 = e2 x z
    v2 = ux * ex + uy * ey
    c2b, s2b, cg, sg, sign, _ = frame_2d(nx * ex + ny * ey, nz, v2, uz, True)
    alpha_x, alpha_z = fourier_alpha(c2b, s2b, cg, sg, table)
    s23 = min(max(math.sqrt(v2 * v2 + uz * uz), 0.0), 1.0)
    plane = (  # Treers's f23 (terradyn.laws.projection.plane_weight)
        1.99392673405210
        * (math.atanh(1.61146827229181 * s23 - 0.973746396532650) + _PLANE_OFFSET)
        / 5.81083560370960
    )  # fmt: skip
    edge = (  # Treers's f1 (terradyn.laws.projection.edge_weight)
        0.440850096954369
        * (math.tanh(3.62263982880971 * abs(v1) - 1.60910808139526) + _EDGE_OFFSET)
        / 0.832324700111401
    )  # fmt: skip
    side = 1.0 if v1 > 0.0 else (-1.0 if v1 < 0.0 else 0.0)
    px = (-alpha_x * sign) * plane
    pz = alpha_z * plane
    lat = -edge * lateral * side
    return px * ex + lat * ey, px * ey - lat * ex, pz


@compiled
def _point_depth(x, y, z, m, position, height, terrain, grid):
    """Depth [m] below a non-level surface of the body point ``(x, y, z)`` [m]
    (an element's centre, or a corner) at the pose.  (The coordinates, not a
    row and column of the body table: literal column numbers would make numba
    compile it once per column, :mod:`terradyn.jit` notes.)"""
    wx = m[0, 0] * x + m[0, 1] * y + m[0, 2] * z + position[0]
    wy = m[1, 0] * x + m[1, 1] * y + m[1, 2] * z + position[1]
    wz = m[2, 0] * x + m[2, 1] * y + m[2, 2] * z + position[2]
    return terrain_height(wx, wy, height, terrain, grid) - wz


@compiled(inline=True)
def _clipped(body, i, depth, m, position, height, terrain, grid, level):
    """``(depth, fraction)`` [m, -] of element ``i`` crossing the surface at the
    pose: :func:`terradyn.clipping.clip_element` on the depths of its corners
    (below the one ``height`` of a level surface, or below the surface above
    each corner, :func:`_point_depth`)."""
    if level:
        pz = position[2]
        return clip_element(
            int(body[i, 8]), body[i, 9], depth,
            height - (m[2, 0] * body[i, 10] + m[2, 1] * body[i, 11] + m[2, 2] * body[i, 12] + pz),
            height - (m[2, 0] * body[i, 13] + m[2, 1] * body[i, 14] + m[2, 2] * body[i, 15] + pz),
            height - (m[2, 0] * body[i, 16] + m[2, 1] * body[i, 17] + m[2, 2] * body[i, 18] + pz),
            height - (m[2, 0] * body[i, 19] + m[2, 1] * body[i, 20] + m[2, 2] * body[i, 21] + pz),
        )  # fmt: skip
    return clip_element(
        int(body[i, 8]), body[i, 9], depth,
        _point_depth(body[i, 10], body[i, 11], body[i, 12], m, position, height, terrain, grid),
        _point_depth(body[i, 13], body[i, 14], body[i, 15], m, position, height, terrain, grid),
        _point_depth(body[i, 16], body[i, 17], body[i, 18], m, position, height, terrain, grid),
        _point_depth(body[i, 19], body[i, 20], body[i, 21], m, position, height, terrain, grid),
    )  # fmt: skip


@compiled(
    inputs=("body", "m", "position", "velocity", "omega", "coefficients", "table", "parameters",
            "terrain", "grid", "screened"),
)  # fmt: skip
def _rft3d_pose(
    body, m, position, velocity, omega, coefficients, table, parameters, height, terrain, grid,
    record, screened, leading, stresses, work, law,
):  # fmt: skip
    """Force and moment of one pose under 3D-RFT, and the submerged area:
    ``(fx, fy, fz, mx, my, mz, area)``.

    The one compiled implementation of the 3D per-element rules (module
    notes), tested cheapest first (submerged, then leading).  ``parameters`` =
    (surface friction or -1, closed, extra depth [m], lambda rho [kg/m^3],
    rest speed [m/s], moment point (3) [m], the lateral coefficient alpha_y
    of a projected law [N/m^3] or 0, 1 for a level surface else 0): one
    array, so that a call unboxes few arguments.  The law is 3D-RFT of
    ``coefficients`` (3, 20) when ``table`` is empty (:data:`_NO_TABLE`),
    else the projected Fourier law of harmonic ``table`` (2, i, j)
    (:func:`_projected_stress`; ``coefficients`` unused).  The surface is
    ``height`` [m] with ``terrain`` and ``grid``
    (:func:`terradyn.surface.kernel_terrain`): a level surface takes the
    branch of a single height; a plane (``grid`` None) or heightfield
    gives each centre and corner the height above it
    (:func:`terradyn.surface.terrain_height`) and scales the corner reach by
    ``terrain[6]``.  Law and level surface are run-time branches on values
    that do not change along the loop, the grid a compile-time one (numba
    prunes ``is None`` branches on argument types): two machine codes (with
    and without a grid) serve every law and surface, where compile-time
    branches for each made numba compile this function 22 times in the test
    suite (about 4 s each on a fresh install); the run-time branches cost
    nothing measurable (``benchmarks/bench_evaluator.py``), a run-time grid
    branch made the plane 1.7 times slower.  The element loop is written out in this
    one function: the same loop through helpers returning the element state
    was 30 % slower (measured).

    With ``record`` (the steps of :func:`terradyn.simulate`) every element is
    visited: ``leading`` (n,) receives the leading set, ``stresses`` (n, 3)
    the stresses of the elements that carry any (it must hold zeros), and a
    ``screened`` (n,) element (when ``screened`` is not empty) carries
    nothing.  Without ``record`` these three are empty and unused, and the
    submerged area returned is 0.
    """
    friction, closed = parameters[0], parameters[1] != 0.0
    extra_depth, inertia, rest_speed = parameters[2], parameters[3], parameters[4]
    lateral, level = parameters[8], parameters[9] != 0.0
    projected = table.shape[0] > 0
    if (
        _not_finite(m)
        | _not_finite(position)
        | _not_finite(velocity)
        | _not_finite(omega)
        | (height * 0.0 != 0.0)
    ):
        return np.nan, np.nan, np.nan, np.nan, np.nan, np.nan, np.nan
    m00, m01, m02 = m[0, 0], m[0, 1], m[0, 2]
    m10, m11, m12 = m[1, 0], m[1, 1], m[1, 2]
    m20, m21, m22 = m[2, 0], m[2, 1], m[2, 2]
    qx, qy, qz = parameters[5], parameters[6], parameters[7]
    lx = m00 * qx + m01 * qy + m02 * qz
    ly = m10 * qx + m11 * qy + m12 * qz
    lz = m20 * qx + m21 * qy + m22 * qz
    pz = position[2]
    v0x, v0y, v0z = velocity[0], velocity[1], velocity[2]
    wx, wy, wz = omega[0], omega[1], omega[2]
    screening = record and screened.shape[0] > 0
    keep = record and stresses.shape[0] > 0
    fx = fy = fz = 0.0
    mx = my = mz = 0.0
    submerged_area = 0.0
    count = body.shape[0] * 0  # columns filled in ``work`` (not a literal 0: one compile)
    for i in range(body.shape[0]):
        cx, cy, cz = body[i, 0], body[i, 1], body[i, 2]
        oz = m20 * cx + m21 * cy + m22 * cz
        a = body[i, 6]
        if level:  # a level surface: one height (a run-time branch: kernel notes)
            depth = height - (oz + pz)
            reach = body[i, 7]
        else:
            reach = body[i, 7] * terrain[6]
            if height + terrain[9] - (oz + pz) <= -reach:  # above the surface's top
                depth = -reach
            else:
                depth = _point_depth(
                    body[i, 0], body[i, 1], body[i, 2], m, position, height, terrain, grid
                )
        if depth > reach:  # every corner under: the centre rule
            fraction = 1.0
        elif depth <= -reach:  # every corner above
            fraction = 0.0
            depth = 0.0
        else:  # crossing the surface: its submerged part (terradyn.clipping)
            depth, fraction = _clipped(body, i, depth, m, position, height, terrain, grid, level)
        submerged = (fraction > 0.0) & (a > 0.0)
        if record:
            submerged_area += a * fraction
        elif not submerged:
            continue
        ox = m00 * cx + m01 * cy + m02 * cz
        oy = m10 * cx + m11 * cy + m12 * cz
        bx, by, bz = body[i, 3], body[i, 4], body[i, 5]
        nx = m00 * bx + m01 * by + m02 * bz
        ny = m10 * bx + m11 * by + m12 * bz
        nz = m20 * bx + m21 * by + m22 * bz
        vx = v0x + (wy * oz - wz * oy)
        vy = v0y + (wz * ox - wx * oz)
        vz = v0z + (wx * oy - wy * ox)
        dot = nx * vx + ny * vy + nz * vz
        speed2 = vx * vx + vy * vy + vz * vz
        lead = _leads_3d(dot, speed2, closed)
        if record:
            leading[i] = lead
            if screening and screened[i]:
                continue
        if not (lead & submerged):
            continue
        nx, ny, nz, dot = _facing(nx, ny, nz, dot, closed)
        speed = math.sqrt(speed2)
        inverse = 1.0 / speed
        effective = depth + extra_depth * fraction
        if speed < rest_speed:  # the rest ramp (docs/threed.md, "The rest rule")
            effective = effective * (speed / rest_speed)
        work[0, count], work[1, count], work[2, count] = nx, ny, nz
        ux, uy, uz = vx * inverse, vy * inverse, vz * inverse
        work[3, count], work[4, count], work[5, count] = ux, uy, uz
        work[6, count] = effective
        work[7, count] = inertia * dot * dot * fraction
        work[8, count] = a
        work[9, count], work[10, count], work[11, count] = ox - lx, oy - ly, oz - lz
        edge = not closed and dot * dot <= _TOLERANCE2 * speed2  # edge-on: both sides
        work[12, count] = 1.0 if edge else 0.0  # 1: the next column is the other side
        work[13, count] = i
        count += 1
        if edge:
            work[0, count], work[1, count], work[2, count] = -nx, -ny, -nz
            work[3, count], work[4, count], work[5, count] = ux, uy, uz
            count += 1
    # the second pass: the law on the elements that carry stress, in one loop (vectorised
    # for 3D-RFT: module notes)
    if not projected:  # 3D-RFT (a run-time branch, as the surface's)
        rft3d_stress_loop(
            work[0], work[1], work[2], work[3], work[4], work[5], coefficients, friction,
            law, count,
        )  # fmt: skip
    else:  # a projected Fourier law
        for j in range(count):
            law[0, j], law[1, j], law[2, j] = _projected_stress(
                work[0, j], work[1, j], work[2, j], work[3, j], work[4, j], work[5, j],
                table, lateral,
            )  # fmt: skip
    # the third pass: depth, inertia and the sums, in the order of the elements
    j = 0
    while j < count:
        sx, sy, sz = law[0, j], law[1, j], law[2, j]
        nx, ny, nz = work[0, j], work[1, j], work[2, j]
        edge = work[12, j] != 0.0
        if edge:  # an edge-on element of an open shell: the mean of its sides
            tx, ty, tz = law[0, j + 1], law[1, j + 1], law[2, j + 1]
            sx, sy, sz = 0.5 * (sx + tx), 0.5 * (sy + ty), 0.5 * (sz + tz)
        effective = work[6, j]
        sx, sy, sz = sx * effective, sy * effective, sz * effective
        if inertia != 0.0:
            push = work[7, j]
            sx, sy, sz = sx - push * nx, sy - push * ny, sz - push * nz
        if keep:
            i = int(work[13, j])
            stresses[i, 0], stresses[i, 1], stresses[i, 2] = sx, sy, sz
        a = work[8, j]
        ex, ey, ez = sx * a, sy * a, sz * a
        rx, ry, rz = work[9, j], work[10, j], work[11, j]
        fx += ex
        fy += ey
        fz += ez
        mx += ry * ez - rz * ey
        my += rz * ex - rx * ez
        mz += rx * ey - ry * ex
        j += 2 if edge else 1
    return fx, fy, fz, mx, my, mz, submerged_area


@compiled
def _work_tables(count):
    """The work table (:data:`_WORK_ROWS`, 2 count) and the law's output (3,
    2 count) of :func:`_rft3d_pose` for a body of ``count`` elements (an
    edge-on element of an open shell takes two columns)."""
    return np.empty((_WORK_ROWS, 2 * count)), np.empty((3, 2 * count))


@compiled(
    inputs=("bodies", "matrices", "positions", "velocities", "omegas", "coefficients", "table",
            "parameters", "heights", "terrain", "grid"),
)  # fmt: skip
def _pose_batch(
    bodies, matrices, positions, velocities, omegas, coefficients, table, parameters, heights,
    terrain, grid, forces, moments,
):  # fmt: skip
    """:func:`_rft3d_pose` for each pose ``k``: body ``k`` of ``bodies`` (or
    the only one), surface height ``heights[k]`` (or the only one)."""
    several_bodies, several_heights = bodies.shape[0] > 1, heights.shape[0] > 1
    unused, no_stresses = np.zeros(0, dtype=np.bool_), np.zeros((0, 3))
    work, law = _work_tables(bodies.shape[1])
    record = matrices.shape[0] < 0  # False, as a value: one compile of _rft3d_pose (jit notes)
    for k in range(matrices.shape[0]):
        body = bodies[k] if several_bodies else bodies[0]
        height = heights[k] if several_heights else heights[0]
        (forces[k, 0], forces[k, 1], forces[k, 2],
         moments[k, 0], moments[k, 1], moments[k, 2], _) = _rft3d_pose(
            body, matrices[k], positions[k], velocities[k], omegas[k], coefficients, table,
            parameters, height, terrain, grid, record, unused, unused, no_stresses, work, law,
        )  # fmt: skip


@compiled(
    inputs=("body", "matrices", "positions", "velocities", "omegas", "coefficients", "table",
            "parameters", "terrain", "grid", "screened"),
)  # fmt: skip
def _pose_steps(
    body, matrices, positions, velocities, omegas, coefficients, table, parameters, height,
    terrain, grid, screened, forces, moments, area, leading, stresses,
):  # fmt: skip
    """:func:`_rft3d_pose` with ``record`` for each step ``k`` of one body:
    forces, moments, submerged ``area`` (k,), ``leading`` (k, n), and
    ``stresses`` (k, n, 3) when it is not empty (zeros in); ``screened``
    (k, n) or empty."""
    screening, keep = screened.shape[0] > 0, stresses.shape[0] > 0
    unused, no_stresses = np.zeros(0, dtype=np.bool_), np.zeros((0, 3))
    work, law = _work_tables(body.shape[0])
    record = matrices.shape[0] >= 0  # True, as a value: one compile of _rft3d_pose (jit notes)
    for k in range(matrices.shape[0]):
        (forces[k, 0], forces[k, 1], forces[k, 2],
         moments[k, 0], moments[k, 1], moments[k, 2], area[k]) = _rft3d_pose(
            body, matrices[k], positions[k], velocities[k], omegas[k], coefficients, table,
            parameters, height, terrain, grid, record, screened[k] if screening else unused,
            leading[k], stresses[k] if keep else no_stresses, work, law,
        )  # fmt: skip


# The entries called from Python are _pose_batch and _pose_steps (3D: every law and
# surface) and _fourier2d_batch (2D); a single pose is a batch of one (a separate
# single-pose entry cost its own compile of the fused loop, 5 s each, for less than 1 us
# per call).

#: the harmonic table of a law without one (3D-RFT), for the kernels
_NO_TABLE = np.zeros((0, 1, 1))
_NO_TABLE.setflags(write=False)


@compiled(
    inputs=("bodies", "matrices", "positions", "velocities", "omegas", "point", "heights",
            "terrain", "grid"),
)  # fmt: skip
def _states_3d(
    bodies, matrices, positions, velocities, omegas, point, closed, level, heights, terrain, grid,
    out,
):  # fmt: skip
    """Element states of every pose for the NumPy law path, into ``out``
    (B, n, 16): offset from the moment point (3), facing normal (3),
    velocity (3), ``n . v``, ``|v|``, effective depth, 1.0 where the element
    carries stress (0.0 elsewhere), 1.0 where it leads, the submerged
    fraction, and 1.0 for an edge-on element of an open shell, by the rules
    of :func:`_rft3d_pose`; a pose with a non-finite entry is all NaN."""
    several_bodies, several_heights = bodies.shape[0] > 1, heights.shape[0] > 1
    for k in range(matrices.shape[0]):
        body = bodies[k] if several_bodies else bodies[0]
        height = heights[k] if several_heights else heights[0]
        m, p, v, w = matrices[k], positions[k], velocities[k], omegas[k]
        if (
            _not_finite(m)
            | _not_finite(p)
            | _not_finite(v)
            | _not_finite(w)
            | (height * 0.0 != 0.0)
        ):
            out[k] = np.nan
            continue
        lx = m[0, 0] * point[0] + m[0, 1] * point[1] + m[0, 2] * point[2]
        ly = m[1, 0] * point[0] + m[1, 1] * point[1] + m[1, 2] * point[2]
        lz = m[2, 0] * point[0] + m[2, 1] * point[1] + m[2, 2] * point[2]
        for i in range(body.shape[0]):
            cx, cy, cz = body[i, 0], body[i, 1], body[i, 2]
            ox = m[0, 0] * cx + m[0, 1] * cy + m[0, 2] * cz
            oy = m[1, 0] * cx + m[1, 1] * cy + m[1, 2] * cz
            oz = m[2, 0] * cx + m[2, 1] * cy + m[2, 2] * cz
            bx, by, bz = body[i, 3], body[i, 4], body[i, 5]
            nx = m[0, 0] * bx + m[0, 1] * by + m[0, 2] * bz
            ny = m[1, 0] * bx + m[1, 1] * by + m[1, 2] * bz
            nz = m[2, 0] * bx + m[2, 1] * by + m[2, 2] * bz
            vx = v[0] + (w[1] * oz - w[2] * oy)
            vy = v[1] + (w[2] * ox - w[0] * oz)
            vz = v[2] + (w[0] * oy - w[1] * ox)
            dot = nx * vx + ny * vy + nz * vz
            speed2 = vx * vx + vy * vy + vz * vz
            if level:
                depth = height - (oz + p[2])
                reach = body[i, 7]
            else:
                reach = body[i, 7] * terrain[6]
                if height + terrain[9] - (oz + p[2]) <= -reach:  # above the surface's top
                    depth = -reach
                else:
                    depth = _point_depth(
                        body[i, 0], body[i, 1], body[i, 2], m, p, height, terrain, grid
                    )
            if depth > reach:
                fraction = 1.0
            elif depth <= -reach:
                depth, fraction = 0.0, 0.0
            else:
                depth, fraction = _clipped(body, i, depth, m, p, height, terrain, grid, level)
            lead = _leads_3d(dot, speed2, closed)
            active = lead & (fraction > 0.0) & (body[i, 6] > 0.0)
            nx, ny, nz, dot = _facing(nx, ny, nz, dot, closed)
            row = out[k, i]
            row[0], row[1], row[2] = ox - lx, oy - ly, oz - lz
            row[3], row[4], row[5] = nx, ny, nz
            row[6], row[7], row[8] = vx, vy, vz
            row[9], row[10], row[11] = dot, math.sqrt(speed2), depth
            row[12] = 1.0 if active else 0.0
            row[13] = 1.0 if lead else 0.0
            row[14] = fraction
            row[15] = 1.0 if (not closed) and dot * dot <= _TOLERANCE2 * speed2 else 0.0


@compiled
def _fourier2d_pose(body, angle, position, velocity, omega, table, parameters, height):
    """Force and moment of one 2D pose under a first-order Fourier law:
    ``(fx, fz, moment)``; the per-element arithmetic of
    ``terradyn.forces._first_order_stress_loop``.

    ``parameters`` = (closed, cohesive depth [m], rest speed [m/s], moment
    point (2) [m])."""
    closed, offset, rest_speed = parameters[0] != 0.0, parameters[1], parameters[2]
    if (
        _not_finite(position)
        | _not_finite(velocity)
        | ((angle * 0.0 != 0.0) | (omega * 0.0 != 0.0) | (height * 0.0 != 0.0))
    ):
        return np.nan, np.nan, np.nan
    c, s = math.cos(angle), math.sin(angle)
    lx = c * parameters[3] - s * parameters[4]
    lz = s * parameters[3] + c * parameters[4]
    pz, v0x, v0z = position[1], velocity[0], velocity[1]
    fx = fz = moment = 0.0
    for i in range(body.shape[0]):
        cx, cz = body[i, 0], body[i, 1]
        ox = c * cx - s * cz
        oz = s * cx + c * cz
        depth = height - (oz + pz)
        a = body[i, 4]
        reach = body[i, 5]
        fraction = 1.0
        if depth <= reach:  # not wholly under: its submerged part (terradyn.clipping)
            if depth <= -reach:
                continue
            depth, fraction = clip_element(
                2, 0.5, depth, height - (s * body[i, 6] + c * body[i, 7] + pz),
                height - (s * body[i, 8] + c * body[i, 9] + pz), 0.0, 0.0,
            )  # fmt: skip
        if not ((fraction > 0.0) & (a > 0.0)):
            continue
        bx, bz = body[i, 2], body[i, 3]
        nx = c * bx - s * bz
        nz = s * bx + c * bz
        vx = v0x - omega * oz
        vz = v0z + omega * ox
        c2b, s2b, cg, sg, sign, lead = frame_2d(nx, nz, vx, vz, closed)
        if not lead:
            continue
        alpha_x, alpha_z = first_order_alpha(c2b, s2b, cg, sg, table)
        weight = depth + offset * fraction
        if rest_speed > 0.0:
            speed = math.sqrt(vx * vx + vz * vz)
            if speed < rest_speed:  # the rest ramp (docs/threed.md, "The rest rule")
                weight = weight * (speed / rest_speed)
        ex = ((-alpha_x * sign) * weight) * a
        ez = (alpha_z * weight) * a
        fx += ex
        fz += ez
        moment += (ox - lx) * ez - (oz - lz) * ex
    return fx, fz, moment


@compiled
def _fourier2d_batch(
    bodies, angles, positions, velocities, omegas, table, parameters, heights, forces, moments,
):  # fmt: skip
    """:func:`_fourier2d_pose` for each pose (see :func:`_pose_batch`)."""
    several_bodies, several_heights = bodies.shape[0] > 1, heights.shape[0] > 1
    for k in range(angles.shape[0]):
        body = bodies[k] if several_bodies else bodies[0]
        height = heights[k] if several_heights else heights[0]
        forces[k, 0], forces[k, 1], moments[k] = _fourier2d_pose(
            body, angles[k], positions[k], velocities[k], omegas[k], table, parameters, height,
        )  # fmt: skip


@compiled
def _states_2d(bodies, angles, positions, velocities, omegas, point, heights, out):
    """Element states of every 2D pose for the general law path, into ``out``
    (B, n, 9): offset from the moment point (2), normal (2), velocity (2),
    ``|v|``, effective depth and submerged fraction (:mod:`terradyn.clipping`);
    a pose with a non-finite entry is all NaN."""
    several_bodies, several_heights = bodies.shape[0] > 1, heights.shape[0] > 1
    for k in range(angles.shape[0]):
        body = bodies[k] if several_bodies else bodies[0]
        height = heights[k] if several_heights else heights[0]
        angle, omega = angles[k], omegas[k]
        if (
            _not_finite(positions[k])
            | _not_finite(velocities[k])
            | ((angle * 0.0 != 0.0) | (omega * 0.0 != 0.0) | (height * 0.0 != 0.0))
        ):  # NaN in, NaN out (as the compiled Fourier path)
            out[k] = np.nan
            continue
        c, s = math.cos(angle), math.sin(angle)
        lx = c * point[0] - s * point[1]
        lz = s * point[0] + c * point[1]
        for i in range(body.shape[0]):
            cx, cz, bx, bz = body[i, 0], body[i, 1], body[i, 2], body[i, 3]
            ox = c * cx - s * cz
            oz = s * cx + c * cz
            vx = velocities[k, 0] - omega * oz
            vz = velocities[k, 1] + omega * ox
            row = out[k, i]
            row[0], row[1] = ox - lx, oz - lz
            row[2], row[3] = c * bx - s * bz, s * bx + c * bz
            row[4], row[5] = vx, vz
            row[6] = math.sqrt(vx * vx + vz * vz)
            pz = positions[k, 1]
            row[7], row[8] = clip_element(
                2, 0.5, height - (oz + pz), height - (s * body[i, 6] + c * body[i, 7] + pz),
                height - (s * body[i, 8] + c * body[i, 9] + pz), 0.0, 0.0,
            )  # fmt: skip


# ----------------------------------------------------------------------------------------
# input checks (cheap: shapes and dtypes only)
# ----------------------------------------------------------------------------------------


def _array(value, name, shape, unit):
    """``value`` as a C-contiguous float64 array of ``shape`` (a None entry:
    any size), or ValueError naming ``name``."""
    try:
        array = np.ascontiguousarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: expected numbers {unit}, got {type(value).__name__}") from None
    if array.shape == shape or (np.ndim(value) == len(shape) and all(
        s is None or s == t for s, t in zip(shape, array.shape, strict=True)
    )):  # fmt: skip
        return _writable(array)
    expected = ", ".join("B" if s is None else str(s) for s in shape)
    expected = f"({expected},)" if len(shape) == 1 else f"({expected})"
    raise ValueError(f"{name}: expected shape {expected} {unit}, got {np.shape(value)}")


def _writable(array):
    """``array``, or a writable copy of a read-only one: the kernels then see one
    array type whatever the caller's write flags (numba compiles a function once
    per type, and a read-only array is another type: each compile of the fused
    3D loop costs seconds, :mod:`terradyn.jit`)."""
    return array if array.flags.writeable else array.copy()


def _matrices(value, name, shape):
    """Rotation matrices from an array or anything with ``.as_matrix()``."""
    if not isinstance(value, np.ndarray) and hasattr(value, "as_matrix"):
        value = value.as_matrix()
    return _array(value, name, shape, "(rotation matrices, body -> world)")


def _output(value, name, shape):
    if (
        not isinstance(value, np.ndarray)
        or value.dtype != np.float64
        or not value.flags.c_contiguous
        or not value.flags.writeable
        or value.shape != shape
    ):
        got = (
            f"{value.dtype} array of shape {value.shape}"
            if isinstance(value, np.ndarray)
            else type(value).__name__
        )
        raise ValueError(
            f"{name}: expected a writeable C-contiguous float64 array of shape {shape}, got {got}"
        )
    return value


def _finite_number(value, name, unit, *, minimum=None):
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: expected a number {unit}, got {value!r}") from None
    if not math.isfinite(number) or (minimum is not None and number < minimum):
        bound = "" if minimum is None else f" >= {minimum}"
        raise ValueError(f"{name}: expected a finite number{bound} {unit}, got {number}")
    return number


def _body_tables(body):
    """Packed (nb, n, 22) or (nb, n, 10) table of a single or batched body (the
    columns of ``_COLUMNS_3D`` and ``_COLUMNS_2D``), and
    its dimension, count, number of bodies and closedness."""
    try:
        centres = np.asarray(body.centres, dtype=float)
        normals = np.asarray(body.normals, dtype=float)
        areas = np.asarray(body.areas, dtype=float)
    except AttributeError:
        raise TypeError(
            f"body: expected elements with centres, normals and areas, got {type(body).__name__}"
        ) from None
    if centres.ndim not in (2, 3) or centres.shape[-1] not in (2, 3):
        raise ValueError(
            f"body: expected centres of shape (n, d) or (B, n, d) with d = 2 or 3, "
            f"got {centres.shape}"
        )
    if normals.shape != centres.shape or areas.shape != centres.shape[:-1]:
        raise ValueError(
            f"body: expected normals {centres.shape} and areas {centres.shape[:-1]}, "
            f"got {normals.shape} and {areas.shape}"
        )
    dimension = centres.shape[-1]
    closed = bool(body.closed)
    corners = getattr(body, "corners", None)
    reach = corner_reach(centres, corners)
    p = 0 if corners is None else np.shape(corners)[-2]
    if p not in (2, 3, 4) or (dimension == 2) != (p == 2):  # the centre rule
        p, points = 0, np.broadcast_to(centres[..., None, :], (*centres.shape[:-1], 1, dimension))
        reach = np.zeros(areas.shape)
    else:
        points = np.asarray(corners, dtype=float)
    padded = np.zeros((*centres.shape[:-1], 4 if dimension == 3 else 2, dimension))
    padded[..., : points.shape[-2], :] = points
    padded[..., points.shape[-2] :, :] = points[..., :1, :]
    flat = padded.reshape(*centres.shape[:-1], -1)
    if dimension == 3:
        shares = quad_shares(points) if p == 4 else np.full(areas.shape, 0.5)
        extra = [reach[..., None], np.full((*areas.shape, 1), float(p)), shares[..., None], flat]
    else:
        extra = [reach[..., None], flat]
    table = np.concatenate([centres, normals, areas[..., None], *extra], axis=-1)
    if table.ndim == 2:
        table = table[None]
    return np.ascontiguousarray(table), dimension, closed


def _kernels_3d():
    """The 3D entries (batch, steps), looked up now: after the first
    compilation the module holds dispatchers in place of the proxies
    (:mod:`terradyn.jit`), one call layer fewer."""
    return _pose_batch, _pose_steps


def _projected_table(law):
    """The harmonic table of a :class:`~terradyn.laws.ProjectedLaw` of a
    Fourier law (bare or in a :class:`~terradyn.Material`), for the compiled
    3D kernel; None for any other law.  Exact types, as
    :func:`terradyn.forces._first_order_table`: a subclass may override
    ``alpha`` or ``stress_per_depth``, and then its own must be used."""
    if type(law) is not ProjectedLaw:
        return None
    inner = law.law.law if type(law.law) is Material else law.law
    if type(inner) is not FourierLaw:
        return None
    return np.ascontiguousarray(inner.table, dtype=float)


# ----------------------------------------------------------------------------------------
# the evaluator
# ----------------------------------------------------------------------------------------


class Evaluator:
    """Force and moment of one body in one material, built once, evaluated
    at any pose and velocity in microseconds (module notes).

    Parameters
    ----------
    body : Elements
        A 2D (x, z) or 3D body in its own frame, or a batch of ``B0`` bodies
        (batch shape ``(B0,)``, e.g. padded by zero-area elements) for
        :meth:`evaluate_batch`.  Only ``centres``, ``normals``, ``areas`` and
        the closedness ``closed`` and ``corners`` are read; the
        arrays are copied once, so later changes to them are not seen.
        Its ``corners`` (when it has them) make every element carry its
        submerged part (:mod:`terradyn.clipping`).
    material : Material or stress law
        3D: anything :func:`terradyn.medium.medium_parameters` accepts
        (a 3D law, a 2D law through the Treers projection, or a Material,
        which also supplies cohesion, density and inertia coefficient).
        2D: a Material or law with ``alpha``.
    surface : FlatSurface, PlaneSurface, HeightField or float, optional
        The free surface (:mod:`terradyn.surface`) or the height of a level
        one [m] (default the plane ``z = 0``).  3D: any of the three (each
        element centre and corner is evaluated at the height above it; a
        level surface keeps the one-height fast path); a heightfield is
        shared, not copied, so the evaluator sees its
        :meth:`~terradyn.surface.HeightField.update`.  2D: level only.
    inertia : bool
        3D only: add the dynamic-RFT inertial stress (needs the material's
        density and inertia coefficient).
    moment_point : array_like, shape (d,), optional
        Body-frame point the moment is taken about [m] (default the body
        frame's origin); it moves with the body.
    rest_speed : float
        Speed [m/s] below which an element's quasi-static stress is ramped
        down linearly to 0 at rest (docs/threed.md, "The rest rule"); 0
        (default) turns the ramp off.

    Raises
    ------
    TypeError
        ``body`` without element arrays, ``material`` that is no stress law.
    ValueError
        Inconsistent body arrays, a non-finite option, a 2D surface that
        is not level, ``inertia`` without the material's density or inertia
        coefficient or in 2D.

    Attributes
    ----------
    dimension : int
        2 or 3.
    closed : bool
        Closed body (outward normals) or open two-sided shell/profile.
    law : object
        The law evaluated: in 3D the 3D law of ``material``
        (:func:`terradyn.laws.as_law3d`), in 2D ``material`` itself.
    compiled : bool
        True when the fused compiled kernel is used (3D-RFT and projected
        Fourier laws in 3D, first-order Fourier laws in 2D); False for the
        NumPy law path (slower, same rules).
    surface : FlatSurface, PlaneSurface or HeightField
        The free surface (a height given is a FlatSurface).
    surface_height : float
        Its height at the horizontal origin [m] (a level surface's height,
        a plane's ``height``; 0 for a heightfield, whose grid holds
        absolute heights): the default of ``surface_heights``.
    rest_speed, moment_point, inertia
        The options, as given.

    Notes
    -----
    An evaluator cannot be changed after construction (its settings are
    packed into its kernel tables); build a new one instead.  It holds no
    scratch memory, so threads may share it.

    Examples
    --------
    >>> import numpy as np, terradyn as td
    >>> from terradyn.laws import RFT3DLaw
    >>> pad = td.geometry.disk(diameter=0.1, n_around=32)
    >>> evaluator = Evaluator(pad, RFT3DLaw(1e6))
    >>> force, moment = evaluator.evaluate([0, 0, -0.05], np.eye(3), [0, 0, -0.01], [0, 0, 0])
    >>> area = 16 * np.sin(2 * np.pi / 32) * 0.05**2         # bottom polygon [m^2]
    >>> round(float(force[2] / (0.875760758e6 * area * 0.05)), 9)
    1.0
    """

    def __init__(
        self, body, material, *, surface=None, inertia=False, moment_point=None, rest_speed=0.0,
    ):  # fmt: skip
        tables, dimension, closed = _body_tables(body)
        # read-only, so that every entry passes the kernels one array type (one
        # machine code: terradyn.jit)
        tables.setflags(write=False)
        self._tables = tables
        self._table = tables[0]  # the single body's (n, columns) table
        self.dimension = dimension
        self.closed = closed
        self.surface = as_surface(surface)
        self.surface_height, self._terrain, self._grid = kernel_terrain(self.surface)
        self._level = is_level(self.surface)
        if dimension == 2 and not self._level:
            raise ValueError(
                f"surface: the 2D evaluator takes a level surface (FlatSurface or a height "
                f"[m]), got {type(self.surface).__name__}"
            )
        # the kernel arguments after the height: the surface in 3D, none in 2D
        self._surface_args = (self._terrain, self._grid) if dimension == 3 else ()
        self.rest_speed = _finite_number(rest_speed, "rest_speed", "[m/s]", minimum=0.0)
        self._heights = np.array([self.surface_height])
        if moment_point is None:
            self.moment_point = np.zeros(dimension)
        else:
            self.moment_point = _array(moment_point, "moment_point", (dimension,), "[m]").copy()
        if not np.isfinite(self.moment_point).all():
            raise ValueError(f"moment_point: expected finite values [m], got {self.moment_point}")
        self.moment_point.setflags(write=False)
        self.inertia = bool(inertia)
        self._batched = tables.shape[0] != 1
        self._batch_kernel = None  # the NumPy law path
        if dimension == 3:
            self._build_3d(material)
        else:
            self._build_2d(material)
        self._frozen = True

    def __setattr__(self, name, value):
        if getattr(self, "_frozen", False):
            raise AttributeError(
                f"{name}: an Evaluator cannot be changed (its settings are packed into its "
                "kernel tables); build a new one"
            )
        object.__setattr__(self, name, value)

    # -- construction ------------------------------------------------------------------

    def _build_3d(self, material):
        law, _, inertial, _ = medium_parameters(material, inertia=self.inertia)
        self.law = law
        self._extra_depth = cohesive_depth(material, law=law)
        self._inertial = float(inertial)
        table = _projected_table(law)
        self.compiled = isinstance(law, RFT3DLaw) or table is not None
        self._steps_kernel = None
        if self.compiled:
            if table is None:
                friction = -1.0 if law.surface_friction is None else law.surface_friction
                coefficients, lateral = np.ascontiguousarray(law.scaled_coefficients), 0.0
                table = _NO_TABLE
            else:  # a projected Fourier law: its harmonic table (kernel notes)
                friction, coefficients, lateral = -1.0, np.ascontiguousarray(table[0]), law.lateral
            self._parameters = np.array(
                [friction, float(self.closed), self._extra_depth, self._inertial, self.rest_speed,
                 *self.moment_point, lateral, float(self._level)]
            )  # fmt: skip
            # the kernel arguments between the angular velocity and the height
            self._law_args = (coefficients, table, self._parameters)
            self._batch_kernel, self._steps_kernel = _kernels_3d()

    def _build_2d(self, material):
        if self.inertia:
            raise ValueError("inertia: the 2D core has no inertial term; use inertia=False")
        if not hasattr(material, "alpha"):
            raise TypeError(
                f"material: expected a Material or 2D stress law with .alpha(), "
                f"got {type(material).__name__}"
            )
        self.law = material
        table = _first_order_table(material)
        self.compiled = table is not None
        self._offset = cohesive_depth(material)
        if self.compiled:
            coefficients = np.ascontiguousarray(table, dtype=float)
            self._parameters = np.array(
                [float(self.closed), self._offset, self.rest_speed, *self.moment_point]
            )
            self._law_args = (coefficients, self._parameters)
            self._batch_kernel = _fourier2d_batch

    # -- properties --------------------------------------------------------------------

    @property
    def count(self):
        """Elements per body (padding included)."""
        return self._tables.shape[1]

    @property
    def bodies(self):
        """Number of bodies (1 for a single body)."""
        return self._tables.shape[0]

    def __repr__(self):
        kind = "compiled" if self.compiled else "NumPy law"
        return (
            f"Evaluator({self.dimension}D, {self.bodies} x {self.count} elements, "
            f"{type(self.law).__name__} ({kind}), surface_height={self.surface_height})"
        )

    # -- one pose ----------------------------------------------------------------------

    def evaluate(self, position, orientation, velocity, angular_velocity, *, out=None):
        """Force and moment at one pose and velocity.

        Parameters
        ----------
        position : array_like, shape (d,)
            Body-frame origin in the world [m].
        orientation : array_like, shape (3, 3), or float
            3D: rotation matrix body -> world [-] (anything with
            ``.as_matrix()`` is converted; it is trusted to be a rotation).
            2D: angle [rad], counter-clockwise.
        velocity : array_like, shape (d,)
            Velocity of the body-frame origin [m/s].
        angular_velocity : array_like, shape (3,), or float
            World frame [rad/s] (2D: counter-clockwise, scalar).
        out : tuple of numpy.ndarray, optional
            ``(force, moment)`` to fill: float64 arrays of shape (d,) and,
            in 3D, (3,), in 2D () or (1,).  They are returned.

        Returns
        -------
        force : numpy.ndarray, shape (d,)
            [N], world frame.
        moment : numpy.ndarray, shape (3,), or float
            About the moving body point ``moment_point`` [N m], world
            components (2D: counter-clockwise scalar).

        Raises
        ------
        ValueError
            An argument of the wrong shape (the message names it), or a
            batched body (use :meth:`evaluate_batch`).
        """
        if self._batched:
            raise ValueError(
                f"body: the evaluator holds {self._tables.shape[0]} bodies; "
                "use evaluate_batch (pose k moves body k)"
            )
        d = self.dimension
        position = _array(position, "position", (d,), "[m]")
        velocity = _array(velocity, "velocity", (d,), "[m/s]")
        if d == 3:
            orientation = _matrices(orientation, "orientation", (3, 3))
            angular_velocity = _array(angular_velocity, "angular_velocity", (3,), "[rad/s]")
        else:
            orientation = _scalar(orientation, "orientation", "(angle [rad])")
            angular_velocity = _scalar(angular_velocity, "angular_velocity", "[rad/s]")
        if out is None:
            force, moment = np.empty(d), np.empty(3 if d == 3 else 1)
            scalar = d == 2
        else:
            force, moment, scalar = self._single_outputs(out)
        self.evaluate_unchecked(position, orientation, velocity, angular_velocity, force, moment)
        if scalar:
            return force, float(moment[0])
        return (force, moment) if out is None else out

    def _single_outputs(self, out):
        try:
            force, moment = out
        except (TypeError, ValueError):
            raise ValueError("out: expected a tuple (force, moment) of arrays") from None
        d = self.dimension
        force = _output(force, "out[0] (force)", (d,))
        if d == 3:
            return force, _output(moment, "out[1] (moment)", (3,)), False
        if isinstance(moment, np.ndarray) and moment.shape == ():
            _output(moment.reshape(1), "out[1] (moment)", (1,))
            return force, moment.reshape(1), False
        return force, _output(moment, "out[1] (moment)", (1,)), False

    def evaluate_unchecked(self, position, orientation, velocity, angular_velocity, force, moment):
        """:meth:`evaluate` without checks or conversions, into given arrays.

        All arrays must be C-contiguous float64 of the documented shapes
        (``moment`` of shape (1,) in 2D, where ``orientation`` and
        ``angular_velocity`` are Python floats); nothing is checked, a wrong
        shape gives wrong numbers or a numba typing error.  Returns None.
        """
        kernel = self._batch_kernel
        if kernel is not None:  # a batch of one pose: one compiled entry for both (module notes)
            if self.dimension == 3:
                kernel(
                    self._tables, orientation[None], position[None], velocity[None],
                    angular_velocity[None], *self._law_args, self._heights, *self._surface_args,
                    force[None], moment[None],
                )  # fmt: skip
            else:
                kernel(
                    self._tables, np.array([orientation]), position[None], velocity[None],
                    np.array([angular_velocity]), *self._law_args, self._heights, force[None],
                    moment,
                )  # fmt: skip
            return
        if self.dimension == 3:
            forces, moments = self._numpy_3d(
                orientation[None], position[None], velocity[None], angular_velocity[None],
                self._heights,
            )  # fmt: skip
            force[:], moment[:] = forces[0], moments[0]
        else:
            forces, moments = self._numpy_2d(
                np.array([orientation]), position[None], velocity[None],
                np.array([angular_velocity]), self._heights,
            )  # fmt: skip
            force[:], moment[0] = forces[0], moments[0]

    # -- many poses --------------------------------------------------------------------

    def evaluate_batch(
        self, positions, orientations, velocities, angular_velocities, *, surface_heights=None,
        out=None,
    ):  # fmt: skip
        """Force and moment at B poses: one compiled pass (module notes).

        Parameters
        ----------
        positions : array_like, shape (B, d)
            [m].
        orientations : array_like, shape (B, 3, 3), or (B,)
            Rotation matrices body -> world (anything with ``.as_matrix()``
            is converted), or 2D angles [rad].
        velocities : array_like, shape (B, d)
            [m/s].
        angular_velocities : array_like, shape (B, 3), or (B,)
            World frame [rad/s].
        surface_heights : array_like, shape (B,), optional
            One free-surface height per pose [m] (many environments): a
            level surface's height, or a plane's height at the origin;
            default the evaluator's ``surface_height``.  Not for a
            heightfield.
        out : tuple of numpy.ndarray, optional
            ``(forces (B, d), moments (B, 3) or (B,))``, float64,
            C-contiguous; filled and returned.

        Returns
        -------
        forces : numpy.ndarray, shape (B, d)
            [N].
        moments : numpy.ndarray, shape (B, 3), or (B,)
            [N m] about the moving ``moment_point``.

        Raises
        ------
        ValueError
            An argument of the wrong shape or batch size (named), or a
            batched body with a number of poses other than its number of
            bodies.
        """
        d = self.dimension
        positions = _array(positions, "positions", (None, d), "[m]")
        size = positions.shape[0]
        velocities = _array(velocities, "velocities", (size, d), "[m/s]")
        if d == 3:
            orientations = _matrices(orientations, "orientations", (size, 3, 3))
            angular_velocities = _array(
                angular_velocities, "angular_velocities", (size, 3), "[rad/s]"
            )
        else:
            orientations = _array(orientations, "orientations", (size,), "(angles [rad])")
            angular_velocities = _array(
                angular_velocities, "angular_velocities", (size,), "[rad/s]"
            )
        if surface_heights is None:
            heights = self._heights
        elif self._grid is not None:
            raise ValueError(
                "surface_heights: one height per pose is for a level or plane surface; "
                "this evaluator's surface is a HeightField"
            )
        else:
            heights = _array(surface_heights, "surface_heights", (size,), "[m]")
        if self._tables.shape[0] != 1 and self._tables.shape[0] != size:
            raise ValueError(
                f"positions: the evaluator holds {self._tables.shape[0]} bodies (pose k moves "
                f"body k), got {size} poses"
            )
        moment_shape = (size, 3) if d == 3 else (size,)
        if out is None:
            forces, moments = np.empty((size, d)), np.empty(moment_shape)
        else:
            try:
                forces, moments = out
            except (TypeError, ValueError):
                raise ValueError("out: expected a tuple (forces, moments) of arrays") from None
            forces = _output(forces, "out[0] (forces)", (size, d))
            moments = _output(moments, "out[1] (moments)", moment_shape)
        if size == 0:
            return forces, moments
        self.evaluate_batch_unchecked(
            positions, orientations, velocities, angular_velocities, heights, forces, moments
        )
        return forces, moments

    def evaluate_batch_unchecked(
        self, positions, orientations, velocities, angular_velocities, heights, forces, moments,
    ):  # fmt: skip
        """:meth:`evaluate_batch` without checks or conversions, into given arrays.

        All arrays must be C-contiguous float64 of the documented shapes, the
        batch size B >= 1 (and equal to the number of bodies of a batched
        body); ``heights`` is an array of B surface heights or of one (the
        evaluator's own is ``self.surface_height``; any one array on a
        heightfield, where it is unused).  Nothing is checked: a wrong shape
        gives wrong numbers or a numba typing error.  Returns None.
        """
        if self._batch_kernel is not None:
            self._batch_kernel(
                self._tables, orientations, positions, velocities, angular_velocities,
                *self._law_args, heights, *self._surface_args, forces, moments,
            )  # fmt: skip
        elif self.dimension == 3:
            forces[:], moments[:] = self._numpy_3d(
                orientations, positions, velocities, angular_velocities, heights
            )
        else:
            forces[:], moments[:] = self._numpy_2d(
                orientations, positions, velocities, angular_velocities, heights
            )

    # -- laws without a compiled table -------------------------------------------------

    def _numpy_3d(self, matrices, positions, velocities, omegas, heights, records=None):
        """Compiled element states, then the law's ``stress_per_depth`` on the
        leading submerged subset.  With ``records`` (a dict, for
        :meth:`_steps`; one body) it also receives ``area`` (B,), ``leading``
        (B, n) and, when it holds ``stresses`` (B, n, 3) zeros, the stresses;
        a ``screened`` (B, n) entry removes those elements."""
        size, n = matrices.shape[0], self.count
        states = np.empty((size, n, 16))
        _states_3d(
            self._tables, matrices, positions, velocities, omegas, self.moment_point,
            self.closed, self._level, heights, *self._surface_args, states,
        )  # fmt: skip
        carries = states[..., 12] != 0.0  # NaN rows (non-finite poses) included
        if records is not None:
            records["leading"] = states[..., 13] == 1.0
            records["area"] = np.sum(self._tables[0, :, 6] * states[..., 14], axis=-1)
            if records.get("screened") is not None:
                carries &= ~records["screened"]
        flat = states.reshape(-1, 16)
        active = np.flatnonzero(carries.reshape(-1))
        rows = flat[active]
        normals, velocity, speed = rows[:, 3:6], rows[:, 6:9], rows[:, 10]
        if hasattr(self.law, "stress_components"):
            inverse = 1.0 / speed
            parts = self.law.stress_components(*normals.T, *(velocity * inverse[:, None]).T)
            per_depth = np.stack(parts, axis=-1)
        else:
            per_depth = self.law.stress_per_depth(normals, velocity / speed[:, None])
        edge = rows[:, 15] != 0.0  # edge-on elements of an open shell: both sides
        if edge.any():
            other = self.law.stress_per_depth(-normals[edge], velocity[edge] / speed[edge, None])
            per_depth = np.array(per_depth)
            per_depth[edge] = 0.5 * (per_depth[edge] + other)
        effective = rows[:, 11] + self._extra_depth * rows[:, 14]
        if self.rest_speed > 0.0:
            effective = effective * np.minimum(1.0, speed / self.rest_speed)
        stresses = per_depth * effective[:, None]
        if self._inertial:
            push = self._inertial * rows[:, 9] ** 2 * rows[:, 14]
            stresses = stresses - push[:, None] * normals
        if records is not None and records.get("stresses") is not None:
            records["stresses"].reshape(-1, 3)[active] = stresses
        areas = self._tables[:, :, 6].reshape(-1)
        if self._tables.shape[0] == 1:
            areas = np.broadcast_to(areas, (size, n)).reshape(-1)
        forces = stresses * areas[active][:, None]
        moments = np.cross(rows[:, 0:3], forces)
        step = active // n
        force = np.zeros((size, 3))
        moment = np.zeros((size, 3))
        np.add.at(force, step, forces)
        np.add.at(moment, step, moments)
        return force, moment

    def _steps(self, matrices, positions, velocities, omegas, *, screened=None,
               return_stresses=False):  # fmt: skip
        """The steps of a 3D motion of the single body (for
        :func:`terradyn.simulate`; inputs trusted: C-contiguous float64 of
        shapes (k, 3, 3), (k, 3), (k, 3), (k, 3)).

        Returns ``(force (k, 3), moment (k, 3), area (k,), leading (k, n),
        stresses (k, n, 3) or None)``; ``screened`` (k, n) elements carry
        nothing.  The same kernels and rules as :meth:`evaluate_batch`.
        """
        k, n = matrices.shape[0], self.count
        matrices, positions = _writable(matrices), _writable(positions)
        velocities, omegas = _writable(velocities), _writable(omegas)
        force, moment = np.empty((k, 3)), np.empty((k, 3))
        stresses = np.zeros((k, n, 3)) if return_stresses else None
        if self.compiled:
            area, leading = np.empty(k), np.zeros((k, n), dtype=bool)
            self._steps_kernel(
                self._table, matrices, positions, velocities, omegas, *self._law_args,
                self.surface_height, *self._surface_args,
                np.zeros((0, 0), dtype=bool) if screened is None else screened,
                force, moment, area, leading, np.zeros((0, 0, 3)) if stresses is None else stresses,
            )  # fmt: skip
            return force, moment, area, leading, stresses
        records = {"screened": screened, "stresses": stresses}
        force[:], moment[:] = self._numpy_3d(
            matrices, positions, velocities, omegas, self._heights, records
        )
        return force, moment, records["area"], records["leading"], stresses

    def _numpy_2d(self, angles, positions, velocities, omegas, heights):
        """Compiled element states, then :func:`terradyn.forces.element_stresses`
        (the core's own rules for any law) and the resultants."""
        size, n = angles.shape[0], self.count
        states = np.empty((size, n, 9))
        _states_2d(
            self._tables, angles, positions, velocities, omegas, self.moment_point, heights,
            states,
        )  # fmt: skip
        stresses, _ = element_stresses(
            states[..., 2:4], states[..., 4:6], states[..., 7], self.law,
            closed=self.closed, fractions=states[..., 8],
        )  # fmt: skip
        if self.rest_speed > 0.0:
            stresses = stresses * np.minimum(1.0, states[..., 6] / self.rest_speed)[..., None]
        forces = stresses * self._tables[:, :, 4][..., None]
        lever = states[..., 0:2]
        moment = np.sum(lever[..., 0] * forces[..., 1] - lever[..., 1] * forces[..., 0], axis=-1)
        return forces.sum(axis=-2), moment


def _scalar(value, name, unit):
    """A Python float from a number or a 0-d array, or ValueError naming ``name``."""
    if isinstance(value, float):
        return value
    if np.ndim(value) != 0:
        raise ValueError(f"{name}: expected a scalar {unit}, got shape {np.shape(value)}")
    try:
        return float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: expected a number {unit}, got {value!r}") from None
