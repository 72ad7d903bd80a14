"""A 2D body translated into the medium -> forces at each depth.

:func:`force_vs_depth` is the fast path for pure translation: the direction of
motion is the same for every element and step, so the angles, the leading set
and the screened set are computed once, and one binning pass over the depths
(:mod:`terradyn.binning`) gives force, moment and area at every depth.
Any rigid 2D motion (rotation included) is :func:`terradyn.stepping.simulate`.
"""

from __future__ import annotations

import numpy as np

from terradyn.binning import binned_sums
from terradyn.forces import cohesive_depth, stress_per_depth
from terradyn.geometry.elements import Elements
from terradyn.history import ForceHistory
from terradyn.kinematics import direction_from_intrusion_angle, unit_direction
from terradyn.shadowing import screened

__all__ = ["force_vs_depth", "translation_forces"]


def _check_body(body):
    if not isinstance(body, Elements):
        raise TypeError(f"body: expected terradyn.geometry.Elements, got {type(body).__name__}")


def _check_law(law):
    if not hasattr(law, "alpha"):
        raise TypeError(f"law: expected a Material or stress law with .alpha(), got {type(law)}")


def _direction(gamma, direction):
    if (gamma is None) == (direction is None):
        raise ValueError("give exactly one of gamma (intrusion angle [rad]) and direction (dx, dz)")
    if gamma is not None:
        return direction_from_intrusion_angle(gamma)
    if np.shape(direction) != (2,):  # a 2D motion
        shown = np.asarray(direction, dtype=float).tolist()
        raise ValueError(f"direction: expected a non-zero finite (dx, dz), got {shown}")
    return unit_direction(direction)


def translation_forces(
    body, law, direction, depths, *, shadowing=True, moment_point=(0.0, 0.0), return_stresses=False
):
    """Core of :func:`force_vs_depth`, batched over bodies; trusts its inputs.

    Parameters
    ----------
    body : Elements
        Batch shape ``(...)``, ``n`` elements per body.
    law : stress law
    direction : numpy.ndarray, shape (2,)
        Unit direction of motion.
    depths : numpy.ndarray, shape (k,)
        Depths of each body's lowest point [m].
    shadowing : bool
    moment_point : array_like, shape (2,)
        Body-frame point for the moment [m].
    return_stresses : bool
        Also return per-element stresses, shape (..., k, n, 2).

    Returns
    -------
    ForceHistory
    """
    direction = np.asarray(direction, dtype=float)
    depths = np.asarray(depths, dtype=float)
    velocities = np.broadcast_to(direction, body.centres.shape)
    per_depth, leading = stress_per_depth(body.normals, velocities, law, closed=body.closed)
    shaded = (
        screened(body.centres, body.normals, body.lengths, velocities) & leading
        if shadowing
        else np.zeros_like(leading)
    )
    weights = per_depth * (body.areas * ~shaded)[..., None]  # (..., n, 2)
    heights = body.centres[..., 1] - body.lowest_height()[..., None]  # (..., n)
    r = body.centres - np.asarray(moment_point, dtype=float)
    lever = r[..., 0] * weights[..., 1] - r[..., 1] * weights[..., 0]  # (..., n)
    # force, moment (linear in depth) and area (a step) by one binning pass: no
    # (..., k, n) array; a cohesive offset acts as extra depth on every submerged element
    linear, steps = binned_sums(
        heights, depths, np.concatenate([weights, lever[..., None]], axis=-1),
        body.areas[..., None], offset=cohesive_depth(law),
    )  # fmt: skip
    force, moment, area = linear[..., :2], linear[..., 2], steps[..., 0]
    stresses = None
    if return_stresses:  # k x n by nature: the dense depths only when asked
        immersion = depths[..., :, None] - heights[..., None, :]  # (..., k, n)
        element_depth = np.where(immersion > 0, immersion + cohesive_depth(law), 0.0)
        stresses = per_depth[..., None, :, :] * (element_depth * ~shaded[..., None, :])[..., None]
    return ForceHistory(
        np.broadcast_to(depths, force.shape[:-1]),
        force,
        moment,
        area,
        leading,
        shaded,
        stresses,
    )


def force_vs_depth(
    body,
    law,
    *,
    gamma=None,
    direction=None,
    depths,
    shadowing=True,
    moment_point=(0.0, 0.0),
    return_stresses=False,
):
    """Forces on a body translated into the medium, at each depth.

    The body keeps its orientation and moves along ``(cos gamma, -sin gamma)``
    (or ``direction``).  Under quasi-static RFT the force depends only on where
    the body is and where it goes, so each depth is evaluated with the same
    direction of motion; ``depths`` are those of the body's lowest point below
    the free surface, the body starting just touching it at depth 0.

    Parameters
    ----------
    body : Elements
        A single 2D body.
    law : Material or stress law
    gamma : float, optional
        Intrusion angle [rad] in [-pi/2, pi/2]; pi/2 is straight down.
    direction : array_like, shape (2,), optional
        Direction of motion (dx, dz) instead of ``gamma``.
    depths : array_like, shape (k,)
        Depths of the lowest point [m].
    shadowing : bool, optional
        Screen elements with another part of the body in front (default True).
    moment_point : array_like, shape (2,)
        Body-frame point the moment is taken about [m].
    return_stresses : bool
        Keep per-element stresses.

    Returns
    -------
    ForceHistory
        ``depth`` (k,) [m], ``force`` (k, 2) [N] as (Fx, Fz), ``moment`` (k,),
        ``area`` (k,) submerged [m^2].

    Examples
    --------
    >>> import numpy as np, terradyn as td
    >>> law = td.materials.get("li2013-generic")
    >>> plate = td.geometry.plate(length=0.025, width=0.038)
    >>> h = td.force_vs_depth(plate, law, gamma=np.pi / 2, depths=[0.05])
    >>> round(float(h.force[0, 1]), 2)     # 1e6 N/m^3 * 9.5e-4 m^2 * 0.05 m
    47.5
    """
    _check_body(body)
    _check_law(law)
    if body.batch_shape != ():
        raise ValueError(
            f"body: expected a single body, got a batch of shape {body.batch_shape}; "
            "use terradyn.translation.translation_forces for batches"
        )
    unit = _direction(gamma, direction)
    depths = np.asarray(depths, dtype=float)
    if depths.ndim != 1 or depths.size == 0:
        raise ValueError(f"depths: expected a non-empty 1D array [m], got shape {depths.shape}")
    if not np.isfinite(depths).all():
        bad = np.flatnonzero(~np.isfinite(depths))[:10].tolist()
        raise ValueError(f"depths: non-finite values at indices {bad}")
    return translation_forces(
        body,
        law,
        unit,
        depths,
        shadowing=bool(shadowing),
        moment_point=moment_point,
        return_stresses=return_stresses,
    )
