"""3D element stresses and resultants, vectorised over any batch axes.

Rules (the 3D form of :mod:`terradyn.conventions`):

* A face of a closed body leads when ``n . v > PARALLEL_TOLERANCE |v|``
  (the same tolerance as in 2D): faces parallel to their motion, such as the
  side wall of a footpad pushed straight down, carry no stress.
* An element of an open (two-sided) shell meets the medium with the face
  that looks along its motion: its normal is flipped where ``n . v < 0``, and
  every moving element leads (as 2D two-sided plates do).
* Only submerged elements (centroid below the free surface) carry stress.
  The quasi-static stress is ``law.stress_per_depth(n, v/|v|) * (depth +
  cohesion / alpha_z(0, 90 deg))``: a cohesive offset [Pa] enters as the
  stress intercept at zero depth, along the direction of the frictional
  stress.
* Dynamic RFT (Agarwal, Karsai, Goldman and Kamrin 2021, Sci. Adv.): the
  inertial stress ``-lambda rho (v . n)^2 n`` on leading submerged elements,
  opposing the normal motion [Pa]; it is added when ``inertia`` (``lambda
  rho`` [kg/m^3]) is non-zero.

The functions trust their inputs (documented shapes, unit normals); the
friendly layer (:func:`terradyn.simulate`) validates.  NaN in gives NaN out.
"""

from __future__ import annotations

import numpy as np

from terradyn.conventions import PARALLEL_TOLERANCE

__all__ = ["element_stresses_3d", "facing_normals", "resultants_3d", "vertical_scale"]


def facing_normals(normals, velocities, *, closed=True):
    """Normals of the faces that meet the medium, and which elements lead.

    Parameters
    ----------
    normals : numpy.ndarray, shape (..., n, 3)
        Unit normals [-].
    velocities : numpy.ndarray, shape (..., n, 3)
        Element velocities [m/s].
    closed : bool
        Closed body (outward normals) or open two-sided shell.

    Returns
    -------
    normals : numpy.ndarray, shape (..., n, 3)
        Flipped toward the motion for an open shell.
    leading : numpy.ndarray of bool, shape (..., n)
    normal_speed : numpy.ndarray, shape (..., n)
        ``n . v`` with the returned normals [m/s].
    """
    normals, velocities = np.broadcast_arrays(
        np.asarray(normals, dtype=float), np.asarray(velocities, dtype=float)
    )
    speed = np.linalg.norm(velocities, axis=-1)
    dot = np.sum(normals * velocities, axis=-1)
    if closed:
        return normals, dot > PARALLEL_TOLERANCE * speed, dot
    flip = np.where(dot < 0, -1.0, 1.0)
    return normals * flip[..., None], speed > 0, dot * flip


def vertical_scale(law):
    """``alpha_z`` of a horizontal face pushed straight down [N/m^3]."""
    down = np.array([0.0, 0.0, -1.0])
    return float(law.stress_per_depth(down, down)[2])


def element_stresses_3d(
    normals, velocities, depths, law, *, closed=True, cohesion=0.0, inertia=0.0, active=None
):
    """Stress on each element [Pa]: quasi-static RFT plus optional inertia.

    Parameters
    ----------
    normals : numpy.ndarray, shape (..., n, 3)
        Unit normals in the fixed frame [-].
    velocities : numpy.ndarray, shape (..., n, 3)
        Element velocities [m/s].
    depths : numpy.ndarray, shape (..., n)
        Depth of each element centroid below the free surface [m]; <= 0 is
        out of the medium.
    law : 3D stress law
        ``stress_per_depth(normals, directions)`` [N/m^3] (see
        :func:`terradyn.laws.as_law3d`).
    closed : bool
        See :func:`facing_normals`.
    cohesion : float
        Cohesive offset [Pa].
    inertia : float
        ``lambda rho`` [kg/m^3] of the dynamic-RFT inertial stress; 0 for
        quasi-static RFT.
    active : numpy.ndarray of bool, shape (..., n), optional
        Extra mask.

    Returns
    -------
    stresses : numpy.ndarray, shape (..., n, 3)
        [Pa] on the body, in the fixed frame.
    leading : numpy.ndarray of bool, shape (..., n)

    Examples
    --------
    >>> from terradyn.laws import RFT3DLaw
    >>> s, lead = element_stresses_3d([[0, 0, -1.0]], [[0, 0, -1.0]], [0.1], RFT3DLaw(1e6))
    >>> (s.round(1) + 0.0).tolist()          # + 0.0 turns -0.0 into 0.0
    [[0.0, 0.0, 87576.1]]
    """
    normals, leading, normal_speed = facing_normals(normals, velocities, closed=closed)
    velocities = np.asarray(velocities, dtype=float)
    speed = np.linalg.norm(velocities, axis=-1)
    directions = velocities / np.where(speed > 0, speed, 1.0)[..., None]
    per_depth = law.stress_per_depth(normals, directions)
    depths = np.asarray(depths, dtype=float)
    submerged = depths > 0
    effective = depths
    if cohesion:
        effective = depths + float(cohesion) / vertical_scale(law)
    mask = leading & submerged
    if active is not None:
        mask = mask & np.asarray(active, dtype=bool)
    # multiply by masks (not np.where) so that NaN inputs stay NaN
    weight = effective * mask  # NaN * False is NaN: NaN depths stay NaN
    stresses = per_depth * weight[..., None]
    if inertia:
        stresses = stresses - (float(inertia) * normal_speed**2 * mask)[..., None] * normals
    return stresses, leading


def resultants_3d(stresses, areas, centres, point=(0.0, 0.0, 0.0)):
    """Net force and moment of element stresses.

    Parameters
    ----------
    stresses : numpy.ndarray, shape (..., n, 3)
        [Pa].
    areas : numpy.ndarray, shape (..., n)
        [m^2].
    centres : numpy.ndarray, shape (..., n, 3)
        Element centroids [m], same frame as ``point``.
    point : array_like, shape (..., 3)
        Point the moment is taken about [m].

    Returns
    -------
    force : numpy.ndarray, shape (..., 3)
        [N].
    moment : numpy.ndarray, shape (..., 3)
        ``sum r x F`` about ``point`` [N m].
    """
    forces = np.asarray(stresses) * np.asarray(areas)[..., None]
    r = np.asarray(centres) - np.asarray(point, dtype=float)[..., None, :]
    return forces.sum(axis=-2), np.cross(r, forces).sum(axis=-2)
