"""Shadowing: concave profiles moving sideways lose their trailing part, convex
bodies lose nothing (issue 2 items 5 and 8).  Expected screened sets are worked
out by hand from the rule of terradyn.shadowing (a ray from the element centre
along its velocity meets another part of the body)."""

import math

import numpy as np
import pytest

import terradyn as td
from _core_reference import ray_hits

CM = 0.01


@pytest.fixture(scope="module")
def generic():
    return td.materials.get("li2013-generic")


def _open_u():
    # thin U: left arm x = 0, bottom z = 0 (4 cm), right arm x = 4 cm, arms 3 cm tall;
    # 30 elements over 10 cm -> 9 per arm, 12 on the bottom
    return td.geometry.polyline(
        np.array([[0, 3], [0, 0], [4, 0], [4, 3]]) * CM, width=0.01, n_elements=30
    )


def test_open_u_moving_sideways_and_down_screens_its_left_arm(generic):
    # gamma = 20 and 45 deg, moving right and down. A ray from the left arm at height z reaches
    # x = 4 cm at z - 4 tan(gamma) cm: on the right arm when that is >= 0, else it meets the
    # bottom (at x = z / tan(gamma) < 4 cm). So every left-arm element is screened; bottom rays
    # go down and away, right-arm rays go right and away: nothing else is.
    body = _open_u()
    left_arm = np.isclose(body.centres[:, 0], 0.0)
    assert left_arm.sum() == 9
    for gamma in np.radians([20.0, 45.0]):
        on = td.force_vs_depth(body, generic, intrusion_angle=gamma, depths=[0.05], shadowing=True)
        off = td.force_vs_depth(
            body, generic, intrusion_angle=gamma, depths=[0.05], shadowing=False
        )
        np.testing.assert_array_equal(on.screened, left_arm)
        assert not off.screened.any()
        # the shadowed force is the force without the left arm's share
        arm = td.geometry.polyline(np.array([[0, 3], [0, 0]]) * CM, width=0.01, n_elements=9)
        share = td.force_vs_depth(
            arm, generic, intrusion_angle=gamma, depths=[0.05], shadowing=False
        )
        np.testing.assert_allclose(on.force, off.force - share.force, rtol=1e-12)
        assert abs(on.force[0, 0]) < abs(off.force[0, 0])


def test_open_u_horizontal_drag_screens_the_trailing_arm(generic):
    # gamma = 0: rays from the left arm run at constant height into the right arm
    body = _open_u()
    hist = td.force_vs_depth(body, generic, intrusion_angle=0.0, depths=[0.05])
    left_arm = np.isclose(body.centres[:, 0], 0.0)
    right_arm = np.isclose(body.centres[:, 0], 0.04)
    assert hist.screened[left_arm].all()
    assert not hist.screened[right_arm].any()


def test_open_w_moving_sideways(generic):
    # W through (0,3) (1,0) (2,2) (3,0) (4,3) cm, moving right along gamma = 10 deg: each of the
    # first three strokes has a later stroke in front; the last stroke (3,0)-(4,3) has nothing
    # ahead. Checked element by element against the plain ray cast of _core_reference.
    points = np.array([[0, 3], [1, 0], [2, 2], [3, 0], [4, 3]]) * CM
    body = td.geometry.polyline(points, width=0.01, n_elements=40)
    gamma = math.radians(10.0)
    direction = (math.cos(gamma), -math.sin(gamma))
    hist = td.force_vs_depth(body, generic, intrusion_angle=gamma, depths=[0.05])
    start, end = body.endpoints()
    segments = list(zip(start.tolist(), end.tolist(), strict=True))
    size = float(body.lengths.max()) * body.count
    expected = [
        any(ray_hits(c, direction, a, b, size=size) for j, (a, b) in enumerate(segments) if j != i)
        for i, c in enumerate(body.centres.tolist())
    ]
    np.testing.assert_array_equal(hist.screened, expected)
    last_stroke = body.centres[:, 0] > 0.03
    assert not hist.screened[last_stroke].any()
    assert hist.screened[body.centres[:, 0] < 0.01].all()  # first stroke: fully behind


def test_closed_u_outline_moving_sideways(generic):
    # thick U: outer 5 x 3 cm, slot 3 cm wide (x = 1..4) from z = 1 to 3 cm. Moving right
    # (gamma = 0): leading faces are the outer right wall (x = 5) and the slot's left inner
    # wall (x = 1, facing +x), whose rays run into the slot's right wall: exactly the inner
    # wall is screened. Moving right and up at 20 deg: the slot floor (z = 1, normal up)
    # also leads, and its rays rise to at most 1 + 3 tan20 = 2.09 cm at x = 4: screened too;
    # rays from the inner wall at height z reach x = 4 at z + 3 tan20, above the right tooth
    # (3 cm) when z > 3 - 3 tan20 = 1.908 cm: those inner-wall elements are not screened.
    points = np.array([[0, 0], [5, 0], [5, 3], [4, 3], [4, 1], [1, 1], [1, 3], [0, 3]]) * CM
    body = td.geometry.outline(points, width=0.01, n_elements=60)
    inner_left = np.isclose(body.centres[:, 0], 0.01) & np.isclose(body.normals[:, 0], 1.0)
    floor = np.isclose(body.centres[:, 1], 0.01) & np.isclose(body.normals[:, 1], 1.0)
    assert inner_left.sum() > 0 and floor.sum() > 0
    sideways = td.force_vs_depth(body, generic, intrusion_angle=0.0, depths=[0.05])
    np.testing.assert_array_equal(sideways.screened, inner_left)
    rising = td.force_vs_depth(body, generic, intrusion_angle=math.radians(-20.0), depths=[0.05])
    below = body.centres[:, 1] < 0.03 - 0.03 * math.tan(math.radians(20.0))
    np.testing.assert_array_equal(rising.screened, (inner_left & below) | floor)
    assert (inner_left & ~below).sum() == 3  # centres at 2.17, 2.5, 2.83 cm
    off = td.force_vs_depth(body, generic, intrusion_angle=0.0, depths=[0.05], shadowing=False)
    assert not off.screened.any()
    assert off.force[0, 0] < sideways.force[0, 0] < 0  # screening lowers the drag


