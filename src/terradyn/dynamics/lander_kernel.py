"""The compiled right-hand side of :func:`terradyn.dynamics.land`: the leg
kinematics before the soil forces and the leg and body dynamics after them.

One right-hand side of a landing is: (1) from the state, the attitude, each
pad's ball joint, its world leg axis, the velocity of the rigid body point
at the joint and the probe velocity at which its soil force is evaluated
(:func:`leg_kinematics`); (2) the soil force on every pad, one call of the
pre-built :class:`~terradyn.evaluator.Evaluator` per footpad; (3) each
leg's series rule (:func:`terradyn.dynamics.legs.series_force`), the force
and moment on the body, Newton-Euler's equations and the power into soil,
dampers and strokes (:func:`body_rates`).  Steps (1) and (3) are compiled
(:mod:`terradyn.jit`): written per leg in Python floats they cost some
170 us per right-hand side against 80 us for the soil forces of four
384-face pads (measured, ``benchmarks/bench_landing.py``), and a landing
takes a few thousand right-hand sides.  The physics is that of
:mod:`terradyn.dynamics.lander` and :mod:`terradyn.dynamics.legs`, whose
notes it follows line by line.

State layout (``m = 13 + 2 n + 3`` for ``n`` legs): centre of mass
position (0..2) and velocity (3..5), world; attitude quaternion
``(w, x, y, z)`` body -> world (6..9); angular velocity, body axes (10..12);
spring compressions (13 .. 13 + n); crushed lengths (13 + n .. 13 + 2 n);
work into soil, dampers and strokes (the last three).
"""

from __future__ import annotations

import math

import numpy as np

from terradyn.dynamics.legs import series_force
from terradyn.jit import compiled

__all__ = ["body_rates", "leg_kinematics", "support_margin", "tilt_from"]


@compiled
def tilt_from(x, y, z, nx, ny, nz):
    """Angle [rad] of the body's vertical axis (world components ``x, y, z``)
    from the unit reference direction ``(nx, ny, nz)``, and the unit axis
    ``(ax, ay, az)`` about which a positive moment turns it back (zeros when
    the two are parallel): ``(angle, ax, ay, az)``."""
    cx, cy, cz = y * nz - z * ny, z * nx - x * nz, x * ny - y * nx  # vertical x reference
    size = math.sqrt(cx * cx + cy * cy + cz * cz)
    angle = math.atan2(size, x * nx + y * ny + z * nz)
    if size == 0.0:
        return angle, 0.0, 0.0, 0.0
    return angle, cx / size, cy / size, cz / size


