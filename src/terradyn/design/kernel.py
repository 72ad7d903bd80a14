"""The sweep kernel: forces on a batch of bodies translated along one direction.

This is :func:`terradyn.simulate.translation_forces` specialised to what a
design sweep needs (forces at every depth, nothing per element), and made
faster in two places, both exact reformulations of the core:

* **Shadowing with parallel rays.**  Under translation every element moves
  along the same unit direction ``d``.  In the frame ``u = r . d``,
  ``w = r . p`` with ``p = (-d_z, d_x)``, the ray of element ``i`` meets
  segment ``j`` at the fraction ``s = (w_i - w_start_j) / w_edge_j`` of ``j``
  and at the distance ``t = u_start_j + s u_edge_j - u_i`` along the ray.
  These are the same ``s`` and ``t`` as the general ray test of
  :func:`terradyn.shadowing.screened` (same tolerances: a hit needs
  ``-1e-9 <= s <= 1 + 1e-9``, ``t > 1e-9 * n * max(length)``, a non-zero
  ``w_edge_j``, ``j != i`` and ``j`` not padding) with fewer operations per
  pair; rays are cast only from leading elements (only they can be screened),
  and, on closed bodies, tested only against elements that do not lead: a ray
  that has left the body can only meet it again where it re-enters, on a face
  with ``n . d <= 0`` (it meets an exiting face, or a vertex of one, only
  after or together with such an entry), so the answer is the same.
* **Force at every depth by sorting.**  ``F(D) = sum_n w_n max(0, D - h_n)``
  is piecewise linear in the depth ``D``; with the heights ``h`` sorted, it is
  ``D W(D) - H(D)`` where ``W`` and ``H`` are cumulative sums of ``w`` and
  ``w h`` over the elements already submerged.  That costs
  ``O(n log n + k)`` per body instead of ``O(n k)``.

The angles, the leading test and the law come from the core
(:func:`terradyn.forces.stress_per_depth`), so the conventions stay in one
place.  ``tests/test_design_sweep.py`` checks the kernel against per-shape
calls of :func:`terradyn.force_vs_depth`.  Like the core, the kernel trusts
its inputs.
"""

from __future__ import annotations

import numpy as np

from terradyn.forces import stress_per_depth
from terradyn.geometry.elements import tangents_of

__all__ = ["screened_translation", "translation_force_curves"]

_BLOCK_PAIRS = 1 << 18  # pair tests per block: keeps the temporaries in cache


def _compact(mask):
    """Column indices of the True entries of each row, left-aligned, padded:
    ``(index (B, m), valid (B, m))`` with ``m`` the largest row count."""
    order = np.argsort(~mask, axis=1, kind="stable")
    width = int(mask.sum(axis=1).max()) if mask.size else 0
    index = order[:, :width]
    return index, np.take_along_axis(mask, index, axis=1)


