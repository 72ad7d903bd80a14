"""Resultant forces of simple bodies against hand calculations, and the RFT
pitfalls of literature.md section 6 that apply to 2D.

Law values used below (generic law of literature.md section 2, zeta = 1 N/cm^3
= 1e6 N/m^3), worked out by hand:

* alpha(0, 90)  = (0, 1)                         horizontal plate pushed down
* alpha(0, 45)  = (0.136 cos45, 0.375 + 0.625 sin45) = (0.0961665, 0.8169417)
* alpha(0, 0)   = (0.136, 0.375)                  horizontal plate dragged sideways
* alpha(90, 0)  = (0.124 + 0.253 - 0.007, 0.206 - 0.169) = (0.37, 0.037)
* alpha(90, 45) = (0.37 cos45, 0.037 + 0.091 sin45) = (0.2616295, 0.1013467)
* alpha(30, 90) = (0.219 sin60, 0.206 + 0.0845 + 0.106 + 0.358 + 0.0275)
                = (0.1896596, 0.782)
* alpha(0, -90) = (0, 0.375 - 0.625) = (0, -0.25)  horizontal face moving up
"""

import math

import numpy as np
import pytest

import terradyn as td
from terradyn.kinematics import Motion, translation

ZETA = 1.0e6  # N/m^3
SIN45 = math.sqrt(0.5)


@pytest.fixture(scope="module")
def generic():
    return td.materials.get("li2013-generic")


def _box(**kwargs):
    return td.geometry.box(length=0.04, height=0.02, width=0.01, **kwargs)


@pytest.mark.parametrize("depth", [0.0, 0.01, 0.05, 0.123])
@pytest.mark.parametrize("material", ["li2013-generic", "poppy-lp", "glass-beads"])
def test_plate_pushed_straight_down(material, depth):
    # Fz = alpha_z(0, 90 deg) A d (issue 2 item 8), A = 2.5 cm x 3.8 cm = 9.5e-4 m^2;
    # alpha_z(0, 90) = 1, 0.254 and 0.33 N/cm^3 (literature.md section 2); Fx = 0
    law = td.materials.get(material)
    scale = {"li2013-generic": 1.0, "poppy-lp": 0.254, "glass-beads": 0.33}[material] * ZETA
    plate = td.geometry.plate(length=0.025, width=0.038, attack_angle=0.0)
    for shadowing in (True, False):
        hist = td.force_vs_depth(
            plate, law, intrusion_angle=np.radians(90), depths=[depth], shadowing=shadowing
        )
        fx, fz = hist.force[0]
        assert fz == pytest.approx(scale * 9.5e-4 * depth, rel=1e-12, abs=1e-12)
        assert abs(fx) <= 1e-12 * max(fz, 1.0)


def test_plate_pushed_down_hand_value_47_5(generic):
    # 1e6 N/m^3 * 9.5e-4 m^2 * 0.05 m = 47.5 N; also along direction=(0, -1) and in simulate
    plate = td.geometry.plate(length=0.025, width=0.038)
    by_gamma = td.force_vs_depth(plate, generic, intrusion_angle=np.pi / 2, depths=[0.05])
    by_direction = td.force_vs_depth(plate, generic, direction=(0.0, -3.0), depths=[0.05])
    motion = Motion([[0.0, -0.05]], 0.0, [[0.0, -0.01]], 0.0)
    simulated = td.simulate(plate, generic, motion)
    for hist in (by_gamma, by_direction, simulated):
        assert hist.force[0, 1] == pytest.approx(47.5, rel=1e-12)
        assert hist.area[0] == pytest.approx(9.5e-4, rel=1e-12)


