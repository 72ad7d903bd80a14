"""Plain per-element Python reference of 2D RFT, written from the formulas of
``/work/shared/reference/literature.md`` section 2 (Li, Zhang and Goldman 2013)
and the rules stated in ``terradyn.conventions`` / ``terradyn.shadowing``.

Nothing here calls terradyn: scalar ``math`` only, one element at a time, so
that the vectorised core can be checked against an independent reading of
the same formulas.

Formulas used (per element, literature.md section 2):

* ``e`` = unit horizontal vector along the horizontal part of the velocity;
  for a vertical velocity ``e`` follows the horizontal part of the normal
  (``+x`` for a horizontal face) -- the tie rule of terradyn.conventions.
* velocity direction = ``cos(gamma) e - sin(gamma) z``;
  plate tangent = ``cos(beta) e + sin(beta) z``, beta folded into (-90, 90] deg.
* ``alpha_z = sum A_mn cos(phi) + B_mn sin(phi)``,
  ``alpha_x = sum C_mn cos(phi) + D_mn sin(phi)``, ``phi = 2 m beta + n gamma``.
* stress on a leading, submerged element = ``depth (alpha_z z - alpha_x e)``,
  force = stress x area, moment = ``r_x F_z - r_z F_x``.
* leading: ``n . v > 1e-9 |v|`` for closed bodies, any moving element for
  two-sided (thin, open) profiles, whose angles are those of the side facing
  the motion (normal flipped to ``n . v >= 0``).
"""

from __future__ import annotations

import math

import numpy as np

TOLERANCE = 1e-9  # the documented parallel / vertical tolerance of terradyn.conventions


def alpha_reference(coefficients, beta, gamma):
    """``(alpha_x, alpha_z)`` from ``{"A[m,n]": value}`` at scalar beta, gamma [rad]."""
    alpha_x = alpha_z = 0.0
    for name, value in coefficients.items():
        component = name[0]
        m_text, n_text = name[2:-1].split(",")
        phi = 2 * int(m_text) * beta + int(n_text) * gamma
        if component == "A":
            alpha_z += value * math.cos(phi)
        elif component == "B":
            alpha_z += value * math.sin(phi)
        elif component == "C":
            alpha_x += value * math.cos(phi)
        elif component == "D":
            alpha_x += value * math.sin(phi)
        else:  # pragma: no cover - a typo in a test table
            raise AssertionError(name)
    return alpha_x, alpha_z


def angles_reference(normal, velocity):
    """``(beta, gamma, e_sign)`` of one element, scalar arithmetic."""
    nx, nz = normal
    vx, vz = velocity
    speed = math.hypot(vx, vz)
    if abs(vx) <= TOLERANCE * speed:  # vertical motion: e from the normal
        e_sign = (1.0 if nx > 0 else -1.0) if abs(nx) > TOLERANCE else 1.0
        v_e = 0.0
    else:
        e_sign = 1.0 if vx > 0 else -1.0
        v_e = abs(vx)
    gamma = math.atan2(-vz, v_e)
    # travel tangent (-nz, nx) in (x, z), expressed in (e, z)
    t_e, t_z = -nz * e_sign, nx
    beta = math.pi / 2 if t_e == 0 else math.atan(t_z / t_e)
    return beta, gamma, e_sign


def elements_from_vertices(vertices, *, closed):
    """``[(centre, normal, length), ...]`` with the normal right of travel."""
    count = len(vertices) if closed else len(vertices) - 1
    out = []
    for i in range(count):
        p = vertices[i]
        q = vertices[(i + 1) % len(vertices)]
        dx, dz = q[0] - p[0], q[1] - p[1]
        length = math.hypot(dx, dz)
        out.append((((p[0] + q[0]) / 2, (p[1] + q[1]) / 2), (dz / length, -dx / length), length))
    return out


def _cross(ax, az, bx, bz):
    return ax * bz - az * bx


def ray_hits(origin, direction, start, end, *, size):
    """Does the ray ``origin + t direction`` (t > 1e-9 size) meet segment start-end?"""
    dx, dz = direction
    norm = math.hypot(dx, dz)
    dx, dz = dx / norm, dz / norm
    ex, ez = end[0] - start[0], end[1] - start[1]
    denom = _cross(dx, dz, ex, ez)
    if abs(denom) <= TOLERANCE * math.hypot(ex, ez):
        return False  # parallel (collinear) segments never screen
    gx, gz = start[0] - origin[0], start[1] - origin[1]
    t = _cross(gx, gz, ex, ez) / denom
    s = _cross(gx, gz, dx, dz) / denom
    return t > 1e-9 * size and -1e-9 <= s <= 1 + 1e-9


