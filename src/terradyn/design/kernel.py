"""The sweep kernel: forces on a batch of bodies translated along one direction.

This is :func:`terradyn.translation.translation_forces` specialised to what a
design sweep needs (forces at every depth, nothing per element), and made
faster by exact reformulations of the core:

* **Shadowing with parallel rays**: the core's
  :func:`terradyn.shadowing.screened_translation` (interval stabbing; the
  same answer as the general ray test).
* **Force at every depth by binning.**  ``F(D) = sum_n w_n max(0, D - h_n)``
  once a segment is wholly under (in its crossing window, the closed form
  of :mod:`terradyn.clipping`) is piecewise linear in the depth ``D``:
  ``D W(D) - H(D)``, where ``W`` and ``H`` are cumulative sums over depth
  of ``w`` and ``w h`` binned by the depth at which each element submerges
  (:class:`terradyn.binning.Submersion`, the core's binning, shared with
  :func:`terradyn.force_vs_depth`).  That costs ``O(n + k)`` per body
  instead of ``O(n k)``, and it is shared by every direction of motion.
* **The law** is the core's :func:`terradyn.forces.stress_per_depth`, which
  evaluates a Fourier law without any trigonometry.

The angles, the leading test and the stress direction come from
:mod:`terradyn.conventions`, so the conventions stay in one place.
``tests/test_design_sweep.py`` checks the kernel against per-shape calls of
:func:`terradyn.force_vs_depth` and against the core's batched
:func:`~terradyn.translation.translation_forces`.  Like the core, the kernel
trusts its inputs.
"""

from __future__ import annotations

import numpy as np

from terradyn.binning import Submersion
from terradyn.forces import cohesive_depth, stress_per_depth
from terradyn.shadowing import screened_translation

__all__ = [
    "Submersion",
    "submersion_of",
    "translation_force_curves",
    "translation_stress_per_depth",
]


def translation_force_curves(body, law, direction, depths, *, shadowing=True, submersion=None):
    """Net force on every body of a batch at every depth of a translation.

    Parameters
    ----------
    body : Elements
        Batch of shape ``(B,)``: centres ``(B, n, 2)``; closed or two-sided.
    law : stress law
        ``alpha(beta, gamma) -> (alpha_x, alpha_z)`` [N/m^3].
    direction : numpy.ndarray, shape (2,)
        Unit direction of motion.
    depths : numpy.ndarray, shape (k,)
        Depths of each body's lowest point below the free surface [m].
    shadowing : bool
        Screen leading elements with another part of the body in front.
    submersion : Submersion, optional
        :func:`submersion_of` this body and these depths, to reuse across
        directions of motion.

    Returns
    -------
    force : numpy.ndarray, shape (B, k, 2)
        (Fx, Fz) [N], as ``translation_forces(...).force``.
    heights : numpy.ndarray, shape (B, n)
        Height of each element centre above the body's lowest point [m].
    """
    direction = np.asarray(direction, dtype=float)
    depths = np.asarray(depths, dtype=float)
    per_depth, leading = translation_stress_per_depth(
        body.normals, direction, law, closed=body.closed
    )
    active = body.areas
    if shadowing:
        shaded = screened_translation(
            body.centres, body.normals, body.lengths, direction, leading, closed=body.closed
        )
        active = active * ~shaded
    weights = per_depth * active[..., None]  # (B, n, 2)
    if submersion is None:
        submersion = submersion_of(body, depths)
    return submersion.force(weights, offset=cohesive_depth(law)), submersion.heights


def translation_stress_per_depth(normals, direction, law, *, closed=True):
    """:func:`terradyn.forces.stress_per_depth` for one direction of motion.

    The core's trig-free path already evaluates a Fourier law with a few
    multiply-adds per element, so this only broadcasts the direction.

    Returns
    -------
    per_depth : numpy.ndarray, shape (..., n, 2)
        [N/m^3], zero on trailing elements.
    leading : numpy.ndarray of bool, shape (..., n)
    """
    normals = np.asarray(normals, dtype=float)
    velocities = np.broadcast_to(np.asarray(direction, dtype=float), normals.shape)
    return stress_per_depth(normals, velocities, law, closed=closed)


def submersion_of(body, depths):
    """:class:`Submersion` of a batched body (heights of the centres and of the
    segment ends above its lowest point: each segment carries its submerged
    part, as in :func:`terradyn.force_vs_depth`)."""
    lowest = body.lowest_height()[..., None]
    heights = body.centres[..., 1] - lowest
    return Submersion(heights, depths, corner_heights=body.corners[..., 1] - lowest[..., None])
