"""Triangle meshes -> 3D :class:`~terradyn.geometry.Elements`, with the checks a body needs.

A triangle ``(a, b, c)`` is wound counter-clockwise seen from outside, so its
outward normal is ``(b - a) x (c - a) / |...|`` (see ``DESIGN.md``).  The
checks, each reported with the faces concerned:

* degenerate faces: area below ``1e-12`` of the squared size of the mesh;
* open meshes: edges used by one face only (a closed body needs none), and
  edges shared by more than two faces;
* inconsistent winding: an edge crossed in the same direction by its two
  faces (one of the two is wound the other way);
* inward normals: a consistently wound closed mesh whose signed volume is
  negative (every face points in).

Files are read by :func:`terradyn.io.mesh_file.read_mesh` (trimesh); this
module is pure and does not need trimesh.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from terradyn.geometry.elements import Elements

__all__ = ["MeshError", "MeshReport", "check_mesh", "from_triangles", "from_trimesh"]

#: relative area below which a face counts as degenerate [-] (times size^2)
DEGENERATE_TOLERANCE = 1e-12


class MeshError(ValueError):
    """A mesh that cannot be used as asked; ``faces`` holds the face indices."""

    def __init__(self, message, faces):
        super().__init__(message)
        self.faces = np.asarray(faces, dtype=int)


@dataclass(frozen=True)
class MeshReport:
    """What :func:`check_mesh` found.

    Attributes
    ----------
    degenerate_faces : numpy.ndarray of int
        Faces of (near) zero area.
    boundary_faces : numpy.ndarray of int
        Faces with an edge that no other face shares (an open mesh).
    nonmanifold_faces : numpy.ndarray of int
        Faces with an edge shared by more than two faces.
    misoriented_faces : numpy.ndarray of int
        Pairs of faces that cross a shared edge in the same direction.
    signed_volume : float
        Enclosed volume by the divergence theorem [m^3]; negative when the
        normals point in (meaningful for closed, consistent meshes).
    """

    degenerate_faces: np.ndarray
    boundary_faces: np.ndarray
    nonmanifold_faces: np.ndarray
    misoriented_faces: np.ndarray
    signed_volume: float

    @property
    def is_closed(self):
        """Every edge shared by exactly two faces."""
        return self.boundary_faces.size == 0 and self.nonmanifold_faces.size == 0

    @property
    def is_consistent(self):
        """No shared edge crossed twice in the same direction."""
        return self.misoriented_faces.size == 0


def _arrays(vertices, faces):
    vertices = np.array(vertices, dtype=float)
    if vertices.ndim != 2 or vertices.shape[1] != 3:
        raise ValueError(f"vertices: expected shape (m, 3) [m], got {vertices.shape}")
    if not np.isfinite(vertices).all():
        bad = np.flatnonzero(~np.isfinite(vertices).all(axis=1))
        raise ValueError(f"vertices: non-finite coordinates at vertex indices {bad[:10].tolist()}")
    faces_in = np.asarray(faces)
    if faces_in.ndim != 2 or faces_in.shape[1] != 3 or len(faces_in) == 0:
        raise ValueError(
            f"faces: expected a non-empty (f, 3) array of indices, got {faces_in.shape}"
        )
    if not np.issubdtype(faces_in.dtype, np.integer):
        raise TypeError(f"faces: expected integer vertex indices, got dtype {faces_in.dtype}")
    faces = faces_in.astype(np.int64)
    bad = np.flatnonzero(((faces < 0) | (faces >= len(vertices))).any(axis=1))
    if bad.size:
        raise ValueError(
            f"faces: vertex indices outside 0..{len(vertices) - 1} in faces {bad[:10].tolist()}"
        )
    return vertices, faces


def _face_vectors(vertices, faces):
    a, b, c = (vertices[faces[:, i]] for i in range(3))
    cross = np.cross(b - a, c - a)
    return a, b, c, cross


def check_mesh(vertices, faces):
    """Check a triangle mesh and report what is wrong, without raising.

    Parameters
    ----------
    vertices : array_like, shape (m, 3)
        Vertex coordinates [m].
    faces : array_like of int, shape (f, 3)
        Vertex indices of each triangle.

    Returns
    -------
    MeshReport

    Examples
    --------
    >>> report = check_mesh([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]])
    >>> report.boundary_faces.tolist(), report.is_closed
    ([0], False)
    """
    vertices, faces = _arrays(vertices, faces)
    a, _, _, cross = _face_vectors(vertices, faces)
    doubled_area = np.linalg.norm(cross, axis=1)
    size = float(np.ptp(vertices, axis=0).max()) if len(vertices) > 1 else 0.0
    degenerate = np.flatnonzero(doubled_area <= 2 * DEGENERATE_TOLERANCE * size**2)

    count = len(vertices)
    start = faces.reshape(-1)
    end = np.roll(faces, -1, axis=1).reshape(-1)
    owner = np.repeat(np.arange(len(faces)), 3)
    undirected = np.minimum(start, end) * count + np.maximum(start, end)
    _, inverse, uses = np.unique(undirected, return_inverse=True, return_counts=True)
    boundary = np.unique(owner[uses[inverse] == 1])
    nonmanifold = np.unique(owner[uses[inverse] > 2])

    directed = start * count + end
    _, inverse_d, uses_d = np.unique(directed, return_inverse=True, return_counts=True)
    misoriented = np.unique(owner[uses_d[inverse_d] > 1])

    volume = float(np.sum(np.einsum("ij,ij->i", a, cross)) / 6.0)
    return MeshReport(degenerate, boundary, nonmanifold, misoriented, volume)


def _listed(indices):
    shown = indices[:20].tolist()
    more = f" and {indices.size - 20} more" if indices.size > 20 else ""
    return f"{shown}{more}"


def from_triangles(vertices, faces, *, closed=True):
    """Surface elements of a triangle mesh, one element per face.

    Parameters
    ----------
    vertices : array_like, shape (m, 3)
        Vertex coordinates [m].
    faces : array_like of int, shape (f, 3)
        Triangles wound counter-clockwise seen from outside.
    closed : bool, optional
        The mesh bounds a closed body (default).  It must then be closed,
        consistently wound and have outward normals.  With ``closed=False``
        the mesh is a thin two-sided shell: only degenerate faces are refused.

    Returns
    -------
    Elements
        Centres at the face centroids, unit normals, face areas, and each
        face's three corners (``corners`` of shape (f, 3, 3)).

    Raises
    ------
    MeshError
        Naming the problem and the faces concerned (``error.faces``).

    Examples
    --------
    A tetrahedron wound outward:

    >>> v = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]
    >>> f = [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]]
    >>> body = from_triangles(v, f)
    >>> body.normals[0].tolist()
    [0.0, 0.0, -1.0]
    """
    vertices, faces = _arrays(vertices, faces)
    report = check_mesh(vertices, faces)
    if report.degenerate_faces.size:
        raise MeshError(
            f"faces: {report.degenerate_faces.size} degenerate face(s) of zero area: "
            f"{_listed(report.degenerate_faces)}",
            report.degenerate_faces,
        )
    if closed:
        if report.boundary_faces.size:
            raise MeshError(
                "faces: the mesh is open (a closed body was asked for); faces on its boundary: "
                f"{_listed(report.boundary_faces)}; pass closed=False for a thin shell",
                report.boundary_faces,
            )
        if report.nonmanifold_faces.size:
            raise MeshError(
                "faces: edges shared by more than two faces (non-manifold) in faces "
                f"{_listed(report.nonmanifold_faces)}",
                report.nonmanifold_faces,
            )
        if report.misoriented_faces.size:
            raise MeshError(
                "faces: inconsistent winding; these faces cross a shared edge in the same "
                f"direction as a neighbour: {_listed(report.misoriented_faces)}",
                report.misoriented_faces,
            )
        if report.signed_volume <= 0:
            every = np.arange(len(faces))
            raise MeshError(
                f"faces: normals point inward (signed volume {report.signed_volume:.3g} m^3 "
                "< 0) in all faces; reverse the winding of every face",
                every,
            )
    a, b, c, cross = _face_vectors(vertices, faces)
    doubled = np.linalg.norm(cross, axis=1)
    return Elements(
        (a + b + c) / 3.0,
        cross / doubled[:, None],
        doubled / 2.0,
        closed=closed,
        corners=np.stack([a, b, c], axis=1),
    )


def from_trimesh(mesh, *, closed=True):
    """Elements of a :class:`trimesh.Trimesh` (its vertices and faces as given).

    Parameters
    ----------
    mesh : trimesh.Trimesh
    closed : bool, optional
        See :func:`from_triangles`.
    """
    if not (hasattr(mesh, "vertices") and hasattr(mesh, "faces")):
        raise TypeError(f"mesh: expected a trimesh.Trimesh, got {type(mesh).__name__}")
    return from_triangles(np.asarray(mesh.vertices), np.asarray(mesh.faces), closed=closed)