@compiled
def leg_kinematics(y, lengths, axes, attachments, stiffness, damping, probe_speed, matrix,
                   omega, relative, pads, world_axes, velocities, probes, approaches,
                   signs):  # fmt: skip
    """Step (1) of the module notes, into the given arrays.

    Parameters
    ----------
    y : numpy.ndarray, shape (m,)
        The state (module notes).
    lengths : numpy.ndarray, shape (n,)
        Free leg lengths [m].
    axes, attachments : numpy.ndarray, shape (n, 3)
        Unit leg axes and attachment points, body axes [-], [m].
    stiffness, damping : numpy.ndarray, shape (n,)
        [N/m] (``inf``: a rigid leg), [N s/m].
    probe_speed : float
        [m/s] (:mod:`terradyn.dynamics.legs`).
    matrix : numpy.ndarray, shape (3, 3)
        Receives the attitude, body -> world.
    omega : numpy.ndarray, shape (3,)
        Receives the world angular velocity [rad/s].
    relative, pads, world_axes, velocities, probes : numpy.ndarray, shape (n, 3)
        Receive per leg the joint relative to the centre of mass [m], the
        joint [m], the world leg axis, the rigid body point's velocity at
        the joint [m/s] and the probe velocity of the soil force [m/s].
    approaches, signs : numpy.ndarray, shape (n,)
        Receive the approach rate along the leg [m/s] and the sign of the
        trial force (+1 push, -1 pull; +1 for a rigid leg).
    """
    n = lengths.shape[0]
    cx, cy, cz, vx, vy, vz = y[0], y[1], y[2], y[3], y[4], y[5]
    w, x, yy, z = y[6], y[7], y[8], y[9]
    p, q, r = y[10], y[11], y[12]
    scale = 1.0 / math.sqrt(w * w + x * x + yy * yy + z * z)
    w, x, yy, z = w * scale, x * scale, yy * scale, z * scale
    m00, m01, m02 = 1 - 2 * (yy * yy + z * z), 2 * (x * yy - w * z), 2 * (x * z + w * yy)
    m10, m11, m12 = 2 * (x * yy + w * z), 1 - 2 * (x * x + z * z), 2 * (yy * z - w * x)
    m20, m21, m22 = 2 * (x * z - w * yy), 2 * (yy * z + w * x), 1 - 2 * (x * x + yy * yy)
    matrix[0, 0], matrix[0, 1], matrix[0, 2] = m00, m01, m02
    matrix[1, 0], matrix[1, 1], matrix[1, 2] = m10, m11, m12
    matrix[2, 0], matrix[2, 1], matrix[2, 2] = m20, m21, m22
    ox = m00 * p + m01 * q + m02 * r
    oy = m10 * p + m11 * q + m12 * r
    oz = m20 * p + m21 * q + m22 * r
    omega[0], omega[1], omega[2] = ox, oy, oz
    for i in range(n):
        length = lengths[i] - y[13 + i] - y[13 + n + i]
        ax, ay, az = axes[i, 0], axes[i, 1], axes[i, 2]
        bx = attachments[i, 0] + length * ax
        by = attachments[i, 1] + length * ay
        bz = attachments[i, 2] + length * az
        rx = m00 * bx + m01 * by + m02 * bz
        ry = m10 * bx + m11 * by + m12 * bz
        rz = m20 * bx + m21 * by + m22 * bz
        wx = m00 * ax + m01 * ay + m02 * az
        wy = m10 * ax + m11 * ay + m12 * az
        wz = m20 * ax + m21 * ay + m22 * az
        ux = vx + oy * rz - oz * ry
        uy = vy + oz * rx - ox * rz
        uz = vz + ox * ry - oy * rx
        relative[i, 0], relative[i, 1], relative[i, 2] = rx, ry, rz
        pads[i, 0], pads[i, 1], pads[i, 2] = cx + rx, cy + ry, cz + rz
        world_axes[i, 0], world_axes[i, 1], world_axes[i, 2] = wx, wy, wz
        velocities[i, 0], velocities[i, 1], velocities[i, 2] = ux, uy, uz
        approach = ux * wx + uy * wy + uz * wz
        approaches[i] = approach
        if stiffness[i] == math.inf:  # a rigid leg: the pad moves with the body point
            probes[i, 0], probes[i, 1], probes[i, 2] = ux, uy, uz
            signs[i] = 1.0
            continue
        trial = stiffness[i] * y[13 + i] + damping[i] * approach
        sign = 1.0 if trial >= 0.0 else -1.0
        along = sign * max(abs(approach), probe_speed) - approach
        probes[i, 0], probes[i, 1], probes[i, 2] = ux + along * wx, uy + along * wy, uz + along * wz
        signs[i] = sign


