"""A 3D body along a rigid motion -> force and moment history.

:func:`simulate_3d` evaluates every element at every step.  For the 3D-RFT
law this is one compiled pass over steps and elements (:mod:`terradyn.jit`)
that stores nothing per element but the leading set; any other law (a 2D law
through the Treers projection, for instance) is vectorised with NumPy over
(steps, elements) in chunks that bound memory.  The tests hold the two
kernels equal, and both equal to :func:`terradyn.forces.element_stresses`
step by step.  Time integrators
(:mod:`terradyn.dynamics.touchdown`) call
:func:`terradyn.forces.element_stresses` directly.

A quasi-static run (``inertia=False``) at a Froude number ``Fr = v^2 / (g
L)`` above :data:`INERTIAL_FROUDE` (about 1.5: above it inertial drag
dominates impacts, Sunday et al. 2022) issues an :class:`InertiaWarning`
naming the number; ``L`` is the body's size (:meth:`Elements.size`).
"""

from __future__ import annotations

import math
import warnings

import numpy as np

from terradyn.conventions import PARALLEL_TOLERANCE
from terradyn.forces import vertical_scale
from terradyn.geometry.elements import Elements
from terradyn.history import ForceHistory
from terradyn.jit import compiled
from terradyn.kinematics import Motion
from terradyn.laws.projection import as_law3d
from terradyn.laws.rft3d import RFT3DLaw, rft3d_stress
from terradyn.material import EARTH_GRAVITY

__all__ = [
    "INERTIAL_FROUDE",
    "InertiaWarning",
    "froude_number",
    "medium_parameters",
    "simulate_3d",
]

#: Froude number above which inertia dominates impacts (Sunday et al. 2022) [-]
INERTIAL_FROUDE = 1.5

#: element-steps evaluated per chunk in :func:`simulate_3d`
CHUNK_ELEMENTS = 1 << 16


class InertiaWarning(UserWarning):
    """A quasi-static run in a regime where inertia dominates."""


def froude_number(speed, gravity, length):
    """``Fr = v^2 / (g L)`` [-].

    Examples
    --------
    >>> froude_number(2.0, 1.62, 0.3)   # 4 / 0.486
    8.23045267489712
    """
    return float(speed) ** 2 / (float(gravity) * float(length))


def medium_parameters(material, *, inertia):
    """``(law3d, cohesion [Pa], lambda rho [kg/m^3], gravity [m/s^2])`` of a
    material or a bare law.

    Raises
    ------
    ValueError
        When ``inertia`` is asked for and the material has no density or
        inertia coefficient (the message names the field).
    """
    law = as_law3d(material)
    cohesion = float(getattr(material, "cohesive_offset", 0.0) or 0.0)
    gravity = float(getattr(material, "gravity", EARTH_GRAVITY))
    inertial = 0.0
    if inertia:
        density = getattr(material, "density", None)
        coefficient = getattr(material, "inertia_coefficient", None)
        if density is None:
            raise ValueError(
                "density: the inertial term needs the material's bulk density [kg/m^3]; "
                "set Material(density=...) or run without inertia"
            )
        if coefficient is None:
            raise ValueError(
                "inertia_coefficient: the inertial term needs lambda [-]; "
                "set Material(inertia_coefficient=...) or run without inertia"
            )
        inertial = density * coefficient
    return law, cohesion, inertial, gravity


def _warn_froude(speed, gravity, length, stacklevel=3):
    if length <= 0:
        return
    fr = froude_number(speed, gravity, length)
    if fr > INERTIAL_FROUDE:
        warnings.warn(
            f"quasi-static RFT at Froude number Fr = v^2/(g L) = {fr:.3g} > "
            f"{INERTIAL_FROUDE}: inertia dominates here (Sunday et al. 2022); "
            "consider inertia=True",
            InertiaWarning,
            stacklevel=stacklevel,
        )


def _per_step_sums(columns, step, steps):
    """Sums of ``columns`` (c, m) over runs of the sorted ``step`` -> (steps, c)."""
    out = np.zeros((steps, columns.shape[0]))
    if step.size:
        starts = np.flatnonzero(np.r_[True, step[1:] != step[:-1]])
        out[step[starts]] = np.add.reduceat(columns, starts, axis=1).T
    return out


