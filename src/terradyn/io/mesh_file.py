"""Triangle-mesh files (STL, OBJ, PLY, GLB, ...) read through trimesh.

trimesh is an optional dependency (``pip install terradyn[mesh]``); it is
imported only when a file is read.  Vertices shared by faces are merged (an
STL file stores each face's corners separately) but nothing else is
"repaired": degenerate faces, holes and flipped faces are reported by
:func:`terradyn.geometry.from_triangles`, naming the faces.

Length unit rule: there are no silent metres.  Most mesh formats (STL, OBJ,
PLY, OFF) store bare numbers; for them ``length_unit`` is required.  When
the file carries its unit (trimesh reports it as ``mesh.units``, for
example a GLB written with units, or a 3MF), that unit is used, and a
``length_unit`` that disagrees with it is refused.  Coordinates are kept as
the file has them, scaled to metres (a part of an assembly stays where it
was drawn); :func:`terradyn.geometry.placed_on_surface` puts a body's lowest
point on the surface.  A body larger than 5 m or smaller than 1 mm warns
(:func:`terradyn.geometry.check_body_size`): a millimetre STL read as metres
is a 200 m pad.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from terradyn.checks import check_choice
from terradyn.geometry.mesh import from_triangles
from terradyn.geometry.plausibility import check_body_size

__all__ = ["LENGTH_UNITS", "MeshUnitError", "read_mesh", "read_mesh_arrays"]

#: accepted length units of mesh files, with their value in metres
LENGTH_UNITS = {"m": 1.0, "cm": 0.01, "mm": 0.001}


class MeshUnitError(ValueError):
    """A mesh file without a length unit and none given (or a contradicting one)."""


def _file_scale(mesh, path):
    """Metres per file unit when the file carries its unit, else None."""
    units = getattr(mesh, "units", None)
    if not units:
        return None
    from trimesh.units import unit_conversion

    try:
        return float(unit_conversion(units, "meters"))
    except (ValueError, KeyError):
        raise MeshUnitError(f"{path}: unknown length unit {units!r} in the file") from None


def read_mesh_arrays(path, *, length_unit=None):
    """Vertices [m] and faces of a mesh file, in the file's coordinates.

    Parameters
    ----------
    path : str or pathlib.Path
    length_unit : {"m", "cm", "mm"}
        Unit of the coordinates in the file; required unless the file
        carries its unit (then it must agree with it).

    Returns
    -------
    vertices : numpy.ndarray, shape (m, 3)
        [m].
    faces : numpy.ndarray of int, shape (f, 3)

    Raises
    ------
    MeshUnitError
        No ``length_unit`` for a file without one, or one that contradicts
        the file's (a ``ValueError``).
    FileNotFoundError, ValueError, ImportError
    """
    if length_unit is not None:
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
    scale = _file_scale(mesh, path)
    if scale is None:
        if length_unit is None:
            raise MeshUnitError(
                f"length_unit: {path.name} does not say its length unit ({path.suffix or 'this'}"
                f" files store bare numbers); give one of {list(LENGTH_UNITS)}"
            )
        scale = LENGTH_UNITS[length_unit]
    elif length_unit is not None and not np.isclose(scale, LENGTH_UNITS[length_unit]):
        raise MeshUnitError(
            f"length_unit: {path.name} says its unit is {mesh.units!r}, but length_unit="
            f"{length_unit!r} was given; leave it out or give the file's unit"
        )
    mesh.merge_vertices()
    vertices = np.asarray(mesh.vertices, dtype=float) * scale
    return vertices, np.asarray(mesh.faces, dtype=np.int64)


def read_mesh(path, *, length_unit=None, closed=True):
    """Elements of a mesh file; see :func:`terradyn.geometry.from_triangles`.

    Parameters
    ----------
    path : str or pathlib.Path
    length_unit : {"m", "cm", "mm"}
        Unit of the coordinates in the file: required unless the file
        carries its unit (module notes; no silent metres).
    closed : bool
        The mesh must bound a closed body with outward normals (default).

    Returns
    -------
    Elements
        3D, with each face's corners, in the file's coordinates [m] (not
        moved: see :func:`terradyn.geometry.placed_on_surface`).

    Warns
    -----
    PlausibilityWarning
        A body larger than 5 m or smaller than 1 mm, naming its size.
    """
    vertices, faces = read_mesh_arrays(path, length_unit=length_unit)
    body = from_triangles(vertices, faces, closed=closed)
    check_body_size(body, name=Path(path).name, stacklevel=2)
    return body