def test_closed_comb_outline_screens_both_inner_walls(generic):
    # "W"-like comb with three teeth and two slots (x = 1..2 and 3..4, z = 1..3 cm): moving
    # right, the +x-facing inner walls at x = 1 and x = 3 are screened, nothing else
    points = (
        np.array(
            [
                [0, 0],
                [5, 0],
                [5, 3],
                [4, 3],
                [4, 1],
                [3, 1],
                [3, 3],
                [2, 3],
                [2, 1],
                [1, 1],
                [1, 3],
                [0, 3],
            ]
        )
        * CM
    )
    body = td.geometry.outline(points, width=0.01, n_elements=80)
    facing = np.isclose(body.normals[:, 0], 1.0)
    inner = facing & (np.isclose(body.centres[:, 0], 0.01) | np.isclose(body.centres[:, 0], 0.03))
    hist = td.force_vs_depth(body, generic, intrusion_angle=0.0, depths=[0.04])
    np.testing.assert_array_equal(hist.screened, inner)


def test_screening_part_above_the_surface_still_screens(generic):
    # documented rule: the screening part may be above the free surface. The U sunk by 1 cm:
    # the right arm is mostly in the air, the left arm is still screened.
    body = _open_u()
    hist = td.force_vs_depth(body, generic, intrusion_angle=0.0, depths=[0.01])
    left_arm = np.isclose(body.centres[:, 0], 0.0)
    assert hist.screened[left_arm].all()


CONVEX = {
    "cylinder": lambda: td.geometry.cylinder(radius=0.02, width=0.01, n_elements=64),
    "box": lambda: td.geometry.box(length=0.04, height=0.02, width=0.01),
    "wedge": lambda: td.geometry.wedge(length=0.04, height=0.03, width=0.01),
    "hexagon": lambda: td.geometry.outline(
        0.02
        * np.stack(
            [np.cos(np.arange(6) * np.pi / 3 + 0.1), np.sin(np.arange(6) * np.pi / 3 + 0.1)], -1
        ),
        width=0.01,
        n_elements=36,
    ),
}
GAMMAS_DEG = [-90.0, -60.0, -26.565051177, 0.0, 20.0, 26.565051177, 45.0, 63.43494882, 90.0]


@pytest.mark.parametrize("name", sorted(CONVEX))
def test_convex_bodies_screen_nothing(generic, name):
    # a ray leaving a convex body from a leading face never comes back; angles include the
    # slope-0.5 ties of the study's grid (atan 0.5 = 26.57 deg, atan 2 = 63.43 deg)
    body = CONVEX[name]()
    for gamma in np.radians(GAMMAS_DEG):
        for direction_sign in (1.0, -1.0):  # moving right and moving left
            d = td.kinematics.direction_from_intrusion_angle(gamma) * [direction_sign, 1.0]
            on = td.force_vs_depth(body, generic, direction=d, depths=[0.02, 0.06])
            off = td.force_vs_depth(
                body, generic, direction=d, depths=[0.02, 0.06], shadowing=False
            )
            assert not on.screened.any(), (name, math.degrees(gamma), direction_sign)
            np.testing.assert_array_equal(on.force, off.force)


def test_shadowing_is_on_by_default_and_screened_elements_lead(generic):
    body = _open_u()
    default = td.force_vs_depth(body, generic, intrusion_angle=0.3, depths=[0.05])
    on = td.force_vs_depth(body, generic, intrusion_angle=0.3, depths=[0.05], shadowing=True)
    np.testing.assert_array_equal(default.force, on.force)
    np.testing.assert_array_equal(default.screened, on.screened)
    assert default.screened.any()
    assert not np.any(default.screened & ~default.leading)
    # simulate follows the same rule and default
    motion = td.kinematics.Motion([[0.0, -0.05]], 0.0, [[math.cos(0.3), -math.sin(0.3)]], 0.0)
    sim = td.simulate(body, generic, motion)
    np.testing.assert_array_equal(sim.screened[0], on.screened)
    np.testing.assert_allclose(sim.force[0], on.force[0], rtol=1e-12)


def test_tiny_direction_components_raise_no_overflow(generic):
    # found by hypothesis: a subnormal z part of the direction made the ray/segment division
    # overflow (a RuntimeWarning, an error under this suite's filterwarnings); the result must
    # equal the horizontal drag
    body = td.geometry.polyline(np.array([[0, 0], [1, 0], [2, 1]]) * CM, width=0.01)
    tiny = td.force_vs_depth(body, generic, direction=(1.0, -2.2250738585e-313), depths=[0.02])
    plain = td.force_vs_depth(body, generic, direction=(1.0, 0.0), depths=[0.02])
    np.testing.assert_allclose(tiny.force, plain.force, rtol=1e-12)
    np.testing.assert_array_equal(tiny.screened, plain.screened)
