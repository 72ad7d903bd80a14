"""The trig-free, blocked path of the core equals the angle-based definitions."""

from __future__ import annotations

import numpy as np
import pytest

import terradyn as td
from terradyn import conventions, forces


def _cases(seed=0, size=4000):
    rng = np.random.default_rng(seed)
    a = rng.uniform(0, 2 * np.pi, size)
    b = rng.uniform(0, 2 * np.pi, size)
    normals = np.stack([np.cos(a), np.sin(a)], -1)
    velocities = np.stack([np.cos(b), np.sin(b)], -1) * rng.uniform(0.1, 3, size)[:, None]
    # ties: vertical motion (cos 90 deg = 6e-17), vertical and horizontal faces, parallel faces
    velocities[:200] = [np.cos(np.pi / 2), -1.0]
    velocities[200:300] = [0.0, 1.0]
    normals[300:400] = [1.0, 0.0]
    normals[400:500] = [0.0, -1.0]
    normals[500:600] = (
        velocities[500:600, ::-1] * [1, -1] / np.hypot(*velocities[500:600].T)[:, None]
    )
    return normals, velocities


@pytest.mark.parametrize("two_sided", [False, True])
def test_element_frame_equals_angle_map(two_sided):
    normals, velocities = _cases()
    *cosines, sign, leading = conventions.element_frame(normals, velocities, two_sided=two_sided)
    flipped = normals
    if two_sided:
        flipped = np.where((np.sum(normals * velocities, -1) < 0)[:, None], -normals, normals)
    beta, gamma, sign_ref = conventions.intrusion_angles(flipped, velocities)
    expected = [np.cos(2 * beta), np.sin(2 * beta), np.cos(gamma), np.sin(gamma)]
    for got, want in zip(cosines, expected, strict=True):
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-12)
    np.testing.assert_array_equal(sign, sign_ref)
    np.testing.assert_array_equal(
        leading, conventions.is_leading(normals, velocities, two_sided=two_sided)
    )


@pytest.mark.parametrize("two_sided", [False, True])
def test_angles_from_cosines_give_back_the_angle_map(two_sided):
    # the path for laws that only take angles: element_frame -> angles == intrusion_angles
    normals, velocities = _cases(seed=1)
    *cosines, sign, _ = conventions.element_frame(normals, velocities, two_sided=two_sided)
    beta, gamma = conventions.angles_from_cosines(*cosines)
    flipped = normals
    if two_sided:
        flipped = np.where((np.sum(normals * velocities, -1) < 0)[:, None], -normals, normals)
    beta_ref, gamma_ref, sign_ref = conventions.intrusion_angles(flipped, velocities)
    # compare as line orientations: beta = +-pi/2 is the same vertical face
    np.testing.assert_allclose(np.cos(2 * beta), np.cos(2 * beta_ref), atol=1e-12)
    np.testing.assert_allclose(np.sin(2 * beta), np.sin(2 * beta_ref), atol=1e-12)
    np.testing.assert_allclose(gamma, gamma_ref, atol=1e-12)
    np.testing.assert_array_equal(sign, sign_ref)
    assert np.all((beta > -np.pi / 2) & (beta <= np.pi / 2))


@pytest.mark.parametrize("name", ["li2013-generic", "poppy-cp", "demo-powder"])
def test_alpha_from_cosines_equals_alpha(name):
    law = td.materials.get(name)
    rng = np.random.default_rng(2)
    beta = rng.uniform(-np.pi / 2, np.pi / 2, 500)
    gamma = rng.uniform(-np.pi / 2, np.pi / 2, 500)
    direct = law.alpha(beta, gamma)
    fast = law.alpha_from_cosines(np.cos(2 * beta), np.sin(2 * beta), np.cos(gamma), np.sin(gamma))
    np.testing.assert_allclose(fast, direct, rtol=1e-12, atol=1e-6)  # atol: 1e-12 of 1e6 N/m^3


def test_law_without_fast_path_gives_the_same_stresses():
    class AngleOnly:  # a law that only knows alpha(beta, gamma)
        def __init__(self, law):
            self.law = law

        def alpha(self, beta, gamma):
            return self.law.alpha(beta, gamma)

    law = td.materials.get("li2013-generic")
    normals, velocities = _cases(seed=3)
    for two_sided in (False, True):
        fast = forces.stress_per_depth(normals, velocities, law, two_sided=two_sided)
        slow = forces.stress_per_depth(normals, velocities, AngleOnly(law), two_sided=two_sided)
        np.testing.assert_allclose(fast[0], slow[0], rtol=1e-12, atol=1e-6)
        np.testing.assert_array_equal(fast[1], slow[1])


def test_blocks_change_nothing(monkeypatch):
    law = td.materials.get("poppy-lp")
    normals, velocities = _cases(seed=4, size=5000)
    whole = forces._stress_per_depth_block(normals, velocities, law, False)
    monkeypatch.setattr(forces, "BLOCK_SIZE", 64)
    blocked = forces.stress_per_depth(
        normals.reshape(50, 100, 2), velocities.reshape(50, 100, 2), law
    )
    np.testing.assert_array_equal(blocked[0].reshape(-1, 2), whole[0])
    np.testing.assert_array_equal(blocked[1].reshape(-1), whole[1])