@compiled
def _rigid_rft3d_steps(
    centres, normals, areas, matrices, positions, velocities, omegas, point, coefficients,
    surface_friction, closed, surface_height, extra_depth, inertia, with_stresses,
    force, moment, area, lowest, leading, stresses,
):  # fmt: skip
    """The compiled kernel of :func:`simulate_3d` for the 3D-RFT law.

    Per step and element: the body-frame centroid and normal rotated by the
    step's matrix, the velocity ``v0 + omega x (R r)``, the leading test and
    the open-shell flip of :mod:`terradyn.forces`, then on leading,
    submerged elements :func:`~terradyn.laws.rft3d.rft3d_stress` times the
    depth (plus ``extra_depth``, the cohesive depth), the inertial stress
    ``-inertia (n . v)^2 n``, and the sums of force and moment about the
    rotated ``point``.  One pass; nothing is stored per element but
    ``leading`` (and ``stresses`` when asked).
    """
    tolerance2 = PARALLEL_TOLERANCE * PARALLEL_TOLERANCE
    for k in range(matrices.shape[0]):
        m = matrices[k]
        m00, m01, m02 = m[0, 0], m[0, 1], m[0, 2]
        m10, m11, m12 = m[1, 0], m[1, 1], m[1, 2]
        m20, m21, m22 = m[2, 0], m[2, 1], m[2, 2]
        lx = m00 * point[0] + m01 * point[1] + m02 * point[2]
        ly = m10 * point[0] + m11 * point[1] + m12 * point[2]
        lz = m20 * point[0] + m21 * point[1] + m22 * point[2]
        pz = positions[k, 2]
        v0x, v0y, v0z = velocities[k, 0], velocities[k, 1], velocities[k, 2]
        wx, wy, wz = omegas[k, 0], omegas[k, 1], omegas[k, 2]
        fx = fy = fz = 0.0
        mx = my = mz = 0.0
        submerged_area = 0.0
        low = np.inf
        for i in range(centres.shape[0]):
            cx, cy, cz = centres[i, 0], centres[i, 1], centres[i, 2]
            oz = m20 * cx + m21 * cy + m22 * cz
            height = oz + pz
            valid = areas[i] > 0.0
            if valid and height < low:
                low = height
            depth = surface_height - height
            if depth > 0.0:
                submerged_area += areas[i]
            ox = m00 * cx + m01 * cy + m02 * cz
            oy = m10 * cx + m11 * cy + m12 * cz
            bx, by, bz = normals[i, 0], normals[i, 1], normals[i, 2]
            nx = m00 * bx + m01 * by + m02 * bz
            ny = m10 * bx + m11 * by + m12 * bz
            nz = m20 * bx + m21 * by + m22 * bz
            vx = v0x + (wy * oz - wz * oy)
            vy = v0y + (wz * ox - wx * oz)
            vz = v0z + (wx * oy - wy * ox)
            dot = nx * vx + ny * vy + nz * vz
            speed2 = vx * vx + vy * vy + vz * vz
            if closed:
                lead = (dot > 0.0) & (dot * dot > tolerance2 * speed2) & (speed2 > 0.0)
            else:
                lead = speed2 > 0.0
            leading[k, i] = lead
            if not (lead and depth > 0.0 and valid):
                continue
            if not closed and dot < 0.0:
                nx, ny, nz, dot = -nx, -ny, -nz, -dot
            inverse = 1.0 / math.sqrt(speed2)
            sx, sy, sz = rft3d_stress(
                nx, ny, nz, vx * inverse, vy * inverse, vz * inverse, coefficients,
                surface_friction,
            )  # fmt: skip
            effective = depth + extra_depth
            sx, sy, sz = sx * effective, sy * effective, sz * effective
            if inertia != 0.0:
                push = inertia * dot * dot
                sx, sy, sz = sx - push * nx, sy - push * ny, sz - push * nz
            if with_stresses:
                stresses[k, i, 0], stresses[k, i, 1], stresses[k, i, 2] = sx, sy, sz
            a = areas[i]
            ex, ey, ez = sx * a, sy * a, sz * a
            rx, ry, rz = ox - lx, oy - ly, oz - lz
            fx += ex
            fy += ey
            fz += ez
            mx += ry * ez - rz * ey
            my += rz * ex - rx * ez
            mz += rx * ey - ry * ex
        force[k, 0], force[k, 1], force[k, 2] = fx, fy, fz
        moment[k, 0], moment[k, 1], moment[k, 2] = mx, my, mz
        area[k] = submerged_area
        lowest[k] = low


