"""3D forces: the vectorised path against 2D, hand values, symmetries and a plain loop."""

import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

import terradyn as td
from _core_reference import submerged_part_reference
from terradyn.geometry import Elements, concatenate, cone, disk, extrude, solid_box, sphere
from terradyn.kinematics import Motion, translation
from terradyn.laws import ProjectedLaw, RFT3DLaw
from terradyn.laws.rft3d import local_alpha
from terradyn.medium import InertiaWarning
from terradyn.stepping import simulate

GENERIC = td.materials.get("li2013-generic")
SLOW = 0.01  # m/s: Froude number far below 1.5 for these bodies


def _down(depths, *, speed=SLOW, start=(0.0, 0.0, 0.0)):
    return translation(direction=[0, 0, -1], distances=depths, start=start, speed=speed)


@pytest.mark.parametrize(
    "profile",
    [
        td.geometry.box(length=0.06, height=0.02, width=0.04),
        td.geometry.wedge(length=0.05, height=0.03, width=0.03),
        td.geometry.spline(
            [[0, 0], [0.02, -0.01], [0.05, 0.0], [0.03, 0.02]],
            width=0.02,
            closed=True,
            n_elements=40,
        ),
        td.geometry.plate(length=0.025, width=0.038, attack_angle=0.3),
    ],
)
@pytest.mark.parametrize("gamma_deg", [90.0, 45.0, 20.0, -30.0])
@pytest.mark.parametrize("material", ["li2013-generic", "demo-powder"])
def test_prism_in_plane_gives_the_2d_forces(profile, gamma_deg, material):
    law = td.materials.get(material)
    gamma = np.radians(gamma_deg)
    depths = np.array([0.0, 0.01, 0.03, 0.05])
    expected = td.force_vs_depth(
        profile, law, intrusion_angle=gamma, depths=depths, shadowing=False
    )
    prism = extrude(profile, n_width=2)
    # place the prism so its lowest 2D point is at each depth, moving along (cos g, 0, -sin g)
    lowest = float(profile.lowest_height())
    positions = np.stack([np.zeros(4), np.zeros(4), -depths - lowest], axis=-1)
    velocity = np.array([np.cos(gamma), 0.0, -np.sin(gamma)]) * SLOW
    motion = Motion(positions, Rotation.identity(), velocity, np.zeros(3))
    got = simulate(prism, ProjectedLaw(law), motion)
    scale = np.abs(expected.force).max()
    assert got.force[:, [0, 2]] == pytest.approx(expected.force, abs=1e-9 * scale)
    assert np.abs(got.force[:, 1]).max() <= 1e-9 * scale


def test_disk_pushed_down_hand_value():
    n, radius, depth = 48, 0.05, 0.04
    pad = disk(diameter=2 * radius, n_around=n)
    bottom_area = n / 2 * radius**2 * np.sin(2 * np.pi / n)
    for law, scale in ((RFT3DLaw(1.0e6), 0.875760758e6), (ProjectedLaw(GENERIC), 1.0e6)):
        h = simulate(pad, law, _down([depth]))
        assert h.force[0] == pytest.approx([0.0, 0.0, scale * bottom_area * depth], abs=1e-9)
        assert h.depth[0] == pytest.approx(depth)


def test_box_walls_parallel_to_the_motion_carry_nothing():
    body = solid_box(length=0.04, width=0.03, height=0.02, divisions=(3, 3, 3))
    h = simulate(body, RFT3DLaw(1.0e6), _down([0.05]), return_stresses=True)
    sides = np.abs(body.normals[:, 2]) < 0.5
    assert np.all(h.stresses[0, sides] == 0.0)
    assert not h.leading[0, sides].any()
    assert h.force[0, 0] == 0.0 and h.force[0, 1] == 0.0
    # pushed along +x: only the front wall (normal +x) leads, over its submerged part
    motion = translation(direction=[1, 0, 0], distances=[0.0], start=(0, 0, -0.05), speed=SLOW)
    h = simulate(body, RFT3DLaw(1.0e6), motion)
    front = body.normals[:, 0] > 0.999
    assert h.leading[0].tolist() == front.tolist()
    # front wall: 0.03 x 0.02 at mean depth 0.05 - 0.01; alpha = (-0.19184, 0, 0.074614) xi
    area, mean_depth = 0.03 * 0.02, 0.04
    f1 = 0.0021231923 - 0.4308302 - 0.0041537655 + 0.40799421  # c_k[0, 3, 6, 12]
    f2 = -0.067959406 - 0.069135453 - 0.11984567 + 0.089964959
    f3 = -0.026339162 + 0.0083481212 - 0.055316533 - 0.0013060591
    expected = np.array([f1 + f2, 0.0, -f3]) * 1e6 * area * mean_depth
    assert h.force[0] == pytest.approx(expected, rel=1e-8, abs=1e-9)


