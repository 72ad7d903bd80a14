"""The force and moment history of a body along its motion (the value that
:mod:`terradyn.translation` and :mod:`terradyn.stepping` return)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["ForceHistory"]


@dataclass(frozen=True)
class ForceHistory:
    """Forces on a body along its motion.

    Attributes
    ----------
    depth : numpy.ndarray, shape (..., k)
        Depth of the body's lowest point below the free surface [m]
        (negative when it is above).
    force : numpy.ndarray, shape (..., k, 2)
        (Fx, Fz) in the fixed frame [N].
    moment : numpy.ndarray, shape (..., k)
        Moment about the body-fixed ``moment_point`` [N m], counter-clockwise.
    area : numpy.ndarray, shape (..., k)
        Submerged area (elements whose centre is below the surface) [m^2].
    leading, screened : numpy.ndarray of bool, shape (..., n) or (..., k, n)
        Elements that lead, and leading elements screened by shadowing.
    stresses : numpy.ndarray, shape (..., k, n, 2) or None
        Per-element stresses [Pa], when asked for.
    """

    depth: np.ndarray
    force: np.ndarray
    moment: np.ndarray
    area: np.ndarray
    leading: np.ndarray
    screened: np.ndarray
    stresses: np.ndarray | None = None

    def __post_init__(self):
        for name in ("depth", "force", "moment", "area", "leading", "screened", "stresses"):
            value = getattr(self, name)
            if value is not None:
                value = np.array(value)
                value.setflags(write=False)
                object.__setattr__(self, name, value)
