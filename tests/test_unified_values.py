"""One Elements and one Motion for 2D and 3D: validation, corners, orientations,
and geometry and kinematics without scipy."""

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import terradyn as td
from terradyn.geometry import Elements, concatenate, stack
from terradyn.kinematics import Motion, point_velocities, translation

UP3 = [[0.0, 0.0, 1.0]]

# ----------------------------------------------------------------------- validation

ELEMENT_ERRORS = [
    # (call, kind, message pattern)
    (
        lambda: Elements(np.zeros((2, 4)), np.zeros((2, 4)), np.zeros(2)),
        ValueError,
        r"centres: expected shape \(\.\.\., n, 2\) or \(\.\.\., n, 3\), got \(2, 4\)",
    ),
    (
        lambda: Elements([[0.0, 0.0]], [[0.0, 1.0]], [1.0]),
        ValueError,
        r"width: a 2D body needs its out-of-plane width \[m\], got None",
    ),
    (
        lambda: Elements([[0.0, 0.0]], [[0.0, 1.0]], [1.0], width="wide"),
        TypeError,
        r"width: expected a number \[m\], got 'wide'",
    ),
    (
        lambda: Elements([[0.0, 0.0]], [[0.0, 1.0]], [1.0], width=-1.0),
        ValueError,
        r"width: expected a positive out-of-plane width \[m\], got -1.0",
    ),
    (
        lambda: Elements([[0.0, 0.0, 0.0]], UP3, [1.0], width=0.1),
        ValueError,
        r"width: a 3D body has no out-of-plane width, expected None, got 0.1",
    ),
    (
        lambda: Elements([[0.0, math.nan]], [[0.0, 1.0]], [1.0], width=1.0),
        ValueError,
        r"centres: expected finite values, got NaN or infinity",
    ),
    (
        lambda: Elements([[0.0, 0.0]], [[0.0, 1.0]], [-1.0], width=1.0),
        ValueError,
        r"areas: expected areas >= 0 \[m\^2\], got negative values",
    ),
    (
        lambda: Elements([[0.0, 0.0]], [[0.0, 0.5]], [1.0], width=1.0),
        ValueError,
        r"normals: expected unit vectors, got lengths \[0.5\] at flat element indices \[0\]",
    ),
    (
        lambda: Elements([[0.0, 0.0, 0.0]], UP3, [1.0], corners=np.zeros((1, 3, 2))),
        ValueError,
        r"corners: expected shape \(1,\) \+ \(p, 3\) with p >= 1 points per element, "
        r"got \(1, 3, 2\)",
    ),
    (
        lambda: Elements([[0.0, 0.0]], [[0.0, 1.0]], [1.0], width=1.0, corners=np.zeros((2, 2, 2))),
        ValueError,
        r"corners: expected shape \(1,\) \+ \(p, 2\)",
    ),
    (
        lambda: Elements([[0.0, 0.0, 0.0]], UP3, [1.0], corners=[[[0.0, 0.0, math.inf]] * 3]),
        ValueError,
        r"corners: expected finite values",
    ),
    (
        lambda: td.geometry.cone(radius=0.1, height=0.1).lengths,
        ValueError,
        r"lengths: only 2D elements have lengths \(areas / width\); this body is 3D",
    ),
    (
        lambda: td.geometry.cone(radius=0.1, height=0.1).endpoints(),
        ValueError,
        r"endpoints: only 2D elements are segments",
    ),
    (
        lambda: td.geometry.plate(length=0.1, width=0.1).transformed(rotation=np.eye(3)),
        ValueError,
        r"rotation: a 2D body turns by angle=",
    ),
    (
        lambda: td.geometry.cone(radius=0.1, height=0.1).transformed(angle=0.3),
        ValueError,
        r"angle: a 3D body turns by rotation=",
    ),
    (
        lambda: td.geometry.cone(radius=0.1, height=0.1).transformed(rotation=np.eye(2)),
        ValueError,
        r"rotation: expected one finite \(3, 3\) rotation matrix",
    ),
    (
        lambda: td.geometry.cone(radius=0.1, height=0.1).transformed(translation=(1.0, 2.0)),
        ValueError,
        r"translation: expected shape \(3,\) \[m\], got \(2,\)",
    ),
    (
        lambda: stack([td.geometry.plate(length=0.1, width=0.1), td.geometry.disk(diameter=0.1)]),
        ValueError,
        r"bodies: cannot stack 2D and 3D bodies together",
    ),
    (
        lambda: concatenate(
            [td.geometry.plate(length=0.1, width=0.1), td.geometry.disk(diameter=0.1)]
        ),
        ValueError,
        r"parts: cannot join 2D and 3D elements",
    ),
    (
        lambda: td.geometry.extrude(td.geometry.disk(diameter=0.1)),
        TypeError,
        r"profile: expected 2D terradyn.geometry.Elements, got 3D Elements",
    ),
    (
        lambda: td.geometry.revolve("square"),
        TypeError,
        r"profile: expected 2D terradyn.geometry.Elements, got str",
    ),
]