def screened_translation(centres, normals, lengths, direction, leading, *, two_sided=False):
    """Leading elements screened by another part of their body, for a
    translation along one ``direction`` (parallel rays).

    Parameters
    ----------
    centres : numpy.ndarray, shape (B, n, 2)
        Element centres [m].
    normals : numpy.ndarray, shape (B, n, 2)
        Unit normals [-].
    lengths : numpy.ndarray, shape (B, n)
        Element lengths [m]; 0 marks padding.
    direction : numpy.ndarray, shape (2,)
        Unit direction of motion.
    leading : numpy.ndarray of bool, shape (B, n)
        Elements that lead; only these cast rays.
    two_sided : bool
        Thin open profiles; for closed bodies (False) only elements that do
        not lead are tested as obstacles (see the module docstring).

    Returns
    -------
    numpy.ndarray of bool, shape (B, n)
        Same result as ``terradyn.shadowing.screened(...) & leading``.
    """
    centres = np.asarray(centres, dtype=float)
    lengths = np.asarray(lengths, dtype=float)
    batch, n = lengths.shape
    d = np.asarray(direction, dtype=float)
    p = np.array([-d[1], d[0]])
    half = tangents_of(normals) * (lengths[..., None] / 2)
    start = centres - half
    edge = 2 * half
    def along(vectors, axis):  # elementwise (not BLAS): the same bits whatever the batch
        return vectors[..., 0] * axis[0] + vectors[..., 1] * axis[1]

    u_centre, w_centre = along(centres, d), along(centres, p)  # (B, n)
    u_start, w_start = along(start, d), along(start, p)
    u_edge, w_edge = along(edge, d), along(edge, p)
    valid = lengths > 0
    crossable = valid & (w_edge != 0)
    with np.errstate(divide="ignore"):
        inverse = np.where(crossable, 1.0 / np.where(crossable, w_edge, 1.0), 0.0)
    eps_t = 1e-9 * np.max(lengths, axis=-1) * n  # (B,)
    eps_s = 1e-9
    out = np.zeros((batch, n), dtype=bool)
    rows = np.arange(batch)[:, None]
    # cast rays only from leading elements: gather them into a compact (B, r) block
    origin, origin_valid = _compact(leading)
    if origin.shape[1] == 0:
        return out
    # a ray that leaves a closed body can only be stopped where it enters the body
    # again, i.e. on an element with n . d <= 0 (a crossing of an exiting element,
    # or a vertex of one, comes after or with such an entry); two-sided bodies:
    # every element can stop a ray
    targets_mask = crossable if two_sided else crossable & ~leading
    target, target_valid = _compact(targets_mask)
    if target.shape[1] == 0:
        return out
    u_o, w_o = u_centre[rows, origin], w_centre[rows, origin]
    threshold = u_o + eps_t[:, None]  # t > eps_t  <=>  u_hit > u_o + eps_t
    u_s, w_s = u_start[rows, target], w_start[rows, target]
    u_e, inv = u_edge[rows, target], np.where(target_valid, inverse[rows, target], 0.0)
    rays, stops = origin.shape[1], target.shape[1]
    step = max(1, _BLOCK_PAIRS // max(1, rays * stops))
    for first in range(0, batch, step):
        b = slice(first, min(batch, first + step))
        s = (w_o[b, :, None] - w_s[b, None, :]) * inv[b, None, :]  # (b, r, q)
        hit = (s >= -eps_s) & (s <= 1 + eps_s)
        hit &= (u_s[b, None, :] + s * u_e[b, None, :]) > threshold[b, :, None]
        hit &= target_valid[b, None, :]
        if two_sided:
            hit &= origin[b, :, None] != target[b, None, :]
        found = hit.any(axis=-1) & origin_valid[b]
        np.put_along_axis(out[b], origin[b], found, axis=1)
    return out & leading


def translation_force_curves(body, law, direction, depths, *, shadowing=True):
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

    Returns
    -------
    force : numpy.ndarray, shape (B, k, 2)
        (Fx, Fz) [N], as ``translation_forces(...).force``.
    heights : numpy.ndarray, shape (B, n)
        Height of each element centre above the body's lowest point [m].
    """
    direction = np.asarray(direction, dtype=float)
    depths = np.asarray(depths, dtype=float)
    velocities = np.broadcast_to(direction, body.centres.shape)
    per_depth, leading = stress_per_depth(body.normals, velocities, law, two_sided=body.two_sided)
    active = body.areas
    if shadowing:
        shaded = screened_translation(
            body.centres, body.normals, body.lengths, direction, leading, two_sided=body.two_sided
        )
        active = active * ~shaded
    weights = per_depth * active[..., None]  # (B, n, 2)
    heights = body.centres[..., 1] - body.lowest_height()[..., None]  # (B, n)
    return _piecewise_linear_sum(weights, heights, depths), heights


def _piecewise_linear_sum(weights, heights, depths):
    """``sum_n weights[b, n] * max(0, depths[k] - heights[b, n])`` -> (B, k, 2)."""
    batch, n = heights.shape
    order = np.argsort(heights, axis=1)
    rows = np.arange(batch)[:, None]
    h = heights[rows, order]  # (B, n) ascending
    w = weights[rows, order]  # (B, n, 2)
    cumulative_w = np.concatenate([np.zeros((batch, 1, 2)), np.cumsum(w, axis=1)], axis=1)
    cumulative_wh = np.concatenate(
        [np.zeros((batch, 1, 2)), np.cumsum(w * h[..., None], axis=1)], axis=1
    )
    # count[b, k] = number of heights strictly below depths[k], by merging the depths
    # into each row's heights with one stable argsort (depths first, so that a depth
    # equal to a height sorts before it): exact, and independent of the other rows
    k = len(depths)
    merged = np.concatenate([np.broadcast_to(depths, (batch, k)), h], axis=1)
    order_merged = np.argsort(merged, axis=1, kind="stable")
    rank = np.empty_like(order_merged)
    np.put_along_axis(rank, order_merged, np.arange(n + k)[None, :], axis=1)
    depth_rank = np.empty(k, dtype=rank.dtype)
    depth_rank[np.argsort(depths, kind="stable")] = np.arange(k)
    count = rank[:, :k] - depth_rank[None, :]
    total_w = np.take_along_axis(cumulative_w, count[..., None], axis=1)  # (B, k, 2)
    total_wh = np.take_along_axis(cumulative_wh, count[..., None], axis=1)
    return depths[None, :, None] * total_w - total_wh