def test_tilted_plate_pushed_down_hand_value(generic):
    # plate 2.5 cm at beta = 30 deg (rising toward +x), lowest point at 5 cm: the centre is
    # 1.25 sin30 = 0.625 cm higher, at 4.375 cm; depth is linear along the plate, so the
    # midpoint rule is exact: F = alpha(30, 90) A 0.04375 with A = 9.5e-4 m^2 (factor 41.5625 N)
    # Fz = 0.782 * 41.5625 = 32.501875 N; Fx = -0.219 sin60 * 41.5625 = -7.8827256 N
    b = math.radians(30)
    ends = 0.0125 * np.array([[-math.cos(b), -math.sin(b)], [math.cos(b), math.sin(b)]])
    for points in (ends, ends[::-1]):  # point order of a thin plate does not matter
        plate = td.geometry.polyline(points, width=0.038, n_elements=7)
        fx, fz = td.force_vs_depth(plate, generic, intrusion_angle=np.pi / 2, depths=[0.05]).force[
            0
        ]
        assert fz == pytest.approx(32.501875, rel=1e-12)
        assert fx == pytest.approx(-0.219 * math.sin(math.radians(60)) * 41.5625, rel=1e-12)


def test_box_pushed_down_only_bottom_carries(generic):
    # closed box 4 cm x 2 cm, width 1 cm: bottom area 4e-4 m^2. Pushed down fully submerged
    # (bottom at 5 cm, top at 3 cm): Fz = 1e6 * 4e-4 * 0.05 = 20 N. The trailing top face and
    # the two parallel walls carry nothing (a top carrying stress would give 20 - 12 N).
    box = _box()
    hist = td.force_vs_depth(box, generic, intrusion_angle=np.pi / 2, depths=[0.05, 0.1])
    np.testing.assert_allclose(hist.force[:, 1], [20.0, 40.0], rtol=1e-12)
    assert np.all(np.abs(hist.force[:, 0]) <= 1e-12 * hist.force[:, 1])
    bottom = np.isclose(box.normals[:, 1], -1.0)
    np.testing.assert_array_equal(hist.leading, bottom)
    # both walls alike (the cos(90 deg) tie), also for a body turned by 90 / 180 deg
    for angle in (np.pi / 2, np.pi, 3 * np.pi / 2):
        turned = box.transformed(angle=angle)
        force = td.force_vs_depth(turned, generic, intrusion_angle=np.pi / 2, depths=[0.05]).force[
            0
        ]
        side = 0.02 if angle in (np.pi / 2, 3 * np.pi / 2) else 0.04
        assert force[1] == pytest.approx(ZETA * side * 0.01 * 0.05, rel=1e-12)
        assert abs(force[0]) <= 1e-12 * force[1]


def test_box_dragged_sideways_bottom_face_carries_nothing(generic):
    # gamma = 0: only the front wall leads (beta = 90, gamma = 0): alpha = (0.37, 0.037);
    # wall area 2 cm x 1 cm = 2e-4 m^2 at centre depth 5 - 1 = 4 cm: factor 1e6*2e-4*0.04 = 8 N
    # Fx = -0.37 * 8 = -2.96 N, Fz = 0.037 * 8 = 0.296 N. The bottom is parallel to the motion
    # and would add alpha_z(0, 0) = 0.375 * 1e6 * 4e-4 * 0.05 = 7.5 N if it counted.
    # Moment about the body origin (bottom middle): the wall is cut into 7 elements of
    # h = 2/7 cm (40 elements shared by length: 40 * 2/12 = 6.67 -> 7), r_x = 2 cm for all;
    # M = 0.02 Fz - sum z_i Fx_i, sum z_i (d - z_i) h = int_0^H z (d - z) dz + H h^2 / 12
    # (midpoint rule on z^2) = 1e-5 - 8e-6/3 + 0.02 (0.02/7)^2 / 12 = 7.3469388e-6 m^3, so
    # M = 0.02 * 0.296 + 0.37e6 * 0.01 * 7.3469388e-6 = 0.0331037 N m
    sum_z_depth = 0.05 * 0.02**2 / 2 - 0.02**3 / 3 + 0.02 * (0.02 / 7) ** 2 / 12
    moment = 0.02 * 0.296 + 0.37e6 * 0.01 * sum_z_depth
    assert moment == pytest.approx(0.0331037, abs=1e-7)
    box = _box()
    assert np.count_nonzero(np.isclose(box.normals[:, 0], 1.0)) == 7
    for shadowing in (True, False):
        hist = td.force_vs_depth(
            box, generic, intrusion_angle=0.0, depths=[0.05], shadowing=shadowing
        )
        np.testing.assert_allclose(hist.force[0], [-2.96, 0.296], rtol=1e-12)
        assert hist.moment[0] == pytest.approx(moment, rel=1e-12)