@compiled
def body_rates(y, forces, relative, world_axes, velocities, approaches, signs, matrix,
               stiffness, damping, crush_force, stroke, mass, gravity, inertia, inverse_inertia,
               rotational, normal, derivative, grounds, axials):  # fmt: skip
    """Step (3) of the module notes, into the given arrays.

    Parameters
    ----------
    y : numpy.ndarray, shape (m,)
        The state.
    forces : numpy.ndarray, shape (n, 3)
        Soil force on each pad at its probe velocity [N], world.
    relative, world_axes, velocities, approaches, signs, matrix
        The outputs of :func:`leg_kinematics` for ``y``.
    stiffness, damping, crush_force, stroke : numpy.ndarray, shape (n,)
        [N/m] (``inf``: rigid), [N s/m], [N] (``inf``: none), [m].
    mass, gravity : float
        [kg], [m/s^2].
    inertia, inverse_inertia : numpy.ndarray, shape (3, 3)
        Body axes [kg m^2] and its inverse.
    rotational : float
        Sum of the legs' joint stiffnesses [N m/rad].
    normal : numpy.ndarray, shape (3,)
        Unit surface normal the joint springs turn the body's vertical to.
    derivative : numpy.ndarray, shape (m,)
        Receives the state's derivative.
    grounds : numpy.ndarray, shape (n, 3)
        Receives the ground force on each pad [N] (the soil force scaled by
        the mobilised fraction of its yield force).
    axials : numpy.ndarray, shape (n,)
        Receives the force in each leg [N], compression positive.
    """
    n = stiffness.shape[0]
    fx = fy = fz = mx = my = mz = 0.0
    soil = damper = crush = 0.0
    for i in range(n):
        gx, gy, gz = forces[i, 0], forces[i, 1], forces[i, 2]
        wx, wy, wz = world_axes[i, 0], world_axes[i, 1], world_axes[i, 2]
        approach, sign = approaches[i], signs[i]
        axial = -(gx * wx + gy * wy + gz * wz)  # soil force along the leg, push positive
        resisted = max(sign * axial, 0.0)
        force, spring_rate, crush_rate, pad_rate = series_force(
            stiffness[i], damping[i], crush_force[i], y[13 + i], y[13 + n + i], stroke[i],
            approach, resisted, resisted, axial,
        )  # fmt: skip
        rigid = stiffness[i] == math.inf
        capacity = axial if rigid else sign * resisted
        scale = force / capacity if capacity != 0.0 else 0.0
        gx, gy, gz = gx * scale, gy * scale, gz * scale
        rx, ry, rz = relative[i, 0], relative[i, 1], relative[i, 2]
        fx, fy, fz = fx + gx, fy + gy, fz + gz
        mx += ry * gz - rz * gy
        my += rz * gx - rx * gz
        mz += rx * gy - ry * gx
        ux, uy, uz = velocities[i, 0], velocities[i, 1], velocities[i, 2]
        slide = pad_rate - approach  # pad velocity = rigid-point velocity + slide * axis
        soil -= gx * (ux + slide * wx) + gy * (uy + slide * wy) + gz * (uz + slide * wz)
        if not rigid:
            damper += damping[i] * spring_rate * spring_rate
        if crush_rate != 0.0:
            crush += crush_force[i] * crush_rate
        derivative[13 + i], derivative[13 + n + i] = spring_rate, crush_rate
        grounds[i, 0], grounds[i, 1], grounds[i, 2] = gx, gy, gz
        axials[i] = force
    if rotational != 0.0:
        angle, jx, jy, jz = tilt_from(matrix[0, 2], matrix[1, 2], matrix[2, 2], normal[0],
                                      normal[1], normal[2])  # fmt: skip
        torque = rotational * angle
        mx, my, mz = mx + torque * jx, my + torque * jy, mz + torque * jz
    fz -= mass * gravity
    # body-axis moment, Euler's equations
    bx = matrix[0, 0] * mx + matrix[1, 0] * my + matrix[2, 0] * mz
    by = matrix[0, 1] * mx + matrix[1, 1] * my + matrix[2, 1] * mz
    bz = matrix[0, 2] * mx + matrix[1, 2] * my + matrix[2, 2] * mz
    p, q, r = y[10], y[11], y[12]
    hx = inertia[0, 0] * p + inertia[0, 1] * q + inertia[0, 2] * r
    hy = inertia[1, 0] * p + inertia[1, 1] * q + inertia[1, 2] * r
    hz = inertia[2, 0] * p + inertia[2, 1] * q + inertia[2, 2] * r
    ex, ey, ez = bx - (q * hz - r * hy), by - (r * hx - p * hz), bz - (p * hy - q * hx)
    w, x, yy, z = y[6], y[7], y[8], y[9]
    derivative[0], derivative[1], derivative[2] = y[3], y[4], y[5]
    derivative[3], derivative[4], derivative[5] = fx / mass, fy / mass, fz / mass
    derivative[6] = 0.5 * (-x * p - yy * q - z * r)
    derivative[7] = 0.5 * (w * p + yy * r - z * q)
    derivative[8] = 0.5 * (w * q + z * p - x * r)
    derivative[9] = 0.5 * (w * r + x * q - yy * p)
    j = inverse_inertia
    derivative[10] = j[0, 0] * ex + j[0, 1] * ey + j[0, 2] * ez
    derivative[11] = j[1, 0] * ex + j[1, 1] * ey + j[1, 2] * ez
    derivative[12] = j[2, 0] * ex + j[2, 1] * ey + j[2, 2] * ez
    derivative[13 + 2 * n] = soil
    derivative[14 + 2 * n] = damper
    derivative[15 + 2 * n] = crush


@compiled
def support_margin(points, cx, cy):
    """Signed distance [m] of the point ``(cx, cy)`` inside the polygon of
    ``points`` (k, 2) taken in angular order about their mean (negative
    outside); +inf for fewer than 3 points."""
    k = points.shape[0]
    if k < 3:
        return math.inf
    mean_x, mean_y = 0.0, 0.0
    for i in range(k):
        mean_x += points[i, 0]
        mean_y += points[i, 1]
    mean_x, mean_y = mean_x / k, mean_y / k
    angles = np.empty(k)
    order = np.empty(k, dtype=np.int64)
    for i in range(k):  # insertion sort by angle (a few legs; np.argsort cost 4 s to compile)
        angle = math.atan2(points[i, 1] - mean_y, points[i, 0] - mean_x)
        j = i
        while j > 0 and angles[j - 1] > angle:
            angles[j], order[j] = angles[j - 1], order[j - 1]
            j -= 1
        angles[j], order[j] = angle, i
    margin = math.inf
    for j in range(k):
        ax, ay = points[order[j], 0], points[order[j], 1]
        bx, by = points[order[(j + 1) % k], 0], points[order[(j + 1) % k], 1]
        ex, ey = bx - ax, by - ay
        length = math.hypot(ex, ey)
        cross = ex * (cy - ay) - ey * (cx - ax)
        margin = min(margin, cross / (length if length > 0.0 else 1.0))
    return margin
