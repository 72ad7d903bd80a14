"""THE CORE: element stresses and resultants, vectorised over any batch axes.

The functions here trust their inputs (shapes as documented, unit normals,
finite or deliberately NaN values); the friendly layer in
:mod:`terradyn.translation` and :mod:`terradyn.stepping` validate.  NaN in gives NaN out.
"""

from __future__ import annotations

import numpy as np

from terradyn.conventions import (
    angles_from_cosines,
    element_frame,
    frame_2d,
    stress_direction_2d,
)
from terradyn.jit import compiled
from terradyn.laws.fourier import FourierLaw, first_order_alpha
from terradyn.material import Material

__all__ = ["cohesive_depth", "element_stresses", "resultants", "stress_per_depth"]


#: elements per block of the NumPy path (laws without a compiled table): small
#: enough for the temporaries to stay in cache
BLOCK_SIZE = 1 << 14


@compiled
def _first_order_stress_loop(
    normals, velocities, depths, active, offset, closed, table, out, leading
):
    """The fused compiled path of :func:`element_stresses` for a first-order
    Fourier law (2 x 3 x 3 table: the Li 2013 and full term sets).

    Per element: :func:`~terradyn.conventions.frame_2d`,
    :func:`~terradyn.laws.fourier.first_order_alpha`, then the masks and the
    depth weight in the order of the NumPy path (``per_depth * leading *
    weight``), so that NaN stays NaN.  ``depths`` and ``active`` of size 0 mean
    "per unit depth" and "all active".  Everything is written out in this one
    loop: moving the last step into a helper taking arrays made it five times
    slower (measured, also with numba's ``inline="always"``).
    """
    with_depths = depths.shape[0] > 0
    with_active = active.shape[0] > 0
    for i in range(normals.shape[0]):
        c2b, s2b, cg, sg, sign, lead = frame_2d(
            normals[i, 0], normals[i, 1], velocities[i, 0], velocities[i, 1], closed
        )
        alpha_x, alpha_z = first_order_alpha(c2b, s2b, cg, sg, table)
        mask = 1.0 if lead else 0.0
        per_x = (-alpha_x * sign) * mask
        per_z = alpha_z * mask
        if with_depths:
            depth = depths[i]
            weight = (depth + offset) * (1.0 if depth > 0.0 else 0.0)
            if with_active:
                weight = weight * active[i]
            per_x = per_x * weight
            per_z = per_z * weight
        out[i, 0] = per_x
        out[i, 1] = per_z
        leading[i] = lead


def _first_order_table(law):
    """The compiled table of a first-order Fourier law, bare or in a
    :class:`~terradyn.Material`; None for any other law, which takes the
    blocked NumPy path."""
    # exact types: a subclass may override alpha, and then its own alpha must be used
    inner = law.law if type(law) is Material else law
    if type(inner) is not FourierLaw or inner.table.shape != (2, 3, 3):
        return None
    return inner.table


def _stress_per_depth_block(normals, velocities, law, closed):
    *cosines, sign, leading = element_frame(normals, velocities, closed=closed)
    if hasattr(law, "alpha_from_cosines"):
        alpha_x, alpha_z = law.alpha_from_cosines(*cosines)
    else:
        alpha_x, alpha_z = law.alpha(*angles_from_cosines(*cosines))
    per_depth = stress_direction_2d(alpha_x, alpha_z, sign)
    # multiply by the mask (not np.where) so that NaN inputs stay NaN
    return per_depth * leading[..., None], leading


def _compiled_stresses(normals, velocities, depths, active, law, table, closed):
    """Broadcast, flatten and run :func:`_first_order_stress_loop`."""
    normals = normals_in = np.asarray(normals, dtype=float)
    velocities = velocities_in = np.asarray(velocities, dtype=float)
    extras = [None if values is None else np.asarray(values, dtype=float)
              for values in (depths, active)]  # fmt: skip
    motion_shape = np.broadcast_shapes(normals.shape[:-1], velocities.shape[:-1])
    shape = np.broadcast_shapes(motion_shape, *(e.shape for e in extras if e is not None))

    def flat(values, tail=()):
        return np.ascontiguousarray(np.broadcast_to(values, (*shape, *tail)).reshape(-1, *tail))

    normals, velocities = flat(normals, (2,)), flat(velocities, (2,))
    depths, active = (np.empty(0) if e is None else flat(e) for e in extras)
    out = np.empty((normals.shape[0], 2))
    leading = np.empty(normals.shape[0], dtype=bool)
    offset = cohesive_depth(law)
    _first_order_stress_loop(
        normals, velocities, depths, active, offset, bool(closed), table, out, leading
    )
    if out.size == 0 and int(np.prod(motion_shape)) > 0:
        # an empty axis from depths or masks alone: no element was evaluated, but the
        # leading set of the (non-empty) motion is still defined
        leading = element_frame(*np.broadcast_arrays(normals_in, velocities_in),
                                closed=closed)[-1]  # fmt: skip
        return out.reshape((*shape, 2)), leading
    return out.reshape((*shape, 2)), _motion_part(leading.reshape(shape), motion_shape)


def _motion_part(leading, motion_shape):
    """``leading`` of the shape of normals and velocities alone (as the NumPy path
    gives it): it does not vary along axes that only depths or masks add."""
    extra = leading.ndim - len(motion_shape)
    index = (0,) * extra + tuple(
        slice(0, 1) if size == 1 else slice(None) for size in motion_shape
    )
    part = leading[index].reshape(motion_shape)
    return part[()] if motion_shape == () else part


