"""THE CORE: element stresses and resultants, vectorised over any batch axes.

The functions here trust their inputs (shapes as documented, unit normals,
finite or deliberately NaN values); the friendly layer in
:mod:`terradyn.simulate` validates.  NaN in gives NaN out.
"""

from __future__ import annotations

import numpy as np

from terradyn.conventions import (
    angles_from_cosines,
    element_frame,
    stress_direction_2d,
)

__all__ = ["cohesive_depth", "element_stresses", "resultants", "stress_per_depth"]


#: elements per block: small enough for the temporaries to stay in cache
BLOCK_SIZE = 1 << 14


def _stress_per_depth_block(normals, velocities, law, two_sided):
    *cosines, sign, leading = element_frame(normals, velocities, two_sided=two_sided)
    if hasattr(law, "alpha_from_cosines"):
        alpha_x, alpha_z = law.alpha_from_cosines(*cosines)
    else:
        alpha_x, alpha_z = law.alpha(*angles_from_cosines(*cosines))
    per_depth = stress_direction_2d(alpha_x, alpha_z, sign)
    # multiply by the mask (not np.where) so that NaN inputs stay NaN
    return per_depth * leading[..., None], leading


def stress_per_depth(normals, velocities, law, *, two_sided=False):
    """Stress per unit depth of each element and whether it leads.

    Large inputs are cut into blocks of :data:`BLOCK_SIZE` elements, so that
    temporaries stay in cache; the result does not depend on the block size.
    (Threads over blocks were tried and measured: on this project's 2-core
    machine they made the design sweep slower, so there are none.)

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
    two_sided : bool
        Thin open profiles: every moving element leads.

    Returns
    -------
    per_depth : numpy.ndarray, shape (..., n, 2)
        ``alpha_z z - alpha_x e`` in (x, z) [N/m^3], zero on trailing elements.
    leading : numpy.ndarray of bool, shape (..., n)
    """
    normals, velocities = np.broadcast_arrays(
        np.asarray(normals, dtype=float), np.asarray(velocities, dtype=float)
    )
    shape = normals.shape[:-1]
    size = int(np.prod(shape))
    if size <= 2 * BLOCK_SIZE:
        return _stress_per_depth_block(normals, velocities, law, two_sided)
    flat_normals = normals.reshape(size, 2)
    flat_velocities = velocities.reshape(size, 2)
    per_depth = np.empty((size, 2))
    leading = np.empty(size, dtype=bool)

    for start in range(0, size, BLOCK_SIZE):
        block = slice(start, min(size, start + BLOCK_SIZE))
        per_depth[block], leading[block] = _stress_per_depth_block(
            flat_normals[block], flat_velocities[block], law, two_sided
        )
    return per_depth.reshape((*shape, 2)), leading.reshape(shape)


def element_stresses(normals, velocities, depths, law, *, two_sided=False, active=None):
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
    two_sided : bool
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
    per_depth, leading = stress_per_depth(normals, velocities, law, two_sided=two_sided)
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
