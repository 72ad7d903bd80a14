"""One core for 2D and 3D: element_stresses / resultants in both dimensions, one
ForceHistory, one force_vs_depth, 3D shadowing on a body's corners, the two 2D
screening tests equal (issue 9, items 1, 2, 5 and 6)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import terradyn as td
from terradyn.conventions import is_leading
from terradyn.forces import element_stresses, resultants
from terradyn.geometry import extrude
from terradyn.history import ForceHistory
from terradyn.laws import RFT3DLaw
from terradyn.shadowing import screened, screened_translation
from terradyn.shadowing3d import element_triangles, screened_3d
from terradyn.translation import force_vs_depth, translation_forces

LAW = td.materials.get("li2013-generic")
CM = 0.01


# --------------------------------------------------------------- element stresses, 2D and 3D


def test_one_element_stresses_for_both_dimensions_hand_values():
    # a horizontal face pushed straight down at 10 cm: 2D, alpha_z(0, 90 deg) = 1e6 N/m^3
    # -> 1e5 Pa up; 3D-RFT with xi_n = 1e6: 0.875760758e6 N/m^3 -> 87576.0758 Pa up
    s2, lead2 = element_stresses([[0.0, -1.0]], [[0.0, -1.0]], [0.1], LAW)
    s3, lead3 = element_stresses([[0.0, 0.0, -1.0]], [[0.0, 0.0, -1.0]], [0.1], RFT3DLaw(1e6))
    assert s2.shape == (1, 2) and s3.shape == (1, 3)
    assert s2[0, 1] == pytest.approx(1e5, rel=1e-12)
    assert s3[0, 2] == pytest.approx(87576.0758, rel=1e-9)
    assert lead2.tolist() == lead3.tolist() == [True]


def test_2d_inertial_stress_is_minus_lambda_rho_normal_speed_squared_along_n():
    # the 3D rule in the x-z plane: a face tilted 30 deg, n = (sin 30, -cos 30), v = (1, -2)
    # m/s: v . n = 0.5 + 1.7321 = 2.2321 m/s, lambda rho = 1500 kg/m^3 ->
    # -1500 * 4.9821 * n = (-3736.5, 6471.9) Pa, on submerged leading faces only
    n = np.array([[0.5, -np.sqrt(3) / 2]])
    v = np.array([[1.0, -2.0]])
    quasi, lead = element_stresses(n, v, [0.04], LAW)
    dynamic, _ = element_stresses(n, v, [0.04], LAW, inertia=1500.0)
    assert lead.tolist() == [True]
    assert (dynamic - quasi)[0] == pytest.approx([-3736.5, 6471.9], abs=0.2)
    dry, _ = element_stresses(n, v, [0.0], LAW, inertia=1500.0)
    assert dry.tolist() == [[0.0, 0.0]]
    # an open profile meets the medium with the face along its motion: the same push
    flipped, _ = element_stresses(-n, v, [0.04], LAW, closed=False, inertia=1500.0)
    quasi_open, _ = element_stresses(-n, v, [0.04], LAW, closed=False)
    assert (flipped - quasi_open)[0] == pytest.approx([-3736.5, 6471.9], abs=0.2)


def test_nan_in_gives_nan_out_in_both_dimensions():
    for normals, law in (([[0.0, -1.0]], LAW), ([[0.0, 0.0, -1.0]], RFT3DLaw(1e6))):
        down = normals
        stresses, _ = element_stresses(normals, down, [np.nan], law, inertia=10.0)
        assert np.isnan(stresses[0, -1])


def test_cohesive_offset_comes_from_the_material_in_both_dimensions():
    # 300 Pa offset: 2D adds 300 Pa along the frictional stress of a face pushed down
    cohesive = dataclasses.replace(LAW, cohesive_offset=300.0)
    plain, _ = element_stresses([[0.0, -1.0]], [[0.0, -1.0]], [0.1], LAW)
    with_offset, _ = element_stresses([[0.0, -1.0]], [[0.0, -1.0]], [0.1], cohesive)
    assert with_offset[0, 1] - plain[0, 1] == pytest.approx(300.0, rel=1e-12)
    plain3, _ = element_stresses([[0.0, 0, -1.0]], [[0.0, 0, -1.0]], [0.1], LAW)
    offset3, _ = element_stresses([[0.0, 0, -1.0]], [[0.0, 0, -1.0]], [0.1], cohesive)
    assert offset3[0, 2] - plain3[0, 2] == pytest.approx(300.0, rel=1e-12)


def test_resultants_moment_is_ccw_in_2d_and_r_cross_f_in_3d():
    force, moment = resultants([[0.0, 2.0]], [0.5], [[3.0, 0.0]])
    assert force.tolist() == [0.0, 1.0] and float(moment) == 3.0
    force, moment = resultants([[0.0, 0.0, 2.0]], [0.5], [[3.0, 0.0, 0.0]], [1.0, 0.0, 0.0])
    # r = (2, 0, 0), F = (0, 0, 1): r x F = (0, -2, 0)
    assert force.tolist() == [0.0, 0.0, 1.0] and moment.tolist() == [0.0, -2.0, 0.0]
    with pytest.raises(ValueError, match="normals: expected a last axis of 2"):
        element_stresses([[1.0, 0.0, 0.0, 0.0]], [[1.0, 0.0, 0.0, 0.0]], [0.1], LAW)


# ---------------------------------------------------------------------------- ForceHistory


def test_force_history_from_the_core_is_read_only_and_the_constructor_copies():
    plate = td.geometry.plate(length=0.02, width=0.01)
    history = force_vs_depth(plate, LAW, intrusion_angle=np.pi / 2, depths=[0.01, 0.02])
    for name in ("depth", "force", "moment", "area", "leading", "screened"):
        assert not getattr(history, name).flags.writeable, name
    assert history.dimension == 2
    depths = np.array([0.01, 0.02])
    history = force_vs_depth(plate, LAW, intrusion_angle=np.pi / 2, depths=depths)
    depths[0] = 5.0  # the caller's array stays theirs
    assert history.depth.tolist() == [0.01, 0.02]
    force = np.zeros((2, 3))
    made = ForceHistory(np.zeros(2), force, np.zeros((2, 3)), np.zeros(2),
                        np.zeros(1, bool), np.zeros(1, bool))  # fmt: skip
    assert force.flags.writeable and made.force is not force and made.dimension == 3


# --------------------------------------------------------- force_vs_depth in 2D and 3D


U_POINTS = np.array([[0, 0], [3, 0], [3, 2], [2, 2], [2, 1], [1, 1], [1, 2], [0, 2]]) * CM


def test_extruded_u_moving_sideways_is_the_2d_force_times_the_width():
    # motion in the x-z plane: 3D (the 2D law through the Treers projection, exact for
    # v along the profile) equals 2D, with shadowing off and on (the inner wall of the
    # trailing arm is screened in both); per unit width the 2D force times the width
    width = 0.02
    profile = td.geometry.outline(U_POINTS, width=width, n_elements=40)
    unit = td.geometry.outline(U_POINTS, width=1.0, n_elements=40)
    prism = extrude(profile, n_width=3)
    depths = np.linspace(0.0, 0.04, 17)
    for angle in np.radians([0.0, 20.0, -35.0]):
        for sign in (1.0, -1.0):
            d2 = np.array([sign * np.cos(angle), -np.sin(angle)])
            for shadowing in (False, True):
                flat = force_vs_depth(profile, LAW, direction=d2, depths=depths,
                                      shadowing=shadowing)  # fmt: skip
                per_width = force_vs_depth(unit, LAW, direction=d2, depths=depths,
                                           shadowing=shadowing)  # fmt: skip
                solid = force_vs_depth(prism, LAW, direction=[d2[0], 0.0, d2[1]], depths=depths,
                                       shadowing=shadowing)  # fmt: skip
                scale = np.abs(flat.force).max()
                assert scale > 0.1
                np.testing.assert_allclose(solid.force[:, [0, 2]], flat.force, rtol=0,
                                           atol=1e-12 * scale)  # fmt: skip
                np.testing.assert_allclose(solid.force[:, 1], 0.0, atol=1e-12 * scale)
                np.testing.assert_allclose(per_width.force * width, flat.force, rtol=1e-12,
                                           atol=1e-14 * scale)  # fmt: skip
                assert (solid.area >= flat.area - 1e-15).all()  # the caps add their part
                sides = profile.count * 3
                np.testing.assert_array_equal(solid.screened[:sides],
                                              np.repeat(flat.screened, 3))  # fmt: skip
                assert not solid.screened[sides:].any()
    # moving sideways the trailing arm's inner wall is screened, and that matters
    on = force_vs_depth(prism, LAW, direction=[1.0, 0, 0], depths=[0.03])
    off = force_vs_depth(prism, LAW, direction=[1.0, 0, 0], depths=[0.03], shadowing=False)
    inner = np.isclose(prism.centres[:, 0], 0.01) & (prism.normals[:, 0] > 0.5)
    assert inner.sum() > 0 and on.screened[inner].all()
    assert abs(on.force[0, 0] - off.force[0, 0]) > 0.05 * abs(off.force[0, 0])


def test_a_convex_sphere_is_not_changed_by_shadowing():
    sphere = td.geometry.sphere(radius=0.03, n_around=24, n_rings=12)
    depths = np.linspace(0.0, 0.06, 13)
    for direction in ([0.0, 0.0, -1.0], [0.6, -0.3, -0.7], [1.0, 0.0, 0.0]):
        on = force_vs_depth(sphere, LAW, direction=direction, depths=depths)
        off = force_vs_depth(sphere, LAW, direction=direction, depths=depths, shadowing=False)
        assert not on.screened.any()
        np.testing.assert_array_equal(on.force, off.force)
        np.testing.assert_array_equal(on.moment, off.moment)


def test_3d_intrusion_angle_is_the_direction_cos_0_minus_sin():
    box = td.geometry.solid_box(length=0.04, width=0.03, height=0.02)
    depths = [0.01, 0.03]
    for angle in np.radians([90.0, 30.0, -20.0]):
        by_angle = force_vs_depth(box, LAW, intrusion_angle=angle, depths=depths)
        by_direction = force_vs_depth(
            box, LAW, direction=[np.cos(angle), 0.0, -np.sin(angle)], depths=depths
        )
        np.testing.assert_allclose(by_angle.force, by_direction.force, rtol=1e-12, atol=1e-12)


def test_3d_shadowing_needs_the_corners():
    sphere = td.geometry.sphere(radius=0.02, n_around=8, n_rings=4)
    bare = td.geometry.Elements(sphere.centres, sphere.normals, sphere.areas)
    with pytest.raises(ValueError, match="shadowing: a 3D body needs its corners"):
        force_vs_depth(bare, LAW, direction=[0, 0, -1], depths=[0.01])
    got = force_vs_depth(bare, LAW, direction=[0, 0, -1], depths=[0.01], shadowing=False)
    assert got.force[0, 2] > 0


def test_3d_batch_is_screened_body_by_body():
    u = extrude(td.geometry.outline(U_POINTS, width=0.02, n_elements=40), n_width=2)
    square = [[0, 0], [0.03, 0], [0.03, 0.02], [0, 0.02]]  # corners with p = 4, as the U
    box = extrude(td.geometry.outline(square, width=0.02, n_elements=8), n_width=2)
    batch = td.geometry.stack([u.padded(max(u.count, box.count)),
                               box.padded(max(u.count, box.count))])  # fmt: skip
    direction = np.array([0.8, 0.0, -0.6])
    depths = np.linspace(0.0, 0.03, 7)
    got = translation_forces(batch, LAW, direction, depths)
    for i, body in enumerate((u, box)):
        want = force_vs_depth(body, LAW, direction=direction, depths=depths)
        np.testing.assert_allclose(got.force[i], want.force, rtol=1e-12,
                                   atol=1e-12 * np.abs(want.force).max())  # fmt: skip
        np.testing.assert_array_equal(got.screened[i, : body.count], want.screened)
    assert got.screened[0].any()


def test_2d_translation_with_inertia_adds_the_push_of_each_leading_element():
    # a horizontal plate pushed down at 0.5 m/s: lambda rho v^2 A = 1560 * 0.25 * 3e-4 N more
    medium = dataclasses.replace(LAW, density=1300.0, inertia_coefficient=1.2)
    plate = td.geometry.plate(length=0.03, width=0.01)
    quasi = force_vs_depth(plate, medium, intrusion_angle=np.pi / 2, depths=[0.0, 0.02])
    dynamic = force_vs_depth(plate, medium, intrusion_angle=np.pi / 2, depths=[0.0, 0.02],
                             inertia=True, speed=0.5, return_stresses=True)  # fmt: skip
    extra = dynamic.force - quasi.force
    assert extra[0].tolist() == [0.0, 0.0]  # at depth 0 the plate is not under yet
    assert extra[1] == pytest.approx([0.0, 1560 * 0.25 * 3e-4], abs=1e-12)
    summed = np.einsum("kni,n->ki", dynamic.stresses, plate.areas)
    np.testing.assert_allclose(summed, dynamic.force, rtol=1e-12, atol=1e-12)


# ------------------------------------------------- the two 2D screening tests agree


def _bodies_2d():
    family = td.design.FootpadFamily(levels=(0.01, 0.02), columns=(0.02, 0.04))
    batch = family.elements(np.arange(family.size))
    rng = np.random.default_rng(9)
    zigzag = np.column_stack([np.arange(12) * CM, rng.uniform(0, 3, 12) * CM])
    return {
        "family": batch,
        "closed u": td.geometry.outline(U_POINTS, width=0.01, n_elements=40),
        "open u": td.geometry.polyline(
            np.array([[0, 3], [0, 0], [4, 0], [4, 3]]) * CM, width=0.01, n_elements=30
        ),
        "zigzag": td.geometry.polyline(zigzag, width=0.01, n_elements=60),
        "tilted plate": td.geometry.plate(length=0.05, width=0.01, attack_angle=0.5, n_elements=20),
    }


@pytest.mark.parametrize("name", sorted(_bodies_2d()))
def test_parallel_ray_screening_equals_the_general_ray_test(name):
    body = _bodies_2d()[name]
    if body.batch_shape == ():
        body = td.geometry.stack([body])
    angles = np.radians([0, 90, 180, 270, 20, 135, -60, -100, 200, 12.5, -28.6479])
    angles = np.concatenate([angles, [-0.5, np.pi - 0.5]])  # along the tilted plate
    screened_any = 0
    for angle in angles:
        d = np.array([np.cos(angle), np.sin(angle)])
        leading = np.broadcast_to(is_leading(body.normals, d, closed=body.closed),
                                  body.areas.shape)  # fmt: skip
        general = screened(body.centres, body.normals, body.lengths, d) & leading
        fast = screened_translation(body.centres, body.normals, body.lengths, d, leading,
                                    closed=body.closed)  # fmt: skip
        np.testing.assert_array_equal(fast, general)
        screened_any += int(general.sum())
    if name != "tilted plate":
        assert screened_any > 0  # not a vacuous check
    else:
        assert screened_any == 0  # along its own line: collinear elements never screen


def test_element_triangles_split_quads_and_follow_the_normals():
    prism = extrude(td.geometry.outline(U_POINTS, width=0.02, n_elements=40), n_width=2)
    triangles, owner = element_triangles(prism.corners, prism.normals, prism.areas)
    cross = np.cross(triangles[:, 1] - triangles[:, 0], triangles[:, 2] - triangles[:, 0])
    area = 0.5 * np.linalg.norm(cross, axis=1)
    np.testing.assert_allclose(np.bincount(owner, area), prism.areas, rtol=1e-12)
    assert (np.einsum("ij,ij->i", cross, prism.normals[owner]) >= 0).all()
    # the general 3D ray test on these triangles: the x-moving U screens its inner wall
    leading = prism.normals @ [1.0, 0, 0] > 1e-9
    shaded = screened_3d(prism.centres, triangles, owner, [1.0, 0, 0], leading)
    assert shaded[np.isclose(prism.centres[:, 0], 0.01) & leading].all()
