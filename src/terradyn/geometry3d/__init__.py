"""3D bodies as flat surface elements: meshes, primitives, extrusions, revolutions."""

from terradyn.geometry3d.elements import Elements3D, concatenate
from terradyn.geometry3d.extrusion import extrude
from terradyn.geometry3d.mesh import MeshError, MeshReport, check_mesh, from_triangles, from_trimesh
from terradyn.geometry3d.primitives import (
    box,
    box_mesh,
    cone,
    cylinder,
    disk,
    revolution_mesh,
    sphere,
)
from terradyn.geometry3d.revolution import revolve

__all__ = [
    "Elements3D",
    "MeshError",
    "MeshReport",
    "box",
    "box_mesh",
    "check_mesh",
    "concatenate",
    "cone",
    "cylinder",
    "disk",
    "extrude",
    "from_triangles",
    "from_trimesh",
    "revolution_mesh",
    "revolve",
    "sphere",
]
