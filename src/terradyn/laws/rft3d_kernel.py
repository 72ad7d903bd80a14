"""The compiled 3D-RFT stress of one element in the fixed frame.

:func:`cubic_stress` is the only implementation of the law in the fixed
frame (``alpha = f1 n + f2 v - f3 z``, with the upward-normal rule and the
optional friction cap of :mod:`terradyn.laws.rft3d`); :func:`rft3d_stress`
(one element), :func:`rft3d_stress_loop` (a loop over elements, which the
value :class:`terradyn.laws.rft3d.RFT3DLaw` and the evaluator's kernel run)
and :func:`rft3d_stress_arrays` call it.  The tests check it against the
angle-based reference forms of :mod:`terradyn.laws.rft3d_reference`.

Why a loop of its own, and why the helpers are inlined: evaluated element by
element inside a longer loop, the three 20-term sums are chains of dependent
fused multiply-adds, and the processor waits on them (about 40 ns per
leading face of the evaluator's 1,920-face sphere).  In a loop of their own,
with the coefficients loaded before the loop (:func:`_coefficient_rows`:
loaded inside, they could alias the output, and LLVM would load them again
per element and not vectorise) and the law written without branches (the
upward-normal rule and the cap are selects), LLVM evaluates four elements
per instruction: 7-9 us for 960 elements against 22-24 us for the same loop
calling the law as a function (measured with throwaway scripts, on random
normals and velocities).  The helpers take tuples of floats, which LLVM did
not inline from a separate function, so they are inlined at numba's level
(``compiled(inline=True)``).  The results are those of the element-by-element
form bit for bit without the cap, and to 1.4e-16 of the largest force with
it (the capped sum may now be fused into one multiply-add).
"""

from __future__ import annotations

import math

import numpy as np

from terradyn.conventions import WALL_TOLERANCE
from terradyn.jit import compiled

__all__ = ["cubic_stress", "rft3d_stress", "rft3d_stress_arrays", "rft3d_stress_loop"]


@compiled(inline=True)
def _coefficient_rows(k):
    """The three rows of ``k`` (3, 20) as tuples: loaded once, before a loop."""
    return (
        (k[0, 0], k[0, 1], k[0, 2], k[0, 3], k[0, 4], k[0, 5], k[0, 6], k[0, 7], k[0, 8], k[0, 9],
         k[0, 10], k[0, 11], k[0, 12], k[0, 13], k[0, 14], k[0, 15], k[0, 16], k[0, 17],
         k[0, 18], k[0, 19]),
        (k[1, 0], k[1, 1], k[1, 2], k[1, 3], k[1, 4], k[1, 5], k[1, 6], k[1, 7], k[1, 8], k[1, 9],
         k[1, 10], k[1, 11], k[1, 12], k[1, 13], k[1, 14], k[1, 15], k[1, 16], k[1, 17],
         k[1, 18], k[1, 19]),
        (k[2, 0], k[2, 1], k[2, 2], k[2, 3], k[2, 4], k[2, 5], k[2, 6], k[2, 7], k[2, 8], k[2, 9],
         k[2, 10], k[2, 11], k[2, 12], k[2, 13], k[2, 14], k[2, 15], k[2, 16], k[2, 17],
         k[2, 18], k[2, 19]),
    )  # fmt: skip


@compiled(inline=True)
def _row_sum(c, t):
    """``sum_j c[j] t[j]`` over the 20 basis terms ``t``, written out in the
    order of a loop from 0.0 (the same numbers)."""
    return (
        0.0
        + c[0] * t[0] + c[1] * t[1] + c[2] * t[2] + c[3] * t[3] + c[4] * t[4]
        + c[5] * t[5] + c[6] * t[6] + c[7] * t[7] + c[8] * t[8] + c[9] * t[9]
        + c[10] * t[10] + c[11] * t[11] + c[12] * t[12] + c[13] * t[13] + c[14] * t[14]
        + c[15] * t[15] + c[16] * t[16] + c[17] * t[17] + c[18] * t[18] + c[19] * t[19]
    )  # fmt: skip


@compiled(inline=True)
def cubic_stress(nx, ny, nz, vx, vy, vz, rows, surface_friction):
    """``xi_n alpha`` [N/m^3] of one element, the coefficients given as the
    tuples of :func:`_coefficient_rows` (the one implementation of the law in
    the fixed frame; :func:`rft3d_stress` and :func:`rft3d_stress_loop` call it).

    Branch-free (the upward-normal rule and the cap are selects), and inlined
    into its callers, so that a loop over elements is vectorised (module notes).
    """
    # the plate's lower normal (:mod:`terradyn.laws.rft3d` notes); a wall (|n_z| within the
    # float32 noise of terradyn.conventions.WALL_TOLERANCE) keeps its own normal
    up = nz > WALL_TOLERANCE
    nx = -nx if up else nx
    ny = -ny if up else ny
    nz = -nz if up else nz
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
    f1 = _row_sum(rows[0], basis)
    f2 = _row_sum(rows[1], basis)
    f3 = _row_sum(rows[2], basis)
    sx = f1 * nx + f2 * vx
    sy = f1 * ny + f2 * vy
    sz = f1 * nz + f2 * vz - f3
    if surface_friction >= 0.0:  # friction_cap, per element
        along = sx * nx + sy * ny + sz * nz
        px, py, pz = along * nx, along * ny, along * nz
        tx, ty, tz = sx - px, sy - py, sz - pz
        size = math.sqrt(tx * tx + ty * ty + tz * tz)
        limit = surface_friction * abs(along)
        factor = limit / size if size > limit else 1.0  # t * 1.0 is t: the same numbers
        sx, sy, sz = px + tx * factor, py + ty * factor, pz + tz * factor
    return sx, sy, sz


@compiled
def rft3d_stress(nx, ny, nz, vx, vy, vz, coefficients, surface_friction):
    """``xi_n alpha`` [N/m^3] of one element (compiled;
    :meth:`~terradyn.laws.rft3d.RFT3DLaw.stress_per_depth` element by element).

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
    return cubic_stress(nx, ny, nz, vx, vy, vz, _coefficient_rows(coefficients), surface_friction)


@compiled(inputs=("nx", "ny", "nz", "vx", "vy", "vz", "coefficients"))
def rft3d_stress_loop(nx, ny, nz, vx, vy, vz, coefficients, surface_friction, out, count):
    """:func:`cubic_stress` of elements ``0 .. count - 1`` into ``out``: the
    vectorised loop (module notes).

    Parameters
    ----------
    nx, ny, nz, vx, vy, vz : numpy.ndarray, shape (>= m,)
        Unit normals of the faces that meet the medium and unit velocity
        directions [-] (only the first ``count`` are read).
    coefficients : numpy.ndarray, shape (3, 20)
        ``xi_n c`` [N/m^3].
    surface_friction : float
        ``mu_surf`` of the friction cap; negative for no cap.
    out : numpy.ndarray, shape (3, >= m)
        Receives the stresses [N/m^3]; it must not overlap the inputs.
    count : int
        ``m``, the number of elements.
    """
    rows = _coefficient_rows(coefficients)
    for i in range(count):
        out[0, i], out[1, i], out[2, i] = cubic_stress(
            nx[i], ny[i], nz[i], vx[i], vy[i], vz[i], rows, surface_friction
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
    rft3d_stress_loop(*flat, coefficients, float(surface_friction), out, out.shape[1])
    return tuple(row.reshape(shape) for row in out)