@pytest.mark.parametrize(("call", "kind", "match"), ELEMENT_ERRORS)
def test_elements_errors_name_the_argument(call, kind, match):
    with pytest.raises(kind, match=match):
        call()


def test_one_type_two_dimensions():
    flat = td.geometry.plate(length=0.02, width=0.01, n_elements=4)
    solid = td.geometry.disk(diameter=0.1, n_around=16)
    assert isinstance(flat, Elements) and isinstance(solid, Elements)
    assert (flat.dimension, solid.dimension) == (2, 3)
    assert flat.width == 0.01 and solid.width is None
    assert flat.corners.shape == (4, 2, 2) and solid.corners.shape == (solid.count, 3, 3)
    np.testing.assert_array_equal(flat.areas, flat.lengths * 0.01)
    assert not flat.closed and solid.closed
    with pytest.raises(ValueError, match="read-only"):
        solid.corners[0, 0, 0] = 1.0


# --------------------------------------------------------------- lowest point, corners


def test_lowest_height_from_corners_not_centres():
    # one triangle with its centroid at z = 1/3 and its lowest corner at z = 0: the
    # lowest point is the corner when the corners are known, else the centroid
    corners = np.array([[[0.0, 0.0, 0.0], [1.0, 0.0, 1.0], [0.0, 1.0, 0.0]]])
    centre = corners.mean(axis=1)
    normal = np.cross(corners[0, 1] - corners[0, 0], corners[0, 2] - corners[0, 0])
    normal = [normal / np.linalg.norm(normal)]
    with_corners = Elements(centre, normal, [0.5], corners=corners)
    without = Elements(centre, normal, [0.5])
    assert with_corners.lowest_height() == 0.0
    assert without.lowest_height() == pytest.approx(1.0 / 3.0, rel=1e-15)


def test_lowest_height_of_a_2d_plate_is_its_lower_end():
    # plate of length L at attack angle b about the origin: ends at +-(L/2)(cos b, sin b)
    length, angle = 0.03, 0.4
    plate = td.geometry.plate(length=length, width=0.01, attack_angle=angle, n_elements=3)
    assert plate.lowest_height() == pytest.approx(-length / 2 * math.sin(angle), rel=1e-14)
    assert plate.lowest_height() < plate.centres[:, 1].min()
    start, end = plate.endpoints()
    np.testing.assert_array_equal(start, plate.corners[:, 0])
    np.testing.assert_array_equal(end, plate.corners[:, 1])


def test_lowest_height_ignores_padding_corners():
    # a padding element placed far below (area 0) changes nothing, in 2D and 3D
    pad3 = Elements([[0.0, 0.0, -5.0]], UP3, [0.0], corners=[[[0.0, 0.0, -9.0]] * 3])
    cone = td.geometry.cone(radius=0.03, height=0.04, n_around=12)
    joined = concatenate([cone, pad3])
    assert joined.lowest_height() == cone.lowest_height() == 0.0
    short = td.geometry.plate(length=0.01, width=0.01, attack_angle=0.3, n_elements=2)
    long = td.geometry.plate(length=0.05, width=0.01, attack_angle=0.3, n_elements=5)
    batch = stack([short, long])
    assert batch.corners.shape == (2, 5, 2, 2)
    np.testing.assert_array_equal(
        batch.lowest_height(), [short.lowest_height(), long.lowest_height()]
    )


