"""A 3D body translated into the medium: forces at every depth, exactly and fast.

Under a pure translation every face moves along the same unit direction
``d``, keeps its orientation and its lever arm about a body point, and sinks
at the same rate.  Its quasi-static stress is therefore a constant of the
face times its depth, so the whole force-depth curve needs the law once per
face and one binning pass over the depths (:mod:`terradyn.binning`):

* the leading test and the open-shell flip of :mod:`terradyn.forces3d`
  (a closed body's face leads when ``n . d > PARALLEL_TOLERANCE``; every face
  of an open shell leads, with its normal turned to face ``d``);
* ``law.stress_per_depth(n, d)`` [N/m^3] once on the leading faces;
* the force ``w = area * stress per depth`` and its moment ``r x w`` about
  the moment point, both linear in depth: six linear columns;
* the submerged area (a step in depth) and, for dynamic RFT at a constant
  ``speed``, the inertial force ``-lambda rho speed^2 (n . d)^2 n area`` of
  each leading face with its moment: constant once the face is under, so
  step columns as well;
* a cohesive offset [Pa] as the extra depth ``cohesion / alpha_z(down,
  down)`` of every submerged face, as in :mod:`terradyn.forces3d`.

Depth convention (the same as the 2D :func:`terradyn.force_vs_depth`):
``depths`` are depths of the body's lowest point below the free surface, the
lowest corner when the body carries its corners (else its lowest face
centroid), so that at depth 0 the body just touches the surface.  A face is
submerged when its centroid is below the surface: ``depth > h``, with ``h``
the height of its centroid above the lowest point.  This equals
:func:`terradyn.simulate` (stepped) of
:func:`terradyn.kinematics.translation` started with the lowest point
on the surface, to rounding (``tests/test_binning.py``).

Cost ``O(n log k + k)`` for ``n`` faces and ``k`` depths, memory ``O(n + k)``
beyond the result; no ``depths x faces`` array is formed.
"""

from __future__ import annotations

import numpy as np

from terradyn.binning import binned_sums
from terradyn.conventions import PARALLEL_TOLERANCE
from terradyn.forces3d import vertical_scale
from terradyn.geometry.elements import Elements
from terradyn.history import ForceHistory
from terradyn.medium import medium_parameters, warn_froude

__all__ = ["force_vs_depth_3d", "translation_forces_3d"]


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


def translation_forces_3d(
    body, law, direction, depths, *, moment_point=None, inertia=False, speed=None
):
    """Core of :func:`force_vs_depth_3d`, batched over bodies; trusts its inputs.

    Parameters
    ----------
    body : Elements
        A 3D body (``dimension == 3``).
        Batch shape ``(...)``, ``n`` faces per body (zero area: padding).
    law : Material, 3D law or 2D law
        Through :func:`terradyn.medium.medium_parameters`: a 2D law is
        projected (Treers et al. 2021), a Material adds its cohesion [Pa]
        (and its density and inertia coefficient when ``inertia``).
    direction : numpy.ndarray, shape (3,)
        Unit direction of motion [-].
    depths : numpy.ndarray, shape (k,)
        Depths of each body's lowest point below the surface [m], any order.
    moment_point : array_like, shape (3,), optional
        Body-frame point the moment is taken about [m] (default the frame
        origin).
    inertia : bool
        Add the dynamic-RFT inertial stress at the constant ``speed``.
    speed : float, optional
        Speed of the translation [m/s]; needed (positive) when ``inertia``.

    Returns
    -------
    ForceHistory3D
        ``depth`` (..., k) [m], ``force`` and ``moment`` (..., k, 3) [N],
        [N m], ``area`` (..., k) submerged [m^2], ``leading`` (..., n): the
        same at every depth.
    """
    law3d, cohesion, inertial, _ = medium_parameters(law, inertia=inertia)
    d = np.asarray(direction, dtype=float)
    depths = np.asarray(depths, dtype=float)
    normals, areas, centres = body.normals, body.areas, body.centres
    dot = normals @ d  # (..., n): n . d
    if body.closed:
        leading = dot > PARALLEL_TOLERANCE  # |d| = 1 (forces3d.facing_normals)
        facing = normals
    else:  # open shell: every face leads with the side that looks along d
        leading = np.ones(dot.shape, dtype=bool)
        flip = dot < 0
        facing = np.where(flip[..., None], -normals, normals)
        dot = np.abs(dot)
    weights = np.zeros(normals.shape)  # (..., n, 3): force per depth [N/m]
    if leading.any():
        weights[leading] = law3d.stress_per_depth(facing[leading], d) * areas[leading][..., None]
    lever = centres if moment_point is None else centres - np.asarray(moment_point, dtype=float)
    linear = np.concatenate([weights, _cross(lever, weights)], axis=-1)  # (..., n, 6)
    steps = areas[..., None]
    if inertial:
        push = -inertial * float(speed) ** 2 * (dot * dot * areas * leading)[..., None] * facing
        steps = np.concatenate([steps, push, _cross(lever, push)], axis=-1)  # (..., n, 7)
    offset = cohesion / vertical_scale(law3d) if cohesion else 0.0
    heights = centres[..., 2] - np.asarray(body.lowest_height(), dtype=float)[..., None]
    linear, steps = binned_sums(heights, depths, linear, steps, offset=offset)
    force, moment, area = linear[..., :3], linear[..., 3:], steps[..., 0]
    if inertial:
        force = force + steps[..., 1:4]
        moment = moment + steps[..., 4:7]
    return ForceHistory(
        np.broadcast_to(depths, area.shape), force, moment, area, leading,
        np.zeros_like(leading), None,
    )  # fmt: skip


