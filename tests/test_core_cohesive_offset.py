"""A cohesive offset acts the same way in the 2D core, the sweep kernel and 3D."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import terradyn as td
from terradyn.geometry import extrude
from terradyn.kinematics import Motion

COHESION = 150.0  # Pa
LAW = dataclasses.replace(td.materials.get("li2013-generic"), cohesive_offset=COHESION)


def test_plate_pushed_down_feels_the_offset_times_area():
    # hand value: Fz = alpha_z(0, 90) A d + c A = 1e6 * 9.5e-4 * 0.05 + 150 * 9.5e-4
    plate = td.geometry.plate(length=0.025, width=0.038)
    h = td.force_vs_depth(plate, LAW, intrusion_angle=np.pi / 2, depths=[0.0, 0.05])
    assert h.force[1, 1] == pytest.approx(47.5 + 0.1425, rel=1e-12)
    assert h.force[0].tolist() == [0.0, 0.0]  # nothing submerged at depth 0
    assert LAW.cohesive_depth == pytest.approx(150.0 / 1e6)


def test_simulate_matches_force_vs_depth_with_cohesion():
    body = td.geometry.wedge(length=0.06, height=0.03, width=0.01, n_elements=30)
    depths = np.linspace(0.0, 0.05, 6)
    direction = np.array([np.cos(0.6), -np.sin(0.6)])
    fast = td.force_vs_depth(body, LAW, direction=direction, depths=depths)
    start = -float(body.lowest_height())
    motion = td.kinematics.translation(
        direction=direction, distances=depths / np.sin(0.6), start=(0.0, start)
    )
    slow = td.simulate(body, LAW, motion)
    np.testing.assert_allclose(slow.force, fast.force, rtol=1e-12, atol=1e-12)


def test_sweep_kernel_matches_force_vs_depth_with_cohesion():
    from terradyn.design.kernel import translation_force_curves

    family = td.design.FootpadFamily(levels=(0.01, 0.02), columns=(0.02, 0.04))
    body = family.elements(np.arange(family.size))
    depths = np.linspace(0, 0.05, 11)
    direction = td.kinematics.direction_from_intrusion_angle(np.radians(45))
    curves, _ = translation_force_curves(body, LAW, direction, depths)
    for i in range(family.size):
        single = td.geometry.Elements(
            body.centres[i],
            body.normals[i],
            body.areas[i],
            corners=body.corners[i],
            width=body.width,
        )
        alone = td.force_vs_depth(single, LAW, direction=direction, depths=depths)
        np.testing.assert_allclose(curves[i], alone.force, rtol=1e-12, atol=1e-12)


def test_prism_in_plane_gives_the_2d_forces_with_cohesion():
    profile = td.geometry.box(length=0.04, height=0.02, width=0.03, n_elements=24)
    gamma = np.radians(60)
    depths = np.array([0.01, 0.03])
    expected = td.force_vs_depth(
        profile, LAW, intrusion_angle=gamma, depths=depths, shadowing=False
    )
    lowest = float(profile.lowest_height())
    positions = np.stack([np.zeros(2), np.zeros(2), -depths - lowest], axis=-1)
    velocity = np.array([np.cos(gamma), 0.0, -np.sin(gamma)]) * 1e-3
    motion = Motion(positions, Rotation.identity(), velocity, np.zeros(3))
    got = td.simulate(extrude(profile), LAW, motion)
    np.testing.assert_allclose(got.force[:, [0, 2]], expected.force, rtol=1e-9, atol=1e-9)
