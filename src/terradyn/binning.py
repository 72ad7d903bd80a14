"""Sums over submerged elements at every depth of a translation, by binning.

Under a pure translation an element's stress is its stress per unit depth (a
constant of the element and the direction of motion) times its depth below
the surface, ``D - h_n`` for a body whose lowest point is at depth ``D`` and
an element ``h_n`` above that point.  Any resultant that is linear in the
element forces is then a sum::

    S(D) = sum_n w_n (D - h_n + c) [D > h_n]   (linear columns)
    A(D) = sum_n a_n [D > h_n]                   (step columns)

over the elements submerged at ``D``: forces (``w`` the stress per depth
times the area, 2 or 3 columns), moments about a fixed body point (``w`` the
lever arm cross that product, 1 or 3 columns; the lever arm does not change
along a translation), the submerged area (``a`` the element area, a step in
``D``, not linear) and a depth-independent stress such as the inertial term
of dynamic RFT at constant speed (a step as well).  ``c`` is a cohesive
depth (:func:`terradyn.forces.cohesive_depth`), added to every submerged
element.

``S(D) = (D + c) W(D) - H(D)`` where ``W`` and ``H`` are the sums of ``w``
and ``w h`` over the submerged elements: running sums over the sorted depths
of per-depth bins.  Element ``n`` goes into the bin of the first sorted depth
``D_j > h_n`` (one ``searchsorted``), so the decisions are those of the
definition, exactly (a tie ``D = h_n`` is not under, as ``max(0, D - h_n)``
gives 0), and the cost is ``O(n log k + k)`` per body instead of
``O(n k)``.  The only difference from the term-by-term sum is rounding: the
products ``D W - H`` lose at most a few units in the last place of
``(|D| + |c|) sum |w|``.

Memory is bounded by the inputs and the ``(B, k, columns)`` result: the
compiled kernel (:func:`_binned_sums`) works one body at a time in a
``(k + 1, 2 c + s)`` table of bins that it reuses, and no ``bodies x depths
x elements`` array exists anywhere.  Like the rest of the core, these
functions trust their inputs (finite depths; NaN weights give NaN sums from
the depth at which their element goes under).
"""

from __future__ import annotations

import numpy as np

from terradyn.jit import compiled

__all__ = ["Submersion", "binned_sums"]


@compiled
def _binned_sums(first, heights, linear, steps, depths, offset, out_linear, out_steps):
    """The binning pass of :meth:`Submersion.sums` (compiled).

    Parameters
    ----------
    first : numpy.ndarray of int64, shape (B, n)
        Index of the first sorted depth at which each element is under
        (``k`` for never).
    heights : numpy.ndarray, shape (B, n)
        [m].
    linear : numpy.ndarray, shape (B, n, c)
        Per-depth weights.
    steps : numpy.ndarray, shape (B, n, s)
        Depth-independent weights.
    depths : numpy.ndarray, shape (k,)
        Sorted depths [m].
    offset : float
        Extra depth of every submerged element [m].
    out_linear : numpy.ndarray, shape (B, k, c)
    out_steps : numpy.ndarray, shape (B, k, s)
    """
    k = depths.shape[0]
    c = linear.shape[2]
    s = steps.shape[2]
    width = 2 * c + s
    bins = np.zeros((k + 1, width))
    totals = np.zeros(width)
    for b in range(first.shape[0]):
        bins[:] = 0.0
        for i in range(first.shape[1]):
            j = first[b, i]
            if j >= k:  # above the surface at every depth
                continue
            h = heights[b, i]
            for q in range(c):
                w = linear[b, i, q]
                bins[j, q] += w
                bins[j, c + q] += w * h
            for q in range(s):
                bins[j, 2 * c + q] += steps[b, i, q]
        totals[:] = 0.0
        for j in range(k):
            for q in range(width):
                totals[q] += bins[j, q]
            depth = depths[j] + offset
            for q in range(c):
                out_linear[b, j, q] = depth * totals[q] - totals[c + q]
            for q in range(s):
                out_steps[b, j, q] = totals[2 * c + q]


