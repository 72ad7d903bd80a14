"""A 2D body along any rigid motion -> force and moment history, step by
step, vectorised over steps and elements.  Pure translation has the faster
:func:`terradyn.translation.force_vs_depth`."""

from __future__ import annotations

import numpy as np

from terradyn.forces import element_stresses, resultants, stress_per_depth
from terradyn.history import ForceHistory
from terradyn.kinematics import Motion, point_velocities
from terradyn.shadowing import screened
from terradyn.translation import _check_body, _check_law

__all__ = ["simulate"]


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
