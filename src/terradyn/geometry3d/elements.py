"""The :class:`Elements3D` value: a 3D body cut into flat surface elements."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from terradyn.checks import readonly

__all__ = ["Elements3D", "concatenate"]


@dataclass(frozen=True)
class Elements3D:
    """Flat surface elements of a 3D body in its own frame.

    Parameters
    ----------
    centres : numpy.ndarray, shape (..., n, 3)
        Element centroids (x, y, z) [m].
    normals : numpy.ndarray, shape (..., n, 3)
        Unit outward normals [-].
    areas : numpy.ndarray, shape (..., n)
        Element areas [m^2]; 0 marks padding (contributes nothing).
    closed : bool
        True when the elements bound a closed body (only faces leading into
        the medium carry stress, see :mod:`terradyn.forces3d`).
    vertices : numpy.ndarray, shape (m, 3), optional
        Corner points of the surface [m], kept by the builders so that the
        body's true lowest point is known (:meth:`lowest_height`); a pointed
        body's lowest centroid can sit well above its tip.

    Notes
    -----
    Arrays are copied and made read-only.  The builders in
    :mod:`terradyn.geometry3d` validate their input; this constructor checks
    shapes, finiteness and unit normals only.  The depth of an element is the
    depth of its centroid; because RFT stress is linear in depth, a fully
    submerged flat element then carries exactly the integral of its stress.

    Examples
    --------
    >>> body = Elements3D([[0.0, 0.0, 0.0]], [[0.0, 0.0, -1.0]], [2.0e-4])
    >>> body.count, float(body.areas.sum())
    (1, 0.0002)
    """

    centres: np.ndarray
    normals: np.ndarray
    areas: np.ndarray
    closed: bool = True
    vertices: np.ndarray | None = None

    def __post_init__(self):
        centres, normals, areas = map(readonly, (self.centres, self.normals, self.areas))
        if centres.ndim < 2 or centres.shape[-1] != 3:
            raise ValueError(f"centres: expected shape (..., n, 3), got {centres.shape}")
        if normals.shape != centres.shape:
            raise ValueError(f"normals: expected shape {centres.shape}, got {normals.shape}")
        if areas.shape != centres.shape[:-1]:
            raise ValueError(f"areas: expected shape {centres.shape[:-1]}, got {areas.shape}")
        for name, value in (("centres", centres), ("normals", normals), ("areas", areas)):
            if not np.isfinite(value).all():
                raise ValueError(f"{name}: expected finite values, got NaN or infinity")
        if np.any(areas < 0):
            raise ValueError("areas: expected areas >= 0 [m^2], got negative values")
        length = np.linalg.norm(normals, axis=-1)
        bad = np.flatnonzero(np.abs(length - 1.0).reshape(-1) > 1e-6)
        if bad.size:
            raise ValueError(
                f"normals: expected unit vectors, got lengths {length.reshape(-1)[bad[:5]]} "
                f"at flat element indices {bad[:10].tolist()}"
            )
        object.__setattr__(self, "centres", centres)
        object.__setattr__(self, "normals", normals)
        object.__setattr__(self, "areas", areas)
        object.__setattr__(self, "closed", bool(self.closed))
        if self.vertices is not None:
            vertices = readonly(self.vertices)
            if vertices.ndim != 2 or vertices.shape[1] != 3 or not np.isfinite(vertices).all():
                raise ValueError(
                    f"vertices: expected finite points of shape (m, 3), got {vertices.shape}"
                )
            if self.batch_shape != ():
                raise ValueError("vertices: only single bodies (no batch axes) carry vertices")
            object.__setattr__(self, "vertices", vertices)

    @property
    def count(self):
        """Number of elements per body (including padding)."""
        return self.centres.shape[-2]

    @property
    def batch_shape(self):
        """Leading batch shape (``()`` for a single body)."""
        return self.centres.shape[:-2]

    @property
    def total_area(self):
        """Surface area [m^2], shape batch_shape."""
        return self.areas.sum(axis=-1)

    def lowest_height(self):
        """Height of the body's lowest point [m]: its lowest vertex when the
        vertices are known, else its lowest element centroid (padding ignored)."""
        if self.vertices is not None and len(self.vertices):
            return float(self.vertices[:, 2].min())
        z = np.where(self.areas > 0, self.centres[..., 2], np.inf)
        return z.min(axis=-1)

    def size(self):
        """Largest extent of the element centroids along x, y or z [m].

        Used as the body's length scale (for instance in a Froude number).
        """
        valid = (self.areas > 0)[..., None]
        high = np.where(valid, self.centres, -np.inf).max(axis=-2)
        low = np.where(valid, self.centres, np.inf).min(axis=-2)
        return (high - low).max(axis=-1)

    def transformed(self, *, rotation=None, translation=(0.0, 0.0, 0.0)):
        """The body turned by ``rotation`` about its frame origin, then moved.

        Parameters
        ----------
        rotation : scipy.spatial.transform.Rotation, optional
            A single rotation.
        translation : array_like, shape (3,)
            [m].
        """
        centres, normals, vertices = self.centres, self.normals, self.vertices
        if rotation is not None:
            matrix = rotation.as_matrix()
            centres = centres @ matrix.T
            normals = normals @ matrix.T
            vertices = None if vertices is None else vertices @ matrix.T
        shift = np.asarray(translation, dtype=float)
        return Elements3D(
            centres + shift,
            normals,
            self.areas,
            self.closed,
            None if vertices is None else vertices + shift,
        )


def concatenate(parts, *, closed=True):
    """Join element sets of one body (for example a side and its caps).

    Parameters
    ----------
    parts : sequence of Elements3D
        Single bodies (no batch axes).
    closed : bool
        Whether the union bounds a closed body.
    """
    parts = list(parts)
    if not parts:
        raise ValueError("parts: nothing to concatenate")
    for part in parts:
        if part.batch_shape != ():
            raise ValueError(f"parts: expected single bodies, got batch shape {part.batch_shape}")
    known = all(p.vertices is not None for p in parts)
    return Elements3D(
        np.concatenate([p.centres for p in parts]),
        np.concatenate([p.normals for p in parts]),
        np.concatenate([p.areas for p in parts]),
        closed,
        np.concatenate([p.vertices for p in parts]) if known else None,
    )