class Submersion:
    """When each element of a batch of bodies goes under, for a set of depths.

    The heights depend only on the bodies and the depths, not on the law or
    the direction of motion, so one :class:`Submersion` serves every
    direction (the design sweep reuses it across angles).

    Parameters
    ----------
    heights : numpy.ndarray, shape (..., n)
        Height of each element above its body's lowest point [m].
    depths : numpy.ndarray, shape (k,)
        Depths of the lowest point below the free surface [m], in any order
        (ties allowed).

    Examples
    --------
    >>> s = Submersion([[0.0, 0.01]], [0.005, 0.02])
    >>> s.force([[[2.0], [1.0]]]).round(6).tolist()   # 2 (D - 0) + 1 (D - 0.01) once under
    [[[0.01], [0.05]]]
    """

    def __init__(self, heights, depths):
        self.heights = np.asarray(heights, dtype=float)
        depths = np.asarray(depths, dtype=float).reshape(-1)
        self.batch_shape = self.heights.shape[:-1]
        self.count = self.heights.shape[-1]
        self._heights = np.ascontiguousarray(self.heights.reshape(-1, self.count))
        # sorted depths (the usual case) need no sort and no reordering of the result
        if depths.size < 2 or bool((depths[1:] >= depths[:-1]).all()):
            self._order = None
            self._sorted = np.ascontiguousarray(depths)
        else:
            self._order = np.argsort(depths, kind="stable")
            self._sorted = np.ascontiguousarray(depths[self._order])
        # (B, n) in 0..k: the first sorted depth at which each element is under
        first = np.searchsorted(self._sorted, self._heights, side="right")
        self._first = np.ascontiguousarray(first, dtype=np.int64)

    @property
    def depth_count(self):
        """Number of depths ``k``."""
        return self._sorted.size

    def _columns(self, values, name):
        batch, n = self._heights.shape
        if values is None:
            return np.empty((batch, n, 0))
        values = np.asarray(values, dtype=float)
        size = len(self.batch_shape) + 1
        if values.shape[:size] != self.heights.shape or values.ndim > size + 1:
            raise ValueError(
                f"{name}: expected shape {(*self.heights.shape, 'c')}, got {values.shape}"
            )
        columns = values.shape[size] if values.ndim > size else 1
        return np.ascontiguousarray(values.reshape(batch, n, columns))

    def sums(self, linear=None, steps=None, *, offset=0.0):
        """Linear and step sums over the submerged elements at every depth.

        Parameters
        ----------
        linear : numpy.ndarray, shape (..., n, c), optional
            Weights ``w`` of ``sum_n w_n (D - h_n + offset) [D > h_n]``
            (forces: stress per depth times area [N/m]; moments: lever arm
            cross that [N]).
        steps : numpy.ndarray, shape (..., n, s), optional
            Weights ``a`` of ``sum_n a_n [D > h_n]`` (areas [m^2],
            depth-independent forces [N]).
        offset : float
            Extra depth of every submerged element [m] (a cohesive depth);
            it does not enter the step sums.

        Returns
        -------
        linear : numpy.ndarray, shape (..., k, c)
        steps : numpy.ndarray, shape (..., k, s)
            In the order of the depths given.
        """
        linear = self._columns(linear, "linear")
        steps = self._columns(steps, "steps")
        batch, k = self._heights.shape[0], self.depth_count
        out_linear = np.empty((batch, k, linear.shape[2]))
        out_steps = np.empty((batch, k, steps.shape[2]))
        _binned_sums(
            self._first, self._heights, linear, steps, self._sorted, float(offset),
            out_linear, out_steps,
        )  # fmt: skip
        results = []
        for out in (out_linear, out_steps):
            if self._order is not None:
                ordered = np.empty_like(out)
                ordered[:, self._order] = out
                out = ordered
            results.append(out.reshape(*self.batch_shape, k, out.shape[2]))
        return tuple(results)

    def force(self, weights, *, offset=0.0):
        """``sum_n weights[..., n, :] (depths[k] - heights[..., n] + offset)`` over
        the elements submerged at ``depths[k]`` -> (..., k, c); ``offset`` [m] is
        a cohesive depth (see :func:`terradyn.forces.cohesive_depth`)."""
        return self.sums(weights, offset=offset)[0]

    def area(self, areas):
        """``sum_n areas[..., n] [depths[k] > heights[..., n]]`` -> (..., k)."""
        return self.sums(steps=np.asarray(areas, dtype=float)[..., None])[1][..., 0]


def binned_sums(heights, depths, linear=None, steps=None, *, offset=0.0):
    """:meth:`Submersion.sums` in one call (see the module notes).

    Parameters
    ----------
    heights : numpy.ndarray, shape (..., n)
        Element heights above each body's lowest point [m].
    depths : numpy.ndarray, shape (k,)
        Depths of the lowest point [m], any order.
    linear : numpy.ndarray, shape (..., n, c), optional
    steps : numpy.ndarray, shape (..., n, s), optional
    offset : float
        Extra depth of every submerged element [m].

    Returns
    -------
    linear : numpy.ndarray, shape (..., k, c)
    steps : numpy.ndarray, shape (..., k, s)

    Examples
    --------
    >>> lin, area = binned_sums([0.0, 0.02], [0.01, 0.03], [[1.0], [1.0]], [[2.0], [3.0]])
    >>> lin[:, 0].round(6).tolist(), area[:, 0].tolist()
    ([0.01, 0.04], [2.0, 5.0])
    """
    return Submersion(heights, depths).sums(linear, steps, offset=offset)
