"""simulate_3d's gathered kernel keeps the element rules of forces.element_stresses (3D).

The kernel re-states the leading test, the open-shell flip, cohesion and inertia for
speed; this test ties it, step by step, to the element function on rotating motions.
"""

from __future__ import annotations

import dataclasses
import warnings

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import terradyn as td
from _core_reference import reference_depths
from terradyn.forces import element_stresses, resultants
from terradyn.kinematics import Motion, point_velocities
from terradyn.laws import RFT3DLaw
from terradyn.medium import medium_parameters
from terradyn.stepping import simulate

MATERIAL = dataclasses.replace(
    td.materials.get("poppy-cp"), cohesive_offset=120.0, density=1300.0, inertia_coefficient=0.8
)
# the 3D-RFT law takes simulate_3d's compiled kernel (the 2D law above, its NumPy kernel)
RFT3D_MATERIAL = td.Material(
    "rft3d-test", RFT3DLaw(6e5, surface_friction=0.4), cohesive_offset=90.0, density=1500.0,
    inertia_coefficient=1.1,
)  # fmt: skip


def _motion(seed, k=6):
    rng = np.random.default_rng(seed)
    positions = np.column_stack([rng.normal(0, 0.01, (k, 2)), rng.uniform(-0.06, 0.01, k)])
    rotations = Rotation.from_rotvec(rng.normal(0, 0.6, (k, 3)))
    velocities = rng.normal(0, 0.3, (k, 3)) + np.array([0.0, 0.0, -0.2])
    spins = rng.normal(0, 1.5, (k, 3))
    return Motion(positions, rotations, velocities, spins)


@pytest.mark.parametrize("material", [MATERIAL, RFT3D_MATERIAL], ids=["treers", "rft3d"])
@pytest.mark.parametrize(
    ("body", "inertia"),
    [
        (td.geometry.cone(radius=0.03, height=0.04, n_around=12, n_height=3), True),
        (td.geometry.solid_box(length=0.04, width=0.03, height=0.02, divisions=(2, 2, 2)), False),
        (
            td.geometry.revolve(
                td.geometry.arc(
                    radius=0.03, start_angle=-2.8, end_angle=-0.3, width=0.01, n_elements=6
                )
            ),
            True,
        ),  # open shell
    ],
)
def test_kernel_equals_the_element_function_step_by_step(body, inertia, material):
    motion = _motion(seed=body.count)
    point = np.array([0.01, -0.02, 0.005])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # Froude warnings of the quasi-static case
        history = simulate(
            body, material, motion, inertia=inertia, return_stresses=True, moment_point=point
        )
    assert np.count_nonzero(np.abs(history.force).max(axis=1)) >= 3  # not a vacuous check
    inertial = medium_parameters(material, inertia=inertia)[2]
    for step in range(motion.steps):
        matrix = motion.orientations[step]
        offsets = body.centres @ matrix.T
        normals = body.normals @ matrix.T
        velocities = point_velocities(
            motion.velocities[step], motion.angular_velocities[step], offsets
        )
        centres = offsets + motion.positions[step]
        # each face carries its submerged part (geometric clipping, tests/_core_reference.py)
        depths, fractions = reference_depths(
            -centres[:, 2], body.corners @ matrix.T + motion.positions[step], 0.0
        )
        stresses, _ = element_stresses(
            normals,
            velocities,
            depths,
            material,
            closed=body.closed,
            inertia=inertial,
            fractions=fractions,
        )
        lever = motion.positions[step] + matrix @ point
        force, moment = resultants(stresses, body.areas, centres, lever)
        scale = max(1.0, np.abs(force).max())
        np.testing.assert_allclose(
            history.stresses[step],
            stresses,
            rtol=1e-10,
            atol=1e-10 * np.abs(stresses).max(initial=1.0),
        )
        np.testing.assert_allclose(history.force[step], force, rtol=1e-10, atol=1e-12 * scale)
        np.testing.assert_allclose(history.moment[step], moment, rtol=1e-10, atol=1e-12 * scale)