def test_wall_moved_along_its_face_feels_nothing():
    wall = Elements([[0.0, 0.0, -0.05]], [[0.0, 1.0, 0.0]], [1e-3])
    motion = translation(direction=[1, 0, 0], distances=[0.0], speed=SLOW)
    assert np.all(simulate(wall, RFT3DLaw(1e6), motion).force == 0.0)


@settings(max_examples=25, deadline=None)
@given(turn=st.floats(-np.pi, np.pi), tilt=st.floats(-1.2, 1.2), spin=st.floats(-2.0, 2.0))
def test_rotating_body_and_motion_about_z_rotates_the_force(turn, tilt, spin):
    body = cone(radius=0.03, height=0.05, n_around=16, n_height=4)
    rotation = Rotation.from_euler("z", turn)
    positions = np.array([[0.01, 0.0, -0.04], [0.012, 0.001, -0.05]])
    velocity = np.array([np.cos(tilt), 0.3, -np.sin(tilt)]) * SLOW
    omega = np.array([0.0, spin, 0.2]) * SLOW
    motion = Motion(positions, Rotation.from_euler("x", 0.2), velocity, omega)
    for law in (RFT3DLaw(1e6), ProjectedLaw(GENERIC)):
        a = simulate(body, law, motion)
        b = simulate(body, law, motion.rotated(rotation))
        scale = np.abs(a.force).max() + 1e-12
        assert b.force == pytest.approx(rotation.apply(np.array(a.force)), abs=1e-9 * scale)


def test_mirror_motion_gives_mirror_force():
    body = solid_box(length=0.04, width=0.03, height=0.02, divisions=(2, 2, 2))
    mirror = np.array([1.0, -1.0, 1.0])
    for law in (RFT3DLaw(1e6), ProjectedLaw(GENERIC)):
        go = translation(direction=[1, 0.4, -1], distances=[0.0], start=(0, 0, -0.03),
                            speed=SLOW)  # fmt: skip
        back = translation(direction=[1, -0.4, -1], distances=[0.0], start=(0, 0, -0.03),
                              speed=SLOW)  # fmt: skip
        a, b = simulate(body, law, go), simulate(body, law, back)
        assert b.force[0] == pytest.approx(a.force[0] * mirror, rel=1e-9)


def _loop_force(body, motion, coefficients_law):
    """Plain per-element loop through the local (r, theta, z) angles of 3D-RFT; each
    face carries its submerged part (geometric clipping of its corners,
    tests/_core_reference.py)."""
    forces = []
    for step in range(motion.steps):
        matrix = motion.orientations[step]
        total = np.zeros(3)
        for centre, normal, area, corners in zip(body.centres, body.normals, body.areas,
                                                 body.corners, strict=True):  # fmt: skip
            offset = matrix @ centre
            n = matrix @ normal
            v = motion.velocities[step] + np.cross(motion.angular_velocities[step], offset)
            depth = -(offset + motion.positions[step])[2]
            placed = corners @ matrix.T + motion.positions[step]
            depth = submerged_part_reference(placed, depth, 0.0)[0]
            speed = np.linalg.norm(v)
            if depth <= 0 or n @ v <= 1e-9 * speed:
                continue
            v = v / speed
            if n[2] > 1e-9:  # the plate's lower normal (terradyn.laws.rft3d notes)
                n = -n
            horizontal = np.array([v[0], v[1], 0.0])
            if np.linalg.norm(horizontal) <= 1e-9:
                horizontal = np.array([n[0], n[1], 0.0])
            if np.linalg.norm(horizontal) <= 1e-9:
                horizontal = np.array([1.0, 0.0, 0.0])
            r = horizontal / np.linalg.norm(horizontal)
            theta = np.cross([0.0, 0.0, 1.0], r)
            gamma = np.arctan2(-v[2], v @ r)
            beta = np.arccos(np.clip(-n[2], -1, 1))
            psi = np.arctan2(n @ theta, n @ r)
            a_r, a_t, a_z = local_alpha(beta, gamma, psi) * coefficients_law.scale
            total += (a_r * r + a_t * theta + a_z * np.array([0, 0, 1.0])) * depth * area
        forces.append(total)
    return np.array(forces)


