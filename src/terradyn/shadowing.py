"""2D shadowing: a leading element with another part of the same body in front
of it, along its own direction of motion, is screened and carries no stress.

Two entry points, one rule: :func:`screened` casts a general ray per element
(one direction each: any motion, used when stepping); :func:`screened_translation`
is the same test for a translation, where every ray is parallel (used by
:func:`terradyn.force_vs_depth` and the design sweep).  The tests hold them
equal.

"In front" is tested with a ray from the element's centre along its velocity:
the element is screened when the ray meets any other element of the same body
(padding, of zero length, never screens).  The screening part may be above or
below the free surface.  Rays that pass exactly through a vertex count as
hits; the ray starts a relative ``1e-9`` of the body's size beyond the centre
so that an element never screens itself.  A ray parallel to an element (their
cross product within ``PARALLEL_TOLERANCE`` of the element's length) never
meets it, so the collinear elements of a straight plate moving along its own
line do not screen one another, whatever rounding makes of their directions.

Parallel rays (translation)
---------------------------
Under translation every element moves along the same unit direction ``d``.
In the frame ``u = r . d``, ``w = r . p`` with ``p = (-d_z, d_x)``, the ray
of element ``i`` meets segment ``j`` at the fraction ``s = (w_i -
w_start_j) / w_edge_j`` of ``j`` and at the distance ``t = u_start_j + s
u_edge_j - u_i`` along the ray.  These are the same ``s`` and ``t`` as the
general ray test, with the same tolerances: a hit needs ``-1e-9 <= s <= 1 +
1e-9``, ``t > 1e-9 * n * max(length)``, ``|w_edge_j| > PARALLEL_TOLERANCE
length_j`` (``w_edge_j`` is the cross product of the general test), ``j !=
i`` and ``j`` not padding.  Rays are cast only from leading elements (only they
can be screened).  On closed bodies they are tested only against elements
that do not lead: a ray that has left the body can only meet it again where
it re-enters, on a face with ``n . d <= 0`` (it meets an exiting face, or a
vertex of one, only after or together with such an entry), so the answer is
the same.  Candidate pairs come from interval stabbing in ``w`` (sorted keys
and ``searchsorted``), so the exact test runs on a few pairs per ray instead
of all ``n^2``: ``O(n log n)`` per body for a typical profile.
"""

from __future__ import annotations

import numpy as np

from terradyn.conventions import PARALLEL_TOLERANCE
from terradyn.geometry.elements import tangents_of

__all__ = ["screened", "screened_translation"]

_BLOCK = 1 << 22  # pair tests per block: bounds memory to ~ 32 MB per array


def _cross(a, b):
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


def screened(centres, normals, lengths, directions):
    """Which elements are screened by another part of their body.

    Parameters
    ----------
    centres : numpy.ndarray, shape (..., n, 2)
        Element centres [m].
    normals : numpy.ndarray, shape (..., n, 2)
        Unit normals (define the element's line) [-].
    lengths : numpy.ndarray, shape (..., n)
        Element lengths [m]; 0 marks padding.
    directions : numpy.ndarray, shape (..., n, 2)
        Direction of motion of each element (any positive length).

    Returns
    -------
    numpy.ndarray of bool, shape (..., n)
    """
    centres = np.asarray(centres, dtype=float)
    lengths = np.asarray(lengths, dtype=float)
    directions = np.broadcast_to(np.asarray(directions, dtype=float), centres.shape)
    norm = np.hypot(directions[..., 0], directions[..., 1])[..., None]
    directions = directions / np.where(norm > 0, norm, 1.0)
    half = tangents_of(normals) * (lengths[..., None] / 2)
    start = centres - half
    edge = 2 * half  # end - start
    n = centres.shape[-2]
    scale = np.max(lengths, axis=-1, keepdims=True) * n  # a bound on the body's size
    eps_t = 1e-9 * scale  # (..., 1)
    eps_s = 1e-9
    out = np.zeros(centres.shape[:-1], dtype=bool)
    valid = lengths > 0
    rows = max(1, _BLOCK // max(1, n * max(1, int(np.prod(centres.shape[:-2])))))
    j_index = np.arange(n)
    for first in range(0, n, rows):
        i = slice(first, min(n, first + rows))
        origin = centres[..., i, None, :]  # (..., r, 1, 2)
        ray = directions[..., i, None, :]  # (..., r, 1, 2)
        gap = start[..., None, :, :] - origin  # (..., r, n, 2)
        e = edge[..., None, :, :]
        denom = _cross(ray, e)  # (..., r, n)
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            t = _cross(gap, e) / denom
            s = _cross(gap, ray) / denom
        crossing = np.abs(denom) > PARALLEL_TOLERANCE * lengths[..., None, :]
        hit = crossing & (t > eps_t[..., None]) & (s >= -eps_s) & (s <= 1 + eps_s)
        hit &= valid[..., None, :]
        hit &= j_index[None, :] != np.arange(i.start, i.stop)[:, None]
        out[..., i] = hit.any(axis=-1)
    return out & valid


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
        that do not lead are tested as obstacles (module notes).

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
    w_e = along(edge, p)  # = d x edge, the denominator of the general test
    # a segment parallel to the rays (within the tolerance of the general test) is never
    # crossed; this also keeps 1 / w_e finite
    crossable = np.abs(w_e) > PARALLEL_TOLERANCE * lengths[t_row, t_col]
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