class _Screen:
    """The (steps x elements) kernel of :func:`simulate_3d`.

    For a rigid motion, ``n . v``, ``|v|^2`` and the height of every element
    are bilinear in body-frame element data and per-step vectors (with
    ``V = R^T v``, ``W = R^T omega``: ``n . v = n_b . V + (r_b x n_b) . W``),
    so they come from matrix products for all elements at once.  The law,
    the inertial term and the resultants are then evaluated only on the
    leading, submerged elements.
    """

    def __init__(self, body):
        self.body = body
        r, nb = body.centres, body.normals
        self.closed = body.closed
        self.n = body.count
        self.dot_rows = np.ascontiguousarray(np.vstack([nb.T, np.cross(r, nb).T]))  # (6, n)
        pairs = [(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)]
        outer = np.array([r[:, i] * r[:, j] for i, j in pairs])
        rows = np.vstack([np.ones(self.n), r.T, (r * r).sum(axis=1), outer])
        self.speed_rows = np.ascontiguousarray(rows)  # (11, n)
        self.pairs = pairs
        self.normals_t = np.ascontiguousarray(nb.T)  # (3, n)
        self.centres_t = np.ascontiguousarray(r.T)
        # C-contiguous operands keep the matrix products on the fast BLAS path
        self.centres_one = np.ascontiguousarray(np.vstack([r.T, np.ones(self.n)]))  # (4, n)
        self.valid = body.areas > 0
        self.all_valid = bool(self.valid.all())

    def chunk(
        self,
        matrices,
        positions,
        velocities,
        omegas,
        law,
        *,
        surface_height,
        cohesion,
        inertia,
        point,
        return_stresses,
    ):
        n, kc = self.n, len(matrices)
        V = np.einsum("kji,kj->ki", matrices, velocities)  # body-frame velocity
        W = np.einsum("kji,kj->ki", matrices, omegas)
        dot = np.hstack([V, W]) @ self.dot_rows  # (kc, n): n . v
        cross = np.cross(V, W)
        ww = [W[:, i] * W[:, j] * (1.0 if i == j else 2.0) for i, j in self.pairs]
        speed_coefficients = np.column_stack(
            [(V * V).sum(axis=1), 2 * cross, (W * W).sum(axis=1), -np.column_stack(ww)]
        )
        speed2 = np.maximum(speed_coefficients @ self.speed_rows, 0.0)
        # fixed-frame offsets and normals, (kc, 3, n)
        offsets = (matrices.reshape(-1, 3) @ self.centres_t).reshape(kc, 3, n)
        heights = offsets[:, 2, :] + positions[:, 2:3]
        depths = surface_height - heights
        if self.closed:
            # speed2 > 0: speed2 comes from an expanded quadratic form and can cancel to
            # exactly 0 where n . v is a tiny positive rounding residue; at rest, no lead
            lead = (dot > 0) & (dot * dot > (PARALLEL_TOLERANCE**2) * speed2) & (speed2 > 0)
        else:
            lead = speed2 > 0
        active = lead & (depths > 0)
        if not self.all_valid:
            active &= self.valid
        flat = np.flatnonzero(active)
        step, elem = np.divmod(flat, n)
        base = step * (3 * n) + elem
        rows = (base, base + n, base + 2 * n)  # x, y, z entries in (kc, 3, n) arrays
        normals_full = (matrices.reshape(-1, 3) @ self.normals_t).reshape(kc, 3, n)
        nx, ny, nz = (np.take(normals_full, index) for index in rows)
        ox, oy, oz = (np.take(offsets, index) for index in rows)
        # v = v0 + omega x (R r_b) = [Omega R | v0] [r_b; 1], one product for all elements
        spin = np.zeros((kc, 3, 3))
        spin[:, 0, 1], spin[:, 0, 2], spin[:, 1, 2] = -omegas[:, 2], omegas[:, 1], -omegas[:, 0]
        spin -= spin.transpose(0, 2, 1)
        motion = np.concatenate([spin @ matrices, velocities[:, :, None]], axis=2)
        velocities_full = (motion.reshape(-1, 4) @ self.centres_one).reshape(kc, 3, n)
        vx, vy, vz = (np.take(velocities_full, index) for index in rows)
        normal_speed = np.take(dot, flat)
        if not self.closed:
            facing = np.where(normal_speed < 0, -1.0, 1.0)
            nx, ny, nz, normal_speed = nx * facing, ny * facing, nz * facing, normal_speed * facing
        speed = np.sqrt(np.take(speed2, flat))
        depth = np.take(depths, flat)
        if cohesion:
            depth = depth + cohesion / vertical_scale(law)
        if hasattr(law, "stress_components"):
            inverse = 1.0 / speed
            sx, sy, sz = law.stress_components(nx, ny, nz, vx * inverse, vy * inverse, vz * inverse)
        else:
            normals = np.stack([nx, ny, nz], axis=-1)
            directions = np.stack([vx, vy, vz], axis=-1) / speed[:, None]
            per_depth = law.stress_per_depth(normals, directions)
            sx, sy, sz = per_depth[:, 0], per_depth[:, 1], per_depth[:, 2]
        sx, sy, sz = sx * depth, sy * depth, sz * depth
        if inertia:
            push = inertia * normal_speed**2
            sx, sy, sz = sx - push * nx, sy - push * ny, sz - push * nz
        areas = np.take(self.body.areas, elem)
        fx, fy, fz = sx * areas, sy * areas, sz * areas
        if np.any(point):
            lever = np.einsum("kij,j->ki", matrices, point)
            rx, ry, rz = ox - lever[step, 0], oy - lever[step, 1], oz - lever[step, 2]
        else:
            rx, ry, rz = ox, oy, oz
        columns = np.stack([fx, fy, fz, ry * fz - rz * fy, rz * fx - rx * fz, rx * fy - ry * fx])
        sums = _per_step_sums(columns, step, kc)
        force, moment = sums[:, :3], sums[:, 3:]
        area = np.einsum("kn,n->k", depths > 0, self.body.areas)
        lowest = (heights if self.all_valid else np.where(self.valid, heights, np.inf)).min(-1)
        stresses = None
        if return_stresses:
            stresses = np.zeros((kc * n, 3))
            stresses[flat] = np.stack([sx, sy, sz], axis=-1)
            stresses = stresses.reshape(kc, n, 3)
        return force, moment, area, lowest, lead, stresses


