"""Elements that cross the free surface: the submerged part of each element.

RFT stress is the law's stress per depth times the depth, and the depth
``d(x)`` is linear over a flat element.  An element therefore carries the
integral of its stress over its submerged part (docs/model.md, "Depth of an
element")::

    force = alpha * integral over the element of max(0, d(x) + c [d(x) > 0]) dA
          = alpha * A * (D_eff + c f)

with the *effective depth* ``D_eff = (1/A) integral max(0, d) dA`` and the
*submerged fraction* ``f = A_sub / A`` (``c`` the cohesive depth: the offset
acts on the submerged part only).  A fully submerged element has ``D_eff`` =
its centre depth and ``f = 1`` (the centre rule, exactly: this module returns
the centre depth then), a dry one ``0, 0``.  Closed forms, from the depths of
the element's corners:

* segment (2D), end depths ``d1 <= d2`` crossing the surface
  (``d1 < 0 < d2``): the wet part is the fraction ``f = d2 / (d2 - d1)`` of
  the segment, over which the depth falls linearly from ``d2`` to 0, so
  ``D_eff = f d2 / 2 = d2^2 / (2 (d2 - d1))``;
* triangle (3D), corner depths ``d1 <= d2 <= d3``:

  - one corner wet (``d2 <= 0 < d3``): the wet part is the triangle cut off
    at corner 3, similar to the whole along the two edges with ratios
    ``d3 / (d3 - d1)`` and ``d3 / (d3 - d2)``, so
    ``f = d3^2 / ((d3 - d1)(d3 - d2))``; its corner depths are ``d3, 0, 0``,
    mean ``d3 / 3``, so ``D_eff = d3^3 / (3 (d3 - d1)(d3 - d2))``;
  - two corners wet (``d1 < 0 < d2``): ``max(0, d) = d + max(0, -d)``, and
    ``-d`` has one positive corner, so by the case above
    ``D_eff = (d1 + d2 + d3) / 3 + (-d1)^3 / (3 (d2 - d1)(d3 - d1))`` and
    ``f = 1 - d1^2 / ((d2 - d1)(d3 - d1))``;

  both are cubic (``f`` quadratic) in a common depth shift, and continuous
  at ``d2 = 0``;
* quad (3D panels of ``extrude`` and ``revolve``): split into the triangles
  (0, 1, 2) and (0, 2, 3), weighted by their areas (``share`` = the first
  one's share).

The denominators never vanish in their cases (``d3 - d2 >= d3 > 0`` when
``d2 <= 0``, ``d2 - d1 >= -d1 > 0`` when ``d1 < 0 <= d2``), and every ratio
stays within the element's depth range, so the forms are well conditioned
for any flat, tilted or degenerate element.  Elements with another number
of corners (or none: a 3D body without ``corners``) keep the centre rule:
submerged when the centre is, at the centre's depth.  NaN in gives NaN out.

:func:`clip_element` is the one compiled implementation; the stepping
paths, the evaluator's kernels and the binned translation path call it.
"""

from __future__ import annotations

import numpy as np

from terradyn.jit import compiled

__all__ = [
    "clip_element",
    "corner_reach",
    "effective_depths",
    "quad_shares",
    "segment_clip",
    "triangle_clip",
]


@compiled
def segment_clip(d1, d2):
    """``(D_eff, f)`` [m, -] of a segment whose ends are at signed depths
    ``d1``, ``d2`` [m] (module notes; positive is under the surface)."""
    lo, hi = (d1, d2) if d1 <= d2 else (d2, d1)
    if lo >= 0.0:
        return 0.5 * (d1 + d2), 1.0
    if hi <= 0.0:
        return 0.0, 0.0
    fraction = hi / (hi - lo)
    return 0.5 * hi * fraction, fraction


@compiled
def triangle_clip(d1, d2, d3):
    """``(D_eff, f)`` [m, -] of a triangle whose corners are at signed depths
    ``d1, d2, d3`` [m] (module notes)."""
    if d1 > d2:
        d1, d2 = d2, d1
    if d2 > d3:
        d2, d3 = d3, d2
    if d1 > d2:
        d1, d2 = d2, d1
    if d1 >= 0.0:
        return (d1 + d2 + d3) / 3.0, 1.0
    if d3 <= 0.0:
        return 0.0, 0.0
    if d2 <= 0.0:  # one corner wet
        fraction = (d3 / (d3 - d1)) * (d3 / (d3 - d2))
        return fraction * d3 / 3.0, fraction
    dry = (d1 / (d2 - d1)) * (d1 / (d3 - d1))  # the dry fraction (two corners wet)
    return (d1 + d2 + d3) / 3.0 - dry * d1 / 3.0, 1.0 - dry


