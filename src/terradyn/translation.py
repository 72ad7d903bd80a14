"""A body translated into the medium -> forces at every depth, exactly and fast,
in 2D and 3D.

Under a pure translation every element moves along the same unit direction
``d``, keeps its orientation and its lever arm about a body point, and sinks
at the same rate.  Its quasi-static stress is therefore a constant of the
element times its depth, so the whole force-depth curve needs the law once
per element and one binning pass over the depths (:mod:`terradyn.binning`):

* the leading test, and the stress per unit depth of each leading element:
  2D, :func:`terradyn.forces.stress_per_depth` (the compiled Fourier path);
  3D, ``law.stress_per_depth(n, d)`` [N/m^3] once on the leading faces, with
  the leading test and the open-shell flip of :mod:`terradyn.forces` (a
  closed body's face leads when ``n . d > WALL_TOLERANCE``; every face
  of an open shell leads, with its normal turned to face ``d``, an edge-on
  one with the mean of its two sides);
* shadowing (``shadowing=True``): leading elements with another part of the
  body in front of them along ``d`` carry nothing; parallel rays, computed
  once: :func:`terradyn.shadowing.screened_translation` in 2D,
  :func:`terradyn.shadowing3d.screened_translation_3d` on the triangles of
  the body's corners in 3D (a 3D body needs its corners for it);
* the force ``w = area * stress per depth`` and its moment about the moment
  point, both linear in depth (2D: 2 + 1 columns; 3D: 3 + 3);
* the submerged area (each element's area times its submerged fraction)
  and, for dynamic RFT at a constant ``speed``, the inertial force
  ``-lambda rho speed^2 (n . d)^2 n area`` of each leading, unscreened
  element with its moment, on its submerged fraction as well;
* a cohesive offset [Pa] as the extra depth
  :func:`terradyn.forces.cohesive_depth` of every submerged element.

Depth convention: ``depths`` are depths of the body's lowest point below the
free surface (its lowest corner when the body carries its corners, else its
lowest element centre), so that at depth 0 the body just touches the
surface.  An element carries its submerged part (:mod:`terradyn.clipping`):
from the depth at which its lowest corner goes under, its force grows as a
quadratic (segment) or two cubics (triangle) in depth, and once its highest
corner is under it follows the centre rule, ``depth - h`` with ``h`` the
height of its centre above the lowest point (a 3D body without corners
keeps the centre rule throughout).  This equals the stepping simulation of
:func:`terradyn.kinematics.translation` started with the lowest point on the
surface, to rounding (``tests/test_binning.py``, ``tests/test_clipping.py``).

Cost ``O(n log k + k + T)`` for ``n`` elements and ``k`` depths, ``T`` the
(element, depth) pairs inside the elements' crossing windows (plus the
shadowing), memory ``O(n + k)`` beyond the result; no ``depths x elements``
array is formed unless the stresses are asked for.  Any rigid motion
(rotation included) is :func:`terradyn.simulate`.
"""

from __future__ import annotations

import numpy as np

from terradyn import validity
from terradyn.binning import binned_sums
from terradyn.clipping import effective_depths, quad_shares
from terradyn.conventions import WALL_TOLERANCE
from terradyn.forces import cohesive_depth, stress_per_depth
from terradyn.geometry.elements import Elements
from terradyn.geometry.plausibility import check_depths
from terradyn.history import ForceHistory
from terradyn.kinematics import unit_direction
from terradyn.laws.projection import as_law3d
from terradyn.medium import medium_parameters, warn_froude
from terradyn.shadowing import screened_translation
from terradyn.shadowing3d import element_triangles, screened_translation_3d

__all__ = ["force_vs_depth", "translation_forces"]


def _cross(a, b):
    """``a x b`` on (..., 3) arrays, componentwise (cheaper than np.cross)."""
    return np.stack(
        [
            a[..., 1] * b[..., 2] - a[..., 2] * b[..., 1],
            a[..., 2] * b[..., 0] - a[..., 0] * b[..., 2],
            a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0],
        ],
        axis=-1,
    )


def _lever(r, w):
    """Moment of ``w`` at lever ``r``: 2D ``r_x w_z - r_z w_x`` (..., 1), 3D ``r x w``."""
    if r.shape[-1] == 2:
        return (r[..., 0] * w[..., 1] - r[..., 1] * w[..., 0])[..., None]
    return _cross(r, w)