def test_thin_plate_edge_on_carries_alpha_0_0(generic):
    # a thin horizontal plate dragged sideways is edge-on but still a plate with beta = gamma = 0
    # (literature.md section 6): F = alpha(0, 0) A d = (-0.136, 0.375) * 1e6 * 4e-4 * 0.05
    # = (-2.72, 7.5) N, with and without shadowing (collinear elements do not screen)
    plate = td.geometry.plate(length=0.04, width=0.01, n_elements=16)
    for shadowing in (True, False):
        hist = td.force_vs_depth(
            plate, generic, intrusion_angle=0.0, depths=[0.05], shadowing=shadowing
        )
        np.testing.assert_allclose(hist.force[0], [-2.72, 7.5], rtol=1e-12)
        assert not hist.screened.any()
    # moving left: drag flips, lift stays
    left = td.force_vs_depth(plate, generic, direction=(-1.0, 0.0), depths=[0.05])
    np.testing.assert_allclose(left.force[0], [2.72, 7.5], rtol=1e-12)


@pytest.mark.parametrize("attack_deg", [10.0, 30.0, 45.0, -30.0, -60.0])
def test_tilted_thin_plate_edge_on_is_not_screened_by_itself(generic, attack_deg):
    # a straight plate moving along its own line: every element is a plate with
    # beta = -gamma (tangent parallel to the velocity), none is screened, whatever rounding
    # makes of the collinear elements. gamma = -attack (moving along +tangent).
    b = math.radians(attack_deg)
    plate = td.geometry.plate(length=0.05, width=0.01, attack_angle=b, n_elements=20)
    hist = td.force_vs_depth(plate, generic, intrusion_angle=-b, depths=[0.06], shadowing=True)
    plain = td.force_vs_depth(plate, generic, intrusion_angle=-b, depths=[0.06], shadowing=False)
    assert not hist.screened.any()
    np.testing.assert_allclose(hist.force, plain.force, rtol=1e-12)
    # hand value: centre depth 6 - 2.5 |sin b| cm, F = depth A (alpha_z z - alpha_x e)
    ax, az = generic.alpha(b, -b)  # beta = -gamma = b
    depth = 0.06 - 0.025 * abs(math.sin(b))
    np.testing.assert_allclose(plain.force[0], [-ax * 5e-4 * depth, az * 5e-4 * depth], rtol=1e-12)


def test_box_at_45_deg_hand_value(generic):
    # bottom (alpha(0,45), area 4e-4, depth 5 cm -> factor 20 N) plus front wall
    # (alpha(90,45), area 2e-4, centre depth 4 cm -> factor 8 N):
    # Fx = -0.0961665*20 - 0.2616295*8 = -4.016366 N, Fz = 0.8169417*20 + 0.1013467*8 = 17.149609 N
    hist = td.force_vs_depth(_box(), generic, intrusion_angle=np.radians(45), depths=[0.05])
    fx = -(0.136 * SIN45) * 20 - (0.37 * SIN45) * 8
    fz = (0.375 + 0.625 * SIN45) * 20 + (0.037 + 0.091 * SIN45) * 8
    np.testing.assert_allclose(hist.force[0], [fx, fz], rtol=1e-12)
    assert fx == pytest.approx(-4.016366, abs=1e-6) and fz == pytest.approx(17.149609, abs=1e-6)


