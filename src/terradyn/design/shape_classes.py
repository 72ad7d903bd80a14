"""Shape classes of footpad outlines, from their geometry.

A class is read off the bottom curve itself (``docs/design.md``, "Shape
classes", draws one member of each), not off the control depths: equal
control depths make a thin plate at 0.5 cm but a 3 cm deep tub at 3 cm, and a
V with a small extra dip is still a V.

The curve is sampled at ``samples`` points uniform in x (default 301: every
0.2 mm on the default 6 cm pad); ``d(x) = -z(x) >= 0``
is its depth below the top edge and ``D = max d`` the depth of the shape.
Four measures decide the class:

* **pocket fraction**: the area between the curve and its single-valley hull
  ``u(x) = min(max_{s <= x} d(s), max_{s >= x} d(s))`` (the water the extra
  dips would hold if the deepest valley were filled), divided by the cross
  section ``integral d dx``.  0 for a single valley.
* **floor fraction**: the share of the length where the bottom lies within
  ``floor_tolerance`` (default 1 mm) of its deepest level.
* **steepest wall** [rad]: the largest inclination of the curve.
* **fill fraction**: ``integral d dx / (D * length)``: 1/2 for a triangle
  (V) spanning the pad, 2/3 for a parabola (bowl), near 1 for a box.

Classes, decided in this order:

``wavy``
    several valleys: pocket fraction above ``pocket_tolerance`` (default
    0.15: extra dips holding at most 15 % of the section are "small" and
    leave one dominant valley).
``thin flat``
    a flat bottom (floor fraction >= ``floor_share``, default 1/2) whose walls
    are nowhere steeper than ``wall_angle`` (default 45 deg): a plate.
``tub``
    a flat bottom with walls steeper than ``wall_angle``.
``wedge``
    one dominant valley without a flat bottom and with straight or hollow
    sides: fill fraction at most ``wedge_fill`` (default 7/12, halfway
    between a triangle's 1/2 and a parabola's 2/3).
``bowl``
    one smooth valley without a flat bottom (fill fraction above
    ``wedge_fill``).

On the default family (levels 0.5 .. 3 cm, PCHIP): shape 0 (every control at
0.5 cm, walls at most 37 deg) is thin flat; shape 7775 (every control at 3 cm,
walls up to 78 deg) is a tub; shape 2143 (1, 2, 3, 2, 1 cm) is a wedge; shape
182 (0.5, 0.5, 3, 0.5, 1.5 cm: one central 3 cm V and an extra dip holding 12 %
of the section) is a wedge; shape 6665 (3, 0.5, 3, 0.5, 3 cm) is wavy.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = [
    "SHAPE_CLASSES",
    "ClassRule",
    "ShapeGeometry",
    "classify_geometry",
    "shape_classes",
    "shape_geometry",
]

#: the classes, in the order they are decided
SHAPE_CLASSES = ("wavy", "thin flat", "tub", "wedge", "bowl")


@dataclass(frozen=True)
class ClassRule:
    """The tolerances of the classes (see the module docstring).

    Parameters
    ----------
    floor_tolerance : float
        Depth band of the floor below the deepest level [m].
    floor_share : float
        Least share of the length on the floor for a flat bottom [-].
    wall_angle : float
        Inclination above which a wall is steep [rad].
    pocket_tolerance : float
        Largest pocket fraction of one dominant valley [-].
    wedge_fill : float
        Largest fill fraction of a wedge [-].
    samples : int
        Samples of the curve, uniform in x.
    """

    floor_tolerance: float = 1e-3
    floor_share: float = 0.5
    wall_angle: float = float(np.radians(45.0))
    pocket_tolerance: float = 0.15
    wedge_fill: float = 7.0 / 12.0
    samples: int = 301

    def describe(self):
        """One line naming the tolerances (for summaries)."""
        return (
            f"wavy: extra dips hold more than {self.pocket_tolerance:.0%} of the cross section; "
            f"thin flat: at least {self.floor_share:.0%} of the length within "
            f"{self.floor_tolerance * 1e3:g} mm of the deepest level and no wall steeper than "
            f"{np.degrees(self.wall_angle):g} deg; tub: such a flat bottom with steeper walls; "
            f"wedge: one dominant valley, no flat bottom, fill fraction (section / (depth x "
            f"length)) at most {self.wedge_fill:.3f}; bowl: one smooth valley, fuller than that"
        )


@dataclass(frozen=True)
class ShapeGeometry:
    """The measures of each shape (arrays of shape ``(B,)``).

    Attributes
    ----------
    depth : numpy.ndarray
        Depth of the deepest point below the top edge [m].
    pocket_fraction, floor_fraction, fill_fraction : numpy.ndarray
        See the module docstring [-].
    steepest_wall : numpy.ndarray
        Largest inclination of the bottom curve [rad].
    steep_fraction : numpy.ndarray
        Share of the bottom curve's length steeper than the rule's wall angle [-].
    """

    depth: np.ndarray
    pocket_fraction: np.ndarray
    floor_fraction: np.ndarray
    fill_fraction: np.ndarray
    steepest_wall: np.ndarray
    steep_fraction: np.ndarray


def _trapezoid(values, x):
    return np.sum((values[:, 1:] + values[:, :-1]) * np.diff(x), axis=1) / 2


def shape_geometry(x, heights, *, rule=ClassRule()):
    """The class measures of curves ``z(x)`` sampled on a common grid.

    Parameters
    ----------
    x : numpy.ndarray, shape (s,)
        Increasing sample positions [m]; the first and last are the pad's ends.
    heights : numpy.ndarray, shape (B, s)
        ``z`` of each bottom curve [m] (<= 0; the top edge is z = 0).
    rule : ClassRule

    Returns
    -------
    ShapeGeometry
    """
    x = np.asarray(x, dtype=float)
    d = -np.atleast_2d(np.asarray(heights, dtype=float))
    if d.shape[-1] != x.size or x.size < 3:
        raise ValueError(
            f"heights: expected shape (B, {x.size}) on at least 3 samples, got {d.shape}"
        )
    length = x[-1] - x[0]
    deepest = d.max(axis=1)
    hull = np.minimum(
        np.maximum.accumulate(d, axis=1), np.maximum.accumulate(d[:, ::-1], axis=1)[:, ::-1]
    )
    section = _trapezoid(d, x)
    safe = np.where(section > 0, section, 1.0)
    pocket = np.where(section > 0, _trapezoid(hull - d, x) / safe, 0.0)
    weights = np.gradient(x)  # the length each sample stands for
    on_floor = d >= deepest[:, None] - rule.floor_tolerance
    floor = np.sum(on_floor * weights, axis=1) / length
    fill = np.where(deepest > 0, section / np.where(deepest > 0, deepest, 1.0) / length, 1.0)
    dx = np.diff(x)
    slope = np.abs(np.diff(d, axis=1)) / dx  # (B, s - 1)
    chord = dx * np.sqrt(1.0 + slope * slope)
    steep = np.sum(chord * (slope > np.tan(rule.wall_angle)), axis=1) / np.sum(chord, axis=1)
    return ShapeGeometry(deepest, pocket, floor, fill, np.arctan(slope.max(axis=1)), steep)


def classify_geometry(geometry, *, rule=ClassRule()):
    """Class of each shape from its :class:`ShapeGeometry`, ``(B,)`` str."""
    wavy = geometry.pocket_fraction > rule.pocket_tolerance
    flat = geometry.floor_fraction >= rule.floor_share
    steep = geometry.steepest_wall > rule.wall_angle
    out = np.where(geometry.fill_fraction <= rule.wedge_fill, "wedge", "bowl").astype(object)
    out[flat & steep] = "tub"
    out[flat & ~steep] = "thin flat"
    out[wavy] = "wavy"
    return out.astype(str)


def shape_classes(family, free_depths, *, rule=ClassRule()):
    """Class of each member of a footpad family from its bottom curve.

    Parameters
    ----------
    family : FootpadFamily
    free_depths : array_like, shape (B, n_free)
        Free control depths [m] (``family.control_depths(indices)``).
    rule : ClassRule

    Returns
    -------
    numpy.ndarray of str, shape (B,)

    Examples
    --------
    >>> from terradyn.design import default_family
    >>> family = default_family()
    >>> shape_classes(family, family.control_depths([0, 7775, 2143, 182, 6665])).tolist()
    ['thin flat', 'tub', 'wedge', 'wedge', 'wavy']
    """
    free = np.atleast_2d(np.asarray(free_depths, dtype=float))
    x = np.linspace(0.0, family.length, int(rule.samples))
    geometry = shape_geometry(x, family.bottom_heights(free, x), rule=rule)
    return classify_geometry(geometry, rule=rule)
