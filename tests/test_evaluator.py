"""The pre-built evaluator (terradyn.evaluator) against the public per-step paths."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import terradyn as td
from _core_reference import reference_depths
from terradyn.evaluator import Evaluator
from terradyn.forces import element_stresses, resultants
from terradyn.geometry import Elements, disk, plate, solid_box, sphere
from terradyn.kinematics import Motion, point_velocities
from terradyn.laws import ProjectedLaw, RFT3DLaw
from terradyn.medium import medium_parameters
from terradyn.stepping import simulate
from terradyn.surface import FlatSurface, as_surface

RELATIVE = 1e-12
LI = td.materials.get("li2013-generic")


def _rft_material(**extra):
    return td.Material("rft3d-test", RFT3DLaw(8.0e5), density=1500.0, inertia_coefficient=0.8,
                       cohesive_offset=300.0, **extra)  # fmt: skip


def _poses(count, seed, *, depth=0.03, speed=0.2, spin=3.0):
    rng = np.random.default_rng(seed)
    rotations = Rotation.random(count, random_state=seed)
    positions = rng.normal(scale=0.01, size=(count, 3)) + np.array([0.0, 0.0, -depth])
    velocities = rng.normal(scale=speed, size=(count, 3)) + np.array([0.0, 0.0, -speed])
    omegas = rng.normal(scale=spin, size=(count, 3))
    return positions, rotations.as_matrix(), velocities, omegas


def _reference_3d(body, material, pose, *, inertia=False, moment_point=None, surface=0.0):
    # the element function of the core (simulate's 3D steps run the evaluator's own kernel,
    # so the reference is terradyn.forces, independent of it); and simulate must agree
    position, matrix, velocity, omega = pose
    inertial = medium_parameters(material, inertia=inertia)[2]
    offsets = body.centres @ matrix.T
    velocities = point_velocities(velocity, omega, offsets)
    height = as_surface(surface).height
    fractions = None
    depths = as_surface(surface).depth(offsets + position)
    if body.corners is not None:  # each face carries its submerged part (geometric clipping)
        depths, fractions = reference_depths(
            height - (offsets + position)[:, 2], body.corners @ matrix.T + position, height
        )
    stresses, _ = element_stresses(
        body.normals @ matrix.T, velocities, depths, material, closed=body.closed,
        inertia=inertial, fractions=fractions,
    )  # fmt: skip
    point = np.zeros(3) if moment_point is None else np.asarray(moment_point, dtype=float)
    force, moment = resultants(stresses, body.areas, offsets, matrix @ point)
    motion = Motion(position[None], Rotation.from_matrix(matrix), velocity[None], omega[None])
    history = simulate(body, material, motion, inertia=inertia, moment_point=moment_point,
                       surface=surface)  # fmt: skip
    _assert_close(history.force[0], force, np.abs(force).max())
    _assert_close(history.moment[0], moment, np.abs(moment).max())
    return force, moment


def _assert_close(actual, expected, scale):
    assert np.all(np.abs(np.asarray(actual) - np.asarray(expected)) <= RELATIVE * scale), (
        actual,
        expected,
    )


def _check_3d(body, material, *, inertia=False, moment_point=None, surface=0.0, seed=0):
    evaluator = Evaluator(body, material, inertia=inertia, moment_point=moment_point,
                          surface=surface)  # fmt: skip
    positions, matrices, velocities, omegas = _poses(6, seed)
    nonzero = 0
    for pose in zip(positions, matrices, velocities, omegas, strict=True):
        force, moment = evaluator.evaluate(*pose)
        expected_force, expected_moment = _reference_3d(
            body, material, pose, inertia=inertia, moment_point=moment_point,
            surface=surface,
        )  # fmt: skip
        scale = np.abs(expected_force).max()
        nonzero += scale > 0
        _assert_close(force, expected_force, scale)
        _assert_close(moment, expected_moment, np.abs(expected_moment).max())
    assert nonzero >= 4  # the poses do touch the medium
    return evaluator


@pytest.mark.filterwarnings("ignore::terradyn.medium.InertiaWarning")
def test_sphere_with_cohesion_and_inertia_equals_simulate_3d():
    body = sphere(radius=0.05, n_around=24, n_rings=12)
    evaluator = _check_3d(body, _rft_material(), inertia=True, moment_point=[0.01, -0.02, 0.03])
    assert evaluator.compiled


@pytest.mark.filterwarnings("ignore::terradyn.medium.InertiaWarning")
def test_tilted_box_with_cohesion_and_inertia_equals_simulate_3d():
    tilt = Rotation.from_euler("xyz", [0.3, -0.4, 0.2])
    body = solid_box(length=0.08, width=0.05, height=0.03).transformed(
        rotation=tilt, translation=(0.01, 0.0, 0.02)
    )
    _check_3d(body, _rft_material(), inertia=True, seed=1)
    _check_3d(body, _rft_material(), inertia=False, surface=FlatSurface(0.01), seed=2)


@pytest.mark.filterwarnings("ignore::terradyn.medium.InertiaWarning")
def test_open_disk_equals_simulate_3d():
    pad = disk(diameter=0.1, thickness=0.01, n_around=24)
    shell = Elements(pad.centres, pad.normals, pad.areas, closed=False)
    evaluator = _check_3d(shell, RFT3DLaw(1.0e6, surface_friction=0.3), seed=3)
    assert not evaluator.closed
    # open and closed differ (the open shell also pushes with its trailing side)
    pose = (np.array([0, 0, -0.02]), np.eye(3), np.array([0.1, 0, -0.1]), np.zeros(3))
    open_force = evaluator.evaluate(*pose)[0]
    closed_force = Evaluator(pad, RFT3DLaw(1.0e6, surface_friction=0.3)).evaluate(*pose)[0]
    assert not np.allclose(open_force, closed_force)


@pytest.mark.filterwarnings("ignore::terradyn.medium.InertiaWarning")
@pytest.mark.parametrize("law", [RFT3DLaw(1.0e6, surface_friction=0.3), ProjectedLaw(LI)])
def test_edge_on_faces_of_an_open_shell_take_the_mean_of_their_sides(law):
    # an upright open plate (normals +y, or -y) dragged along x in its own plane: every
    # face is edge-on (n . v = 0 exactly) and carries the mean of its two sides (the
    # kernel lists both sides for its law loop), which differ (walls keep their own
    # normal); the element function of the core is the reference
    x, z = np.meshgrid(np.linspace(-0.04, 0.04, 5), np.linspace(-0.04, 0.04, 5))
    centres = np.column_stack([x.ravel(), np.zeros(x.size), z.ravel()])
    pose = (np.array([0.0, 0.0, -0.05]), np.eye(3), np.array([0.1, 0.0, 0.0]), np.zeros(3))
    results = []
    for side in (1.0, -1.0):
        normals = np.tile([0.0, side, 0.0], (x.size, 1))
        shell = Elements(centres, normals, np.full(x.size, 4.0e-4), closed=False)
        force, moment = Evaluator(shell, law).evaluate(*pose)
        expected_force, expected_moment = _reference_3d(shell, law, pose)
        assert np.abs(expected_force).max() > 0
        _assert_close(force, expected_force, np.abs(expected_force).max())
        _assert_close(moment, expected_moment, np.abs(expected_moment).max())
        results.append(force)
    _assert_close(results[0], results[1], np.abs(results[0]).max())  # either side: the mean


@pytest.mark.filterwarnings("ignore::terradyn.medium.InertiaWarning")
@pytest.mark.parametrize("closed", [True, False])
def test_projected_law_equals_simulate_3d(closed):
    body = sphere(radius=0.04, n_around=16, n_rings=8)
    body = Elements(body.centres, body.normals, body.areas, closed=closed)
    evaluator = _check_3d(body, ProjectedLaw(LI), moment_point=[0.0, 0.01, 0.0], seed=4)
    assert evaluator.compiled  # the compiled projected kernel
    # a 2D Material in 3D: the projection, with the Material's cohesion and inertia
    material = td.Material("li-cohesive", LI.law, density=1400.0, inertia_coefficient=1.1,
                           cohesive_offset=250.0)  # fmt: skip
    _check_3d(body, material, inertia=True, seed=5)


def _motion_2d(count, seed):
    rng = np.random.default_rng(seed)
    positions = rng.normal(scale=0.01, size=(count, 2)) + np.array([0.0, -0.02])
    angles = rng.uniform(-np.pi, np.pi, count)
    velocities = rng.normal(scale=0.1, size=(count, 2)) + np.array([0.0, -0.1])
    omegas = rng.normal(scale=2.0, size=count)
    return Motion(positions, angles, velocities, omegas)


class _AngleOnlyLaw:
    """A 2D law with ``alpha`` only (takes the NumPy path)."""

    def __init__(self, law):
        self.law = law

    def alpha(self, attack_angle, intrusion_angle):
        return self.law.alpha(attack_angle, intrusion_angle)


@pytest.mark.parametrize(
    "material",
    [LI, td.Material("li-cohesive", LI.law, cohesive_offset=400.0), _AngleOnlyLaw(LI.law)],
    ids=["fourier", "fourier-cohesive", "angle-law"],
)
@pytest.mark.parametrize("two_sided", [False, True])
def test_2d_equals_simulate_without_shadowing(material, two_sided):
    outline = td.geometry.outline(
        [[-0.03, 0.0], [0.03, 0.0], [0.04, 0.02], [0.0, 0.035], [-0.04, 0.02]],
        width=0.05, n_elements=40,
    )  # fmt: skip
    body = Elements(
        outline.centres, outline.normals, outline.areas, closed=not two_sided, width=outline.width
    )
    motion = _motion_2d(12, seed=7)
    history = simulate(body, material, motion, shadowing=False, surface=0.005)
    evaluator = Evaluator(body, material, surface=FlatSurface(0.005))
    assert evaluator.compiled == (not isinstance(material, _AngleOnlyLaw))
    scale = np.abs(history.force).max()
    moment_scale = np.abs(history.moment).max()
    assert scale > 0
    for k in range(motion.steps):
        force, moment = evaluator.evaluate(
            motion.positions[k], motion.angles[k], motion.velocities[k],
            motion.angular_velocities[k],
        )  # fmt: skip
        assert isinstance(moment, float)
        _assert_close(force, history.force[k], scale)
        _assert_close(moment, history.moment[k], moment_scale)


def test_2d_moment_point_moves_with_the_body():
    body = plate(length=0.04, width=0.03, attack_angle=0.3)
    point = np.array([0.01, 0.005])
    about_origin = Evaluator(body, LI)
    about_point = Evaluator(body, LI, moment_point=point)
    pose = (np.array([0.0, -0.02]), 0.4, np.array([0.05, -0.1]), 1.5)
    force, moment = about_origin.evaluate(*pose)
    force_p, moment_p = about_point.evaluate(*pose)
    c, s = np.cos(pose[1]), np.sin(pose[1])
    lever = np.array([c * point[0] - s * point[1], s * point[0] + c * point[1]])
    np.testing.assert_array_equal(force_p, force)
    expected = moment - (lever[0] * force[1] - lever[1] * force[0])
    assert abs(moment_p - expected) <= RELATIVE * np.abs(force).max()


@pytest.mark.filterwarnings("ignore::terradyn.medium.InertiaWarning")
@pytest.mark.parametrize(
    "material",
    [_rft_material(), td.Material("li-dense", LI.law, density=1400.0, inertia_coefficient=1.0)],
    ids=["rft3d", "projected"],
)
def test_3d_batch_equals_a_loop_of_single_evaluations(material):
    body = sphere(radius=0.04, n_around=16, n_rings=8)
    evaluator = Evaluator(body, material, inertia=True, moment_point=[0.0, 0.0, 0.01])
    positions, matrices, velocities, omegas = _poses(9, seed=11)
    heights = np.linspace(-0.01, 0.02, 9)
    forces, moments = evaluator.evaluate_batch(positions, matrices, velocities, omegas)
    out = (np.empty((9, 3)), np.empty((9, 3)))
    result = evaluator.evaluate_batch(
        positions, Rotation.from_matrix(matrices), velocities, omegas, surface_heights=heights,
        out=out,
    )  # fmt: skip
    assert result[0] is out[0] and result[1] is out[1]
    for k in range(9):
        force, moment = evaluator.evaluate(positions[k], matrices[k], velocities[k], omegas[k])
        _assert_close(forces[k], force, 0.01 * np.abs(force).max())
        _assert_close(moments[k], moment, 0.01 * np.abs(moment).max())
        shifted = Evaluator(body, material, inertia=True, moment_point=[0.0, 0.0, 0.01],
                            surface=heights[k])  # fmt: skip
        force, moment = shifted.evaluate(positions[k], matrices[k], velocities[k], omegas[k])
        # a different compiled caller may contract a * b + c differently: rounding only
        _assert_close(out[0][k], force, 0.01 * np.abs(force).max())
        _assert_close(out[1][k], moment, 0.01 * np.abs(moment).max())
    empty = evaluator.evaluate_batch(np.empty((0, 3)), np.empty((0, 3, 3)), np.empty((0, 3)),
                                     np.empty((0, 3)))  # fmt: skip
    assert empty[0].shape == (0, 3) and empty[1].shape == (0, 3)
    # the unchecked entry (the lander's right-hand side) fills the same numbers
    unchecked = (np.empty((9, 3)), np.empty((9, 3)))
    evaluator.evaluate_batch_unchecked(
        positions, np.ascontiguousarray(matrices), velocities, omegas, heights, *unchecked
    )
    checked = evaluator.evaluate_batch(positions, matrices, velocities, omegas,
                                       surface_heights=heights)  # fmt: skip
    np.testing.assert_array_equal(unchecked[0], checked[0])
    np.testing.assert_array_equal(unchecked[1], checked[1])


@pytest.mark.parametrize("material", [LI, _AngleOnlyLaw(LI.law)], ids=["fourier", "angle-law"])
def test_2d_batch_equals_a_loop_of_single_evaluations(material):
    body = td.geometry.wedge(length=0.05, height=0.02, width=0.03)
    evaluator = Evaluator(body, material, moment_point=[0.01, 0.0])
    motion = _motion_2d(7, seed=3)
    forces, moments = evaluator.evaluate_batch(
        motion.positions, motion.angles, motion.velocities, motion.angular_velocities
    )
    assert forces.shape == (7, 2) and moments.shape == (7,)
    for k in range(7):
        force, moment = evaluator.evaluate(
            motion.positions[k],
            motion.angles[k],
            motion.velocities[k],
            motion.angular_velocities[k],
        )
        np.testing.assert_allclose(forces[k], force, rtol=0, atol=RELATIVE * np.abs(forces).max())
        assert abs(moments[k] - moment) <= RELATIVE * np.abs(moments).max()


def test_batched_bodies_pose_k_moves_body_k():
    small, large = (sphere(radius=r, n_around=12, n_rings=6) for r in (0.02, 0.03))
    count = small.count + 10
    padded = [np.concatenate([b.centres, np.zeros((count - b.count, 3))]) for b in (small, large)]
    normals = [
        np.concatenate([b.normals, np.tile([0.0, 0.0, 1.0], (count - b.count, 1))])
        for b in (small, large)
    ]
    areas = [np.concatenate([b.areas, np.zeros(count - b.count)]) for b in (small, large)]
    corners = [
        np.concatenate([b.corners, np.zeros((count - b.count, *b.corners.shape[1:]))])
        for b in (small, large)
    ]
    batch = Elements(np.stack(padded), np.stack(normals), np.stack(areas),
                     corners=np.stack(corners))  # fmt: skip
    law = RFT3DLaw(1.0e6)
    evaluator = Evaluator(batch, law)
    positions, matrices, velocities, omegas = _poses(2, seed=5, depth=0.02)
    forces, moments = evaluator.evaluate_batch(positions, matrices, velocities, omegas)
    for k, body in enumerate((small, large)):
        force, moment = Evaluator(body, law).evaluate(
            positions[k], matrices[k], velocities[k], omegas[k]
        )
        _assert_close(forces[k], force, 0.01 * np.abs(force).max())
        _assert_close(moments[k], moment, 0.01 * np.abs(moment).max())
    with pytest.raises(ValueError, match="evaluate_batch"):
        evaluator.evaluate(positions[0], matrices[0], velocities[0], omegas[0])
    with pytest.raises(ValueError, match="positions: the evaluator holds 2 bodies"):
        evaluator.evaluate_batch(*(_poses(3, seed=1)))


@pytest.mark.parametrize("material", [RFT3DLaw(1.0e6), ProjectedLaw(LI)], ids=["rft3d", "proj"])
def test_zero_area_padding_changes_nothing_3d(material):
    body = solid_box(length=0.04, width=0.03, height=0.02)
    extra = 7
    padded = Elements(
        np.concatenate([body.centres, np.full((extra, 3), -0.5)]),
        np.concatenate([body.normals, np.tile([0.0, 0.0, -1.0], (extra, 1))]),
        np.concatenate([body.areas, np.zeros(extra)]),
        corners=np.concatenate([body.corners, np.full((extra, 3, 3), -0.5)]),
    )
    pose = (np.array([0.0, 0.0, -0.01]), Rotation.from_rotvec([0.2, 0.1, 0.0]).as_matrix(),
            np.array([0.05, 0.0, -0.1]), np.array([0.0, 1.0, 0.0]))  # fmt: skip
    force, moment = Evaluator(body, material).evaluate(*pose)
    padded_force, padded_moment = Evaluator(padded, material).evaluate(*pose)
    assert np.abs(force).max() > 0
    np.testing.assert_array_equal(padded_force, force)
    np.testing.assert_array_equal(padded_moment, moment)


@pytest.mark.parametrize("material", [LI, _AngleOnlyLaw(LI.law)], ids=["fourier", "angle-law"])
def test_zero_area_padding_changes_nothing_2d(material):
    body = td.geometry.wedge(length=0.05, height=0.02, width=0.03)
    pose = (np.array([0.0, -0.01]), 0.2, np.array([0.05, -0.1]), 0.5)
    force, moment = Evaluator(body, material).evaluate(*pose)
    padded_force, padded_moment = Evaluator(body.padded(body.count + 9), material).evaluate(*pose)
    assert np.abs(force).max() > 0
    np.testing.assert_allclose(padded_force, force, rtol=0, atol=1e-15 * np.abs(force).max())
    assert abs(padded_moment - moment) <= 1e-15 * np.abs(force).max()


@pytest.mark.parametrize("material", [_rft_material(), ProjectedLaw(LI)], ids=["rft3d", "proj"])
def test_rest_rule_3d(material):
    body = sphere(radius=0.03, n_around=16, n_rings=8)
    down = Rotation.from_rotvec([0.1, 0.2, 0.3]).as_matrix()
    position = np.array([0.0, 0.0, -0.02])
    at_rest = Evaluator(body, material).evaluate(position, down, np.zeros(3), np.zeros(3))
    assert np.all(at_rest[0] == 0.0) and np.all(at_rest[1] == 0.0)
    ramped = Evaluator(body, material, rest_speed=0.02)
    plain = Evaluator(body, material)
    direction = np.array([0.3, -0.2, -1.0]) / np.linalg.norm([0.3, -0.2, -1.0])
    full = plain.evaluate(position, down, 0.04 * direction, np.zeros(3))
    slow = ramped.evaluate(position, down, 0.01 * direction, np.zeros(3))
    above = ramped.evaluate(position, down, 0.04 * direction, np.zeros(3))
    assert np.abs(full[0]).max() > 0
    np.testing.assert_allclose(slow[0], 0.5 * full[0], rtol=1e-12)
    np.testing.assert_allclose(slow[1], 0.5 * full[1], rtol=1e-12)
    np.testing.assert_array_equal(above[0], full[0])  # no change above rest_speed
    batch = ramped.evaluate_batch(position[None], down[None], 0.01 * direction[None],
                                  np.zeros((1, 3)))  # fmt: skip
    np.testing.assert_allclose(batch[0][0], slow[0], rtol=1e-14)


@pytest.mark.parametrize("material", [LI, _AngleOnlyLaw(LI.law)], ids=["fourier", "angle-law"])
def test_rest_rule_2d(material):
    body = td.geometry.wedge(length=0.05, height=0.02, width=0.03)
    position = np.array([0.0, -0.015])
    force, moment = Evaluator(body, material).evaluate(position, 0.3, [0.0, 0.0], 0.0)
    assert np.all(force == 0.0) and moment == 0.0
    direction = np.array([0.4, -1.0]) / np.hypot(0.4, 1.0)
    full = Evaluator(body, material).evaluate(position, 0.3, 0.1 * direction, 0.0)
    slow = Evaluator(body, material, rest_speed=0.1).evaluate(position, 0.3, 0.05 * direction,
                                                              0.0)  # fmt: skip
    assert np.abs(full[0]).max() > 0
    np.testing.assert_allclose(slow[0], 0.5 * full[0], rtol=1e-12)
    assert abs(slow[1] - 0.5 * full[1]) <= 1e-12 * abs(full[1])


def test_non_finite_pose_gives_nan():
    body = sphere(radius=0.03, n_around=12, n_rings=6)
    for material in (RFT3DLaw(1.0e6), ProjectedLaw(LI)):
        force, moment = Evaluator(body, material).evaluate(
            [0.0, 0.0, np.nan], np.eye(3), [0.0, 0.0, -1.0], [0.0, 0.0, 0.0]
        )
        assert np.isnan(force).all() and np.isnan(moment).all()
    force, moment = Evaluator(td.geometry.wedge(length=0.05, height=0.02, width=0.03), LI).evaluate(
        [0.0, -0.01], np.inf, [0.0, -1.0], 0.0
    )
    assert np.isnan(force).all() and np.isnan(moment)


def test_single_outputs_are_filled_in_place():
    body = sphere(radius=0.03, n_around=12, n_rings=6)
    evaluator = Evaluator(body, RFT3DLaw(1.0e6))
    pose = ([0.0, 0.0, -0.02], np.eye(3), [0.0, 0.0, -1.0], [0.0, 0.0, 0.0])
    out = (np.empty(3), np.empty(3))
    result = evaluator.evaluate(*pose, out=out)
    assert result[0] is out[0] and result[1] is out[1]
    np.testing.assert_array_equal(out[0], evaluator.evaluate(*pose)[0])
    flat = Evaluator(td.geometry.wedge(length=0.05, height=0.02, width=0.03), LI)
    force, moment = np.empty(2), np.empty(())
    flat.evaluate([0.0, -0.01], 0.1, [0.0, -1.0], 0.0, out=(force, moment))
    expected = flat.evaluate([0.0, -0.01], 0.1, [0.0, -1.0], 0.0)
    np.testing.assert_array_equal(force, expected[0])
    assert float(moment) == expected[1]
    unchecked_force, unchecked_moment = np.empty(2), np.empty(1)
    flat.evaluate_unchecked(np.array([0.0, -0.01]), 0.1, np.array([0.0, -1.0]), 0.0,
                            unchecked_force, unchecked_moment)  # fmt: skip
    np.testing.assert_array_equal(unchecked_force, expected[0])


def test_invalid_inputs_name_the_argument():
    body = sphere(radius=0.03, n_around=12, n_rings=6)
    evaluator = Evaluator(body, RFT3DLaw(1.0e6))
    good = {"position": np.zeros(3), "orientation": np.eye(3), "velocity": np.zeros(3),
            "angular_velocity": np.zeros(3)}  # fmt: skip
    bad = {"position": np.zeros(2), "orientation": np.eye(2), "velocity": [1.0],
           "angular_velocity": np.zeros((3, 1))}  # fmt: skip
    for name, value in bad.items():
        with pytest.raises(ValueError, match=rf"^{name}: expected shape"):
            evaluator.evaluate(**{**good, name: value})
    with pytest.raises(ValueError, match=r"^position: expected numbers"):
        evaluator.evaluate(**{**good, "position": ["a", "b", "c"]})
    with pytest.raises(ValueError, match=r"^out\[1\] \(moment\)"):
        evaluator.evaluate(**good, out=(np.empty(3), np.empty(3, dtype=np.float32)))
    with pytest.raises(ValueError, match=r"^out: expected a tuple"):
        evaluator.evaluate(**good, out=np.empty(3))
    batch = {"positions": np.zeros((4, 3)), "orientations": np.tile(np.eye(3), (4, 1, 1)),
             "velocities": np.zeros((4, 3)), "angular_velocities": np.zeros((4, 3))}  # fmt: skip
    for name in ("orientations", "velocities", "angular_velocities"):
        with pytest.raises(ValueError, match=rf"^{name}: expected shape"):
            evaluator.evaluate_batch(**{**batch, name: batch[name][:3]})
    with pytest.raises(ValueError, match=r"^surface_heights: expected shape"):
        evaluator.evaluate_batch(**batch, surface_heights=np.zeros(3))
    with pytest.raises(ValueError, match=r"^out\[0\] \(forces\)"):
        evaluator.evaluate_batch(**batch, out=(np.empty((3, 3)), np.empty((4, 3))))
    flat = Evaluator(td.geometry.wedge(length=0.05, height=0.02, width=0.03), LI)
    with pytest.raises(ValueError, match=r"^orientation: expected a scalar"):
        flat.evaluate(np.zeros(2), np.eye(2), np.zeros(2), 0.0)
    with pytest.raises(ValueError, match=r"^angular_velocity: expected a scalar"):
        flat.evaluate(np.zeros(2), 0.0, np.zeros(2), np.zeros(3))
    with pytest.raises(ValueError, match=r"^rest_speed: expected a finite number >= 0"):
        Evaluator(body, RFT3DLaw(1.0e6), rest_speed=-1.0)
    with pytest.raises(ValueError, match=r"^surface: expected a finite height"):
        Evaluator(body, RFT3DLaw(1.0e6), surface=np.nan)
    with pytest.raises(ValueError, match=r"^moment_point: expected shape"):
        Evaluator(body, RFT3DLaw(1.0e6), moment_point=[0.0, 0.0])
    with pytest.raises(ValueError, match=r"^density"):
        Evaluator(body, RFT3DLaw(1.0e6), inertia=True)
    with pytest.raises(ValueError, match=r"^inertia: the 2D core"):
        Evaluator(td.geometry.wedge(length=0.05, height=0.02, width=0.03), LI, inertia=True)
    with pytest.raises(TypeError, match=r"^material"):
        Evaluator(td.geometry.wedge(length=0.05, height=0.02, width=0.03), object())
    with pytest.raises(TypeError, match=r"^body"):
        Evaluator(object(), LI)
    with pytest.raises(AttributeError, match=r"^surface_height: an Evaluator cannot be changed"):
        evaluator.surface_height = 1.0


def test_a_non_finite_2d_pose_gives_nan_on_the_general_law_path_too():
    """Review fix: the NumPy 2D path ignored a NaN x-position and returned finite forces,
    where the compiled Fourier path gives NaN (NaN in, NaN out)."""
    body = td.geometry.wedge(length=0.05, height=0.02, width=0.03)
    law = _AngleOnlyLaw(LI.law)
    evaluator = Evaluator(body, law)
    assert not evaluator.compiled
    force, moment = evaluator.evaluate(np.array([np.nan, -0.01]), 0.1, np.array([0.0, -0.1]), 0.0)
    assert np.isnan(force).all() and np.isnan(moment)
    fine, _ = evaluator.evaluate(np.array([0.0, -0.01]), 0.1, np.array([0.0, -0.1]), 0.0)
    assert np.isfinite(fine).all() and np.abs(fine).max() > 0
