"""A body along a motion -> force and moment history.

:func:`force_vs_depth` is the fast path for pure translation: the direction of
motion is the same for every element and step, so the angles, the leading set
and the screened set are computed once, and one binning pass over the depths
(:mod:`terradyn.binning`) gives force, moment and area at every depth.
:func:`simulate` handles any rigid 2D motion (rotation included) step by
step, vectorised over steps and elements.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from terradyn.binning import binned_sums
from terradyn.forces import cohesive_depth, element_stresses, resultants, stress_per_depth
from terradyn.geometry.elements import Elements
from terradyn.kinematics import (
    Motion,
    direction_from_intrusion_angle,
    point_velocities,
    unit_direction,
)
from terradyn.shadowing import screened

__all__ = ["ForceHistory", "force_vs_depth", "simulate", "translation_forces"]


@dataclass(frozen=True)
class ForceHistory:
    """Forces on a body along its motion.

    Attributes
    ----------
    depth : numpy.ndarray, shape (..., k)
        Depth of the body's lowest point below the free surface [m]
        (negative when it is above).
    force : numpy.ndarray, shape (..., k, 2)
        (Fx, Fz) in the fixed frame [N].
    moment : numpy.ndarray, shape (..., k)
        Moment about the body-fixed ``moment_point`` [N m], counter-clockwise.
    area : numpy.ndarray, shape (..., k)
        Submerged area (elements whose centre is below the surface) [m^2].
    leading, screened : numpy.ndarray of bool, shape (..., n) or (..., k, n)
        Elements that lead, and leading elements screened by shadowing.
    stresses : numpy.ndarray, shape (..., k, n, 2) or None
        Per-element stresses [Pa], when asked for.
    """

    depth: np.ndarray
    force: np.ndarray
    moment: np.ndarray
    area: np.ndarray
    leading: np.ndarray
    screened: np.ndarray
    stresses: np.ndarray | None = None

    def __post_init__(self):
        for name in ("depth", "force", "moment", "area", "leading", "screened", "stresses"):
            value = getattr(self, name)
            if value is not None:
                value = np.array(value)
                value.setflags(write=False)
                object.__setattr__(self, name, value)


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
            "use terradyn.simulate.translation_forces for batches"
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


def simulate(body, law, motion, *, shadowing=True, surface_height=0.0, return_stresses=False):
    """Forces on a body along any rigid 2D motion.

    Parameters
    ----------
    body : Elements
        A single body in its own frame.
    law : Material or stress law
    motion : Motion
        Frame positions, angles and (angular) velocities per step.
    shadowing : bool
    surface_height : float
        Height of the free surface [m].
    return_stresses : bool

    Returns
    -------
    ForceHistory
        ``depth`` is the depth of the lowest point; ``moment`` is about the
        frame origin at each step; ``leading`` and ``screened`` are (k, n).
    """
    _check_body(body)
    _check_law(law)
    if not isinstance(motion, Motion):
        raise TypeError(f"motion: expected terradyn.kinematics.Motion, got {type(motion).__name__}")
    if body.batch_shape != ():
        raise ValueError(f"body: expected a single body, got a batch of shape {body.batch_shape}")
    c, s = np.cos(motion.angles), np.sin(motion.angles)
    rotation = np.stack([np.stack([c, -s], -1), np.stack([s, c], -1)], -2)  # (k, 2, 2)
    offsets = np.einsum("kij,nj->kni", rotation, body.centres)  # (k, n, 2)
    normals = np.einsum("kij,nj->kni", rotation, body.normals)
    centres = offsets + motion.positions[:, None, :]
    velocities = point_velocities(motion.velocities, motion.angular_velocities, offsets)
    depths = surface_height - centres[..., 1]
    lengths = np.broadcast_to(body.lengths, depths.shape)
    leading = stress_per_depth(normals, velocities, law, closed=body.closed)[1]
    shaded = (
        screened(centres, normals, lengths, velocities) & leading
        if shadowing
        else np.zeros_like(leading)
    )
    stresses, _ = element_stresses(
        normals, velocities, depths, law, closed=body.closed, active=~shaded
    )
    force, moment = resultants(stresses, body.areas, offsets)
    half = body.lengths[:, None] / 2 * np.abs(normals[..., ::-1])  # |tangent| components
    lowest = np.min(np.where(body.lengths > 0, centres[..., 1] - half[..., 1], np.inf), axis=-1)
    area = np.sum(body.areas * (depths > 0), axis=-1)
    return ForceHistory(
        surface_height - lowest,
        force,
        moment,
        area,
        leading,
        shaded,
        stresses if return_stresses else None,
    )
