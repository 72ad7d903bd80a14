"""THE CORE: element stresses and resultants, in 2D and 3D, vectorised over
any batch axes.

One :func:`element_stresses` and one :func:`resultants` serve both dimensions:
the last axis of the arrays (2 for the x-z plane, 3 for space) decides.

2D (``normals`` of shape ``(..., n, 2)``): the Li 2013 Fourier law on the
angles of :mod:`terradyn.conventions`; a first-order Fourier law takes one
compiled loop (:func:`_first_order_stress_loop`), any other law the blocked
NumPy path of :func:`stress_per_depth`.

3D (``normals`` of shape ``(..., n, 3)``), the 3D form of the same rules:

* A face of a closed body leads when ``n . v > WALL_TOLERANCE |v|``
  (:data:`terradyn.conventions.WALL_TOLERANCE`, set from float32 normal
  noise): faces parallel to their motion, such as the side wall of a footpad
  pushed straight down, carry no stress, whatever the noise in their normals.
* An element of an open (two-sided) shell meets the medium with the face
  that looks along its motion: its normal is flipped where ``n . v < 0``, and
  every moving element leads (as 2D open profiles do); an edge-on element
  (``|n . v| <= WALL_TOLERANCE |v|``) meets it with both sides, its stress
  the mean of the two, so that noise cannot pick a side.
* The quasi-static stress is ``law.stress_per_depth(n, v/|v|) * (depth +
  c)`` with the 3D law of :func:`terradyn.laws.as_law3d` (a 2D law through
  the Treers et al. 2021 projection).

In both dimensions:

* Only submerged elements carry stress: by default an element whose centre
  is below the free surface (``depth > 0``), at its centre's depth; with
  ``fractions`` (:mod:`terradyn.clipping`, what every simulation path
  passes) an element carries its submerged part, at its effective depth.
* The cohesive offset [Pa] of the material (:func:`cohesive_offset`) enters
  as the extra depth ``c = offset / alpha_z`` of every submerged element,
  ``alpha_z`` the law's stress per depth on a horizontal face pushed
  straight down (:func:`cohesive_depth`): the stress intercept at zero
  depth, along the direction of the frictional stress.
* Dynamic RFT (Agarwal, Karsai, Goldman and Kamrin 2021, Sci. Adv.): the
  inertial stress ``-lambda rho (v . n)^2 n`` on leading submerged elements,
  opposing the normal motion [Pa] (``n`` the face meeting the medium); it is
  added when ``inertia`` (``lambda rho`` [kg/m^3]) is non-zero.

The functions here trust their inputs (shapes as documented, unit normals,
finite or deliberately NaN values); the friendly layer in
:mod:`terradyn.translation` and :mod:`terradyn.stepping` validate.  NaN in
gives NaN out.
"""

from __future__ import annotations

import numpy as np

from terradyn.conventions import (
    WALL_TOLERANCE,
    angles_from_cosines,
    element_frame,
    frame_2d,
    stress_direction_2d,
)
from terradyn.jit import compiled
from terradyn.laws.fourier import FourierLaw, first_order_alpha
from terradyn.laws.projection import as_law3d
from terradyn.material import Material

__all__ = [
    "cohesive_depth",
    "cohesive_offset",
    "element_stresses",
    "facing_normals",
    "resultants",
    "stress_per_depth",
    "vertical_scale",
]


#: elements per block of the NumPy path (laws without a compiled table): small
#: enough for the temporaries to stay in cache
BLOCK_SIZE = 1 << 14


