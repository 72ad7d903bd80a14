"""3D walls: float32 noise in a mesh's normals must not pick a side (issue 10).

The upward-face rule of 3D-RFT and the leading test switch at
``conventions.WALL_TOLERANCE`` (2e-6, set from float32 normal noise): a mesh and the
same mesh with every normal perturbed by up to 1e-6 give the same forces to 1e-4.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import terradyn as td
from terradyn.conventions import WALL_TOLERANCE
from terradyn.evaluator import Evaluator
from terradyn.geometry import Elements
from terradyn.kinematics import Motion
from terradyn.laws import RFT3DLaw

LAW = RFT3DLaw.from_medium(bulk_density=1500.0, internal_friction=0.5)


def _perturbed(body, seed, size=1e-6):
    rng = np.random.default_rng(seed)
    normals = body.normals + rng.uniform(-size, size, body.normals.shape)
    normals /= np.linalg.norm(normals, axis=-1, keepdims=True)
    return Elements(body.centres, normals, body.areas, closed=body.closed, corners=body.corners)


BODIES = {
    "box": lambda: td.geometry.solid_box(length=0.04, width=0.03, height=0.02),
    "cylinder": lambda: td.geometry.solid_cylinder(radius=0.02, height=0.03, n_around=24),
}


def test_the_tolerance_is_above_float32_noise():
    assert np.finfo(np.float32).eps < WALL_TOLERANCE <= 1e-5


@pytest.mark.parametrize("name", sorted(BODIES))
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_perturbed_normals_give_the_same_forces(name, seed):
    body = BODIES[name]()
    noisy = _perturbed(body, seed)
    # the walls have n_z = 0 exactly, and their perturbed copies n_z of either sign
    walls = np.abs(body.normals[:, 2]) < 1e-12
    assert walls.any() and (noisy.normals[walls, 2] > 0).any()
    assert (noisy.normals[walls, 2] < 0).any()
    for direction in ([1.0, 0.0, -1.0], [1.0, 0.0, 0.0], [0.6, 0.3, -0.5], [0.0, 1.0, -0.2]):
        direction = np.array(direction) / np.linalg.norm(direction)
        depths = np.linspace(0.002, 0.03, 8)
        a = td.force_vs_depth(body, LAW, direction=direction, depths=depths, shadowing=False)
        b = td.force_vs_depth(noisy, LAW, direction=direction, depths=depths, shadowing=False)
        scale = np.abs(a.force).max()
        assert scale > 0
        np.testing.assert_allclose(b.force, a.force, rtol=0, atol=1e-4 * scale)
        # the stepped path (the evaluator's kernel) at a pose that also turns the body
        matrix = Rotation.from_euler("z", 0.7).as_matrix()
        pose = ([0.0, 0.0, -0.015], matrix, 0.05 * direction, np.zeros(3))
        fa, _ = Evaluator(body, LAW).evaluate(*pose)
        fb, _ = Evaluator(noisy, LAW).evaluate(*pose)
        np.testing.assert_allclose(fb, fa, rtol=0, atol=1e-4 * np.abs(fa).max())


def test_a_wall_tilted_by_noise_gets_the_same_drag_either_way():
    # one vertical face pushed along its normal, n_z = +1e-7 and -1e-7: the same drag
    # (with VERTICAL_TOLERANCE = 1e-9 the upward one was turned over: 20 % different)
    direction = np.array([1.0, 0.0, 0.0])
    stresses = []
    for tilt in (1e-7, -1e-7):
        normal = np.array([np.sqrt(1 - tilt**2), 0.0, tilt])
        stresses.append(LAW.stress_per_depth(normal, direction))
    np.testing.assert_allclose(stresses[0], stresses[1], rtol=1e-5)


def test_faces_parallel_to_their_motion_do_not_lead_on_either_side():
    # a box pushed straight down: its four walls have n . v = 0, +-6e-17 or +-1e-7 (noise)
    body = td.geometry.solid_box(length=0.04, width=0.03, height=0.02)
    down = np.array([0.0, 0.0, -1.0])
    for tilt in (6e-17, -6e-17, 1e-7, -1e-7):
        normals = body.normals.copy()
        walls = np.abs(normals[:, 2]) < 1e-12
        normals[walls, 2] = tilt
        normals /= np.linalg.norm(normals, axis=-1, keepdims=True)
        tilted = Elements(body.centres, normals, body.areas, corners=body.corners)
        h = td.force_vs_depth(tilted, LAW, direction=down, depths=[0.01], shadowing=False)
        assert not h.leading[walls].any()
        motion = Motion([[0.0, 0.0, -0.01]], np.eye(3)[None], [down * 0.01], [[0.0, 0.0, 0.0]])
        stepped = td.simulate(tilted, LAW, motion, return_stresses=True)  # steps, in 3D
        assert not stepped.leading[0, walls].any()


def test_open_shell_edge_on_meets_the_medium_with_both_sides():
    # an open vertical plate dragged along its own plane (edge-on): noise of either sign
    # in its normal gives the same force, the mean of its two sides (no sideways push)
    plate = td.geometry.extrude(td.geometry.plate(length=0.02, width=0.03))  # horizontal
    wall = plate.transformed(rotation=Rotation.from_euler("x", np.pi / 2).as_matrix())
    wall = Elements(wall.centres, wall.normals, wall.areas, closed=False, corners=wall.corners)
    direction = np.array([1.0, 0.0, -0.3]) / np.linalg.norm([1.0, 0.0, -0.3])
    assert abs(wall.normals[0] @ direction) < 1e-12
    forces = []
    for seed in range(4):
        noisy = _perturbed(wall, seed)
        h = td.force_vs_depth(noisy, LAW, direction=direction, depths=[0.02], shadowing=False)
        forces.append(h.force[0])
        got, _ = Evaluator(noisy, LAW).evaluate([0, 0, -0.02 - noisy.lowest_height()], np.eye(3),
                                                0.01 * direction, np.zeros(3))  # fmt: skip
        np.testing.assert_allclose(got, h.force[0], rtol=0, atol=1e-9 * np.abs(got).max())
    forces = np.array(forces)
    scale = np.abs(forces).max()
    np.testing.assert_allclose(forces, forces[:1].repeat(4, axis=0), rtol=0, atol=1e-4 * scale)
    assert abs(forces[0, 1]) <= 1e-4 * scale  # the normal parts of the two sides cancel