@compiled
def clip_element(count, share, centre, c0, c1, c2, c3):
    """Effective depth [m] and submerged fraction [-] of one element.

    Parameters
    ----------
    count : int
        Corners of the element: 2 (segment), 3 (triangle), 4 (quad); any
        other number: the centre rule.
    share : float
        Area share of the triangle (0, 1, 2) of a quad [-] (unused otherwise).
    centre : float
        Signed depth of the element's centre [m].
    c0, c1, c2, c3 : float
        Signed depths of its corners [m] (the unused ones ignored).

    Returns
    -------
    effective : float
        ``D_eff``: the centre depth when every corner is under, 0 when none.
    fraction : float
        ``f``.
    """
    if centre != centre:
        return np.nan, np.nan
    if count == 2:
        lo, hi, total = min(c0, c1), max(c0, c1), c0 + c1
    elif count == 3:
        lo, hi, total = min(c0, c1, c2), max(c0, c1, c2), c0 + c1 + c2
    elif count == 4:
        lo, hi, total = min(c0, c1, c2, c3), max(c0, c1, c2, c3), c0 + c1 + c2 + c3
    else:
        lo = hi = total = centre
    if total != total:  # a NaN corner (min and max may skip it)
        return np.nan, np.nan
    if lo > 0.0:
        return centre, 1.0
    if hi <= 0.0:
        return 0.0, 0.0
    if count == 2:
        return segment_clip(c0, c1)
    if count == 3:
        return triangle_clip(c0, c1, c2)
    first, f1 = triangle_clip(c0, c1, c2)
    second, f2 = triangle_clip(c0, c2, c3)
    rest = 1.0 - share
    return share * first + rest * second, share * f1 + rest * f2


@compiled
def _clip_loop(count, shares, centres, corners, effective, fraction):
    p = corners.shape[1]
    for i in range(centres.shape[0]):
        c0 = corners[i, 0] if p > 0 else 0.0
        c1 = corners[i, 1] if p > 1 else 0.0
        c2 = corners[i, 2] if p > 2 else 0.0
        c3 = corners[i, 3] if p > 3 else 0.0
        effective[i], fraction[i] = clip_element(count, shares[i], centres[i], c0, c1, c2, c3)


def effective_depths(centre_depths, corner_depths=None, shares=None):
    """Effective depth and submerged fraction of every element (module notes).

    Parameters
    ----------
    centre_depths : numpy.ndarray, shape (..., n)
        Signed depth of each element's centre below the surface [m]
        (negative above it).
    corner_depths : numpy.ndarray, shape (..., n, p), optional
        Signed depths of its corners [m]; None (or ``p`` not 2, 3, 4): the
        centre rule.
    shares : numpy.ndarray, shape (..., n), optional
        :func:`quad_shares` of quads (``p = 4``).

    Returns
    -------
    effective : numpy.ndarray, shape (..., n)
        ``D_eff`` [m].
    fraction : numpy.ndarray, shape (..., n)
        ``f`` [-].

    Examples
    --------
    >>> eff, f = effective_depths([0.0], [[-0.01, 0.01]])   # half a segment under
    >>> float(eff[0]), float(f[0])                         # (0.01 / 2) / 2, 1/2
    (0.0025, 0.5)
    """
    centre = np.asarray(centre_depths, dtype=float)
    if corner_depths is None:
        corners = np.zeros((*centre.shape, 0))
    else:
        corners = np.asarray(corner_depths, dtype=float)
    p = corners.shape[-1]
    shape = np.broadcast_shapes(centre.shape, corners.shape[:-1])
    flat_centre = np.ascontiguousarray(np.broadcast_to(centre, shape).reshape(-1))
    flat_corners = np.ascontiguousarray(np.broadcast_to(corners, (*shape, p)).reshape(-1, p))
    if shares is None:
        flat_shares = np.full(flat_centre.size, 0.5)
    else:
        flat_shares = np.ascontiguousarray(
            np.broadcast_to(np.asarray(shares, dtype=float), shape).reshape(-1)
        )
    effective = np.empty(flat_centre.size)
    fraction = np.empty(flat_centre.size)
    _clip_loop(p if p in (2, 3, 4) else 0, flat_shares, flat_centre, flat_corners,
               effective, fraction)  # fmt: skip
    return effective.reshape(shape), fraction.reshape(shape)


def quad_shares(corners):
    """Area share of the triangle (0, 1, 2) in the quad (0, 1, 2) + (0, 2, 3)
    [-]; 0.5 for elements that are not quads or have no area.

    Parameters
    ----------
    corners : numpy.ndarray, shape (..., n, p, d)

    Returns
    -------
    numpy.ndarray, shape (..., n)
    """
    corners = np.asarray(corners, dtype=float)
    if corners.shape[-2] != 4 or corners.shape[-1] != 3:
        return np.full(corners.shape[:-2], 0.5)
    first = np.linalg.norm(
        np.cross(corners[..., 1, :] - corners[..., 0, :], corners[..., 2, :] - corners[..., 0, :]),
        axis=-1,
    )
    second = np.linalg.norm(
        np.cross(corners[..., 2, :] - corners[..., 0, :], corners[..., 3, :] - corners[..., 0, :]),
        axis=-1,
    )
    total = first + second
    return np.where(total > 0, first / np.where(total > 0, total, 1.0), 0.5)


def corner_reach(centres, corners):
    """Largest distance from an element's centre to its corners [m] (0 for
    elements whose corners do not count: the centre rule).

    Any corner of an element whose centre is deeper than its reach is under
    the surface, and any corner of one whose centre is higher than its reach
    is above it: the kernels evaluate the corners only in between.

    Parameters
    ----------
    centres : numpy.ndarray, shape (..., n, d)
    corners : numpy.ndarray, shape (..., n, p, d), or None

    Returns
    -------
    numpy.ndarray, shape (..., n)
    """
    centres = np.asarray(centres, dtype=float)
    if corners is None or np.shape(corners)[-2] not in (2, 3, 4):
        return np.zeros(centres.shape[:-1])
    offsets = np.asarray(corners, dtype=float) - centres[..., None, :]
    reach = np.sqrt(np.max(np.sum(offsets * offsets, axis=-1), axis=-1))
    # a margin above rounding, so that "centre deeper than reach" implies every corner under
    return reach * (1.0 + 1e-12) + 1e-300