def test_vectorised_path_matches_a_plain_loop():
    body = sphere(radius=0.03, n_around=12, n_rings=8)
    positions = np.array([[0.0, 0.0, -0.02], [0.001, 0.0, -0.03], [0.002, 0.001, -0.04]])
    orientations = Rotation.from_euler("xyz", [[0, 0, 0], [0.1, 0.2, 0.3], [0.3, -0.2, 1.0]])
    motion = Motion(positions, orientations, [0.005, 0.002, -0.01], [0.1, -0.2, 0.3])
    law = RFT3DLaw(1e6)
    got = simulate(body, law, motion).force
    assert got == pytest.approx(_loop_force(body, motion, law), rel=1e-10, abs=1e-9)


def test_moment_about_a_point():
    pad = disk(diameter=0.1, n_around=32)
    motion = _down([0.03], start=(0.1, 0.0, 0.0))
    h = simulate(pad, RFT3DLaw(1e6), motion, moment_point=(-0.1, 0.0, 0.0))
    fz = h.force[0, 2]
    # about the fixed origin: r = (0.1, 0, 0) from it, r x (0, 0, Fz) = (0, -0.1 Fz, 0)
    assert h.moment[0] == pytest.approx([0.0, -0.1 * fz, 0.0], abs=1e-9 * fz)


def test_zero_area_padding_changes_nothing():
    pad = disk(diameter=0.1, n_around=16)
    padding = Elements([[0.0, 0.0, -1.0]], [[0.0, 0.0, -1.0]], [0.0])
    a = simulate(pad, RFT3DLaw(1e6), _down([0.02]))
    b = simulate(concatenate([pad, padding]), RFT3DLaw(1e6), _down([0.02]))
    assert np.array_equal(a.force, b.force)


def test_open_shell_meets_the_medium_with_either_side():
    plate = extrude(td.geometry.plate(length=0.02, width=0.03))
    up = translation(direction=[0, 0, 1], distances=[0.0], start=(0, 0, -0.05), speed=SLOW)
    down = translation(direction=[0, 0, -1], distances=[0.0], start=(0, 0, -0.05), speed=SLOW)
    a = simulate(plate, RFT3DLaw(1e6), down).force[0]
    b = simulate(plate, RFT3DLaw(1e6), up).force[0]
    assert a[2] == pytest.approx(0.875760758e6 * 6e-4 * 0.05)
    assert b[2] < 0


def test_inertial_term_hand_value():
    n, radius, depth, speed = 32, 0.05, 0.03, 1.0
    pad = disk(diameter=2 * radius, n_around=n)
    area = n / 2 * radius**2 * np.sin(2 * np.pi / n)
    material = td.Material(name="m", law=RFT3DLaw(1e6), density=1500.0, inertia_coefficient=2.0)
    quasi = simulate(pad, material, _down([depth], speed=0.01)).force[0, 2]
    fast = simulate(pad, material, _down([depth], speed=speed), inertia=True).force[0, 2]
    # lambda rho (v.n)^2 A, opposing the downward motion
    assert fast - quasi == pytest.approx(2.0 * 1500.0 * speed**2 * area, rel=1e-12)


def test_cohesive_offset_adds_its_stress():
    n, radius, depth = 32, 0.05, 0.03
    pad = disk(diameter=2 * radius, n_around=n)
    area = n / 2 * radius**2 * np.sin(2 * np.pi / n)
    material = td.Material(name="m", law=RFT3DLaw(1e6), cohesive_offset=500.0)
    fz = simulate(pad, material, _down([depth])).force[0, 2]
    assert fz == pytest.approx(0.875760758e6 * area * depth + 500.0 * area, rel=1e-9)


