"""Comparing media: resistance ratios, scaled coefficients and law maps.

The powder study compares media by their Fourier coefficients each divided
by the medium's ``alpha_z`` at beta = 0, gamma = 90 deg (a horizontal plate
pushed straight down), and finds that powder resists horizontal motion
relatively more than granular media.  The horizontal-to-vertical ratio
``alpha_x(90 deg, 0) / alpha_z(0, 90 deg)`` puts that in one number: for the
Li (2013) generic law it is 0.370 (``reference/literature.md`` section 2).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from terradyn.laws import FULL_TERMS

__all__ = ["LawMaps", "horizontal_vertical_ratio", "law_maps", "scaled_coefficients"]


def _vertical_scale(material):
    scale = float(material.alpha(0.0, np.pi / 2)[1])
    if not np.isfinite(scale) or scale == 0:
        raise ValueError(
            f"material: alpha_z(0, 90 deg) is {scale}; the scaled quantities divide by it"
        )
    return scale


def horizontal_vertical_ratio(material):
    """``alpha_x(beta = 90 deg, gamma = 0) / alpha_z(beta = 0, gamma = 90 deg)`` [-].

    A vertical plate dragged sideways against a horizontal plate pushed
    down.

    Examples
    --------
    >>> import terradyn as td
    >>> round(horizontal_vertical_ratio(td.materials.get("li2013-generic")), 4)
    0.37
    """
    return float(material.alpha(np.pi / 2, 0.0)[0]) / _vertical_scale(material)


def scaled_coefficients(material, terms=FULL_TERMS):
    """Coefficients divided by the law's ``alpha_z(0, 90 deg)`` [-].

    Parameters
    ----------
    material : Material
        A Fourier law.
    terms : sequence of str
        Terms to report (0 for terms the law does not hold); default the
        18-term full series.

    Returns
    -------
    dict of str to float

    Examples
    --------
    >>> import terradyn as td
    >>> round(scaled_coefficients(td.materials.get("poppy-lp"))["A[0,0]"], 3)  # 0.051 / 0.254
    0.201
    """
    scale = _vertical_scale(material)
    law = material.law
    if not hasattr(law, "coefficient"):
        raise TypeError(f"material: expected a Fourier law, got {type(law).__name__}")
    return {name: law.coefficient(name) / scale for name in terms}


@dataclass(frozen=True)
class LawMaps:
    """``alpha_x`` and ``alpha_z`` of a law on a (beta, gamma) grid.

    Attributes
    ----------
    attack_angle : numpy.ndarray, shape (b,)
        [rad]
    intrusion_angle : numpy.ndarray, shape (g,)
        [rad]
    alpha_x, alpha_z : numpy.ndarray, shape (g, b)
        [N/m^3]
    """

    attack_angle: np.ndarray = field(repr=False)
    intrusion_angle: np.ndarray = field(repr=False)
    alpha_x: np.ndarray = field(repr=False)
    alpha_z: np.ndarray = field(repr=False)

    def __sub__(self, other):
        if not (
            np.array_equal(self.attack_angle, other.attack_angle)
            and np.array_equal(self.intrusion_angle, other.intrusion_angle)
        ):
            raise ValueError("other: the two maps are on different grids")
        return LawMaps(
            self.attack_angle,
            self.intrusion_angle,
            self.alpha_x - other.alpha_x,
            self.alpha_z - other.alpha_z,
        )


def law_maps(material, *, attack_angles=None, intrusion_angles=None):
    """A law evaluated on a grid (default beta -90..90 deg, gamma 0..90 deg, 1 deg steps)."""
    beta = np.radians(np.arange(-90, 91)) if attack_angles is None else np.asarray(attack_angles)
    gamma = (
        np.radians(np.arange(0, 91)) if intrusion_angles is None else np.asarray(intrusion_angles)
    )
    ax, az = material.alpha(beta[None, :], gamma[:, None])
    return LawMaps(beta, gamma, ax, az)
