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

``interpolant="cubic"`` uses the not-a-knot cubic spline instead (MATLAB's
``spline``, one reading of the study's unnamed "splines"), which can overshoot:
on the default family 2551 of 7776 curves rise above the top edge.  The curve
is then clipped to the top edge, ``z = min(spline, 0)``: the pad is cut flush
with its top edge where the spline would cross it (zero thickness there), so
the outline stays weakly simple (it may touch the top edge, never cross it).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from terradyn.checks import positive, whole_number
from terradyn.conventions import CM
from terradyn.geometry.elements import Elements, segment_corners

__all__ = [
    "INTERPOLANTS",
    "FootpadFamily",
    "default_family",
    "enclosed_area",
    "not_a_knot_coefficients",
    "pchip_coefficients",
    "pchip_slopes",
]

#: bottom-curve interpolants of a family (see FootpadFamily)
INTERPOLANTS = ("pchip", "cubic")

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
    return whole_number(value, name, minimum=minimum)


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
    interpolant : {"pchip", "cubic"}
        The bottom curve through the control points: ``"pchip"`` (default,
        shape preserving, never above the top edge) or ``"cubic"``, the
        not-a-knot cubic spline (MATLAB's ``spline``) clipped to the top
        edge: ``z(x) = min(spline(x), 0)``, so that where the spline would
        rise above the top edge the pad is cut flush with it (zero thickness
        there).
    top_contact : bool
        Allow a level of 0 (a control point on the top edge; the outline then
        touches the top edge there, and a run of such points makes a plate of
        zero thickness).  Off by default: every level must be > 0.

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
    interpolant: str = "pchip"
    top_contact: bool = False

    def __post_init__(self):
        if self.interpolant not in INTERPOLANTS:
            raise ValueError(
                f"interpolant: expected one of {list(INTERPOLANTS)}, got {self.interpolant!r}"
            )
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
        shallowest_ok = levels[0] >= 0 if self.top_contact else levels[0] > 0
        if np.any(np.diff(levels) <= 0) or not shallowest_ok or levels[-1] > depth * (1 + 1e-12):
            bracket = "[" if self.top_contact else "("
            raise ValueError(
                f"levels: expected distinct increasing depths in {bracket}0, depth={depth}] [m] "
                "(a level of 0 needs top_contact=True), got "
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
            ("interpolant", str(self.interpolant)),
            ("top_contact", bool(self.top_contact)),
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
        """JSON-ready description [m]; :meth:`from_dict` inverts it.

        ``interpolant`` and ``top_contact`` are written only when they are not
        the defaults (PCHIP, no contact), so
        the records of PCHIP families (and the sweep folders holding them) are
        those of earlier versions.
        """
        record = {
            "length_m": self.length,
            "depth_m": self.depth,
            "columns_m": list(self.columns),
            "levels_m": list(self.levels),
            "pinned_m": [list(p) for p in self.pinned],
            "width_m": self.width,
            "n_elements": self.n_elements,
            "top_elements": self.top_elements,
        }
        if self.interpolant != "pchip":
            record["interpolant"] = self.interpolant
        if self.top_contact:
            record["top_contact"] = True
        return record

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
            interpolant=data.get("interpolant", "pchip"),
            top_contact=bool(data.get("top_contact", False)),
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
    def curve_coefficients(self, free_depths):
        """Cubic coefficients of the bottom curve of each shape, ``(4, B, m - 1)``.

        The layout of :func:`pchip_coefficients` (``c[0]`` [1/m^2] ... ``c[3]``
        [m] on each knot interval), for the family's interpolant, before any
        clipping.
        """
        free = np.atleast_2d(np.asarray(free_depths, dtype=float))
        heights = -self.full_control_depths(free)
        if self.interpolant == "cubic":
            return not_a_knot_coefficients(self.knots, heights)
        return pchip_coefficients(self.knots, heights)

    def bottom_heights(self, free_depths, x):
        """Height ``z`` of the bottom curve at ``x`` [m], ``(B, len(x))``.

        The exact curve (clipped to the top edge for ``"cubic"``), for
        geometry measures such as :mod:`terradyn.design.shape_classes`.
        """
        x = np.asarray(x, dtype=float)
        coefficients = self.curve_coefficients(free_depths)
        knots = self.knots
        interval = _interval_of(knots, x)
        z = _horner(coefficients[:, :, interval], x - knots[interval])
        return self._clipped(z)

    def top_crossings(self, free_depths, *, samples=601):
        """Whether the unclipped bottom curve rises above the top edge, ``(B,)``.

        Sampled at ``samples`` points uniform in x (always False for PCHIP).
        """
        x = np.linspace(0.0, self.length, samples)
        coefficients = self.curve_coefficients(free_depths)
        interval = _interval_of(self.knots, x)
        z = _horner(coefficients[:, :, interval], x - self.knots[interval])
        return np.any(z > 1e-12 * self.depth, axis=1)

    def _clipped(self, z):
        """The curve cut flush with the top edge (cubic only; PCHIP is never above)."""
        if self.interpolant == "cubic":
            return np.minimum(z, 0.0)
        return z

    def bottom_vertices(self, free_depths):
        """Vertices of the bottom curve, ``(B, n_elements + 1, 2)`` [m].

        Nearly equal arc length along the PCHIP curve ``z(x)``, all shapes at
        once: the curve is sampled densely (4 samples per element, uniform in
        x), the arc length of that polyline accumulated, and the x of each
        equal-arc target interpolated linearly on it; z is then the exact
        spline value at that x.  The spline's slopes, coefficients and values
        are array expressions over the whole batch (:func:`pchip_slopes`,
        :func:`pchip_coefficients`), with no loop over shapes.
        """
        free = np.atleast_2d(np.asarray(free_depths, dtype=float))
        knots = self.knots
        coefficients = self.curve_coefficients(free)  # (4, B, m - 1)
        count = self.n_elements
        dense_x = np.linspace(0.0, self.length, _DENSE_PER_ELEMENT * count + 1)  # (d,)
        dense_interval = _interval_of(knots, dense_x)  # the same for every shape
        local = dense_x - knots[dense_interval]
        dense_z = np.empty((len(free), len(dense_x)))
        bounds = np.searchsorted(dense_interval, np.arange(len(knots)))
        for i in range(len(knots) - 1):  # over the knot intervals, each a run of samples
            run = slice(bounds[i], bounds[i + 1])
            dense_z[:, run] = _horner(coefficients[:, :, i, None], local[run])
        dense_z = self._clipped(dense_z)
        steps = dense_z[:, 1:] - dense_z[:, :-1]
        steps *= steps
        steps += np.diff(dense_x) ** 2
        np.sqrt(steps, out=steps)
        arc = np.empty(dense_z.shape)
        arc[:, 0] = 0.0
        np.cumsum(steps, axis=1, out=arc[:, 1:])
        targets = arc[:, -1:] * np.linspace(0.0, 1.0, count + 1)[None, :]  # (B, n + 1)
        position = np.clip(_last_at_most(arc, targets), 0, arc.shape[1] - 2)
        rows = (np.arange(len(free)) * arc.shape[1])[:, None]
        low = np.take(arc, rows + position)
        high = np.take(arc, rows + position + 1)
        fraction = (targets - low) / (high - low)
        x = dense_x[position] + fraction * (dense_x[position + 1] - dense_x[position])
        x[:, 0], x[:, -1] = 0.0, self.length
        interval = _interval_of(knots, x)  # (B, n + 1)
        local = x - knots[interval]  # (B, n + 1)
        flat = interval + (np.arange(len(free)) * (len(knots) - 1))[:, None]
        z = self._clipped(_horner(coefficients.reshape(4, -1)[:, flat], local))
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
        shallow = np.any(free < 0) if self.top_contact else np.any(free <= 0)
        if not np.all(np.isfinite(free)) or shallow:
            raise ValueError(
                "free_depths: expected finite positive depths [m] (0 allowed with top_contact)"
            )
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


def pchip_slopes(knots, values):
    """Slopes at the knots of the PCHIP interpolant of each row of ``values``.

    The shape-preserving rule of Fritsch and Butland (1984), as in
    :class:`scipy.interpolate.PchipInterpolator`, evaluated on whole arrays:
    at an interior knot the slope is 0 where the neighbouring secants
    ``m_{k-1}``, ``m_k`` differ in sign or either is 0, and otherwise their
    weighted harmonic mean ``(w1 + w2) / (w1 / m_{k-1} + w2 / m_k)`` with
    ``w1 = 2 h_k + h_{k-1}``, ``w2 = h_k + 2 h_{k-1}``; at an end knot it is
    the one-sided three-point estimate ``((2 h0 + h1) m0 - h0 m1) / (h0 + h1)``,
    set to 0 where its sign differs from ``m0``'s and to ``3 m0`` where
    ``m0`` and ``m1`` differ in sign and it exceeds ``3 |m0|`` (Moler 2004).
    With two knots the curve is the straight line.

    Parameters
    ----------
    knots : numpy.ndarray, shape (m,)
        Increasing x of the knots [m], ``m >= 2``, shared by every row.
    values : numpy.ndarray, shape (B, m)
        Curve values at the knots [m].

    Returns
    -------
    numpy.ndarray, shape (B, m)
        dz/dx at the knots [-].
    """
    knots = np.asarray(knots, dtype=float)
    values = np.asarray(values, dtype=float)
    h = np.diff(knots)  # (m - 1,)
    secant = np.diff(values, axis=-1) / h  # (B, m - 1)
    slopes = np.zeros(values.shape)
    if knots.size == 2:
        slopes[:, 0] = slopes[:, 1] = secant[:, 0]
        return slopes
    left, right = secant[:, :-1], secant[:, 1:]
    w1 = 2 * h[1:] + h[:-1]
    w2 = h[1:] + 2 * h[:-1]
    monotone = (np.sign(left) == np.sign(right)) & (left != 0) & (right != 0)
    safe_left = np.where(monotone, left, 1.0)
    safe_right = np.where(monotone, right, 1.0)
    mean = (w1 / safe_left + w2 / safe_right) / (w1 + w2)
    slopes[:, 1:-1] = np.where(monotone, 1.0 / mean, 0.0)
    slopes[:, 0] = _end_slope(h[0], h[1], secant[:, 0], secant[:, 1])
    slopes[:, -1] = _end_slope(h[-1], h[-2], secant[:, -1], secant[:, -2])
    return slopes


def _end_slope(h0, h1, m0, m1):
    """One-sided three-point end slope of PCHIP, kept shape-preserving."""
    slope = ((2 * h0 + h1) * m0 - h0 * m1) / (h0 + h1)
    wrong_sign = np.sign(slope) != np.sign(m0)
    overshoot = (np.sign(m0) != np.sign(m1)) & (np.abs(slope) > 3.0 * np.abs(m0))
    slope = np.where(overshoot, 3.0 * m0, slope)
    return np.where(wrong_sign, 0.0, slope)


def pchip_coefficients(knots, values):
    """Cubic coefficients of the PCHIP interpolant of each row of ``values``.

    On interval ``i`` (``knots[i] <= x <= knots[i + 1]``, ``s = x - knots[i]``)
    the curve is ``((c[0] s + c[1]) s + c[2]) s + c[3]``: the cubic Hermite
    form with the slopes of :func:`pchip_slopes` (the coefficients
    :class:`scipy.interpolate.CubicHermiteSpline` builds).

    Parameters
    ----------
    knots : numpy.ndarray, shape (m,)
        Increasing x of the knots [m].
    values : numpy.ndarray, shape (B, m)
        Curve values at the knots [m].

    Returns
    -------
    numpy.ndarray, shape (4, B, m - 1)
        ``c[0]`` [1/m^2], ``c[1]`` [1/m], ``c[2]`` [-], ``c[3]`` [m].
    """
    knots = np.asarray(knots, dtype=float)
    values = np.asarray(values, dtype=float)
    slopes = pchip_slopes(knots, values)
    h = np.diff(knots)
    secant = np.diff(values, axis=-1) / h
    curvature = (slopes[:, :-1] + slopes[:, 1:] - 2 * secant) / h
    return np.stack(
        [curvature / h, (secant - slopes[:, :-1]) / h - curvature, slopes[:, :-1], values[:, :-1]]
    )


def not_a_knot_coefficients(knots, values):
    """Cubic coefficients of the not-a-knot cubic spline of each row of ``values``.

    The interpolating cubic spline whose third derivative is continuous at the
    second and the last-but-one knot (MATLAB's ``spline`` without end slopes,
    :class:`scipy.interpolate.CubicSpline` with ``bc_type="not-a-knot"``),
    in the layout of :func:`pchip_coefficients`.  The spline is linear in the
    values, and the system depends on the knots only: it is solved once for
    the whole batch.

    Parameters
    ----------
    knots : numpy.ndarray, shape (m,)
        Increasing x of the knots [m], ``m >= 2``.
    values : numpy.ndarray, shape (B, m)
        Curve values at the knots [m].

    Returns
    -------
    numpy.ndarray, shape (4, B, m - 1)
    """
    from scipy.interpolate import CubicSpline

    knots = np.asarray(knots, dtype=float)
    values = np.atleast_2d(np.asarray(values, dtype=float))
    spline = CubicSpline(knots, values.T, axis=0, bc_type="not-a-knot")
    return np.transpose(spline.c, (0, 2, 1))  # (4, m - 1, B) -> (4, B, m - 1)


def _interval_of(knots, x):
    """Index ``i`` of the knot interval holding each ``x`` (the last interval
    holds the last knot), in ``0 .. m - 2``."""
    return np.clip(np.searchsorted(knots, x, side="right") - 1, 0, len(knots) - 2)


def _horner(coefficients, local):
    """``((c0 s + c1) s + c2) s + c3`` elementwise; ``coefficients`` (4, ...)."""
    value = coefficients[0] * local + coefficients[1]
    value = value * local + coefficients[2]
    return value * local + coefficients[3]


def _last_at_most(rows, values):
    """Per row ``b``: the last index ``k`` with ``rows[b, k] <= values[b, j]``
    (``numpy.searchsorted(rows[b], values[b], side="right") - 1``), for rows
    sorted increasing; -1 where no entry is small enough.

    One search over all rows, kept apart by an offset per row (a linear
    interpolation of the entry index, whose search starts from the previous
    answer: the values are sorted too); the offset's rounding is monotone, so
    it can only confuse a value with an entry next to it, and correction
    passes make the answer exact.
    """
    batch, size = rows.shape
    if rows.size == 0 or values.size == 0:
        return np.full(values.shape, -1, dtype=np.int64)
    span = float(max(np.max(np.abs(rows)), np.max(np.abs(values))))
    offset = np.arange(batch)[:, None] * (4.0 * span + 1.0)
    keys = (rows + offset).ravel()
    index = np.interp((values + offset).ravel(), keys, np.arange(keys.size, dtype=float))
    start = (np.arange(batch) * size)[:, None]
    index = np.where(np.isfinite(index), index, 0.0)  # tied entries; the passes walk on
    position = np.floor(index).astype(np.int64).reshape(values.shape) - start
    flat_rows = rows.ravel()
    while True:  # a step or two: entries within the offset's rounding of a value
        here = np.take(flat_rows, start + np.clip(position, 0, size - 1))
        back = (position >= 0) & (here > values)
        ahead = np.take(flat_rows, start + np.clip(position + 1, 0, size - 1))
        ahead = (position + 1 < size) & (ahead <= values)
        if not (back.any() or ahead.any()):
            return position
        position = position - back + ahead


def default_family(**changes):
    """The study's family (see the module docstring), with optional changes.

    Examples
    --------
    >>> default_family(levels=(0.01, 0.02)).size
    32
    """
    return FootpadFamily(**changes)