def _describe(body):
    if isinstance(body, Elements):
        return f"a {body.dimension}D Elements"
    return type(body).__name__


def _vector(value, name, unit):
    array = np.asarray(value, dtype=float)
    if array.shape != (3,) or not np.isfinite(array).all():
        raise ValueError(f"{name}: expected three finite numbers {unit}, got {value!r}")
    return array


def force_vs_depth_3d(
    body, material, *, direction, depths, moment_point=None, inertia=False, speed=None
):
    """Forces on a 3D body translated into the medium, at each depth.

    The body keeps its orientation and moves along ``direction``.  Under
    quasi-static RFT the force depends only on where the body is and where it
    goes, so the law is evaluated once per face and the force at every depth
    comes from one binning pass (module notes).

    Parameters
    ----------
    body : Elements
        A single 3D body.
        A single body in its own frame (its position at depth 0 is where
        its lowest point touches the surface).
    material : Material, 3D law or 2D law
        A 2D law is used through the Treers et al. (2021) projection; a
        :class:`~terradyn.Material` also supplies its cohesion [Pa].
    direction : array_like, shape (3,)
        Direction of motion (any non-zero length) [-].
    depths : array_like, shape (k,)
        Depths of the body's lowest point (lowest corner) below the free
        surface [m]; 0 is just touching.
    moment_point : array_like, shape (3,), optional
        Body-frame point the moment is taken about [m] (default the frame
        origin).
    inertia : bool
        Add the dynamic-RFT inertial stress ``-lambda rho (v . n)^2 n`` at
        the constant ``speed`` (needs the material's density and inertia
        coefficient).  It does not depend on depth: it acts on every leading
        face from the depth at which the face goes under.
    speed : float, optional
        Speed of the translation [m/s].  Needed with ``inertia``; without
        it, a speed whose Froude number ``v^2 / (g L)`` exceeds
        :data:`terradyn.medium.INERTIAL_FROUDE` issues an
        :class:`~terradyn.medium.InertiaWarning`, as in
        :func:`~terradyn.simulate`.

    Returns
    -------
    ForceHistory3D
        ``depth`` (k,) [m], ``force`` (k, 3) [N], ``moment`` (k, 3) [N m],
        ``area`` (k,) submerged [m^2], ``leading`` (n,) (the same at every
        depth).

    Raises
    ------
    TypeError
        If ``body`` is not a 3D Elements.
    ValueError
        For a batch of bodies, a zero or non-finite direction, empty or
        non-finite depths, a bad moment point, or ``inertia`` without a
        positive ``speed``.

    Examples
    --------
    >>> import numpy as np, terradyn as td
    >>> from terradyn.laws import RFT3DLaw
    >>> pad = td.geometry.disk(diameter=0.1, n_around=32)
    >>> h = force_vs_depth_3d(pad, RFT3DLaw(1e6), direction=[0, 0, -1], depths=[0.05])
    >>> area = 16 * np.sin(2 * np.pi / 32) * 0.05**2         # bottom polygon [m^2]
    >>> round(float(h.force[0, 2] / (0.875760758e6 * area * 0.05)), 9)
    1.0
    """
    if not isinstance(body, Elements) or body.dimension != 3:
        raise TypeError(f"body: expected a 3D terradyn.geometry.Elements, got {_describe(body)}")
    if body.batch_shape != ():
        raise ValueError(
            f"body: expected a single body, got a batch of shape {body.batch_shape}; "
            "use terradyn.translation3d.translation_forces_3d for batches"
        )
    direction = _vector(direction, "direction", "(dx, dy, dz)")
    norm = float(np.linalg.norm(direction))
    if norm == 0 or not np.isfinite(norm):
        raise ValueError(f"direction: expected a non-zero (dx, dy, dz), got {direction.tolist()}")
    depths = np.asarray(depths, dtype=float)
    if depths.ndim != 1 or depths.size == 0:
        raise ValueError(f"depths: expected a non-empty 1D array [m], got shape {depths.shape}")
    if not np.isfinite(depths).all():
        bad = np.flatnonzero(~np.isfinite(depths))[:10].tolist()
        raise ValueError(f"depths: non-finite values at indices {bad}")
    if moment_point is not None:
        moment_point = _vector(moment_point, "moment_point", "[m]")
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
    return translation_forces_3d(
        body, material, direction / norm, depths,
        moment_point=moment_point, inertia=bool(inertia), speed=speed,
    )  # fmt: skip