def test_compiled_kernel_equals_the_numpy_kernel():
    # the same 3D-RFT law through simulate_3d's compiled kernel and, wrapped so that it is
    # no RFT3DLaw, through its NumPy kernel: every output, leading set and depth included
    class Wrapped:
        def __init__(self, law):
            self.law = law

        def stress_per_depth(self, normals, directions):
            return self.law.stress_per_depth(normals, directions)

    law = RFT3DLaw(6e5, surface_friction=0.3)
    body = td.geometry.cone(radius=0.03, height=0.04, n_around=12, n_height=3)
    motion = _motion(seed=3, k=40)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        fast = simulate(body, law, motion, return_stresses=True, moment_point=[0, 0, 0.01])
        slow = simulate(body, Wrapped(law), motion, return_stresses=True,
                           moment_point=[0, 0, 0.01])  # fmt: skip
    assert np.count_nonzero(fast.leading) > 20 and np.abs(fast.force).max() > 0
    np.testing.assert_array_equal(fast.leading, slow.leading)
    np.testing.assert_allclose(fast.depth, slow.depth, rtol=0, atol=1e-15)
    np.testing.assert_allclose(fast.area, slow.area, rtol=1e-13)
    for got, want in ((fast.force, slow.force), (fast.moment, slow.moment),
                      (fast.stresses, slow.stresses)):  # fmt: skip
        np.testing.assert_allclose(got, want, rtol=1e-11, atol=1e-11 * np.abs(want).max())


@pytest.mark.parametrize("law", [RFT3DLaw(6e5), td.materials.get("poppy-cp")],
                         ids=["compiled", "numpy"])  # fmt: skip
def test_zero_area_padding_changes_nothing(law):
    # padding elements (area 0) placed where they would otherwise lead, be submerged and be
    # the lowest point: forces, moments, area and depth are those of the unpadded body
    cone = td.geometry.cone(radius=0.03, height=0.04, n_around=12, n_height=3)
    bare = td.geometry.Elements(cone.centres, cone.normals, cone.areas)  # no vertices
    pads = 5
    padded = td.geometry.Elements(
        np.vstack([cone.centres, np.tile([0.0, 0.0, -0.2], (pads, 1))]),
        np.vstack([cone.normals, np.tile([0.0, 0.0, -1.0], (pads, 1))]),
        np.concatenate([cone.areas, np.zeros(pads)]),
    )
    motion = _motion(seed=9, k=12)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        want = simulate(bare, law, motion, moment_point=[0.01, 0, 0])
        got = simulate(padded, law, motion, moment_point=[0.01, 0, 0])
    assert np.abs(want.force).max() > 0
    np.testing.assert_allclose(got.force, want.force, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(got.moment, want.moment, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(got.area, want.area, rtol=1e-12, atol=0)
    np.testing.assert_allclose(got.depth, want.depth, rtol=0, atol=1e-15)


def test_a_body_without_corners_uses_its_centroids():
    # no corners: the lowest centroid; corners at the centroids themselves: the same depth
    cone = td.geometry.cone(radius=0.03, height=0.04, n_around=12, n_height=3)
    bare = td.geometry.Elements(cone.centres, cone.normals, cone.areas)
    empty = td.geometry.Elements(cone.centres, cone.normals, cone.areas,
                                 corners=cone.centres[:, None, :])  # fmt: skip
    motion = _motion(seed=10, k=4)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        a = simulate(bare, RFT3DLaw(6e5), motion)
        b = simulate(empty, RFT3DLaw(6e5), motion)
    np.testing.assert_array_equal(a.depth, b.depth)


def test_an_element_on_the_spin_axis_gives_no_nan():
    # the body spins about one of its own element centres, so that element's velocity is
    # rounding noise (|v| ~ 1e-18); neither kernel may turn that into NaN
    cone = td.geometry.cone(radius=0.03, height=0.04, n_around=12, n_height=3)
    rng = np.random.default_rng(21)
    k = 60
    rotations = Rotation.from_rotvec(rng.normal(0, 0.8, (k, 3)))
    spins = rng.normal(0, 2.0, (k, 3))
    pivot = rotations.apply(np.tile(cone.centres[5], (k, 1)))
    velocities = -np.cross(spins, pivot)
    positions = np.column_stack([np.zeros((k, 2)), np.full(k, -0.02)])
    motion = Motion(positions, rotations, velocities, spins)
    for law in (RFT3DLaw(6e5), td.materials.get("poppy-cp")):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            history = simulate(cone, law, motion)
        assert np.isfinite(history.force).all() and np.isfinite(history.moment).all()