def _screened_2d(body, direction, leading):
    """:func:`~terradyn.shadowing.screened_translation` on any batch shape."""
    n = body.count
    flat = (-1, n)
    shaded = screened_translation(
        body.centres.reshape(-1, n, 2), body.normals.reshape(-1, n, 2),
        body.lengths.reshape(flat), direction,
        np.broadcast_to(leading, body.areas.shape).reshape(flat), closed=body.closed,
    )  # fmt: skip
    return shaded.reshape(body.areas.shape)


def require_corners(body):
    """Refuse 3D shadowing of a body without corners (the message names
    ``shadowing``): the obstacles are the faces' true shapes."""
    if body.corners is None:
        raise ValueError(
            "shadowing: a 3D body needs its corners (Elements(..., corners=...)) for "
            "shadowing; give them or pass shadowing=False"
        )


def _screened_3d(body, direction, leading):
    """:func:`~terradyn.shadowing3d.screened_translation_3d` on the triangles of
    the body's corners; a loop over the bodies of a batch."""
    require_corners(body)
    n, p = body.count, body.corners.shape[-2]
    centres = body.centres.reshape(-1, n, 3)
    normals = body.normals.reshape(-1, n, 3)
    areas = body.areas.reshape(-1, n)
    corners = body.corners.reshape(-1, n, p, 3)
    leading = np.broadcast_to(leading, body.areas.shape).reshape(-1, n)
    shaded = np.zeros(leading.shape, dtype=bool)
    for b in range(leading.shape[0]):  # per body: the obstacle grid is per body
        triangles, owner = element_triangles(corners[b], normals[b], areas[b])
        shaded[b] = screened_translation_3d(
            centres[b], triangles, owner, direction, leading[b] & (areas[b] > 0),
            closed=body.closed,
        )  # fmt: skip
    return shaded.reshape(body.areas.shape)


def _per_depth_3d(body, law3d, d):
    """Stress per depth (..., n, 3) [N/m^3] (0 where trailing), leading, the
    facing normals and ``n . d`` with them."""
    normals = body.normals
    dot = normals @ d  # (..., n): n . d
    if body.closed:
        leading = dot > WALL_TOLERANCE  # |d| = 1 (forces.facing_normals)
        facing = normals
    else:  # open shell: every face leads with the side that looks along d
        leading = np.ones(dot.shape, dtype=bool)
        facing = np.where((dot < 0)[..., None], -normals, normals)
        dot = np.abs(dot)
    per_depth = np.zeros(normals.shape)
    if leading.any():
        per_depth[leading] = law3d.stress_per_depth(facing[leading], d)
    if not body.closed:  # edge-on: both sides meet the medium (terradyn.conventions)
        edge = dot <= WALL_TOLERANCE
        if edge.any():
            per_depth[edge] = 0.5 * (per_depth[edge] + law3d.stress_per_depth(-facing[edge], d))
    return per_depth, leading, facing, dot


def _corner_heights(body, lowest):
    """Heights of the corners above the lowest point (..., n, p) [m] and the
    quad shares, or (None, None) when the corners do not count (the centre
    rule: a 3D body without corners, or not 2, 3 or 4 per element)."""
    corners = body.corners
    if corners is None or corners.shape[-2] not in (2, 3, 4):
        return None, None
    if (body.dimension == 2) != (corners.shape[-2] == 2):  # segments in 2D, faces in 3D
        return None, None
    shares = quad_shares(corners) if corners.shape[-2] == 4 else None
    return corners[..., -1] - lowest[..., None], shares


