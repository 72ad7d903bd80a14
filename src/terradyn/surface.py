"""The free surface of the medium: a value that gives the depth of any point.

Every depth in terradyn comes from a surface.  The depth of a point is its
*vertical* distance below the local surface, ``height_at(x[, y]) - z``, where
``z`` is the point's last coordinate (2D points are ``(x, z)``, 3D points
``(x, y, z)``); it is negative above the surface.  RFT stresses use
``max(0, depth)``: a point above the surface carries nothing.  The vertical
(not the surface-normal) distance is the one of the plate experiments the
laws were fitted to (depth below a level free surface).

Only the level plane exists today (:class:`FlatSurface`); slopes and
heightfields implement the same two methods.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["FlatSurface", "as_surface", "level_height"]


@dataclass(frozen=True)
class FlatSurface:
    """A level free surface at ``height`` [m] (default 0).

    Examples
    --------
    >>> surface = FlatSurface(height=0.1)
    >>> surface.depth([[0.0, 0.05], [1.0, 0.2]]).tolist()      # (x, z) points [m]
    [0.05, -0.1]
    """

    height: float = 0.0

    def __post_init__(self):
        height = float(self.height)
        if not np.isfinite(height):
            raise ValueError(f"height: expected a finite surface height [m], got {self.height!r}")
        object.__setattr__(self, "height", height)

    def height_at(self, horizontal):
        """Surface height [m] above the points' horizontal coordinates.

        Parameters
        ----------
        horizontal : array_like, shape (..., d - 1)
            ``x`` (2D) or ``(x, y)`` (3D) [m].

        Returns
        -------
        numpy.ndarray, shape (...)
        """
        horizontal = np.asarray(horizontal, dtype=float)
        return np.full(horizontal.shape[:-1], self.height)

    def depth(self, points):
        """Signed depth of points below the surface [m] (negative above).

        Parameters
        ----------
        points : array_like, shape (..., d)
            Points with the vertical coordinate last [m].

        Returns
        -------
        numpy.ndarray, shape (...)
        """
        points = np.asarray(points, dtype=float)
        return self.height - points[..., -1]


def as_surface(surface):
    """A surface value from a surface, a height [m] or None (the plane z = 0).

    Raises
    ------
    TypeError
        For anything else (the message names the argument).
    """
    if surface is None:
        return FlatSurface()
    if hasattr(surface, "depth") and hasattr(surface, "height_at"):
        return surface
    if isinstance(surface, int | float | np.floating | np.integer):
        if not np.isfinite(surface):
            raise ValueError(f"surface: expected a finite height [m], got {surface!r}")
        return FlatSurface(float(surface))
    raise TypeError(
        f"surface: expected a surface value (e.g. terradyn.surface.FlatSurface) or a height [m], "
        f"got {type(surface).__name__}"
    )


def level_height(surface):
    """Height [m] of a level surface, the one number the compiled kernels need.

    Parameters
    ----------
    surface : FlatSurface, float or None
        Anything :func:`as_surface` accepts.

    Raises
    ------
    ValueError
        For a surface that is not level (the kernels take depths below one
        height; slopes and heightfields need per-element depths).

    Examples
    --------
    >>> level_height(0.02), level_height(None), level_height(FlatSurface(height=-0.1))
    (0.02, 0.0, -0.1)
    """
    surface = as_surface(surface)
    if not isinstance(surface, FlatSurface):
        raise ValueError(
            f"surface: the force kernels take a level surface (terradyn.surface.FlatSurface) "
            f"or a height [m], got {type(surface).__name__}"
        )
    return surface.height