def loop_forces(
    segments,
    velocities,
    depths,
    width,
    coefficients,
    *,
    closed,
    shadowing,
    moment_origin=(0.0, 0.0),
    surface=None,
):
    """Force (Fx, Fz) [N] and moment [N m] by a loop over elements.

    With ``surface`` (the height of the free surface in the frame of the
    segments [m]), each segment carries its submerged part
    (:func:`submerged_part_reference`); without it, the centre rule.

    Parameters
    ----------
    segments : list of (start, end) points in the fixed frame [m]
    velocities : list of (vx, vz) per element [m/s]
    depths : list of element-centre depths [m] (negative above the surface)
    width : out-of-plane width [m]
    coefficients : {"A[m,n]": N/m^3}
    moment_origin : point the moment is taken about [m]
    """
    size = max(math.hypot(q[0] - p[0], q[1] - p[1]) for p, q in segments) * len(segments)
    fx = fz = moment = 0.0
    for i, ((p, q), velocity, depth) in enumerate(zip(segments, velocities, depths, strict=True)):
        dx, dz = q[0] - p[0], q[1] - p[1]
        length = math.hypot(dx, dz)
        if surface is not None:
            depth = submerged_part_reference((p, q), depth, surface)[0]
        if length == 0 or depth <= 0:
            continue
        normal = (dz / length, -dx / length)
        speed = math.hypot(*velocity)
        dot = normal[0] * velocity[0] + normal[1] * velocity[1]
        leading = dot > TOLERANCE * speed if closed else speed > 0
        if not leading:
            continue
        if not closed and dot < 0:  # a thin plate's leading side is the one facing the motion
            normal = (-normal[0], -normal[1])
        centre = ((p[0] + q[0]) / 2, (p[1] + q[1]) / 2)
        if shadowing and any(
            ray_hits(centre, velocity, a, b, size=size)
            for j, (a, b) in enumerate(segments)
            if j != i and (a[0] != b[0] or a[1] != b[1])
        ):
            continue
        beta, gamma, e_sign = angles_reference(normal, velocity)
        alpha_x, alpha_z = alpha_reference(coefficients, beta, gamma)
        area = length * width
        force_x = -alpha_x * e_sign * depth * area
        force_z = alpha_z * depth * area
        fx += force_x
        fz += force_z
        rx, rz = centre[0] - moment_origin[0], centre[1] - moment_origin[1]
        moment += rx * force_z - rz * force_x
    return (fx, fz), moment


def _polygon_area_and_depth(points, surface):
    """Area and integral of the depth ``surface - z`` over a planar polygon
    (fan of triangles from the first point; the depth is linear, so each
    triangle's integral is its area times its centroid's depth)."""
    area = integral = 0.0
    p0 = points[0]
    for index in range(1, len(points) - 1):
        p1, p2 = points[index], points[index + 1]
        u = [p1[i] - p0[i] for i in range(3)]
        v = [p2[i] - p0[i] for i in range(3)]
        cross = (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])
        part = 0.5 * math.sqrt(sum(c * c for c in cross))
        area += part
        integral += part * (surface - (p0[2] + p1[2] + p2[2]) / 3.0)
    return area, integral


def submerged_part_reference(corners, centre_depth, surface):
    """Effective depth [m] and submerged fraction [-] of a flat element by
    geometry, independent of terradyn.clipping: the element's polygon (a 2D
    segment's two ends, a 3D face's corners) is clipped at the plane
    ``z = surface`` (Sutherland-Hodgman), and the integral of the depth over
    the wet polygon is divided by the whole polygon's area.  Wholly under:
    the centre's depth and 1 (the centre rule); wholly above: 0, 0.
    """
    points = [tuple(float(x) for x in c) for c in corners]
    if len(points[0]) == 2:  # a segment: lift it into 3D, one unit wide along y
        points = [(x, 0.0, z) for x, z in points] + [(x, 1.0, z) for x, z in points[::-1]]
    depths = [surface - p[2] for p in points]
    if min(depths) > 0:
        return centre_depth, 1.0
    if max(depths) <= 0:
        return 0.0, 0.0
    wet = []
    for i, p in enumerate(points):
        q = points[(i + 1) % len(points)]
        dp, dq = surface - p[2], surface - q[2]
        if dp > 0:
            wet.append(p)
        if (dp > 0) != (dq > 0):
            t = dp / (dp - dq)
            wet.append(tuple(p[j] + t * (q[j] - p[j]) for j in range(3)))
    total, _ = _polygon_area_and_depth(points, surface)
    if len(wet) < 3:
        return 0.0, 0.0
    area, integral = _polygon_area_and_depth(wet, surface)
    return integral / total, area / total


def reference_depths(centre_depths, corners, surface):
    """:func:`submerged_part_reference` of every element: effective depths and
    fractions, arrays (n,), from centre depths (n,) and placed corners (n, p, d)."""
    pairs = [
        submerged_part_reference(c, float(d), surface)
        for c, d in zip(corners, centre_depths, strict=True)
    ]
    return tuple(np.array(values) for values in zip(*pairs, strict=True))