def stress_per_depth(normals, velocities, law, *, closed=True):
    """Stress per unit depth of each element and whether it leads.

    A first-order Fourier law (the Li 2013 and full term sets, alone or in a
    :class:`~terradyn.Material`) is evaluated by one compiled loop
    (:mod:`terradyn.jit`) that does frame, law and masks per element.  Any
    other law takes the NumPy path: the compiled frame, then the law on arrays,
    in blocks of :data:`BLOCK_SIZE` elements so that temporaries stay in cache
    (the result does not depend on the block size).  Threads over blocks were
    tried and measured: on this project's 2-core machine they made the design
    sweep slower, so there are none.

    Parameters
    ----------
    normals : numpy.ndarray, shape (..., n, 2)
        Unit normals in the fixed frame [-].
    velocities : numpy.ndarray, shape (..., n, 2)
        Element velocities [m/s] (broadcasting).
    law : stress law
        ``alpha(beta, gamma) -> (alpha_x, alpha_z)`` [N/m^3]; if it also has
        ``alpha_from_cosines`` (as :class:`~terradyn.laws.FourierLaw` does),
        that is used and no angle is ever evaluated.
    closed : bool
        True (default) for a closed body; False for thin open profiles, on
        which every moving element leads.

    Returns
    -------
    per_depth : numpy.ndarray, shape (..., n, 2)
        ``alpha_z z - alpha_x e`` in (x, z) [N/m^3], zero on trailing elements.
    leading : numpy.ndarray of bool, shape (..., n)
    """
    table = _first_order_table(law)
    if table is not None:
        return _compiled_stresses(normals, velocities, None, None, law, table, closed)
    normals, velocities = np.broadcast_arrays(
        np.asarray(normals, dtype=float), np.asarray(velocities, dtype=float)
    )
    shape = normals.shape[:-1]
    size = int(np.prod(shape))
    if size <= 2 * BLOCK_SIZE:
        return _stress_per_depth_block(normals, velocities, law, closed)
    flat_normals = normals.reshape(size, 2)
    flat_velocities = velocities.reshape(size, 2)
    per_depth = np.empty((size, 2))
    leading = np.empty(size, dtype=bool)

    for start in range(0, size, BLOCK_SIZE):
        block = slice(start, min(size, start + BLOCK_SIZE))
        per_depth[block], leading[block] = _stress_per_depth_block(
            flat_normals[block], flat_velocities[block], law, closed
        )
    return per_depth.reshape((*shape, 2)), leading.reshape(shape)


def element_stresses(normals, velocities, depths, law, *, closed=True, active=None):
    """Stress on each element: ``alpha(beta, gamma) * (depth + c)`` on leading,
    submerged (and, if given, active) elements, zero elsewhere; ``c`` is the
    material's :attr:`~terradyn.Material.cohesive_depth` (0 unless it has a
    cohesive offset).

    Parameters
    ----------
    normals : numpy.ndarray, shape (..., n, 2)
        Unit normals [-].
    velocities : numpy.ndarray, shape (..., n, 2)
        Element velocities [m/s].
    depths : numpy.ndarray, shape (..., n)
        Depth of each element centre below the free surface, >= 0 [m].
    law : stress law
        ``alpha(beta, gamma) -> (alpha_x, alpha_z)`` [N/m^3].
    closed : bool
        See :func:`stress_per_depth`.
    active : numpy.ndarray of bool, shape (..., n), optional
        Extra mask, e.g. not screened by shadowing.

    Returns
    -------
    stresses : numpy.ndarray, shape (..., n, 2)
        (x, z) stress vectors [Pa].
    leading : numpy.ndarray of bool, shape (..., n)

    Examples
    --------
    >>> import terradyn as td
    >>> law = td.materials.get("li2013-generic")
    >>> s, lead = element_stresses([[0.0, -1.0]], [[0.0, -1.0]], [0.1], law)
    >>> float(s[0, 1])                          # 1 N/cm^3 * 10 cm = 1e5 Pa, upward
    100000.0
    >>> abs(float(s[0, 0])) < 1e-9              # cos(90 deg) is 6e-17: rounding only
    True
    """
    table = _first_order_table(law)
    if table is not None:
        return _compiled_stresses(normals, velocities, depths, active, law, table, closed)
    per_depth, leading = stress_per_depth(normals, velocities, law, closed=closed)
    depths = np.asarray(depths, dtype=float)
    weight = (depths + cohesive_depth(law)) * (depths > 0)  # NaN * False is NaN: NaN stays NaN
    if active is not None:
        weight = weight * np.asarray(active)
    return per_depth * weight[..., None], leading


def cohesive_depth(law):
    """Extra depth [m] that a cohesive offset adds to every submerged element:
    :attr:`terradyn.Material.cohesive_depth`, 0 for a bare law."""
    return float(getattr(law, "cohesive_depth", 0.0))


def resultants(stresses, areas, centres, point=(0.0, 0.0)):
    """Net force and moment of element stresses.

    Parameters
    ----------
    stresses : numpy.ndarray, shape (..., n, 2)
        [Pa].
    areas : numpy.ndarray, shape (..., n)
        [m^2].
    centres : numpy.ndarray, shape (..., n, 2)
        Element centres [m], same frame as ``point``.
    point : array_like, shape (..., 2)
        Point the moment is taken about [m].

    Returns
    -------
    force : numpy.ndarray, shape (..., 2)
        (Fx, Fz) [N].
    moment : numpy.ndarray, shape (...)
        ``sum (r_x F_z - r_z F_x)`` [N m], counter-clockwise positive.
    """
    forces = np.asarray(stresses) * np.asarray(areas)[..., None]
    r = np.asarray(centres) - np.asarray(point, dtype=float)[..., None, :]
    moment = np.sum(r[..., 0] * forces[..., 1] - r[..., 1] * forces[..., 0], axis=-1)
    return forces.sum(axis=-2), moment
