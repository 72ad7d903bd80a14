"""simulate_3d's gathered kernel keeps the element rules of forces3d.element_stresses_3d.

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
from terradyn.forces3d import element_stresses_3d, resultants_3d
from terradyn.kinematics3d import Motion3D, point_velocities_3d
from terradyn.simulate3d import medium_parameters, simulate_3d

MATERIAL = dataclasses.replace(
    td.materials.get("poppy-cp"), cohesion=120.0, density=1300.0, inertia_coefficient=0.8
)


def _motion(seed, k=6):
    rng = np.random.default_rng(seed)
    positions = np.column_stack([rng.normal(0, 0.01, (k, 2)), rng.uniform(-0.06, 0.01, k)])
    rotations = Rotation.from_rotvec(rng.normal(0, 0.6, (k, 3)))
    velocities = rng.normal(0, 0.3, (k, 3)) + np.array([0.0, 0.0, -0.2])
    spins = rng.normal(0, 1.5, (k, 3))
    return Motion3D(positions, rotations, velocities, spins)


@pytest.mark.parametrize(
    ("body", "inertia"),
    [
        (td.geometry3d.cone(radius=0.03, height=0.04, n_around=12, n_height=3), True),
        (td.geometry3d.box(length=0.04, width=0.03, height=0.02, divisions=(2, 2, 2)), False),
        (
            td.geometry3d.revolve(
                td.geometry.arc(
                    radius=0.03, start_angle=-2.8, end_angle=-0.3, width=0.01, n_elements=6
                )
            ),
            True,
        ),  # open shell
    ],
)
def test_kernel_equals_the_element_function_step_by_step(body, inertia):
    motion = _motion(seed=body.count)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # Froude warnings of the quasi-static case
        history = simulate_3d(body, MATERIAL, motion, inertia=inertia, return_stresses=True)
    assert np.count_nonzero(np.abs(history.force).max(axis=1)) >= 3  # not a vacuous check
    law, cohesion, inertial, _ = medium_parameters(MATERIAL, inertia=inertia)
    for step in range(motion.steps):
        matrix = motion.orientations[step].as_matrix()
        offsets = body.centres @ matrix.T
        normals = body.normals @ matrix.T
        velocities = point_velocities_3d(
            motion.velocities[step], motion.angular_velocities[step], offsets
        )
        centres = offsets + motion.positions[step]
        stresses, _ = element_stresses_3d(
            normals,
            velocities,
            -centres[:, 2],
            law,
            closed=body.closed,
            cohesion=cohesion,
            inertia=inertial,
        )
        force, moment = resultants_3d(stresses, body.areas, centres, motion.positions[step])
        scale = max(1.0, np.abs(force).max())
        np.testing.assert_allclose(
            history.stresses[step],
            stresses,
            rtol=1e-10,
            atol=1e-10 * np.abs(stresses).max(initial=1.0),
        )
        np.testing.assert_allclose(history.force[step], force, rtol=1e-10, atol=1e-12 * scale)
        np.testing.assert_allclose(history.moment[step], moment, rtol=1e-10, atol=1e-12 * scale)
