"""Named 2D intruders: plate, wedge, box, circular arc, cylinder, curved plate.

Every primitive is centred on the origin of its own frame unless stated; the
depth of a body in :func:`terradyn.force_vs_depth` is measured from its lowest
point, so where a body sits in its frame does not change its forces.
"""

from __future__ import annotations

import numpy as np

from terradyn.checks import positive
from terradyn.geometry.profiles import outline, polyline

__all__ = ["arc", "box", "curved_plate", "cylinder", "plate", "wedge"]


def plate(*, length, width, attack_angle=0.0, n_elements=10):
    """A thin flat plate at an attack angle, centred on the origin.

    Parameters
    ----------
    length : float
        Plate length in the x-z plane [m].
    width : float
        Out-of-plane width [m].
    attack_angle : float, optional
        ``beta`` [rad]: tangent ``(cos beta, sin beta)``, rising toward +x.
    n_elements : int, optional
        Number of equal elements.

    Returns
    -------
    Elements
        Two-sided (a thin plate leads on whichever side faces its motion).
    """
    length = positive(length, "length")
    attack_angle = float(attack_angle)
    if not np.isfinite(attack_angle):
        raise ValueError(f"attack_angle: expected a finite angle [rad], got {attack_angle}")
    half = 0.5 * length * np.array([np.cos(attack_angle), np.sin(attack_angle)])
    return polyline(np.array([-half, half]), width=width, n_elements=n_elements)


def wedge(*, length, height, width, n_elements=30):
    """A closed triangular wedge, flat top edge of ``length`` at z = 0 and its
    apex ``height`` below the middle of the top edge.

    Parameters
    ----------
    length, height : float
        Top edge length and apex depth [m].
    width : float
        Out-of-plane width [m].
    n_elements : int, optional
        Elements around the outline.
    """
    length, height = positive(length, "length"), positive(height, "height")
    points = [[0.0, -height], [length / 2, 0.0], [-length / 2, 0.0]]
    return outline(points, width=width, n_elements=n_elements)


def box(*, length, height, width, n_elements=40):
    """A closed rectangle ``length`` long and ``height`` tall, bottom at z = 0,
    centred on x = 0."""
    length, height = positive(length, "length"), positive(height, "height")
    half = length / 2
    points = [[-half, 0.0], [half, 0.0], [half, height], [-half, height]]
    return outline(points, width=width, n_elements=n_elements)


def arc(*, radius, start_angle, end_angle, width, n_elements=30):
    """A thin open circular arc about the origin from ``start_angle`` to
    ``end_angle`` [rad] (counter-clockwise from +x)."""
    radius = positive(radius, "radius")
    if not (np.isfinite(start_angle) and np.isfinite(end_angle)) or start_angle == end_angle:
        raise ValueError("start_angle, end_angle: expected two different finite angles [rad]")
    angles = np.linspace(start_angle, end_angle, int(n_elements) + 1)
    points = radius * np.stack([np.cos(angles), np.sin(angles)], -1)
    return polyline(points, width=width, element_size=np.inf)  # one element per chord


def cylinder(*, radius, width, n_elements=64):
    """A closed circle of ``radius`` about the origin (a cylinder's section)."""
    radius = positive(radius, "radius")
    if int(n_elements) < 3:
        raise ValueError(f"n_elements: expected at least 3, got {n_elements}")
    angles = np.linspace(0.0, 2 * np.pi, int(n_elements), endpoint=False)
    points = radius * np.stack([np.cos(angles), np.sin(angles)], -1)
    return outline(points, width=width, element_size=np.inf)  # one element per side


def curved_plate(*, chord, sagitta, width, attack_angle=0.0, n_elements=30):
    """A thin plate bent into a circular arc.

    Parameters
    ----------
    chord : float
        Straight-line distance between the ends [m].
    sagitta : float
        Bow height [m]: positive bulges downward (-z), negative upward.
    width : float
        Out-of-plane width [m].
    attack_angle : float, optional
        Rotation of the chord [rad], as for :func:`plate`.
    n_elements : int, optional
        Number of elements (the powder study used 30).
    """
    chord = positive(chord, "chord")
    sagitta = float(sagitta)
    if not np.isfinite(sagitta) or sagitta == 0 or abs(sagitta) > chord / 2:
        raise ValueError(f"sagitta: expected 0 < |sagitta| <= chord/2, got {sagitta}")
    radius = (chord**2 / 4 + sagitta**2) / (2 * abs(sagitta))
    half_angle = np.arcsin(min(1.0, chord / (2 * radius)))
    angles = np.linspace(-half_angle, half_angle, int(n_elements) + 1)
    x = radius * np.sin(angles)
    z = np.sign(sagitta) * (radius * (1 - np.cos(angles)) - abs(sagitta))
    points = np.stack([x, z], -1)
    c, s = np.cos(attack_angle), np.sin(attack_angle)
    points = points @ np.array([[c, -s], [s, c]]).T
    return polyline(points, width=width, element_size=np.inf)  # one element per chord
