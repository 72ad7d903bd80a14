"""3D elements: meshes and their checks, primitives, extrusion, revolution."""

import numpy as np
import pytest

import terradyn as td
from terradyn.geometry import (
    Elements,
    MeshError,
    box_mesh,
    check_mesh,
    cone,
    disk,
    extrude,
    from_triangles,
    revolve,
    solid_box,
    solid_cylinder,
    sphere,
)

TETRA_V = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]
TETRA_F = [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]]


def test_tetrahedron_hand_values():
    body = from_triangles(TETRA_V, TETRA_F)
    # faces: three right triangles of area 1/2 and one equilateral of side sqrt 2
    expected = sorted([0.5, 0.5, 0.5, np.sqrt(3) / 4 * 2])
    assert sorted(body.areas.tolist()) == pytest.approx(expected, rel=1e-12)
    assert body.normals[3] == pytest.approx(np.ones(3) / np.sqrt(3), rel=1e-12)
    assert body.centres[3] == pytest.approx([1 / 3, 1 / 3, 1 / 3])
    assert check_mesh(TETRA_V, TETRA_F).signed_volume == pytest.approx(1 / 6)


def test_arrays_are_read_only():
    body = from_triangles(TETRA_V, TETRA_F)
    with pytest.raises(ValueError):
        body.centres[0, 0] = 1.0


def test_degenerate_face_is_named():
    vertices = [*TETRA_V, [0.5, 0.5, 0.0]]  # on the edge 1-2: collinear with it
    faces = [*TETRA_F, [1, 4, 2]]
    with pytest.raises(MeshError, match=r"degenerate.*\[4\]") as info:
        from_triangles(vertices, faces, closed=False)
    assert info.value.faces.tolist() == [4]


def test_open_mesh_names_its_boundary_faces():
    with pytest.raises(MeshError, match="open") as info:
        from_triangles(TETRA_V, TETRA_F[:3])
    assert info.value.faces.tolist() == [0, 1, 2]
    shell = from_triangles(TETRA_V, TETRA_F[:3], closed=False)
    assert not shell.closed


def test_flipped_face_is_named():
    faces = [list(f) for f in TETRA_F]
    faces[1] = faces[1][::-1]
    with pytest.raises(MeshError, match="inconsistent winding") as info:
        from_triangles(TETRA_V, faces)
    assert 1 in info.value.faces.tolist()


def test_inside_out_mesh_is_refused():
    faces = [f[::-1] for f in TETRA_F]
    with pytest.raises(MeshError, match="inward"):
        from_triangles(TETRA_V, faces)


def test_bad_arrays_name_the_argument():
    with pytest.raises(ValueError, match="vertices"):
        from_triangles([[0, 0], [1, 1]], [[0, 1, 1]])
    with pytest.raises(ValueError, match="faces: vertex indices outside"):
        from_triangles(TETRA_V, [[0, 1, 9]])
    with pytest.raises(TypeError, match="faces: expected integer"):
        from_triangles(TETRA_V, np.array(TETRA_F, dtype=float))


@pytest.mark.parametrize(
    "body",
    [
        disk(diameter=0.2),
        solid_cylinder(radius=0.05, height=0.1),
        sphere(radius=0.1),
        cone(radius=0.05, height=0.1),
        solid_box(length=0.1, width=0.2, height=0.05),
    ],
)
def test_primitives_are_closed(body):
    # a closed surface: sum of area-weighted outward normals is zero
    assert np.abs((body.areas[:, None] * body.normals).sum(axis=0)).max() < 1e-12
    assert body.closed
    assert np.min(body.centres[:, 2]) >= -1e-15


def test_disk_bottom_area_is_the_polygon_area():
    n, radius = 64, 0.1
    pad = disk(diameter=2 * radius, n_around=n)
    bottom = pad.normals[:, 2] < -0.999999
    # regular n-gon of circumradius R: n/2 R^2 sin(2 pi / n)
    assert pad.areas[bottom].sum() == pytest.approx(n / 2 * radius**2 * np.sin(2 * np.pi / n))
    assert np.all(pad.centres[bottom, 2] == 0.0)