def test_box_pulled_up_only_top_carries(generic):
    # gamma = -90 (straight up): the top leads, alpha_z(0, -90) = -0.25: Fz = -0.25 * 1e6 *
    # 4e-4 * 0.03 = -3 N with the bottom at 5 cm (top at 3 cm); the trailing bottom carries 0
    hist = td.force_vs_depth(_box(), generic, intrusion_angle=-np.pi / 2, depths=[0.05])
    assert hist.force[0, 1] == pytest.approx(-3.0, rel=1e-12)
    assert abs(hist.force[0, 0]) <= 1e-12 * 3.0


def test_symmetric_bodies_pushed_down_feel_no_sideways_force(generic):
    # LIT6 pitfall: alpha_x with sin for C and cos for D gives a sideways force on a symmetric
    # body pushed straight down. Fx must vanish (to rounding) and the moment about the
    # symmetry axis too.
    bodies = [
        td.geometry.plate(length=0.03, width=0.01),
        td.geometry.wedge(length=0.04, height=0.03, width=0.01),
        td.geometry.cylinder(radius=0.02, width=0.01, n_elements=48),
        _box(),
        td.geometry.polyline([[-0.02, 0.01], [0.0, 0.0], [0.02, 0.01]], width=0.01),
        td.geometry.curved_plate(chord=0.04, sagitta=0.01, width=0.01),
    ]
    for body in bodies:
        for law in (generic, td.materials.get("poppy-cp")):
            hist = td.force_vs_depth(body, law, intrusion_angle=np.pi / 2, depths=[0.02, 0.06])
            assert np.all(hist.force[:, 1] > 0)
            assert np.all(np.abs(hist.force[:, 0]) <= 1e-12 * hist.force[:, 1])
            assert np.all(np.abs(hist.moment) <= 1e-12 * hist.force[:, 1] * 0.04)


class _SwappedLaw:
    """The LIT6 bug on purpose: alpha_x with sin for the C terms and cos for D10."""

    def __init__(self, coefficients):
        self.c = coefficients

    def alpha(self, beta, gamma):
        c = self.c
        az = (
            c["A[0,0]"]
            + c["A[1,0]"] * np.cos(2 * beta)
            + c["B[1,1]"] * np.sin(2 * beta + gamma)
            + c["B[0,1]"] * np.sin(gamma)
            + c["B[-1,1]"] * np.sin(-2 * beta + gamma)
        )
        ax = (
            c["C[1,1]"] * np.sin(2 * beta + gamma)
            + c["C[0,1]"] * np.sin(gamma)
            + c["C[-1,1]"] * np.sin(-2 * beta + gamma)
            + c["D[1,0]"] * np.cos(2 * beta)
        )
        return ax, az


def test_the_symmetry_test_catches_the_swapped_law():
    # the same check as above on a deliberately wrong law fails loudly: a horizontal plate
    # pushed down gets alpha_x = 0.136 sin90 + 0.088 cos0 = 0.224 zeta, i.e. |Fx| = 0.224 Fz
    wrong = _SwappedLaw({k: v * ZETA for k, v in td.materials.LI2013_GENERIC.items()})
    plate = td.geometry.plate(length=0.03, width=0.01)
    fx, fz = td.force_vs_depth(plate, wrong, intrusion_angle=np.pi / 2, depths=[0.05]).force[0]
    assert abs(fx) == pytest.approx(0.224 * fz, rel=1e-12)