def test_mesh_corners_are_the_face_vertices():
    vertices = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float)
    vertices[:, 2] -= 0.25
    faces = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])
    body = td.geometry.from_triangles(vertices, faces)
    np.testing.assert_array_equal(body.corners, vertices[faces])
    assert body.lowest_height() == vertices[:, 2].min() == -0.25


@pytest.mark.parametrize(
    "body",
    [
        td.geometry.sphere(radius=0.02, n_around=12, n_rings=6),
        td.geometry.solid_cylinder(radius=0.02, height=0.03, n_around=12),
        td.geometry.solid_box(length=0.04, width=0.03, height=0.02, divisions=(2, 2, 2)),
    ],
    ids=["sphere", "solid_cylinder", "solid_box"],
)
def test_primitives_rest_on_z0_by_their_corners(body):
    assert body.lowest_height() == 0.0
    assert body.corners.shape == (body.count, 3, 3)


def test_extrude_and_revolve_give_quadrilateral_corners():
    wedge = td.geometry.wedge(length=0.04, height=0.03, width=0.02, n_elements=6)
    prism = td.geometry.extrude(wedge, n_width=2)
    caps = np.abs(prism.normals[:, 1]) == 1
    assert prism.corners.shape == (6 * 2 + caps.sum(), 4, 3)
    # strips: both ends of their 2D element at both edges of their width band
    start, end = wedge.endpoints()
    strip = prism.corners[0]
    np.testing.assert_array_equal(strip[:, [0, 2]], [start[0], start[0], end[0], end[0]])
    np.testing.assert_allclose(strip[:, 1], [-0.01, 0.0, 0.0, -0.01], atol=1e-18)
    # the caps: true triangles of the outline's own points (the last corner repeated),
    # one per side of the outline less two, the apex (lowest) among their corners
    assert caps.sum() == 2 * (6 - 2)
    cap = prism.corners[caps]
    np.testing.assert_array_equal(cap[:, 3], cap[:, 2])
    outline = {tuple(point) for point in np.asarray(start)}
    assert {tuple(point) for point in cap[:, :3][..., [0, 2]].reshape(-1, 2)} <= outline
    assert cap[..., 2].min() == pytest.approx(-0.03, rel=1e-12)
    np.testing.assert_allclose(prism.areas[caps].sum(), 2 * 0.5 * 0.04 * 0.03, rtol=1e-12)
    assert prism.lowest_height() == pytest.approx(-0.03, rel=1e-12)
    body = td.geometry.revolve(wedge, n_around=10)
    assert body.corners.shape == (body.count, 4, 3)
    assert body.lowest_height() == pytest.approx(-0.03, rel=1e-12)
    # panel corners lie on the rings of the generating profile
    radius = np.hypot(body.corners[..., 0], body.corners[..., 1])
    assert radius.max() == pytest.approx(0.02, rel=1e-12)


def test_transformed_3d_takes_a_matrix_or_a_rotation():
    cone = td.geometry.cone(radius=0.03, height=0.04, n_around=12)
    turn = Rotation.from_euler("x", 180, degrees=True)
    by_rotation = cone.transformed(rotation=turn, translation=(0, 0, 1.0))
    by_matrix = cone.transformed(rotation=turn.as_matrix(), translation=(0, 0, 1.0))
    np.testing.assert_array_equal(by_rotation.corners, by_matrix.corners)
    np.testing.assert_array_equal(by_rotation.centres, by_matrix.centres)
    # upside down: the base (height 0.04) is now the lowest, at 1 - 0.04
    assert by_matrix.lowest_height() == pytest.approx(0.96, rel=1e-12)


# --------------------------------------------------------------------------- motion


def test_motion_2d_construction_and_angles():
    motion = Motion([[0.0, 0.0], [0.1, -0.1]], 0.3, [1.0, -1.0], 0.5, times=[0.0, 0.1])
    assert motion.dimension == 2 and motion.steps == 2
    np.testing.assert_array_equal(motion.orientations, [0.3, 0.3])
    assert motion.angles is motion.orientations
    np.testing.assert_array_equal(motion.angular_velocities, [0.5, 0.5])
    assert not motion.positions.flags.writeable and not motion.orientations.flags.writeable


