"""The (normal, velocity) -> (beta, gamma, e) map pinned on hand cases.

Conventions: literature.md section 2 (Li et al. 2013) and the tie rules in
the docstring of terradyn.conventions.  Every expected angle below is worked
out by hand from "velocity = cos(gamma) e - sin(gamma) z" and
"tangent = cos(beta) e + sin(beta) z, beta in (-90, 90]".
"""

import math

import numpy as np
import pytest

from terradyn.conventions import (
    fold_attack_angle,
    intrusion_angles,
    is_leading,
    stress_direction_2d,
)

S30, C30 = 0.5, math.sqrt(3) / 2
R2 = 1 / math.sqrt(2)

# (normal, velocity) -> (beta deg, gamma deg, e sign); exact to rounding (1e-12 deg)
HAND_CASES = [
    # horizontal plate pushed straight down: beta 0, gamma 90, e = +x (horizontal face)
    (((0.0, -1.0), (0.0, -1.0)), (0.0, 90.0, 1.0)),
    # moving right and down at 45 deg: gamma = +45, e = +x
    (((0.0, -1.0), (R2, -R2)), (0.0, 45.0, 1.0)),
    # moving left and down: same gamma, e = -x
    (((0.0, -1.0), (-R2, -R2)), (0.0, 45.0, -1.0)),
    # moving right and up: gamma = -45 (upward motion)
    (((0.0, 1.0), (R2, R2)), (0.0, -45.0, 1.0)),
    # horizontal drag to the right and to the left: gamma = 0
    (((1.0, 0.0), (1.0, 0.0)), (90.0, 0.0, 1.0)),
    (((-1.0, 0.0), (-1.0, 0.0)), (90.0, 0.0, -1.0)),
    # straight up: gamma = -90
    (((0.0, 1.0), (0.0, 1.0)), (0.0, -90.0, 1.0)),
    # plate rising toward the motion (tangent (cos30, sin30)), lower face leading: beta = +30
    (((S30, -C30), (R2, -R2)), (30.0, 45.0, 1.0)),
    # its mirror image moving left: still rising toward the motion, beta = +30, e = -x
    (((-S30, -C30), (-R2, -R2)), (30.0, 45.0, -1.0)),
    # plate descending toward the motion (tangent (cos30, -sin30)): beta = -30
    (((-S30, -C30), (R2, -R2)), (-30.0, 45.0, 1.0)),
    (((S30, -C30), (-R2, -R2)), (-30.0, 45.0, -1.0)),
    # vertical motion: e follows the normal's horizontal part -> mirror pair alike
    (((S30, -C30), (0.0, -1.0)), (30.0, 90.0, 1.0)),
    (((-S30, -C30), (0.0, -1.0)), (30.0, 90.0, -1.0)),
    # vertical faces fold to beta = +90 (never -90), whichever side and direction
    (((1.0, 0.0), (R2, -R2)), (90.0, 45.0, 1.0)),
    (((-1.0, 0.0), (-R2, -R2)), (90.0, 45.0, -1.0)),
    (((1.0, 0.0), (0.0, -1.0)), (90.0, 90.0, 1.0)),
    (((-1.0, 0.0), (0.0, -1.0)), (90.0, 90.0, -1.0)),
    # upward-pointing leading face: top of a body moving up-left at 30 deg above horizontal
    (((0.0, 1.0), (-C30, S30)), (0.0, -30.0, -1.0)),
    # velocity scale does not matter
    (((0.0, -1.0), (0.0, -7.5)), (0.0, 90.0, 1.0)),
]


@pytest.mark.parametrize(("inputs", "expected"), HAND_CASES)
def test_intrusion_angles_hand_cases(inputs, expected):
    beta, gamma, sign = intrusion_angles(*inputs)
    assert math.degrees(float(beta)) == pytest.approx(expected[0], abs=1e-12)
    assert math.degrees(float(gamma)) == pytest.approx(expected[1], abs=1e-12)
    assert float(sign) == expected[2]


def test_intrusion_angles_vectorised_equals_cases():
    normals = np.array([c[0][0] for c in HAND_CASES])
    velocities = np.array([c[0][1] for c in HAND_CASES])
    beta, gamma, sign = intrusion_angles(normals, velocities)
    expected = np.array([c[1] for c in HAND_CASES])
    np.testing.assert_allclose(np.degrees(beta), expected[:, 0], atol=1e-12)
    np.testing.assert_allclose(np.degrees(gamma), expected[:, 1], atol=1e-12)
    np.testing.assert_array_equal(sign, expected[:, 2])


