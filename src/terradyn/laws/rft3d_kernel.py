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
def _row_sum(k, row, t):
    """``sum_j k[row, j] t[j]`` over the 20 basis terms ``t``, written out in the
    order of a loop from 0.0 (the same numbers): numba schedules this better
    than a loop over the tuple (``evaluate_unchecked`` of the 1,920-face sphere
    of ``benchmarks/bench_evaluator.py`` at 2,000 new poses: 101-103 us with
    the loop, 85-88 us written out, measured once by alternating the two)."""
    return (
        0.0
        + k[row, 0] * t[0] + k[row, 1] * t[1] + k[row, 2] * t[2] + k[row, 3] * t[3]
        + k[row, 4] * t[4] + k[row, 5] * t[5] + k[row, 6] * t[6] + k[row, 7] * t[7]
        + k[row, 8] * t[8] + k[row, 9] * t[9] + k[row, 10] * t[10] + k[row, 11] * t[11]
        + k[row, 12] * t[12] + k[row, 13] * t[13] + k[row, 14] * t[14] + k[row, 15] * t[15]
        + k[row, 16] * t[16] + k[row, 17] * t[17] + k[row, 18] * t[18] + k[row, 19] * t[19]
    )  # fmt: skip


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
    basis = (
        1.0,
        x1,
        x2,
        x3,
        a,
        b,
        c,
        x1 * x2,
        x2 * x3,
        x3 * x1,
        a * x1,
        b * x2,
        c * x3,
        b * x1,
        a * x2,
        c * x2,
        b * x3,
        a * x3,
        c * x1,
        x1 * x2 * x3,
    )  # fmt: skip  (BASIS_ORDER)
    f1 = _row_sum(coefficients, 0, basis)
    f2 = _row_sum(coefficients, 1, basis)
    f3 = _row_sum(coefficients, 2, basis)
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
