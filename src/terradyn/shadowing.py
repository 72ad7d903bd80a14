"""Shadowing: a leading element with another part of the same body in front of
it, along its own direction of motion, is screened and carries no stress.

"In front" is tested with a ray from the element's centre along its velocity:
the element is screened when the ray meets any other element of the same body
(padding, of zero length, never screens).  The screening part may be above or
below the free surface.  Rays that pass exactly through a vertex count as
hits; the ray starts a relative ``1e-9`` of the body's size beyond the centre
so that an element never screens itself.  A ray parallel to an element (their
cross product within ``PARALLEL_TOLERANCE`` of the element's length) never
meets it, so the collinear elements of a straight plate moving along its own
line do not screen one another, whatever rounding makes of their directions.
"""

from __future__ import annotations

import numpy as np

from terradyn.conventions import PARALLEL_TOLERANCE
from terradyn.geometry.elements import tangents_of

__all__ = ["screened"]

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