def translation_forces(
    body,
    material,
    direction,
    depths,
    *,
    shadowing=True,
    moment_point=None,
    inertia=False,
    speed=None,
    return_stresses=False,
):
    """Core of :func:`force_vs_depth`, batched over bodies, 2D or 3D; trusts
    its inputs.

    Parameters
    ----------
    body : Elements
        2D or 3D (``body.dimension``), batch shape ``(...)``, ``n`` elements
        per body (zero area: padding).
    material : Material or stress law
        2D: a law with ``alpha``.  3D: through
        :func:`terradyn.medium.medium_parameters` (a 2D law is projected,
        Treers et al. 2021).  A Material adds its cohesive offset [Pa] (and
        its density and inertia coefficient when ``inertia``).
    direction : numpy.ndarray, shape (d,)
        Unit direction of motion [-].
    depths : numpy.ndarray, shape (k,)
        Depths of each body's lowest point below the surface [m], any order.
    shadowing : bool
        Screen leading elements with another part of the body in front
        (a 3D body needs its corners).  Batched 3D bodies are screened one
        body at a time.
    moment_point : array_like, shape (d,), optional
        Body-frame point the moment is taken about [m] (default the origin
        of the body's frame).
    inertia : bool
        Add the dynamic-RFT inertial stress at the constant ``speed``.
    speed : float, optional
        Speed of the translation [m/s]; needed (positive) when ``inertia``.
    return_stresses : bool
        Also return per-element stresses, shape (..., k, n, d) (dense: k x n).

    Returns
    -------
    ForceHistory
        ``depth`` (..., k) [m], ``force`` (..., k, d) [N], ``moment``
        (..., k) in 2D or (..., k, 3) in 3D [N m], ``area`` (..., k)
        submerged [m^2]; ``leading`` and ``screened`` (..., n): the same at
        every depth.
    """
    d = np.asarray(direction, dtype=float)
    depths = np.asarray(depths, dtype=float)
    dimension = body.dimension
    inertial = 0.0
    if dimension == 2:
        velocities = np.broadcast_to(d, body.centres.shape)
        per_depth, leading = stress_per_depth(body.normals, velocities, material,
                                              closed=body.closed)  # fmt: skip
        offset = cohesive_depth(material)
        if inertia:
            inertial = medium_parameters(material, inertia=True)[2]
            dot = body.normals @ d
            facing = body.normals if body.closed else np.where(
                (dot < 0)[..., None], -body.normals, body.normals)  # fmt: skip
            dot = dot if body.closed else np.abs(dot)
        shaded = _screened_2d(body, d, leading) if shadowing else None
    else:
        law3d, _, inertial, _ = medium_parameters(material, inertia=inertia)
        per_depth, leading, facing, dot = _per_depth_3d(body, law3d, d)
        offset = cohesive_depth(material, law=law3d)
        shaded = _screened_3d(body, d, leading) if shadowing else None
    areas = body.areas
    active = areas if shaded is None else areas * ~shaded
    weights = per_depth * active[..., None]  # (..., n, d): force per depth [N/m]
    lever = body.centres
    if moment_point is not None:
        lever = lever - np.asarray(moment_point, dtype=float)
    linear = np.concatenate([weights, _lever(lever, weights)], axis=-1)
    steps = areas[..., None]
    if inertial:
        push = -inertial * float(speed) ** 2 * (dot * dot * active * leading)[..., None] * facing
        steps = np.concatenate([steps, push, _lever(lever, push)], axis=-1)
    lowest = np.asarray(body.lowest_height(), dtype=float)[..., None]
    heights = body.centres[..., -1] - lowest
    corner_heights, shares = _corner_heights(body, lowest)
    # force, moment and area by one binning pass, each element carrying its submerged
    # part: no (..., k, n) array; a cohesive offset acts as extra depth on the submerged part
    linear, steps = binned_sums(heights, depths, linear, steps, offset=offset,
                                corner_heights=corner_heights, shares=shares)  # fmt: skip
    force, moment, area = linear[..., :dimension], linear[..., dimension:], steps[..., 0]
    if dimension == 2:
        moment = moment[..., 0]
    if inertial:
        force = force + steps[..., 1 : 1 + dimension]
        moment = moment + (steps[..., -1] if dimension == 2 else steps[..., 4:7])
    stresses = None
    if return_stresses:  # k x n by nature: the dense depths only when asked
        immersion = depths[..., :, None] - heights[..., None, :]  # (..., k, n)
        corner_depths = None
        if corner_heights is not None:
            corner_depths = depths[..., :, None, None] - corner_heights[..., None, :, :]
        effective, fraction = effective_depths(
            immersion, corner_depths, None if shares is None else shares[..., None, :]
        )
        element_depth = effective + offset * fraction
        keep = 1.0 if shaded is None else ~shaded[..., None, :]
        stresses = per_depth[..., None, :, :] * (element_depth * keep)[..., None]
        if inertial:
            kept = leading if shaded is None else leading & ~shaded
            push = -inertial * float(speed) ** 2 * (dot * dot * kept)[..., None] * facing
            stresses = stresses + push[..., None, :, :] * fraction[..., None]
    if shaded is None:
        shaded = np.zeros(leading.shape, dtype=bool)
    return ForceHistory._fresh(
        np.broadcast_to(depths, area.shape).copy(), force, moment, area, leading, shaded, stresses
    )