@compiled
def _first_order_stress_loop(
    normals, velocities, depths, active, offset, closed, table, out, leading, fractions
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
    with_fractions = fractions.shape[0] > 0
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
            if with_fractions:
                weight = depth + offset * fractions[i]
            else:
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


def _compiled_stresses(normals, velocities, depths, active, law, table, closed, fractions=None):
    """Broadcast, flatten and run :func:`_first_order_stress_loop`."""
    normals = normals_in = np.asarray(normals, dtype=float)
    velocities = velocities_in = np.asarray(velocities, dtype=float)
    extras = [None if values is None else np.asarray(values, dtype=float)
              for values in (depths, active, fractions)]  # fmt: skip
    motion_shape = np.broadcast_shapes(normals.shape[:-1], velocities.shape[:-1])
    shape = np.broadcast_shapes(motion_shape, *(e.shape for e in extras if e is not None))

    def flat(values, tail=()):
        return np.ascontiguousarray(np.broadcast_to(values, (*shape, *tail)).reshape(-1, *tail))

    normals, velocities = flat(normals, (2,)), flat(velocities, (2,))
    depths, active, fractions = (np.empty(0) if e is None else flat(e) for e in extras)
    out = np.empty((normals.shape[0], 2))
    leading = np.empty(normals.shape[0], dtype=bool)
    offset = cohesive_depth(law)
    _first_order_stress_loop(
        normals, velocities, depths, active, offset, bool(closed), table, out, leading, fractions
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
    index = (0,) * extra + tuple(slice(0, 1) if size == 1 else slice(None) for size in motion_shape)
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


def cohesive_offset(material):
    """Cohesive offset of a material [Pa]: the stress intercept at zero depth
    of a horizontal plate pushed straight down; 0 for a bare law.

    The one place the core reads the field, so that its name is written once.
    """
    return float(getattr(material, "cohesive_offset", 0.0) or 0.0)


def vertical_scale(law):
    """``alpha_z`` of a horizontal face pushed straight down [N/m^3].

    Parameters
    ----------
    law : 2D or 3D stress law, or Material
        A 3D law (``stress_per_depth(normals, directions)``) or a 2D law
        (``alpha(beta, gamma)``, at ``beta = 0``, ``gamma = 90 deg``).

    Returns
    -------
    float
    """
    if hasattr(law, "stress_per_depth"):
        down = np.array([0.0, 0.0, -1.0])
        return float(law.stress_per_depth(down, down)[2])
    return float(law.alpha(0.0, np.pi / 2)[1])


def cohesive_depth(material, *, law=None):
    """Extra depth [m] that a cohesive offset adds to every submerged element:
    ``cohesive_offset(material) / vertical_scale(law)`` (0 without an offset).

    Parameters
    ----------
    material : Material or stress law
        Where the offset comes from (:func:`cohesive_offset`).
    law : stress law, optional
        The law whose vertical scale sets the depth: the material's own 2D
        law by default; the 3D law actually used in 3D (its projection, for
        a 2D law).

    Returns
    -------
    float
    """
    offset = cohesive_offset(material)
    if not offset:
        return 0.0
    return offset / vertical_scale(material if law is None else law)


def facing_normals(normals, velocities, *, closed=True):
    """Normals of the faces that meet the medium, and which elements lead.

    Parameters
    ----------
    normals : numpy.ndarray, shape (..., n, d)
        Unit normals [-], ``d`` = 2 or 3.
    velocities : numpy.ndarray, shape (..., n, d)
        Element velocities [m/s].
    closed : bool
        Closed body (outward normals) or open two-sided shell.

    Returns
    -------
    normals : numpy.ndarray, shape (..., n, d)
        Flipped toward the motion for an open shell.
    leading : numpy.ndarray of bool, shape (..., n)
        The 3D leading test (module notes); in 2D, :func:`element_stresses`
        takes ``leading`` from :mod:`terradyn.conventions` instead.
    normal_speed : numpy.ndarray, shape (..., n)
        ``n . v`` with the returned normals [m/s].
    """
    normals, velocities = np.broadcast_arrays(
        np.asarray(normals, dtype=float), np.asarray(velocities, dtype=float)
    )
    speed = np.linalg.norm(velocities, axis=-1)
    dot = np.sum(normals * velocities, axis=-1)
    if closed:
        return normals, dot > WALL_TOLERANCE * speed, dot
    flip = np.where(dot < 0, -1.0, 1.0)
    return normals * flip[..., None], speed > 0, dot * flip


def _dimension(normals, name="normals"):
    d = np.shape(normals)[-1] if np.ndim(normals) else 0
    if d not in (2, 3):
        raise ValueError(f"{name}: expected a last axis of 2 (x, z) or 3 (x, y, z), got {d}")
    return d


def element_stresses(normals, velocities, depths, material, *, closed=True, inertia=0.0,
                     active=None, fractions=None):  # fmt: skip
    """Stress on each element [Pa], in 2D or 3D: quasi-static RFT
    ``stress per depth * (depth + c)`` on leading, submerged (and, if given,
    active) elements, zero elsewhere, plus the optional inertial stress.

    ``c`` is :func:`cohesive_depth` (0 unless the material has a cohesive
    offset); module notes for the rules.  With ``fractions``, ``depths`` are
    the effective depths of elements that may cross the surface
    (:func:`terradyn.clipping.effective_depths`) and the stress is the mean
    over the element, ``stress per depth * (depth + c f)`` (plus ``f`` times
    the inertial stress).

    Parameters
    ----------
    normals : numpy.ndarray, shape (..., n, d)
        Unit normals in the fixed frame [-]; ``d`` = 2 (x, z) or 3.
    velocities : numpy.ndarray, shape (..., n, d)
        Element velocities [m/s] (broadcasting).
    depths : numpy.ndarray, shape (..., n)
        Depth of each element centre below the free surface [m]; <= 0 is
        out of the medium.
    material : Material or stress law
        2D: ``alpha(beta, gamma) -> (alpha_x, alpha_z)`` [N/m^3].  3D: a 3D
        law, a 2D law (Treers et al. 2021 projection) or a Material
        (:func:`terradyn.laws.as_law3d`).  A :class:`~terradyn.Material`
        also supplies its cohesive offset.
    closed : bool
        True (default) for a closed body; False for open profiles and
        shells, on which every moving element leads.
    inertia : float
        ``lambda rho`` [kg/m^3] of the dynamic-RFT inertial stress; 0 for
        quasi-static RFT.
    active : numpy.ndarray of bool, shape (..., n), optional
        Extra mask, e.g. not screened by shadowing.
    fractions : numpy.ndarray, shape (..., n), optional
        Submerged fraction of each element [-] (docs/model.md, "Depth of an
        element"); None: the centre rule (``depths`` of the centres,
        ``f = [depth > 0]``).

    Returns
    -------
    stresses : numpy.ndarray, shape (..., n, d)
        Stress vectors on the body [Pa], in the fixed frame.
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
    >>> from terradyn.laws import RFT3DLaw
    >>> s, lead = element_stresses([[0, 0, -1.0]], [[0, 0, -1.0]], [0.1], RFT3DLaw(1e6))
    >>> (s.round(1) + 0.0).tolist()          # + 0.0 turns -0.0 into 0.0
    [[0.0, 0.0, 87576.1]]
    """
    if _dimension(normals) == 3:
        return _stresses_3d(normals, velocities, depths, material, closed=closed,
                            inertia=inertia, active=active, fractions=fractions)  # fmt: skip
    table = _first_order_table(material)
    if table is not None:
        stresses, leading = _compiled_stresses(
            normals, velocities, depths, active, material, table, closed, fractions
        )
    else:
        per_depth, leading = stress_per_depth(normals, velocities, material, closed=closed)
        depths = np.asarray(depths, dtype=float)
        # NaN * False is NaN: NaN stays NaN
        if fractions is None:
            weight = (depths + cohesive_depth(material)) * (depths > 0)
        else:
            weight = depths + cohesive_depth(material) * np.asarray(fractions, dtype=float)
        if active is not None:
            weight = weight * np.asarray(active)
        stresses = per_depth * weight[..., None]
    if inertia:
        stresses = stresses + _inertial(normals, velocities, depths, leading, closed, inertia,
                                        active, fractions)  # fmt: skip
    return stresses, leading


def _inertial(normals, velocities, depths, leading, closed, inertia, active, fractions):
    """``-inertia (n . v)^2 n`` on leading, submerged, active elements [Pa]
    (times the submerged fraction, when given)."""
    facing, _, normal_speed = facing_normals(normals, velocities, closed=closed)
    mask = leading & (np.asarray(depths, dtype=float) > 0)
    if active is not None:
        mask = mask & np.asarray(active, dtype=bool)
    scale = normal_speed**2 * mask
    if fractions is not None:
        scale = scale * np.asarray(fractions, dtype=float)
    return -(float(inertia) * scale)[..., None] * facing


def _stresses_3d(normals, velocities, depths, material, *, closed, inertia, active, fractions):
    """The 3D branch of :func:`element_stresses` (module notes)."""
    law = as_law3d(material)
    normals, leading, normal_speed = facing_normals(normals, velocities, closed=closed)
    velocities = np.asarray(velocities, dtype=float)
    speed = np.linalg.norm(velocities, axis=-1)
    directions = velocities / np.where(speed > 0, speed, 1.0)[..., None]
    per_depth = law.stress_per_depth(normals, directions)
    if not closed:  # edge-on elements of an open shell: the mean of both sides
        edge = np.broadcast_to(np.abs(normal_speed) <= WALL_TOLERANCE * speed, per_depth.shape[:-1])
        if edge.any():
            per_depth = np.array(per_depth)
            flipped = np.broadcast_to(normals, per_depth.shape)[edge]
            along = np.broadcast_to(directions, per_depth.shape)[edge]
            per_depth[edge] = 0.5 * (per_depth[edge] + law.stress_per_depth(-flipped, along))
    depths = np.asarray(depths, dtype=float)
    offset = cohesive_depth(material, law=law)
    if fractions is None:
        submerged = depths > 0
        share = submerged
        effective = depths + offset if offset else depths
    else:  # effective depths and submerged fractions (terradyn.clipping)
        share = np.asarray(fractions, dtype=float)
        submerged = share > 0
        effective = depths + offset * share if offset else depths
    mask = leading & submerged
    if active is not None:
        mask = mask & np.asarray(active, dtype=bool)
    # multiply by masks (not np.where) so that NaN inputs stay NaN
    weight = effective * mask  # NaN * False is NaN: NaN depths stay NaN
    stresses = per_depth * weight[..., None]
    if inertia:
        push = float(inertia) * normal_speed**2 * mask * share
        stresses = stresses - push[..., None] * normals
    return stresses, leading


def resultants(stresses, areas, centres, point=None):
    """Net force and moment of element stresses, in 2D or 3D.

    Parameters
    ----------
    stresses : numpy.ndarray, shape (..., n, d)
        [Pa]; ``d`` = 2 (x, z) or 3.
    areas : numpy.ndarray, shape (..., n)
        [m^2].
    centres : numpy.ndarray, shape (..., n, d)
        Element centres [m], same frame as ``point``.
    point : array_like, shape (..., d), optional
        Point the moment is taken about [m] (default the origin).

    Returns
    -------
    force : numpy.ndarray, shape (..., d)
        [N]: (Fx, Fz) in 2D.
    moment : numpy.ndarray, shape (...) in 2D, (..., 3) in 3D
        2D: ``sum (r_x F_z - r_z F_x)`` [N m], counter-clockwise positive
        (about -y); 3D: ``sum r x F`` [N m].

    Examples
    --------
    >>> force, moment = resultants([[0.0, 2.0]], [0.5], [[3.0, 0.0]])
    >>> force.tolist(), float(moment)          # F = (0, 1) N at x = 3 m
    ([0.0, 1.0], 3.0)
    """
    forces = np.asarray(stresses) * np.asarray(areas)[..., None]
    r = np.asarray(centres, dtype=float)
    if point is not None:
        r = r - np.asarray(point, dtype=float)[..., None, :]
    if forces.shape[-1] == 3:
        return forces.sum(axis=-2), np.cross(r, forces).sum(axis=-2)
    moment = np.sum(r[..., 0] * forces[..., 1] - r[..., 1] * forces[..., 0], axis=-1)
    return forces.sum(axis=-2), moment
