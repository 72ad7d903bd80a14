"""Footpad families: closed 2D outlines with a flat top edge and a spline bottom.

A footpad of a family is the closed outline of

* a flat **top edge** at ``z = 0`` from ``x = 0`` to ``x = length`` (where the
  leg attaches), and
* a **bottom curve** ``z(x)`` through control points: the two end points
  pinned to the top edge (``z = 0`` at ``x = 0`` and ``x = length``), some
  interior columns optionally pinned to a fixed depth, and every other
  interior column free to take one of the family's depth ``levels``.

The family is the set of all level combinations of the free columns, in
lexicographic order (the first free column is the most significant digit):
``len(levels) ** n_free`` members, enumerated lazily and rebuilt exactly from
their index.

The default family is our reading of the powder study (Kerimoglu et al.,
"footpad family" in ``docs/design.md``): a grid 6 cm long and 3 cm deep,
control columns every 1 cm, depth levels on the 0.25 cm grid; five free columns
(x = 1..5 cm) with six levels each (0.5, 1.0, ..., 3.0 cm), the ends pinned to
the top edge: ``6 ** 5 = 7776`` shapes, 64 + 1 elements each.  Out-of-plane width 1 cm (the study's
forces are per 2D profile; ours are per 1 cm of width).

The bottom curve is the shape-preserving piecewise-cubic Hermite interpolant
(PCHIP, Fritsch and Carlson 1980, as in :class:`scipy.interpolate.
PchipInterpolator`) of ``z(x)``.  PCHIP is monotone between consecutive control
points, so on each interval ``z`` stays between its two end values.  With every
interior control depth positive, the curve is strictly below the top edge for
``0 < x < length``; being the graph of a function of ``x`` it cannot cross
itself.  The outline is therefore always simple and no shape needs rejecting
(``docs/design.md`` gives the argument; ``tests/test_design_families.py``
checks it on every default member).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.interpolate import PchipInterpolator

from terradyn.checks import positive
from terradyn.conventions import CM
from terradyn.geometry.elements import Elements, segment_corners

__all__ = ["FootpadFamily", "default_family", "enclosed_area"]

_DENSE_PER_ELEMENT = 4  # dense samples per bottom element for the arc-length resampling


def _float_tuple(values, name):
    try:
        array = np.array(values, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise TypeError(f"{name}: expected a sequence of numbers [m], got {values!r}") from None
    if not np.isfinite(array).all():
        raise ValueError(f"{name}: expected finite values [m], got {array.tolist()}")
    return tuple(float(v) for v in array)


def _count(value, name, minimum):
    if isinstance(value, bool) or not isinstance(value, int | np.integer):
        raise TypeError(f"{name}: expected an integer, got {value!r}")
    if value < minimum:
        raise ValueError(f"{name}: expected at least {minimum}, got {value}")
    return int(value)


@dataclass(frozen=True)
class FootpadFamily:
    """A lazily enumerated family of 2D footpad outlines.

    Parameters
    ----------
    length : float
        Length of the flat top edge [m] (the grid's length).
    depth : float
        Depth of the grid [m]; every level and pinned depth lies in (0, depth].
    columns : sequence of float
        x of the interior control columns [m], strictly inside (0, length),
        increasing.
    levels : sequence of float
        Depths below the top edge that a free column may take [m], positive,
        distinct, increasing.
    pinned : sequence of (float, float)
        ``(x, depth)`` [m] of interior columns held at a fixed depth; each x
        must be one of ``columns``.  The end points are always pinned to the
        top edge.
    width : float
        Out-of-plane width [m].
    n_elements : int
        Elements along the bottom curve (chords of nearly equal arc length).
    top_elements : int
        Elements along the top edge (equal length).  One is enough: the edge
        is straight, its elements share one height, and any split gives the
        same forces.

    Examples
    --------
    >>> family = default_family()
    >>> family.size, family.n_free, family.element_count
    (7776, 5, 65)
    >>> family.control_depths_cm(7775).tolist()
    [3.0, 3.0, 3.0, 3.0, 3.0]
    >>> family.index_of([0.005, 0.005, 0.005, 0.005, 0.01])
    1
    """

    length: float = 6 * CM
    depth: float = 3 * CM
    columns: tuple = (1 * CM, 2 * CM, 3 * CM, 4 * CM, 5 * CM)
    levels: tuple = (0.5 * CM, 1.0 * CM, 1.5 * CM, 2.0 * CM, 2.5 * CM, 3.0 * CM)
    pinned: tuple = ()
    width: float = 1 * CM
    n_elements: int = 64
    top_elements: int = 1

    def __post_init__(self):
        length = positive(self.length, "length", unit="m")
        depth = positive(self.depth, "depth", unit="m")
        columns = _float_tuple(self.columns, "columns")
        levels = _float_tuple(self.levels, "levels")
        width = positive(self.width, "width", unit="m")
        n_elements = _count(self.n_elements, "n_elements", 2)
        top_elements = _count(self.top_elements, "top_elements", 1)
        if not columns:
            raise ValueError("columns: expected at least one interior control column [m]")
        if np.any(np.diff(columns) <= 0) or columns[0] <= 0 or columns[-1] >= length:
            raise ValueError(
                f"columns: expected increasing x strictly inside (0, {length}) [m], got "
                f"{list(columns)}"
            )
        if not levels:
            raise ValueError("levels: expected at least one depth level [m]")
        if np.any(np.diff(levels) <= 0) or levels[0] <= 0 or levels[-1] > depth * (1 + 1e-12):
            raise ValueError(
                f"levels: expected distinct increasing depths in (0, depth={depth}] [m], got "
                f"{list(levels)}"
            )
        try:
            pins = tuple((float(x), float(d)) for x, d in self.pinned)
        except (TypeError, ValueError):
            raise TypeError(
                f"pinned: expected a sequence of (x, depth) pairs [m], got {self.pinned!r}"
            ) from None
        pinned_x = set()
        for x, d in pins:
            matches = [i for i, c in enumerate(columns) if abs(c - x) <= 1e-12 * length]
            if not matches:
                raise ValueError(f"pinned: x = {x} [m] is not one of the columns {list(columns)}")
            if matches[0] in pinned_x:
                raise ValueError(f"pinned: column x = {x} [m] is pinned twice")
            if not (np.isfinite(d) and 0 < d <= depth * (1 + 1e-12)):
                raise ValueError(f"pinned: depth at x = {x} must be in (0, {depth}] [m], got {d}")
            pinned_x.add(matches[0])
        if len(pinned_x) == len(columns):
            raise ValueError("pinned: every column is pinned; a family needs a free column")
        for name, value in (
            ("length", length),
            ("depth", depth),
            ("columns", columns),
            ("levels", levels),
            ("pinned", tuple(sorted(pins))),
            ("width", width),
            ("n_elements", n_elements),
            ("top_elements", top_elements),
        ):
            object.__setattr__(self, name, value)

    # ------------------------------------------------------------------ sizes
    @property
    def free_columns(self):
        """Indices (into ``columns``) of the free columns, increasing."""
        pinned = {self._column_of(x) for x, _ in self.pinned}
        return tuple(i for i in range(len(self.columns)) if i not in pinned)

    def _column_of(self, x):
        return int(np.argmin(np.abs(np.asarray(self.columns) - x)))

    @property
    def n_free(self):
        """Number of free control columns."""
        return len(self.free_columns)

    @property
    def size(self):
        """Number of members, ``len(levels) ** n_free``."""
        return len(self.levels) ** self.n_free

    @property
    def element_count(self):
        """Elements per outline (bottom + top)."""
        return self.n_elements + self.top_elements

    def __len__(self):
        return self.size

    def __iter__(self):
        """Control depths of every member in index order, lazily (one per step)."""
        for index in range(self.size):
            yield self.control_depths(index)

    def to_dict(self):
        """JSON-ready description [m]; :meth:`from_dict` inverts it."""
        return {
            "length_m": self.length,
            "depth_m": self.depth,
            "columns_m": list(self.columns),
            "levels_m": list(self.levels),
            "pinned_m": [list(p) for p in self.pinned],
            "width_m": self.width,
            "n_elements": self.n_elements,
            "top_elements": self.top_elements,
        }

    @classmethod
    def from_dict(cls, data):
        """Inverse of :meth:`to_dict`."""
        return cls(
            length=data["length_m"],
            depth=data["depth_m"],
            columns=tuple(data["columns_m"]),
            levels=tuple(data["levels_m"]),
            pinned=tuple(tuple(p) for p in data["pinned_m"]),
            width=data["width_m"],
            n_elements=data["n_elements"],
            top_elements=data["top_elements"],
        )

    # ----------------------------------------------------------- index <-> shape
    def _indices(self, indices):
        array = np.asarray(indices)
        if array.dtype.kind not in "iu":
            if array.dtype.kind == "f" and np.all(np.isfinite(array)) and np.all(array % 1 == 0):
                array = array.astype(np.int64)
            else:
                raise TypeError(f"indices: expected integers, got dtype {array.dtype}")
        array = array.astype(np.int64)
        bad = (array < 0) | (array >= self.size)
        if np.any(bad):
            wrong = array[bad].ravel()[:5].tolist()
            raise ValueError(f"indices: expected values in [0, {self.size}), got {wrong}")
        return array

    def level_digits(self, indices):
        """Level index of each free column, shape ``(..., n_free)`` int.

        The first free column is the most significant digit in base
        ``len(levels)``.
        """
        indices = self._indices(indices)
        base = len(self.levels)
        powers = base ** np.arange(self.n_free - 1, -1, -1, dtype=np.int64)
        return (indices[..., None] // powers) % base

    def control_depths(self, indices):
        """Depths of the free control points of members [m], ``(..., n_free)``."""
        return np.asarray(self.levels)[self.level_digits(indices)]

    def control_depths_cm(self, indices):
        """As :meth:`control_depths`, in cm (for tables and reports)."""
        return np.round(self.control_depths(indices) / CM, 10)

    def index_of(self, control_depths):
        """Index of the member with these free-column depths [m].

        Parameters
        ----------
        control_depths : array_like, shape (..., n_free)
            Depths [m]; each must match a level within 1e-9 m.

        Returns
        -------
        numpy.ndarray of int64, shape (...)  (an int for one shape)

        Raises
        ------
        ValueError
            If the last axis is not ``n_free`` long or a depth is not a level.
        """
        depths = np.asarray(control_depths, dtype=float)
        if depths.shape[-1:] != (self.n_free,):
            raise ValueError(
                f"control_depths: expected shape (..., {self.n_free}), got {depths.shape}"
            )
        levels = np.asarray(self.levels)
        digits = np.argmin(np.abs(depths[..., None] - levels), axis=-1)
        if not np.all(np.abs(levels[digits] - depths) <= 1e-9):
            raise ValueError(
                f"control_depths: every depth must be one of the levels {list(levels)} [m], "
                f"got {depths.tolist()}"
            )
        base = len(self.levels)
        powers = base ** np.arange(self.n_free - 1, -1, -1, dtype=np.int64)
        index = np.sum(digits * powers, axis=-1)
        return int(index) if np.ndim(index) == 0 else index

    def full_control_depths(self, free_depths):
        """Depths at every control point incl. the pinned ends [m], ``(..., m + 2)``.

        ``free_depths`` may be any real depths (the optimiser uses this); each
        must be positive for the outline to be simple.
        """
        free = np.asarray(free_depths, dtype=float)
        out = np.zeros((*free.shape[:-1], len(self.columns) + 2))
        for x, d in self.pinned:
            out[..., 1 + self._column_of(x)] = d
        out[..., 1 + np.asarray(self.free_columns)] = free
        return out

    @property
    def knots(self):
        """x of every control point incl. the ends [m], ``(m + 2,)``."""
        return np.array([0.0, *self.columns, self.length])

    # -------------------------------------------------------------- geometry
    def bottom_vertices(self, free_depths):
        """Vertices of the bottom curve, ``(B, n_elements + 1, 2)`` [m].

        Nearly equal arc length along the PCHIP curve ``z(x)`` (all shapes at
        once): the curve is sampled densely (4 samples per element, uniform in
        x), the arc length of that polyline accumulated, and the
        x of each equal-arc target interpolated; z is then the exact spline
        value at that x.
        """
        free = np.atleast_2d(np.asarray(free_depths, dtype=float))
        knots = self.knots
        heights = -self.full_control_depths(free)  # (B, m)
        spline = PchipInterpolator(knots, heights.T, axis=0)
        count = self.n_elements
        dense_x = np.linspace(0.0, self.length, _DENSE_PER_ELEMENT * count + 1)
        dense_z = spline(dense_x).T  # (B, d)
        steps = np.hypot(np.diff(dense_x)[None, :], np.diff(dense_z, axis=1))
        arc = np.concatenate([np.zeros((len(free), 1)), np.cumsum(steps, axis=1)], axis=1)
        targets = arc[:, -1:] * np.linspace(0.0, 1.0, count + 1)[None, :]  # (B, n+1)
        # one searchsorted over all rows: offset each row by more than any arc length
        offset = (np.arange(len(free)) * (arc[:, -1].max() * 2 + 1.0))[:, None]
        flat = np.searchsorted((arc + offset).ravel(), (targets + offset).ravel(), side="right")
        position = flat.reshape(targets.shape) - np.arange(len(free))[:, None] * arc.shape[1] - 1
        position = np.clip(position, 0, arc.shape[1] - 2)
        rows = np.arange(len(free))[:, None]
        low, high = arc[rows, position], arc[rows, position + 1]
        fraction = (targets - low) / (high - low)
        x = dense_x[position] + fraction * (dense_x[position + 1] - dense_x[position])
        x[:, 0], x[:, -1] = 0.0, self.length
        z = _evaluate_rows(spline, x)
        z[:, 0], z[:, -1] = 0.0, 0.0
        return np.stack([x, z], axis=-1)

    def outline_vertices(self, free_depths):
        """Closed counter-clockwise outline, ``(B, element_count, 2)`` [m].

        Bottom curve from (0, 0) to (length, 0), then the top edge back.
        """
        bottom = self.bottom_vertices(free_depths)
        top_x = np.linspace(self.length, 0.0, self.top_elements + 1)[1:-1]
        top = np.broadcast_to(
            np.stack([top_x, np.zeros_like(top_x)], -1), (len(bottom), len(top_x), 2)
        )
        return np.concatenate([bottom, top], axis=1)

    def elements_from_depths(self, free_depths):
        """Batched :class:`~terradyn.geometry.Elements` for any free depths.

        Parameters
        ----------
        free_depths : array_like, shape (B, n_free)
            Depths of the free control points [m], each > 0.

        Returns
        -------
        Elements
            Shape ``(B, element_count, 2)``, closed, normals outward; the first
            ``n_elements`` elements are the bottom curve.
        """
        free = np.atleast_2d(np.asarray(free_depths, dtype=float))
        if free.ndim != 2 or free.shape[1] != self.n_free:
            raise ValueError(
                f"free_depths: expected shape (B, {self.n_free}) [m], got {free.shape}"
            )
        if not np.all(np.isfinite(free)) or np.any(free <= 0):
            raise ValueError("free_depths: expected finite positive depths [m]")
        vertices = self.outline_vertices(free)
        following = np.roll(vertices, -1, axis=1)
        delta = following - vertices
        lengths = np.hypot(delta[..., 0], delta[..., 1])
        tangents = delta / lengths[..., None]
        normals = np.stack([tangents[..., 1], -tangents[..., 0]], axis=-1)
        centres = (vertices + following) / 2
        return Elements(
            centres,
            normals,
            lengths * self.width,
            corners=segment_corners(centres, normals, lengths),
            width=self.width,
        )

    def elements(self, indices):
        """Batched elements of members, ``(B, element_count, 2)``.

        Examples
        --------
        >>> body = default_family().elements([0, 7775])
        >>> body.centres.shape
        (2, 65, 2)
        """
        indices = np.atleast_1d(self._indices(indices)).ravel()
        return self.elements_from_depths(self.control_depths(indices))

    def cross_section_area(self, free_depths):
        """Area enclosed by each outline [m^2], ``(B,)`` (shoelace)."""
        v = self.outline_vertices(free_depths)
        x, z = v[..., 0], v[..., 1]
        return 0.5 * np.sum(x * np.roll(z, -1, axis=1) - np.roll(x, -1, axis=1) * z, axis=1)


def enclosed_area(body):
    """Area enclosed by closed outlines given as elements [m^2], shape batch.

    ``oint x dz`` edge by edge: on a straight edge ``x`` is linear, so the
    integral is ``x_centre * dz`` with ``dz = tangent_z * length = n_x *
    length`` (counter-clockwise outlines give positive areas; padding adds 0).
    """
    return np.sum(body.centres[..., 0] * body.normals[..., 0] * body.lengths, axis=-1)


def _evaluate_rows(spline, x):
    """Evaluate a PPoly with vector values (axis 0 = x, axis 1 = shape) at a
    different x for each shape: ``x`` (B, k) -> (B, k)."""
    breaks = spline.x
    interval = np.clip(np.searchsorted(breaks, x, side="right") - 1, 0, len(breaks) - 2)
    local = x - breaks[interval]
    rows = np.arange(x.shape[0])[:, None]
    c = spline.c  # (4, intervals, B)
    value = np.zeros_like(x)
    for power in range(c.shape[0]):  # Horner over the 4 cubic coefficients
        value = value * local + c[power][interval, rows]
    return value


def default_family(**changes):
    """The study's family (see the module docstring), with optional changes.

    Examples
    --------
    >>> default_family(levels=(0.01, 0.02)).size
    32
    """
    return FootpadFamily(**changes)
