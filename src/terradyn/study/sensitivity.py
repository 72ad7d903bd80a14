"""Sensitivity of the winning shape to the law: a blend of two laws.

Forces are linear in a Fourier law's coefficients, and the leading and
screened elements do not depend on them, so for the blend ``(1 - t) A + t B``
of two laws (without cohesive offsets) every shape's force is exactly
``(1 - t) F_A + t F_B``: two sweeps give the whole path.  Both laws are first
normalised to the same ``alpha_z(beta = 0, gamma = 90 deg)`` (a ranking does
not depend on a law's overall scale), so that the ratio

    r = alpha_z(90 deg, 90 deg) / alpha_z(0, 90 deg)

(the support of a vertical wall against that of a flat plate, pushed straight
down) is linear along the path, ``r(t) = (1 - t) r_A + t r_B``.  The winner at
each ``t`` is the upper envelope of one line per shape, found exactly
(:func:`blend_winners`), and the values of ``r`` where the winner's class
changes are a statement about the medium that a plate measurement can check.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["WinnerBlend", "blend_winners", "wall_ratio"]


def wall_ratio(material):
    """``alpha_z(90 deg, 90 deg) / alpha_z(0, 90 deg)`` of a material's law [-]."""
    half = np.pi / 2
    wall = float(material.law.alpha(half, half)[1])
    plate = float(material.law.alpha(0.0, half)[1])
    if plate <= 0:
        raise ValueError(
            f"material: alpha_z(0, 90 deg) must be positive for the ratio, got {plate} N/m^3"
        )
    return wall / plate


@dataclass(frozen=True)
class WinnerBlend:
    """The winner along a blend of two laws at one intrusion angle.

    Attributes
    ----------
    gamma_deg : float
        Intrusion angle [deg].
    names : tuple of str
        The two laws (t = 0, t = 1).
    ratios : tuple of float
        Their wall ratios ``r`` [-].
    starts : numpy.ndarray
        ``t`` at which each piece of the upper envelope starts (the first is 0).
    winners : tuple of int
        The winning shape on each piece.
    classes : tuple of str
        The class of each winner.
    """

    gamma_deg: float
    names: tuple
    ratios: tuple
    starts: np.ndarray
    winners: tuple
    classes: tuple

    def ratio_at(self, t):
        """The wall ratio of the blend at ``t`` [-]."""
        return (1 - np.asarray(t)) * self.ratios[0] + np.asarray(t) * self.ratios[1]

    @property
    def class_changes(self):
        """Indices of the pieces whose winner's class differs from the previous one."""
        return [i for i in range(1, len(self.classes)) if self.classes[i] != self.classes[i - 1]]

    @property
    def class_change_ratios(self):
        """Wall ratios at which the winning class changes [-]."""
        return [float(self.ratio_at(self.starts[i])) for i in self.class_changes]

    def change_text(self):
        """Each class change in words."""
        return [
            f"r = {self.ratio_at(self.starts[i]):.3f}: {self.classes[i - 1]} (shape "
            f"{self.winners[i - 1]}) -> {self.classes[i]} (shape {self.winners[i]})"
            for i in self.class_changes
        ]


def blend_winners(fz_a, fz_b, *, classes, ratios, names=("a", "b"), gamma_deg=float("nan")):
    """The exact upper envelope of ``(1 - t) fz_a + t fz_b`` over shapes, t in [0, 1].

    Parameters
    ----------
    fz_a, fz_b : array_like, shape (shapes,)
        Forces of every shape under the two (normalised) laws [N]; index =
        shape number.
    classes : array_like of str, shape (shapes,)
    ratios : (float, float)
        Wall ratios of the two laws [-].
    names : (str, str)
    gamma_deg : float

    Returns
    -------
    WinnerBlend

    Examples
    --------
    >>> blend = blend_winners([3.0, 2.0, 0.0], [0.0, 2.0, 3.0], classes=["a", "b", "c"],
    ...                       ratios=(0.1, 0.5))
    >>> blend.winners, blend.classes, [round(r, 3) for r in blend.class_change_ratios]
    ((0, 1, 2), ('a', 'b', 'c'), [0.233, 0.367])
    """
    a = np.asarray(fz_a, dtype=float)
    b = np.asarray(fz_b, dtype=float)
    if a.shape != b.shape or a.ndim != 1 or a.size == 0:
        raise ValueError(f"fz_a, fz_b: expected two equal 1-D arrays, got {a.shape}, {b.shape}")
    slope = b - a
    best = np.flatnonzero(a == a.max())
    current = int(best[np.argmax(slope[best])])
    starts, winners, t = [0.0], [current], 0.0
    for _ in range(a.size):
        faster = slope > slope[current]
        if not faster.any():
            break
        crossing = np.full(a.shape, np.inf)
        crossing[faster] = (a[current] - a[faster]) / (slope[faster] - slope[current])
        crossing = np.maximum(crossing, t)
        t_next = crossing.min()
        if t_next >= 1.0:
            break
        tied = np.flatnonzero(crossing == t_next)
        current = int(tied[np.argmax(slope[tied])])
        t = float(t_next)
        starts.append(t)
        winners.append(current)
    kinds = np.asarray(classes)
    return WinnerBlend(
        float(gamma_deg),
        tuple(names),
        (float(ratios[0]), float(ratios[1])),
        np.asarray(starts),
        tuple(winners),
        tuple(str(kinds[w]) for w in winners),
    )