def test_vertical_motion_tie_at_cos90():
    # cos(pi/2) = 6.1e-17, not 0: a velocity (cos 90deg, -sin 90deg) must be treated as
    # exactly vertical, gamma = +90 exactly and e from the normal (here -x), not from vx > 0
    velocity = (math.cos(math.pi / 2), -math.sin(math.pi / 2))
    assert velocity[0] > 0
    beta, gamma, sign = intrusion_angles((-S30, -C30), velocity)
    assert float(gamma) == math.pi / 2
    assert float(sign) == -1.0
    assert math.degrees(float(beta)) == pytest.approx(30.0, abs=1e-12)
    # a horizontal face whose normal carries a rounding x part (+-6e-17) gets e = +x both ways
    for nx in (6.1e-17, -6.1e-17):
        _, _, s = intrusion_angles((nx, -1.0), velocity)
        assert float(s) == 1.0
    # and a velocity with vx = -6e-17 gives the same as +6e-17
    b2, g2, s2 = intrusion_angles((-S30, -C30), (-velocity[0], velocity[1]))
    assert (float(b2), float(g2), float(s2)) == (float(beta), float(gamma), float(sign))


def test_mirror_pairs_map_to_equal_angles_and_opposite_e():
    rng = np.random.default_rng(7)
    theta = rng.uniform(0, 2 * np.pi, 200)
    phi = rng.uniform(-np.pi / 2, np.pi / 2, 200)
    normals = np.stack([np.cos(theta), np.sin(theta)], -1)
    velocities = np.stack([np.cos(phi), -np.sin(phi)], -1)
    mirror = np.array([-1.0, 1.0])
    b1, g1, s1 = intrusion_angles(normals, velocities)
    b2, g2, s2 = intrusion_angles(normals * mirror, velocities * mirror)
    np.testing.assert_allclose(b2, b1, atol=1e-12)
    np.testing.assert_allclose(g2, g1, atol=1e-12)
    np.testing.assert_array_equal(s2, -s1)


def test_fold_attack_angle():
    assert float(fold_attack_angle(-np.pi / 2)) == np.pi / 2
    assert float(fold_attack_angle(np.pi / 2)) == np.pi / 2
    assert float(fold_attack_angle(np.radians(120))) == pytest.approx(np.radians(-60), abs=1e-15)
    assert float(fold_attack_angle(np.radians(-150))) == pytest.approx(np.radians(30), abs=1e-15)


def test_leading_test_uses_normal_dot_velocity_with_tolerance():
    v = (math.cos(math.pi / 2), -1.0)  # "straight down" as computed from gamma = 90 deg
    # both walls of a box: normals (+-1, 0) give n.v = +-6e-17: neither leads
    walls = np.array([[1.0, 0.0], [-1.0, 0.0]])
    np.testing.assert_array_equal(is_leading(walls, v), [False, False])
    # walls of a box rotated by a rounding angle: normals (1, 1e-16), (-1, -1e-16)
    tilted = np.array([[1.0, 1e-16], [-1.0, -1e-16]])
    np.testing.assert_array_equal(is_leading(tilted, v), [False, False])
    # a face tilted by 1e-6 rad is a physical tilt and leads on one side only
    tilt = np.array([[math.cos(1e-6), -math.sin(1e-6)], [-math.cos(1e-6), math.sin(1e-6)]])
    np.testing.assert_array_equal(is_leading(tilt, (0.0, -1.0)), [True, False])
    # bottom leads, top trails
    np.testing.assert_array_equal(is_leading([[0.0, -1.0], [0.0, 1.0]], v), [True, False])
    # two-sided thin elements always lead when moving, also edge-on; never when at rest
    np.testing.assert_array_equal(is_leading([[0.0, 1.0]], (1.0, 0.0), closed=False), [True])
    np.testing.assert_array_equal(is_leading([[0.0, 1.0]], (0.0, 0.0), closed=False), [False])


def test_stress_direction_signs():
    # stress per depth = alpha_z z - alpha_x e: drag opposes motion, support is up
    right = stress_direction_2d(2.0, 3.0, 1.0)
    left = stress_direction_2d(2.0, 3.0, -1.0)
    np.testing.assert_array_equal(right, [-2.0, 3.0])
    np.testing.assert_array_equal(left, [2.0, 3.0])
