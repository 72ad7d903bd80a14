"""Triangle-mesh files (STL, OBJ, PLY, ...) read through trimesh.

trimesh is an optional dependency (``pip install terradyn[mesh]``); it is
imported only when a file is read.  Vertices shared by faces are merged (an
STL file stores each face's corners separately) but nothing else is
"repaired": degenerate faces, holes and flipped faces are reported by
:func:`terradyn.geometry.from_triangles`, naming the faces.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from terradyn.checks import check_choice
from terradyn.geometry.mesh import from_triangles

__all__ = ["LENGTH_UNITS", "read_mesh", "read_mesh_arrays"]

#: accepted length units of mesh files, with their value in metres
LENGTH_UNITS = {"m": 1.0, "cm": 0.01, "mm": 0.001}


def read_mesh_arrays(path, *, length_unit="m"):
    """Vertices [m] and faces of a mesh file.

    Parameters
    ----------
    path : str or pathlib.Path
    length_unit : {"m", "cm", "mm"}
        Unit of the coordinates in the file.

    Returns
    -------
    vertices : numpy.ndarray, shape (m, 3)
        [m].
    faces : numpy.ndarray of int, shape (f, 3)

    Raises
    ------
    FileNotFoundError, ValueError, ImportError
    """
    check_choice(length_unit, LENGTH_UNITS, "length_unit")
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"mesh file {path} does not exist")
    try:
        import trimesh
    except ImportError as error:  # pragma: no cover - trimesh is in the test extra
        message = "reading mesh files needs trimesh: pip install 'terradyn[mesh]'"
        raise ImportError(message) from error
    try:
        mesh = trimesh.load(path, force="mesh", process=False)
    except Exception as error:  # trimesh raises many types for bad files
        raise ValueError(f"{path}: not a readable triangle mesh ({error})") from None
    if not hasattr(mesh, "faces") or len(mesh.faces) == 0:
        raise ValueError(f"{path}: the file holds no triangles")
    mesh.merge_vertices()
    vertices = np.asarray(mesh.vertices, dtype=float) * LENGTH_UNITS[length_unit]
    return vertices, np.asarray(mesh.faces, dtype=np.int64)


def read_mesh(path, *, closed=True, length_unit="m"):
    """Elements of a mesh file; see :func:`terradyn.geometry.from_triangles`.

    Parameters
    ----------
    path : str or pathlib.Path
    closed : bool
        The mesh must bound a closed body with outward normals (default).
    length_unit : {"m", "cm", "mm"}
        Unit of the coordinates in the file.

    Returns
    -------
    Elements
        3D, with each face's corners.
    """
    vertices, faces = read_mesh_arrays(path, length_unit=length_unit)
    return from_triangles(vertices, faces, closed=closed)
