"""The :class:`Elements` value: a 2D body cut into flat plate elements."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from terradyn.checks import readonly

__all__ = ["Elements", "stack", "tangents_of"]


def tangents_of(normals):
    """Unit tangents ``(-n_z, n_x)`` of normals; for a counter-clockwise outline
    this is the direction of travel along the boundary.

    Parameters
    ----------
    normals : array_like, shape (..., 2)

    Returns
    -------
    numpy.ndarray, shape (..., 2)
    """
    normals = np.asarray(normals, dtype=float)
    return np.stack([-normals[..., 1], normals[..., 0]], axis=-1)


@dataclass(frozen=True)
class Elements:
    """Plate elements of a 2D body in its own frame.

    Parameters
    ----------
    centres : numpy.ndarray, shape (..., n, 2)
        Element midpoints (x, z) [m].
    normals : numpy.ndarray, shape (..., n, 2)
        Unit normals; outward for a closed body [-].
    lengths : numpy.ndarray, shape (..., n)
        Element lengths in the x-z plane [m]; 0 marks padding.
    width : float
        Out-of-plane width [m]; element area = length x width.
    two_sided : bool
        True for thin open profiles (each element leads on whichever side
        faces its motion), False for closed bodies.

    Notes
    -----
    Arrays are copied and made read-only.  The builders in
    :mod:`terradyn.geometry` validate their input; this constructor checks
    shapes only.  Leading axes before ``n`` are a batch of bodies, padded with
    zero-length elements where bodies differ in ``n``.
    """

    centres: np.ndarray
    normals: np.ndarray
    lengths: np.ndarray
    width: float
    two_sided: bool = False

    def __post_init__(self):
        centres, normals, lengths = map(readonly, (self.centres, self.normals, self.lengths))
        if centres.ndim < 2 or centres.shape[-1] != 2:
            raise ValueError(f"centres: expected shape (..., n, 2), got {centres.shape}")
        if normals.shape != centres.shape:
            raise ValueError(f"normals: expected shape {centres.shape}, got {normals.shape}")
        if lengths.shape != centres.shape[:-1]:
            raise ValueError(f"lengths: expected shape {centres.shape[:-1]}, got {lengths.shape}")
        width = float(self.width)
        if not np.isfinite(width) or width <= 0:
            raise ValueError(f"width: expected a positive out-of-plane width [m], got {width}")
        object.__setattr__(self, "centres", centres)
        object.__setattr__(self, "normals", normals)
        object.__setattr__(self, "lengths", lengths)
        object.__setattr__(self, "width", width)
        object.__setattr__(self, "two_sided", bool(self.two_sided))

    @property
    def areas(self):
        """Element areas [m^2], shape (..., n)."""
        return self.lengths * self.width

    @property
    def count(self):
        """Number of elements per body (including padding)."""
        return self.centres.shape[-2]

    @property
    def batch_shape(self):
        """Leading batch shape (``()`` for a single body)."""
        return self.centres.shape[:-2]

    def endpoints(self):
        """Start and end points of each element [m], each shape (..., n, 2)."""
        half = tangents_of(self.normals) * (self.lengths[..., None] / 2)
        return self.centres - half, self.centres + half

    def lowest_height(self):
        """Height of the body's lowest point [m], shape batch_shape.

        Padding (zero-length elements) is ignored.
        """
        start, end = self.endpoints()
        z = np.minimum(start[..., 1], end[..., 1])
        return np.min(np.where(self.lengths > 0, z, np.inf), axis=-1)

    def transformed(self, *, angle=0.0, translation=(0.0, 0.0)):
        """The body rotated counter-clockwise by ``angle`` [rad] about the
        origin of its frame, then moved by ``translation`` (x, z) [m]."""
        c, s = np.cos(angle), np.sin(angle)
        rotation = np.array([[c, -s], [s, c]])
        return Elements(
            self.centres @ rotation.T + np.asarray(translation, dtype=float),
            self.normals @ rotation.T,
            self.lengths,
            self.width,
            self.two_sided,
        )

    def padded(self, count):
        """The same body with zero-length elements appended up to ``count``."""
        extra = int(count) - self.count
        if extra < 0:
            raise ValueError(f"count: body has {self.count} elements, cannot pad to {count}")
        pad = [(0, 0)] * (self.centres.ndim - 2)
        centres = np.pad(self.centres, [*pad, (0, extra), (0, 0)], mode="edge")
        normals = np.pad(self.normals, [*pad, (0, extra), (0, 0)], mode="edge")
        lengths = np.pad(self.lengths, [*pad, (0, extra)])
        return Elements(centres, normals, lengths, self.width, self.two_sided)


def stack(bodies):
    """Stack single bodies into one batched :class:`Elements`, padding to the
    largest element count.

    Raises
    ------
    ValueError
        If the bodies differ in width or sidedness, or the list is empty.
    """
    bodies = list(bodies)
    if not bodies:
        raise ValueError("bodies: nothing to stack")
    widths = {b.width for b in bodies}
    sides = {b.two_sided for b in bodies}
    if len(widths) > 1 or len(sides) > 1:
        raise ValueError("bodies: all bodies of a batch need the same width and sidedness")
    count = max(b.count for b in bodies)
    padded = [b.padded(count) for b in bodies]
    return Elements(
        np.stack([b.centres for b in padded]),
        np.stack([b.normals for b in padded]),
        np.stack([b.lengths for b in padded]),
        bodies[0].width,
        bodies[0].two_sided,
    )