def test_degrees_given_as_radians_are_refused(generic):
    # LIT6 "degrees twice": gamma is radians; 45 (degrees by mistake) is out of [-pi/2, pi/2]
    plate = td.geometry.plate(length=0.03, width=0.01)
    with pytest.raises(ValueError, match="intrusion_angle: expected an intrusion angle in"):
        td.force_vs_depth(plate, generic, intrusion_angle=45.0, depths=[0.05])
    # and radians(45) gives the hand value alpha(0, 45) A d = 0.8169417 * 1e6 * 3e-4 * 0.05
    fz = td.force_vs_depth(plate, generic, intrusion_angle=np.radians(45), depths=[0.05]).force[
        0, 1
    ]
    assert fz == pytest.approx((0.375 + 0.625 * SIN45) * 15.0, rel=1e-12)


def test_forces_do_not_depend_on_where_the_body_sits_in_its_frame(generic):
    # LIT6: a leading test on position . velocity would change with the body's placement;
    # n . v does not. The same box, moved far away in its own frame, feels the same force.
    box = _box()
    for gamma in np.radians([-60.0, 0.0, 30.0, 90.0]):
        base = td.force_vs_depth(box, generic, intrusion_angle=gamma, depths=[0.03, 0.05])
        for offset in [(-10.0, 3.0), (5.0, -7.0)]:
            moved = box.transformed(translation=offset)
            hist = td.force_vs_depth(
                moved, generic, intrusion_angle=gamma, depths=[0.03, 0.05], moment_point=offset
            )
            np.testing.assert_allclose(hist.force, base.force, rtol=1e-9, atol=1e-12)
            np.testing.assert_allclose(hist.moment, base.moment, rtol=1e-9, atol=1e-12)
            np.testing.assert_array_equal(hist.leading, base.leading)


def test_trailing_faces_carry_nothing(generic):
    # every trailing element has exactly zero stress, at every depth and direction
    body = td.geometry.cylinder(radius=0.02, width=0.01)
    for gamma in np.radians([-90.0, -20.0, 0.0, 45.0, 90.0]):
        hist = td.force_vs_depth(
            body, generic, intrusion_angle=gamma, depths=[0.01, 0.03, 0.08], return_stresses=True
        )
        assert np.all(hist.stresses[:, ~hist.leading] == 0.0)
        dot = body.normals @ td.kinematics.direction_from_intrusion_angle(gamma)
        np.testing.assert_array_equal(hist.leading, dot > 1e-9)


def test_rotating_plate_hand_value(generic):
    # a horizontal thin plate 4 cm long (width 1 cm), centre held at depth 5 cm, spinning
    # counter-clockwise at omega = 1 rad/s: v = omega (-r_z, r_x), the left half moves down
    # (alpha_z(0, 90) = 1), the right half up (alpha_z(0, -90) = -0.25). Each half: area 2e-4,
    # depth 0.05 -> Fz = 1e6*2e-4*0.05*(1 - 0.25) = 7.5 N. Moment about the centre: both halves
    # turn against omega, M = -(1 + 0.25) 1e6 * 0.05 * 0.01 * sum(x dx over a half)
    # = -1.25e6 * 0.05 * 0.01 * (0.02^2 / 2) = -0.125 N m (midpoint rule exact for x dx).
    plate = td.geometry.plate(length=0.04, width=0.01, n_elements=10)
    motion = Motion([[0.0, -0.05]], 0.0, [[0.0, 0.0]], [1.0])
    hist = td.simulate(plate, generic, motion)
    assert hist.force[0, 1] == pytest.approx(7.5, rel=1e-12)
    assert abs(hist.force[0, 0]) <= 1e-12 * 7.5
    assert hist.moment[0] == pytest.approx(-0.125, rel=1e-12)