def test_inertia_needs_density_and_lambda():
    pad = disk(diameter=0.1)
    with pytest.raises(ValueError, match="density"):
        simulate(pad, GENERIC, _down([0.01]), inertia=True)
    no_lambda = td.Material(name="m", law=GENERIC.law, density=1500.0)
    with pytest.raises(ValueError, match="inertia_coefficient"):
        simulate(pad, no_lambda, _down([0.01]), inertia=True)


def test_fast_quasi_static_run_warns_with_the_froude_number():
    pad = disk(diameter=0.1)
    size = float(pad.size())
    speed = 2.0
    expected = speed**2 / (9.81 * size)
    with pytest.warns(InertiaWarning, match=f"Fr = v\\^2/\\(g L\\) = {expected:.3g}"):
        simulate(pad, GENERIC, _down([0.01], speed=speed))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        simulate(pad, GENERIC, _down([0.01], speed=0.1))


def test_friendly_layer_errors():
    # one simulate for 2D and 3D: a 2D body is fine, a 3D motion for it is not
    with pytest.raises(ValueError, match=r"^motion: expected a 2D motion for a 2D body, got a 3D"):
        simulate(td.geometry.plate(length=0.1, width=0.1), GENERIC, _down([0.0]))
    with pytest.raises(TypeError, match=r"^body: expected terradyn\.geometry\.Elements"):
        simulate(object(), GENERIC, _down([0.0]))
    with pytest.raises(TypeError, match="motion"):
        simulate(disk(diameter=0.1), GENERIC, [0.0])
    with pytest.raises(ValueError, match="direction"):
        translation(direction=[0, 0, 0], distances=[0.0])
    with pytest.raises(ValueError, match="orientations"):
        Motion(np.zeros((2, 3)), Rotation.identity(3), np.zeros(3), np.zeros(3))


def test_permuting_elements_changes_nothing_and_stresses_sum_to_the_force():
    body = cone(radius=0.03, height=0.05, n_around=16, n_height=4)
    order = np.random.default_rng(5).permutation(body.count)
    shuffled = Elements(body.centres[order], body.normals[order], body.areas[order],
                        corners=body.corners[order])  # fmt: skip
    orientation = Rotation.from_euler("y", 0.3)
    motion = Motion([[0.0, 0.0, -0.03]], orientation, [0.004, 0.001, -0.01], [0.0, 0.1, 0.0])
    law = ProjectedLaw(GENERIC)
    a = simulate(body, law, motion, return_stresses=True)
    b = simulate(shuffled, law, motion)
    assert b.force == pytest.approx(a.force, rel=1e-12)
    assert b.moment == pytest.approx(a.moment, rel=1e-12, abs=1e-15)
    total = (a.stresses[0] * body.areas[:, None]).sum(axis=0)
    assert total == pytest.approx(a.force[0], rel=1e-12)


def test_depth_is_that_of_the_lowest_vertex():
    # a sphere resting on z = 0 pushed down: its pole (a vertex) is the lowest point, so the
    # depth is the distance travelled, not that of the lowest (higher) triangle centroid;
    # a box tilted by 30 deg about y has its lowest corner at -(L/2 sin 30 + 0) below its
    # bottom centre (hand formula), for the compiled and the NumPy kernel alike
    from scipy.spatial.transform import Rotation

    from terradyn.geometry import sphere
    from terradyn.kinematics import translation

    ball = sphere(radius=0.05, n_around=12, n_rings=7)
    motion = translation(direction=[0, 0, -1], distances=[0.0, 0.01, 0.03], speed=0.01)
    for law in (RFT3DLaw(1.0e6), ProjectedLaw(GENERIC)):
        h = simulate(ball, law, motion)
        np.testing.assert_allclose(h.depth, [0.0, 0.01, 0.03], atol=1e-15)
    assert -float(ball.centres[:, 2].min()) < -0.001  # the centroids alone would say less
    length = 0.04
    block = solid_box(length=length, width=0.03, height=0.02, divisions=(2, 2, 2))
    tilted = translation(
        direction=[0, 0, -1], distances=[0.02], speed=0.01,
        orientation=Rotation.from_euler("y", 30, degrees=True),
    )  # fmt: skip
    for law in (RFT3DLaw(1.0e6), ProjectedLaw(GENERIC)):
        h = simulate(block, law, tilted)
        assert h.depth[0] == pytest.approx(0.02 + length / 2 * np.sin(np.radians(30)), abs=1e-12)
