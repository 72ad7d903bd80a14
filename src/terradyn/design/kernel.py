"""The sweep kernel: forces on a batch of bodies translated along one direction.

This is :func:`terradyn.translation.translation_forces` specialised to what a
design sweep needs (forces at every depth, nothing per element), and made
faster by exact reformulations of the core:

* **Shadowing with parallel rays.**  Under translation every element moves
  along the same unit direction ``d``.  In the frame ``u = r . d``,
  ``w = r . p`` with ``p = (-d_z, d_x)``, the ray of element ``i`` meets
  segment ``j`` at the fraction ``s = (w_i - w_start_j) / w_edge_j`` of ``j``
  and at the distance ``t = u_start_j + s u_edge_j - u_i`` along the ray.
  These are the same ``s`` and ``t`` as the general ray test of
  :func:`terradyn.shadowing.screened`, with the same tolerances: a hit needs
  ``-1e-9 <= s <= 1 + 1e-9``, ``t > 1e-9 * n * max(length)``, a non-zero
  ``w_edge_j``, ``j != i`` and ``j`` not padding.  Rays are cast only from
  leading elements (only they can be screened).  On closed bodies they are
  tested only against elements that do not lead: a ray that has left the body
  can only meet it again where it re-enters, on a face with ``n . d <= 0``
  (it meets an exiting face, or a vertex of one, only after or together with
  such an entry), so the answer is the same.  Candidate pairs come from
  interval stabbing in ``w`` (sorted keys and ``searchsorted``), so the exact
  test runs on a few pairs per ray instead of all ``n^2``.
* **Force at every depth by binning.**  ``F(D) = sum_n w_n max(0, D - h_n)``
  is piecewise linear in the depth ``D``: ``D W(D) - H(D)``, where ``W`` and
  ``H`` are cumulative sums over depth of ``w`` and ``w h`` binned by the
  depth at which each element submerges (:class:`terradyn.binning.Submersion`,
  the core's binning, shared with :func:`terradyn.force_vs_depth`).  That costs
  ``O(n + k)`` per body instead of ``O(n k)``, and it is shared by every
  direction of motion.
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
from terradyn.geometry.elements import tangents_of

__all__ = [
    "Submersion",
    "screened_translation",
    "submersion_of",
    "translation_force_curves",
    "translation_stress_per_depth",
]


def screened_translation(centres, normals, lengths, direction, leading, *, closed=True):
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
    closed : bool
        False for thin open profiles; for closed bodies (True) only elements
        that do not lead are tested as obstacles (see the module docstring).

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

    def along(vectors, axis):  # elementwise (not BLAS): the same bits whatever the batch
        return vectors[..., 0] * axis[0] + vectors[..., 1] * axis[1]

    valid = lengths > 0
    eps_t = 1e-9 * np.max(lengths, axis=-1) * n  # (B,)
    eps_s = 1e-9
    out = np.zeros((batch, n), dtype=bool)
    # a ray that leaves a closed body can only be stopped where it enters the body
    # again, i.e. on an element with n . d <= 0 (a crossing of an exiting element,
    # or a vertex of one, comes after or with such an entry); two-sided bodies:
    # every element can stop a ray
    o_row, o_col = np.nonzero(leading & valid)  # rays, row-major
    t_row, t_col = np.nonzero(valid & ~leading if closed else valid)  # obstacles
    if o_row.size == 0 or t_row.size == 0:
        return out
    centre_o = centres[o_row, o_col]
    w_o, u_o = along(centre_o, p), along(centre_o, d)
    half = tangents_of(np.asarray(normals)[t_row, t_col]) * (lengths[t_row, t_col][:, None] / 2)
    start = centres[t_row, t_col] - half
    edge = 2 * half
    w_e = along(edge, p)
    crossable = w_e != 0  # a segment parallel to the rays is never crossed
    t_row, t_col, start, edge, w_e = (a[crossable] for a in (t_row, t_col, start, edge, w_e))
    if t_row.size == 0:
        return out
    w_s, u_s, u_e = along(start, p), along(start, d), along(edge, d)
    inv = 1.0 / w_e
    threshold = u_o + eps_t[o_row]  # t > eps_t <=> u_hit > u_o + eps_t
    # candidate pairs by interval stabbing: the rays whose w lies in (a slightly widened)
    # w-range of each obstacle; rows are kept apart by an offset per row
    scale = float(np.max(np.abs(w_o)) + np.max(np.abs(w_s)) + np.max(np.abs(w_e)))
    stride = 4.0 * scale + 1.0
    key = w_o + o_row * stride
    order = np.argsort(key)
    key = key[order]
    pad = 4e-9 * np.abs(w_e) + 1e-12 + 8 * np.spacing(stride * batch)
    low = np.minimum(w_s, w_s + w_e) - pad + t_row * stride
    high = np.maximum(w_s, w_s + w_e) + pad + t_row * stride
    first = np.searchsorted(key, low, side="left")
    count = np.searchsorted(key, high, side="right") - first
    pairs = int(count.sum())
    if pairs == 0:
        return out
    obstacle = np.repeat(np.arange(t_row.size), count)
    position = first[obstacle] + np.arange(pairs) - np.repeat(np.cumsum(count) - count, count)
    ray = order[position]
    # the exact test of the general ray cast, on the candidate pairs only
    s = (w_o[ray] - w_s[obstacle]) * inv[obstacle]
    hit = (s >= -eps_s) & (s <= 1 + eps_s)
    hit &= (u_s[obstacle] + s * u_e[obstacle]) > threshold[ray]
    if not closed:
        hit &= o_col[ray] != t_col[obstacle]
    found = ray[hit]
    out[o_row[found], o_col[found]] = True
    return out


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
    """:class:`Submersion` of a batched body (heights above its lowest point)."""
    heights = body.centres[..., 1] - body.lowest_height()[..., None]
    return Submersion(heights, depths)