def test_simulate_translation_equals_force_vs_depth(generic):
    body = td.geometry.wedge(length=0.04, height=0.03, width=0.01)
    gamma = np.radians(30.0)
    direction = td.kinematics.direction_from_intrusion_angle(gamma)
    depths = np.linspace(0.0, 0.06, 13)
    # wedge apex (lowest point) at z = -0.03 in its frame: start with the apex on the surface
    motion = translation(direction=direction, distances=depths / math.sin(gamma), start=(0.0, 0.03))
    sim = td.simulate(body, generic, motion)
    fvd = td.force_vs_depth(body, generic, intrusion_angle=gamma, depths=depths)
    np.testing.assert_allclose(sim.depth, depths, atol=1e-15)
    np.testing.assert_allclose(sim.force, fvd.force, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(sim.area, fvd.area, rtol=1e-12)


def test_element_stresses_hand_value_and_nan(generic):
    # 1 N/cm^3 * 10 cm = 1e5 Pa upward on a horizontal face pushed down; NaN depth stays NaN
    stresses, leading = td.element_stresses(
        [[0.0, -1.0], [0.0, -1.0], [0.0, 1.0]], [[0.0, -1.0]] * 3, [0.1, np.nan, 0.1], generic
    )
    np.testing.assert_allclose(stresses[0], [0.0, 1e5], atol=1e-9)
    assert np.isnan(stresses[1]).all()
    np.testing.assert_array_equal(stresses[2], [0.0, 0.0])
    np.testing.assert_array_equal(leading, [True, True, False])
    force, moment = td.resultants(stresses[[0, 2]], [2.0, 3.0], [[1.0, 0.0], [0.0, 0.0]])
    np.testing.assert_allclose(force, [0.0, 2e5], atol=1e-9)
    assert float(moment) == pytest.approx(2e5, rel=1e-12)  # r_x F_z = 1 * 2e5


def test_submerged_area_and_shallow_depths(generic):
    # elements count as submerged when their centre is below the surface; a body above the
    # surface (negative depth) feels nothing
    plate = td.geometry.plate(length=0.03, width=0.01)
    hist = td.force_vs_depth(plate, generic, intrusion_angle=np.pi / 2, depths=[-0.01, 0.0, 0.01])
    np.testing.assert_allclose(hist.area, [0.0, 0.0, 3e-4], rtol=1e-12)
    np.testing.assert_allclose(hist.force[:, 1], [0.0, 0.0, 3.0], rtol=1e-12)


@pytest.mark.parametrize("name", td.materials.names())
def test_every_preset_symmetric_bodies_pushed_down_no_sideways_force(name):
    # LIT6 pitfall for every shipped preset (the synthetic demo-powder once had a C[1,0]
    # cos(2 beta) term: a flat plate pushed straight down then drifted with Fx = -0.02 Fz),
    # and a tilted thin plate feels the same force whichever order its points are given in
    law = td.materials.get(name)
    for body in (
        td.geometry.plate(length=0.03, width=0.01),
        _box(),
        td.geometry.wedge(length=0.04, height=0.03, width=0.01),
    ):
        fx, fz = td.force_vs_depth(body, law, intrusion_angle=np.pi / 2, depths=[0.05]).force[0]
        assert fz > 0 and abs(fx) <= 1e-12 * fz
    ends = np.array([[-0.01, -0.006], [0.01, 0.006]])
    forward = td.geometry.polyline(ends, width=0.01, n_elements=5)
    backward = td.geometry.polyline(ends[::-1], width=0.01, n_elements=5)
    for gamma in (np.pi / 2, np.radians(30.0), 0.0, -np.pi / 2):
        f1 = td.force_vs_depth(forward, law, intrusion_angle=gamma, depths=[0.05]).force
        f2 = td.force_vs_depth(backward, law, intrusion_angle=gamma, depths=[0.05]).force
        np.testing.assert_allclose(f2, f1, rtol=1e-12, atol=1e-12 * np.abs(f1).max())


def test_slope_half_faces_parallel_to_the_motion_tie(generic):
    # LIT6: on the study's grid (1 cm by 0.5 cm steps) segments of slope 0.5 are parallel to
    # some motions. A diamond with faces of slope +-0.5 (cm coordinates, so normals carry
    # rounding) moving along (2, -1) (gamma = atan 0.5 = 26.57 deg): the two faces of slope -0.5
    # are parallel to the motion, n . v is rounding only, and neither counts; the mirror image
    # moving along (-2, -1) treats its two parallel faces alike and feels the mirrored force.
    diamond = np.array([[0.0, 0.0], [2.0, 1.0], [0.0, 2.0], [-2.0, 1.0]]) * 0.01
    body = td.geometry.outline(diamond, width=0.01, n_elements=40)
    gamma = math.atan(0.5)
    hist = td.force_vs_depth(body, generic, intrusion_angle=gamma, depths=[0.05])
    tangents = np.stack([-body.normals[:, 1], body.normals[:, 0]], -1)
    parallel = np.abs(tangents @ np.array([2.0, -1.0]) / math.sqrt(5)) > 1 - 1e-12
    assert parallel.sum() == 20
    dots = body.normals @ td.kinematics.direction_from_intrusion_angle(gamma)
    assert np.all(np.abs(dots[parallel]) < 1e-15)  # a rounding tie, not a tilt
    assert not hist.leading[parallel].any()
    # the leading set is exactly the face of slope +0.5 between (0,0) and (2,1) cm
    np.testing.assert_array_equal(hist.leading, dots > 0.5)
    mirror = td.geometry.outline(diamond * [-1.0, 1.0], width=0.01, n_elements=40)
    back = td.force_vs_depth(mirror, generic, direction=(-2.0, -1.0), depths=[0.05])
    assert back.leading.sum() == hist.leading.sum() == 10
    np.testing.assert_allclose(back.force[0] * [-1.0, 1.0], hist.force[0], rtol=1e-12)


def test_force_history_records(generic):
    body = td.geometry.wedge(length=0.04, height=0.03, width=0.01)
    hist = td.force_vs_depth(
        body, generic, intrusion_angle=0.7, depths=np.linspace(0, 0.05, 6), return_stresses=True
    )
    assert hist.depth.shape == (6,) and hist.force.shape == (6, 2)
    assert hist.moment.shape == (6,) and hist.area.shape == (6,)
    assert hist.leading.shape == hist.screened.shape == (body.count,)
    assert hist.stresses.shape == (6, body.count, 2)
    # per-element stresses integrate to the resultant
    np.testing.assert_allclose(
        np.sum(hist.stresses * body.areas[:, None], axis=1),
        hist.force,
        rtol=1e-12,
        atol=1e-12 * np.abs(hist.force).max(),
    )
    for name in ("depth", "force", "moment", "area", "leading", "screened", "stresses"):
        with pytest.raises(ValueError, match="read-only"):
            getattr(hist, name).flat[0] = 1


def test_thin_plate_point_order_never_matters_even_for_an_asymmetric_law():
    # a thin plate leads on the side facing its motion, so the order of its points (which only
    # flips the stored normal) must not change its force -- also under vertical motion, where
    # e follows the normal, and for a law without the mirror symmetry (a fitted full-series
    # law can have C[1,0], D[0,1], ... terms that break it at gamma = 90 deg)
    law = td.laws.FourierLaw.from_mapping(
        {"A[0,0]": 1.0e6, "C[1,0]": 2.0e5, "D[0,1]": 1.0e5, "B[1,0]": 3.0e5}
    )
    ends = np.array([[-0.01, -0.006], [0.01, 0.006]])
    forward = td.geometry.polyline(ends, width=0.01, n_elements=5)
    backward = td.geometry.polyline(ends[::-1], width=0.01, n_elements=5)
    for direction in [(0.0, -1.0), (0.0, 1.0), (1.0, -1.0), (-1.0, 0.0)]:
        f1 = td.force_vs_depth(forward, law, direction=direction, depths=[0.05]).force
        f2 = td.force_vs_depth(backward, law, direction=direction, depths=[0.05]).force
        np.testing.assert_allclose(f2, f1, rtol=1e-12, atol=1e-12 * np.abs(f1).max())