def simulate_3d(
    body,
    law,
    motion,
    *,
    surface_height=0.0,
    inertia=False,
    moment_point=None,
    return_stresses=False,
):
    """Forces on a 3D body along a rigid motion.

    Parameters
    ----------
    body : Elements
        A single 3D body in its own frame.
    law : Material, 3D law or 2D law
        A 2D law is used through the Treers et al. (2021) projection
        (:func:`terradyn.laws.as_law3d`).  A :class:`~terradyn.Material`
        also supplies cohesion, density and inertia coefficient.
    motion : Motion
        A 3D motion.
    surface_height : float
        Height of the free surface [m].
    inertia : bool
        Add the dynamic-RFT inertial stress (needs the material's density
        and inertia coefficient).
    moment_point : array_like, shape (3,), optional
        Body-frame point the moment is taken about [m] (default the frame
        origin); it moves with the body.
    return_stresses : bool
        Keep per-element stresses, shape (k, n, 3).

    Returns
    -------
    ForceHistory
        3D: ``force`` and ``moment`` (k, 3); ``screened`` all False (no
        shadowing here).

    Warns
    -----
    InertiaWarning
        Quasi-static run at a Froude number above :data:`INERTIAL_FROUDE`.

    Examples
    --------
    >>> import numpy as np, terradyn as td
    >>> from terradyn.laws import RFT3DLaw
    >>> pad = td.geometry.disk(diameter=0.1, n_around=32)
    >>> motion = td.kinematics.translation(direction=[0, 0, -1], distances=[0.05], speed=0.01)
    >>> h = td.stepping3d.simulate_3d(pad, RFT3DLaw(1e6), motion)
    >>> area = 16 * np.sin(2 * np.pi / 32) * 0.05**2         # bottom polygon [m^2]
    >>> round(float(h.force[0, 2] / (0.875760758e6 * area * 0.05)), 9)
    1.0
    """
    if not isinstance(body, Elements) or body.dimension != 3:
        raise TypeError(f"body: expected 3D terradyn.geometry.Elements, got {_kind(body)}")
    if body.batch_shape != ():
        raise ValueError(f"body: expected a single body, got a batch of shape {body.batch_shape}")
    if not isinstance(motion, Motion) or motion.dimension != 3:
        raise TypeError(f"motion: expected a 3D terradyn.kinematics.Motion, got {_kind(motion)}")
    law3d, cohesion, inertial, gravity = medium_parameters(law, inertia=inertia)
    if not inertia:
        reach = np.linalg.norm(body.centres, axis=-1).max()
        speed = np.linalg.norm(motion.velocities, axis=-1) + reach * np.linalg.norm(
            motion.angular_velocities, axis=-1
        )
        _warn_froude(speed.max(), gravity, float(body.size()))
    point = np.zeros(3) if moment_point is None else np.asarray(moment_point, dtype=float)
    k, n = motion.steps, body.count
    force, moment = np.empty((k, 3)), np.empty((k, 3))
    area, lowest = np.empty(k), np.empty(k)
    leading = np.empty((k, n), dtype=bool)
    stresses_out = np.zeros((k, n, 3)) if return_stresses else None
    matrices = motion.orientations  # (k, 3, 3)
    if isinstance(law3d, RFT3DLaw):  # one compiled pass over steps and elements
        extra_depth = cohesion / vertical_scale(law3d) if cohesion else 0.0
        friction = -1.0 if law3d.surface_friction is None else law3d.surface_friction
        _rigid_rft3d_steps(
            *(np.ascontiguousarray(a, dtype=float) for a in (
                body.centres, body.normals, body.areas, matrices, motion.positions,
                motion.velocities, motion.angular_velocities, point,
            )),
            law3d.scaled_coefficients, friction, bool(body.closed), float(surface_height),
            float(extra_depth), float(inertial), return_stresses, force, moment, area, lowest,
            leading, stresses_out if return_stresses else np.empty((0, 0, 3)),
        )  # fmt: skip
        return ForceHistory._fresh(
            surface_height - _lowest_points(body, motion, matrices, lowest),
            force, moment, area, leading, np.zeros_like(leading), stresses_out,
        )  # fmt: skip
    screen = _Screen(body)
    rows = max(1, CHUNK_ELEMENTS // max(1, n))
    for first in range(0, k, rows):
        part = slice(first, min(k, first + rows))
        out = screen.chunk(
            matrices[part],
            motion.positions[part],
            motion.velocities[part],
            motion.angular_velocities[part],
            law3d,
            surface_height=surface_height,
            cohesion=cohesion,
            inertia=inertial,
            point=point,
            return_stresses=return_stresses,
        )
        force[part], moment[part], area[part], lowest[part], leading[part], stresses = out
        if return_stresses:
            stresses_out[part] = stresses
    lowest = _lowest_points(body, motion, matrices, lowest)
    return ForceHistory._fresh(
        surface_height - lowest, force, moment, area, leading, np.zeros_like(leading), stresses_out
    )


def _kind(value):
    if isinstance(value, (Elements, Motion)):
        return f"{value.dimension}D {type(value).__name__}"
    return type(value).__name__


def _lowest_points(body, motion, matrices, centroid_lowest):
    """Height of the body's lowest corner per step [m] (the lowest centroid,
    ``centroid_lowest``, when the body carries no corners); in chunks of steps
    so that memory stays bounded."""
    if body.corners is None:
        return centroid_lowest
    # the distinct corner points of the non-padding elements
    points = np.unique(body.corners[body.areas > 0].reshape(-1, 3), axis=0)
    if len(points) == 0:
        return centroid_lowest
    vertices_t = np.ascontiguousarray(points.T)  # (3, m)
    rows = max(1, CHUNK_ELEMENTS // max(1, len(points)))
    lowest = np.empty(len(matrices))
    for first in range(0, len(matrices), rows):
        part = slice(first, first + rows)
        lowest[part] = (matrices[part, 2, :] @ vertices_t).min(axis=1)
    return lowest + motion.positions[:, 2]