def test_motion_3d_converts_as_matrix_and_broadcasts_one_matrix():
    turn = Rotation.from_euler("xyz", [0.1, 0.2, 0.3])
    positions = np.zeros((4, 3))
    from_rotation = Motion(positions, turn, [0, 0, -1.0], [0, 0, 0.0])
    from_matrix = Motion(positions, turn.as_matrix(), [0, 0, -1.0], [0, 0, 0.0])
    assert from_rotation.dimension == 3 and from_rotation.orientations.shape == (4, 3, 3)
    np.testing.assert_array_equal(from_rotation.orientations, from_matrix.orientations)
    np.testing.assert_array_equal(from_matrix.orientations[2], turn.as_matrix())
    many = Rotation.from_rotvec(np.random.default_rng(1).normal(0, 1, (4, 3)))
    per_step = Motion(positions, many, np.zeros(3), np.zeros(3))
    np.testing.assert_array_equal(per_step.orientations, many.as_matrix())
    assert type(per_step.orientations) is np.ndarray


MOTION_ERRORS = [
    (
        lambda: Motion(np.zeros((2, 3)), np.eye(3) * 2, np.zeros(3), np.zeros(3)),
        ValueError,
        r"orientations: expected rotation matrices \(orthonormal\), not at steps \[0, 1\]",
    ),
    (
        lambda: Motion(np.zeros((2, 3)), np.zeros((2, 3)), np.zeros(3), np.zeros(3)),
        ValueError,
        r"orientations: expected rotation matrices of shape \(3, 3\) or \(2, 3, 3\)",
    ),
    (
        lambda: Motion(np.zeros((2, 3)), Rotation.identity(3), np.zeros(3), np.zeros(3)),
        ValueError,
        r"orientations: expected 2 rotations, got 3",
    ),
    (
        lambda: Motion(np.zeros((2, 3)), "up", np.zeros(3), np.zeros(3)),
        TypeError,
        r"orientations: expected \(k, 3, 3\) rotation matrices or an object with "
        r"\.as_matrix\(\), got str",
    ),
    (
        lambda: Motion(np.zeros((2, 3)), np.eye(3), np.zeros(3), 0.0).angles,
        ValueError,
        r"angles: a 3D motion has orientation matrices, not angles",
    ),
    (
        lambda: Motion(np.zeros((2, 3)), np.eye(3), np.zeros(2), np.zeros(3)),
        ValueError,
        r"velocities: expected shape \(2, 3\), got \(2,\)",
    ),
    (
        lambda: Motion(np.zeros((2, 2)), [0.0, 1.0, 2.0], np.zeros(2), 0.0),
        ValueError,
        r"orientations: expected shape \(2,\), got \(3,\)",
    ),
    (
        lambda: Motion(np.zeros((2, 2)), 0.0, np.zeros(2), 0.0).rotated(np.eye(3)),
        ValueError,
        r"matrix: rotated\(\) turns 3D motions",
    ),
    (
        lambda: translation(direction=[0, 0, -1], distances=[0.0], angle=0.2),
        ValueError,
        r"angle: a 3D motion takes orientation=",
    ),
    (
        lambda: translation(direction=[1, -1], distances=[0.0], orientation=np.eye(3)),
        ValueError,
        r"orientation: a 2D motion takes angle=",
    ),
    (
        lambda: translation(direction=[1, -1], distances=[0.0], speed=0.0),
        ValueError,
        r"speed: expected a positive finite speed \[m/s\], got 0.0",
    ),
    (
        lambda: translation(direction=[1, 0, 0, 0], distances=[0.0]),
        ValueError,
        r"direction: expected a non-zero finite \(dx, dz\) or \(dx, dy, dz\)",
    ),
]


@pytest.mark.parametrize(("call", "kind", "match"), MOTION_ERRORS)
def test_motion_errors_name_the_argument(call, kind, match):
    with pytest.raises(kind, match=match):
        call()


