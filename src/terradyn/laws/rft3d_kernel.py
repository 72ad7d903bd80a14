"""The compiled 3D-RFT stress of one element in the fixed frame.

:func:`rft3d_stress` is the only implementation of the law in the fixed
frame (``alpha = f1 n + f2 v - f3 z``, with the upward-normal rule and the
optional friction cap of :mod:`terradyn.laws.rft3d`); the value
:class:`terradyn.laws.rft3d.RFT3DLaw` and the fused loops of the core call
it.  The tests check it against the angle-based reference forms of
:mod:`terradyn.laws.rft3d_reference`.
"""

from __future__ import annotations

import math

import numpy as np

from terradyn.conventions import WALL_TOLERANCE
from terradyn.jit import compiled

__all__ = ["rft3d_stress", "rft3d_stress_arrays"]


@compiled
def rft3d_stress(nx, ny, nz, vx, vy, vz, coefficients, surface_friction):
    """``xi_n alpha`` [N/m^3] of one element (compiled; the only implementation
    of the law in the fixed frame, :meth:`~terradyn.laws.rft3d.RFT3DLaw.stress_per_depth`).

    Parameters
    ----------
    nx, ny, nz : float
        Unit normal of the face that meets the medium [-].
    vx, vy, vz : float
        Unit velocity direction [-].
    coefficients : numpy.ndarray, shape (3, 20)
        ``xi_n c`` [N/m^3] (:attr:`~terradyn.laws.rft3d.RFT3DLaw.scaled_coefficients`).
    surface_friction : float
        ``mu_surf`` of the friction cap; negative for no cap.

    Returns
    -------
    sx, sy, sz : float
    """
    # the plate's lower normal (:mod:`terradyn.laws.rft3d` notes); a wall (|n_z| within the
    # float32 noise of terradyn.conventions.WALL_TOLERANCE) keeps its own normal
    if nz > WALL_TOLERANCE:
        nx, ny, nz = -nx, -ny, -nz
    x1, x2 = -vz, -nz
    x3 = nx * vx + ny * vy + nz * vz
    a, b, c = x1 * x1, x2 * x2, x3 * x3  # x1^2, x2^2, x3^2
    # the basis in BASIS_ORDER, each product once; the sums are written out in the
    # order of a loop over it from 0.0 (the same numbers), which numba schedules
    # better than a loop over a tuple (measured: benchmarks/bench_evaluator.py)
    t0 = 1.0
    t1 = x1
    t2 = x2
    t3 = x3
    t4 = a
    t5 = b
    t6 = c
    t7 = x1 * x2
    t8 = x2 * x3
    t9 = x3 * x1
    t10 = a * x1
    t11 = b * x2
    t12 = c * x3
    t13 = b * x1
    t14 = a * x2
    t15 = c * x2
    t16 = b * x3
    t17 = a * x3
    t18 = c * x1
    t19 = x1 * x2 * x3
    k = coefficients
    f1 = (
        0.0
        + k[0, 0] * t0 + k[0, 1] * t1 + k[0, 2] * t2 + k[0, 3] * t3
        + k[0, 4] * t4 + k[0, 5] * t5 + k[0, 6] * t6 + k[0, 7] * t7
        + k[0, 8] * t8 + k[0, 9] * t9 + k[0, 10] * t10 + k[0, 11] * t11
        + k[0, 12] * t12 + k[0, 13] * t13 + k[0, 14] * t14 + k[0, 15] * t15
        + k[0, 16] * t16 + k[0, 17] * t17 + k[0, 18] * t18 + k[0, 19] * t19
    )  # fmt: skip
    f2 = (
        0.0
        + k[1, 0] * t0 + k[1, 1] * t1 + k[1, 2] * t2 + k[1, 3] * t3
        + k[1, 4] * t4 + k[1, 5] * t5 + k[1, 6] * t6 + k[1, 7] * t7
        + k[1, 8] * t8 + k[1, 9] * t9 + k[1, 10] * t10 + k[1, 11] * t11
        + k[1, 12] * t12 + k[1, 13] * t13 + k[1, 14] * t14 + k[1, 15] * t15
        + k[1, 16] * t16 + k[1, 17] * t17 + k[1, 18] * t18 + k[1, 19] * t19
    )  # fmt: skip
    f3 = (
        0.0
        + k[2, 0] * t0 + k[2, 1] * t1 + k[2, 2] * t2 + k[2, 3] * t3
        + k[2, 4] * t4 + k[2, 5] * t5 + k[2, 6] * t6 + k[2, 7] * t7
        + k[2, 8] * t8 + k[2, 9] * t9 + k[2, 10] * t10 + k[2, 11] * t11
        + k[2, 12] * t12 + k[2, 13] * t13 + k[2, 14] * t14 + k[2, 15] * t15
        + k[2, 16] * t16 + k[2, 17] * t17 + k[2, 18] * t18 + k[2, 19] * t19
    )  # fmt: skip
    sx = f1 * nx + f2 * vx
    sy = f1 * ny + f2 * vy
    sz = f1 * nz + f2 * vz - f3
    if surface_friction >= 0.0:  # friction_cap, per element
        along = sx * nx + sy * ny + sz * nz
        px, py, pz = along * nx, along * ny, along * nz
        tx, ty, tz = sx - px, sy - py, sz - pz
        size = math.sqrt(tx * tx + ty * ty + tz * tz)
        limit = surface_friction * abs(along)
        if size > limit:
            factor = limit / size
            tx, ty, tz = tx * factor, ty * factor, tz * factor
        sx, sy, sz = px + tx, py + ty, pz + tz
    return sx, sy, sz


@compiled
def _stress_loop(nx, ny, nz, vx, vy, vz, coefficients, surface_friction, out):
    for i in range(out.shape[1]):
        out[0, i], out[1, i], out[2, i] = rft3d_stress(
            nx[i], ny[i], nz[i], vx[i], vy[i], vz[i], coefficients, surface_friction
        )


def rft3d_stress_arrays(coefficients, surface_friction, nx, ny, nz, vx, vy, vz):
    """:func:`rft3d_stress` on component arrays: broadcast, flatten, one
    compiled loop.

    Parameters
    ----------
    coefficients : numpy.ndarray, shape (3, 20)
        ``xi_n c`` [N/m^3].
    surface_friction : float
        ``mu_surf`` of the friction cap; negative for no cap.
    nx, ny, nz, vx, vy, vz : array_like
        Unit normal and unit velocity direction components [-], broadcasting.

    Returns
    -------
    sx, sy, sz : numpy.ndarray
        [N/m^3], each of the broadcast shape.
    """
    arrays = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in (nx, ny, nz, vx, vy, vz)))
    shape = arrays[0].shape
    flat = [np.ascontiguousarray(x.reshape(-1)) for x in arrays]
    out = np.empty((3, flat[0].size))
    _stress_loop(*flat, coefficients, float(surface_friction), out)
    return tuple(row.reshape(shape) for row in out)