def _describe(value):
    if isinstance(value, Elements):
        return f"a {value.dimension}D Elements"
    return type(value).__name__


def _vector(value, name, dimension, unit):
    array = np.asarray(value, dtype=float)
    if array.shape != (dimension,) or not np.isfinite(array).all():
        words = "two" if dimension == 2 else "three"
        raise ValueError(
            f"{name}: expected {words} finite numbers {unit} for a {dimension}D body, got {value!r}"
        )
    return array


def _direction(intrusion_angle, direction, dimension):
    if (intrusion_angle is None) == (direction is None):
        axes = "(dx, dz)" if dimension == 2 else "(dx, dy, dz)"
        raise ValueError(
            f"give exactly one of intrusion_angle [rad] and direction {axes}, "
            f"got {'both' if direction is not None else 'neither'}"
        )
    if intrusion_angle is not None:
        angle = float(intrusion_angle)
        if not np.isfinite(angle) or abs(angle) > np.pi / 2 + 1e-12:
            raise ValueError(
                "intrusion_angle: expected an intrusion angle in [-pi/2, pi/2] rad "
                f"([-90, 90] deg), got {angle}"
            )
        unit = np.array([np.cos(angle), -np.sin(angle)])
        unit[np.abs(unit) < 1e-15] = 0.0
        return unit if dimension == 2 else np.array([unit[0], 0.0, unit[1]])
    axes = "(dx, dz)" if dimension == 2 else "(dx, dy, dz)"
    vector = _vector(direction, "direction", dimension, axes)
    if not np.any(vector != 0):
        raise ValueError(f"direction: expected a non-zero finite {axes}, got {vector.tolist()}")
    return unit_direction(vector)


def _check_material(material, dimension):
    if dimension == 2:
        if not hasattr(material, "alpha"):
            raise TypeError(
                "material: a 2D body needs a Material or 2D stress law with .alpha(), "
                f"got {type(material).__name__}"
            )
        return
    try:
        as_law3d(material)
    except TypeError:
        raise TypeError(
            f"material: expected a Material, 3D law or 2D stress law, got {type(material).__name__}"
        ) from None