def test_sphere_area_close_to_four_pi_r_squared():
    body = sphere(radius=0.1, n_around=96, n_rings=48)
    assert body.total_area == pytest.approx(4 * np.pi * 0.01, rel=2e-3)


def test_box_area_and_divisions():
    body = solid_box(length=0.1, width=0.2, height=0.05, divisions=(2, 3, 1))
    assert body.total_area == pytest.approx(2 * (0.02 + 0.005 + 0.01))
    # faces: 2*(2*3) + 2*(3*1) + 2*(2*1) quads, two triangles each
    assert body.count == 2 * (12 + 6 + 4)


def test_extruded_square_hand_values():
    square = td.geometry.outline(
        [[0, 0], [0.1, 0], [0.1, 0.1], [0, 0.1]], width=0.3, element_size=np.inf
    )
    prism = extrude(square, n_width=3)
    assert prism.count == 4 * 3 + 2 * 2  # each cap: two true triangles
    assert prism.total_area == pytest.approx(4 * 0.1 * 0.3 + 2 * 0.01)
    for side in (-1.0, 1.0):
        cap = prism.normals[:, 1] == side
        assert prism.areas[cap].sum() == pytest.approx(0.01)
        centroid = prism.areas[cap] @ prism.centres[cap] / prism.areas[cap].sum()
        assert centroid == pytest.approx([0.05, side * 0.15, 0.05])


def test_extruded_plate_is_an_open_shell():
    plate = td.geometry.plate(length=0.02, width=0.04)
    shell = extrude(plate)
    assert not shell.closed
    assert shell.total_area == pytest.approx(0.02 * 0.04)


def test_revolved_triangle_is_a_cone():
    radius, height = 0.05, 0.1
    triangle = td.geometry.outline([[-radius, height], [0, 0], [radius, height]], width=1.0)
    body = revolve(triangle, n_around=720)
    slant = np.hypot(radius, height)
    # lateral pi R s plus base pi R^2 (panels are exact frustum areas)
    expected = np.pi * radius * slant + np.pi * radius**2
    assert body.total_area == pytest.approx(expected, rel=1e-12)
    assert body.closed


def test_revolved_box_outline_matches_cylinder_area():
    outline = td.geometry.box(length=0.2, height=0.05, width=1.0, n_elements=40)
    body = revolve(outline, n_around=90)
    assert body.total_area == pytest.approx(2 * np.pi * 0.01 + 2 * np.pi * 0.1 * 0.05, rel=1e-12)


def test_revolve_refuses_profile_left_of_axis():
    square = td.geometry.outline([[-2, 0], [-1, 0], [-1, 1], [-2, 1]], width=1.0)
    with pytest.raises(ValueError, match="profile: no part"):
        revolve(square)


def test_elements3d_validation_names_fields():
    with pytest.raises(ValueError, match="centres"):
        Elements(np.zeros((2, 4)), np.zeros((2, 4)), np.zeros(2))
    with pytest.raises(ValueError, match="normals: expected unit"):
        Elements(np.zeros((1, 3)), [[0.0, 0.0, 2.0]], [1.0])
    with pytest.raises(ValueError, match="areas"):
        Elements(np.zeros((1, 3)), [[0.0, 0.0, 1.0]], [-1.0])


def test_mesh_file_round_trip(tmp_path):
    trimesh = pytest.importorskip("trimesh")
    from terradyn.io.mesh_file import read_mesh

    vertices, faces = box_mesh(length=10.0, width=20.0, height=5.0, divisions=(1, 1, 1))
    path = tmp_path / "box.stl"
    trimesh.Trimesh(vertices, faces, process=False).export(path)
    body = read_mesh(path, length_unit="cm")
    assert body.total_area == pytest.approx(2 * (0.02 + 0.005 + 0.01))
    with pytest.raises(FileNotFoundError):
        read_mesh(tmp_path / "missing.stl")
    with pytest.raises(ValueError, match="length_unit"):
        read_mesh(path, length_unit="inch")