def test_translation_in_both_dimensions():
    flat = translation(direction=[3.0, -4.0], distances=[0.0, 0.5], start=(0.0, 0.1), speed=2.0)
    np.testing.assert_allclose(flat.positions, [[0.0, 0.1], [0.3, -0.3]], atol=1e-15)
    np.testing.assert_allclose(flat.velocities, [[1.2, -1.6]] * 2, rtol=1e-15)
    np.testing.assert_array_equal(flat.angles, [0.0, 0.0])
    np.testing.assert_allclose(flat.times, [0.0, 0.25], rtol=1e-15)
    turn = Rotation.from_euler("y", 0.3)
    solid = translation(direction=[0, 0, -2], distances=[0.0, 0.1], orientation=turn)
    np.testing.assert_allclose(solid.positions, [[0, 0, 0], [0, 0, -0.1]], atol=1e-15)
    np.testing.assert_array_equal(solid.orientations[1], turn.as_matrix())
    np.testing.assert_array_equal(solid.angular_velocities, np.zeros((2, 3)))


def test_rotated_with_a_matrix_equals_the_rotation():
    rng = np.random.default_rng(4)
    spins = Rotation.from_rotvec(rng.normal(0, 1, (5, 3)))
    motion = Motion(rng.normal(0, 1, (5, 3)), spins, rng.normal(0, 1, (5, 3)),
                    rng.normal(0, 1, (5, 3)))  # fmt: skip
    turn = Rotation.from_euler("z", 0.7)
    a, b = motion.rotated(turn), motion.rotated(turn.as_matrix())
    np.testing.assert_array_equal(a.orientations, b.orientations)
    np.testing.assert_allclose(
        a.positions, turn.apply(np.array(motion.positions)), rtol=1e-14, atol=1e-15
    )
    np.testing.assert_allclose(a.orientations, (turn * spins).as_matrix(), atol=1e-15)
    np.testing.assert_allclose(
        a.angular_velocities,
        turn.apply(np.array(motion.angular_velocities)),
        rtol=1e-14,
        atol=1e-15,
    )


def test_point_velocities_in_both_dimensions():
    # 2D: omega x r = omega (-r_z, r_x); 3D: the cross product
    np.testing.assert_allclose(
        point_velocities([1.0, 0.0], 2.0, [[0.0, 1.0], [3.0, 0.0]]), [[-1.0, 0.0], [1.0, 6.0]]
    )
    np.testing.assert_allclose(
        point_velocities([0.0, 0.0, 1.0], [0.0, 0.0, 2.0], [[1.0, 0.0, 0.0]]), [[0.0, 2.0, 1.0]]
    )


# ------------------------------------------------------------------------ no scipy

_PROBE = """
import importlib.util, json, sys, types
# load the subpackage without running terradyn/__init__.py (which loads the layers
# above): what is checked is what geometry and kinematics import themselves
spec = importlib.util.find_spec("terradyn")
package = types.ModuleType("terradyn")
package.__path__ = list(spec.submodule_search_locations)
sys.modules["terradyn"] = package
import terradyn.{module}
body = None
if "{module}" == "geometry":
    body = terradyn.geometry.cone(radius=0.1, height=0.1)
    terradyn.geometry.outline([[0, 0], [1, 0], [1, 1]], width=1.0).transformed(angle=0.1)
else:
    terradyn.kinematics.translation(direction=[0, 0, -1], distances=[0.0, 0.1])
loaded = [m for m in sys.modules if m.split(".")[0] in ("scipy", "numba", "trimesh")]
print(json.dumps(sorted(loaded)))
"""


@pytest.mark.parametrize("module", ["geometry", "kinematics"])
def test_geometry_and_kinematics_do_not_import_scipy(module):
    source = Path(td.__file__).resolve().parent.parent
    result = subprocess.run(
        [sys.executable, "-c", _PROBE.format(module=module)],
        capture_output=True,
        text=True,
        check=True,
        env={"PYTHONPATH": str(source), "PATH": ""},
    )
    assert json.loads(result.stdout.strip().splitlines()[-1]) == []