def force_vs_depth(
    body,
    material,
    *,
    depths,
    intrusion_angle=None,
    direction=None,
    shadowing=True,
    moment_point=None,
    inertia=False,
    speed=None,
    return_stresses=False,
):
    """Forces on a body translated into the medium, at each depth (2D or 3D).

    The body keeps its orientation and moves along ``direction``, or along
    ``(cos g, -sin g)`` in 2D and ``(cos g, 0, -sin g)`` in 3D for the
    ``intrusion_angle`` ``g``.  Under quasi-static RFT the force depends only
    on where the body is and where it goes, so the law is evaluated once per
    element and the force at every depth comes from one binning pass (module
    notes); ``depths`` are those of the body's lowest point below the free
    surface, the body starting just touching it at depth 0.

    Parameters
    ----------
    body : Elements
        A single body, 2D or 3D (``body.dimension``), in its own frame.
    material : Material or stress law
        2D: a Material or a law with ``alpha(beta, gamma)`` [N/m^3].  3D: a
        Material, a 3D law, or a 2D law through the Treers et al. (2021)
        projection.  A :class:`~terradyn.Material` also supplies its cohesive
        offset [Pa] (and its density and inertia coefficient for ``inertia``).
    depths : array_like, shape (k,)
        Depths of the body's lowest point (lowest corner) below the free
        surface [m]; 0 is just touching.
    intrusion_angle : float, optional
        Intrusion angle [rad] in [-pi/2, pi/2]; pi/2 is straight down.
    direction : array_like, shape (2,) or (3,), optional
        Direction of motion (dx, dz) in 2D or (dx, dy, dz) in 3D (any
        non-zero length) instead of ``intrusion_angle``.
    shadowing : bool, optional
        Screen elements with another part of the body in front (default
        True).  A 3D body needs its corners (all builders give them).
    moment_point : array_like, shape (d,), optional
        Body-frame point the moment is taken about [m] (default the origin
        of the body's frame).
    inertia : bool
        Add the dynamic-RFT inertial stress ``-lambda rho (v . n)^2 n`` at
        the constant ``speed`` (needs the material's density and inertia
        coefficient).  It does not depend on depth: it acts on every leading
        element from the depth at which it goes under.
    speed : float, optional
        Speed of the translation [m/s].  Needed with ``inertia``; without
        it, a speed whose Froude number ``v^2 / (g L)`` exceeds
        :data:`terradyn.medium.INERTIAL_FROUDE` issues an
        :class:`~terradyn.medium.InertiaWarning`.
    return_stresses : bool
        Keep per-element stresses, shape (k, n, d).

    Returns
    -------
    ForceHistory
        ``depth`` (k,) [m], ``force`` (k, d) [N], ``moment`` (k,) in 2D
        (counter-clockwise) or (k, 3) in 3D [N m], ``area`` (k,) submerged
        [m^2], ``leading`` and ``screened`` (n,) (the same at every depth).

    Raises
    ------
    TypeError
        If ``body`` is not an Elements or ``material`` is no stress law.
    ValueError
        For a batch of bodies, both or neither of ``intrusion_angle`` and
        ``direction``, a zero or non-finite direction, empty or non-finite
        depths, a bad moment point, ``inertia`` without a positive ``speed``,
        or shadowing of a 3D body without corners.

    Examples
    --------
    >>> import numpy as np, terradyn as td
    >>> law = td.materials.get("li2013-generic")
    >>> plate = td.geometry.plate(length=0.025, width=0.038)
    >>> h = td.force_vs_depth(plate, law, intrusion_angle=np.pi / 2, depths=[0.05])
    >>> round(float(h.force[0, 1]), 2)     # 1e6 N/m^3 * 9.5e-4 m^2 * 0.05 m
    47.5
    >>> from terradyn.laws import RFT3DLaw
    >>> pad = td.geometry.disk(diameter=0.1, n_around=32)
    >>> h = td.force_vs_depth(pad, RFT3DLaw(1e6), direction=[0, 0, -1], depths=[0.05])
    >>> area = 16 * np.sin(2 * np.pi / 32) * 0.05**2         # bottom polygon [m^2]
    >>> round(float(h.force[0, 2] / (0.875760758e6 * area * 0.05)), 9)
    1.0
    """
    if not isinstance(body, Elements):
        raise TypeError(f"body: expected terradyn.geometry.Elements, got {_describe(body)}")
    if body.batch_shape != ():
        raise ValueError(
            f"body: expected a single body, got a batch of shape {body.batch_shape}; "
            "use terradyn.translation.translation_forces for batches"
        )
    dimension = body.dimension
    _check_material(material, dimension)
    unit = _direction(intrusion_angle, direction, dimension)
    depths = np.asarray(depths, dtype=float)
    if depths.ndim != 1 or depths.size == 0:
        raise ValueError(f"depths: expected a non-empty 1D array [m], got shape {depths.shape}")
    if not np.isfinite(depths).all():
        bad = np.flatnonzero(~np.isfinite(depths))[:10].tolist()
        raise ValueError(f"depths: non-finite values at indices {bad}")
    if moment_point is not None:
        moment_point = _vector(moment_point, "moment_point", dimension, "[m]")
    if speed is not None:
        speed = float(speed)
        if not np.isfinite(speed) or speed <= 0:
            raise ValueError(f"speed: expected a positive finite speed [m/s], got {speed}")
    if inertia and speed is None:
        raise ValueError(
            "speed: the inertial term needs the speed of the translation [m/s]; "
            "give speed=... or run without inertia"
        )
    if not inertia and speed is not None:
        gravity = medium_parameters(material, inertia=False)[3]
        warn_froude(speed, gravity, float(body.size()))
    check_depths(body, depths, stacklevel=3)  # depths in cm given as metres
    horizontal = float(np.hypot(*unit[:-1])) if dimension == 3 else abs(float(unit[0]))
    validity.check(  # the range the material was measured on
        material, intrusion_angle=float(np.arctan2(-unit[-1], horizontal)),
        depth=float(depths.max()), speed=speed,
    )  # fmt: skip
    return translation_forces(
        body, material, unit, depths, shadowing=bool(shadowing), moment_point=moment_point,
        inertia=bool(inertia), speed=speed, return_stresses=bool(return_stresses),
    )  # fmt: skip
