"""Elements that cross the free surface carry their submerged part (issue 10).

Hand derivations are written next to each expected value; the law's own stress per
depth of a face (pinned by the law tests) is the only value taken from the code.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import terradyn as td
from terradyn.clipping import effective_depths, segment_clip, triangle_clip
from terradyn.evaluator import Evaluator
from terradyn.forces import element_stresses, stress_per_depth
from terradyn.laws import RFT3DLaw

LAW2D = td.materials.get("li2013-generic")
DOWN2 = np.array([0.0, -1.0])
DOWN3 = np.array([0.0, 0.0, -1.0])


def _triangle_profile():
    # a closed triangle: apex (0, 0) at the bottom, top side at z = h = 1.5 cm, 1 cm wide,
    # one element per side (the closed form is per element; the default sampling of user
    # shapes would cut the sides finer, with the same force)
    return td.geometry.outline([[0.0, 0.0], [0.01, 0.015], [-0.01, 0.015]], width=0.01,
                               element_size=np.inf)  # fmt: skip


def test_triangle_profile_pushed_down_is_quadratic_then_linear():
    body = _triangle_profile()
    h, w = 0.015, 0.01
    length = np.hypot(0.01, 0.015)
    per_depth, _ = stress_per_depth(body.normals, np.broadcast_to(DOWN2, (3, 2)), LAW2D)
    k_z = per_depth[0, 1] + per_depth[2, 1]  # the two sloping sides (the top trails)
    assert k_z > 0 and per_depth[1, 1] == 0
    depths = np.array([0.002, 0.005, 0.0075, 0.01, 0.015, 0.02, 0.03])
    history = td.force_vs_depth(body, LAW2D, intrusion_angle=np.pi / 2, depths=depths)
    # a side from the apex (depth D) to the top corner (depth D - h) is wet over the
    # fraction f = D / h for D <= h, over which the depth falls linearly from D to 0:
    # integral of the depth over the wet part = (w L f) (D / 2) = w L D^2 / (2 h);
    # once wholly under, its centre (at height h / 2) is at depth D - h / 2
    expected = np.where(depths <= h, k_z * w * length * depths**2 / (2 * h),
                        k_z * w * length * (depths - h / 2))  # fmt: skip
    np.testing.assert_allclose(history.force[:, 1], expected, rtol=1e-12)
    assert history.force[0, 1] > 0  # the old centre rule gave 0 until 0.75 cm
    # the default sampling (finer elements, the same triangle) gives the same curve
    sampled = td.geometry.outline([[0.0, 0.0], [0.01, 0.015], [-0.01, 0.015]], width=0.01)
    assert sampled.count > 3
    fine = td.force_vs_depth(sampled, LAW2D, intrusion_angle=np.pi / 2, depths=depths)
    np.testing.assert_allclose(fine.force[:, 1], expected, rtol=1e-12)
    # the submerged area: 2 w L D / h, then the top side too at D > h
    area = np.where(depths <= h, 2 * w * length * depths / h, 2 * w * length + 2 * 0.01 * w)
    np.testing.assert_allclose(history.area, area, rtol=1e-12)


def test_tilted_square_plate_3d():
    # a square open plate of side a tilted by theta about y: its depth falls linearly along
    # the plate, d(x') = D - x' sin(theta), x' in [0, a]; the integral of max(0, d) over it
    # is a * D^2 / (2 sin theta) for D <= a sin theta, then a^2 (D - a sin(theta) / 2)
    a, theta = 0.02, 0.4
    plate = td.geometry.extrude(td.geometry.plate(length=a, width=a))
    assert plate.corners.shape[-2] == 4
    tilt = Rotation.from_euler("y", theta).as_matrix()
    body = plate.transformed(rotation=tilt)
    law = RFT3DLaw(1.0e6)
    normal = body.normals[0] if body.normals[0] @ DOWN3 > 0 else -body.normals[0]
    per_depth = law.stress_per_depth(normal, DOWN3)
    rise = a * np.sin(theta)
    depths = np.array([0.1, 0.3, 0.6, 0.9, 1.0, 1.4]) * rise
    integral = np.where(depths <= rise, a * depths**2 / (2 * np.sin(theta)),
                        a * a * (depths - rise / 2))  # fmt: skip
    expected = integral[:, None] * per_depth
    history = td.force_vs_depth(body, law, direction=DOWN3, depths=depths, shadowing=False)
    scale = abs(expected).max()
    np.testing.assert_allclose(history.force, expected, rtol=1e-12, atol=1e-12 * scale)
    # the stepped path (the evaluator's kernel, any pose) gives the same
    evaluator = Evaluator(body, law)
    lowest = body.lowest_height()
    for depth, force in zip(depths, expected, strict=True):
        got, _ = evaluator.evaluate([0, 0, -depth - lowest], np.eye(3), DOWN3 * 0.01, np.zeros(3))
        np.testing.assert_allclose(got, force, rtol=1e-12, atol=1e-12 * abs(expected).max())


def test_closed_forms_by_hand():
    # segment, ends at -1 and 3: wet fraction 3/4, mean depth over it 3/2 -> D_eff 9/8
    assert segment_clip(-1.0, 3.0) == pytest.approx((9 / 8, 3 / 4), rel=1e-15)
    # triangle, one corner wet (-1, -1, 2): the wet triangle is similar with ratio 2/3 on
    # both edges: f = 4/9, its mean depth 2/3 -> D_eff = 8/27
    assert triangle_clip(2.0, -1.0, -1.0) == pytest.approx((8 / 27, 4 / 9), rel=1e-15)
    # two wet (-1, 2, 2): the dry triangle at corner 1 has f_dry = 1/9 and mean (-)depth 1/3:
    # D_eff = mean (1) + 1/27
    assert triangle_clip(2.0, -1.0, 2.0) == pytest.approx((1 + 1 / 27, 8 / 9), rel=1e-15)
    # wholly under: the centre's depth (not the corners' mean); dry: zeros
    eff, f = effective_depths([0.5, -0.5], [[0.1, 0.2, 0.3], [-0.1, -0.2, -0.3]])
    assert eff.tolist() == [0.5, 0.0] and f.tolist() == [1.0, 0.0]
    # NaN stays NaN
    eff, f = effective_depths([np.nan, 0.1], [[np.nan, 0.1], [0.2, np.nan]])
    assert np.isnan(eff).all() and np.isnan(f).all()
    stresses, _ = element_stresses([[0.0, -1.0]], [DOWN2], [np.nan], LAW2D, fractions=[np.nan])
    assert np.isnan(stresses).all()


def test_cohesion_acts_on_the_submerged_part_only():
    # a flat plate tilted by 30 deg pushed down: the offset adds c * (wet area) times the
    # stress per depth, with wet area = A D / (L sin 30) while crossing
    length, w = 0.02, 0.01
    plate = td.geometry.polyline([[0.0, 0.0], [length * np.cos(0.5), length * np.sin(0.5)]],
                                 width=w)  # fmt: skip
    cohesive = dataclasses.replace(LAW2D, cohesive_offset=200.0)
    c = 200.0 / LAW2D.alpha(0.0, np.pi / 2)[1]
    depths = np.array([0.2, 0.5, 0.9, 1.3]) * length * np.sin(0.5)
    plain = td.force_vs_depth(plate, LAW2D, intrusion_angle=np.pi / 2, depths=depths)
    with_c = td.force_vs_depth(plate, cohesive, intrusion_angle=np.pi / 2, depths=depths)
    per_depth, _ = stress_per_depth(plate.normals, np.broadcast_to(DOWN2, (1, 2)), LAW2D,
                                    closed=False)  # fmt: skip
    fraction = np.minimum(1.0, depths / (length * np.sin(0.5)))
    expected = c * (length * w * fraction)[:, None] * per_depth[0]
    np.testing.assert_allclose(with_c.force - plain.force, expected, rtol=1e-10)


def test_sphere_converges_and_has_no_jumps():
    law = td.Material("cohesive-rft", RFT3DLaw(1.0e6), cohesive_offset=500.0)
    forces = []
    for rings in (8, 16, 32, 64):
        body = td.geometry.sphere(radius=0.05, n_around=2 * rings, n_rings=rings)
        h = td.force_vs_depth(body, law, direction=DOWN3, depths=[0.004], shadowing=False)
        forces.append(h.force[0, 2])
    changes = np.abs(np.diff(forces))
    assert changes[2] < changes[0] / 4  # converges with refinement
    body = td.geometry.sphere(radius=0.05, n_around=24, n_rings=12)
    depths = np.linspace(0.0, 0.05, 2001)
    h = td.force_vs_depth(body, law, direction=DOWN3, depths=depths, shadowing=False)
    for curve in (h.force[:, 2], h.area):
        jumps = np.abs(np.diff(curve))
        slope = np.abs(curve[10:] - curve[:-10]).max() / 10  # the curve's slope x step
        assert jumps.max() <= 1.5 * slope


@pytest.mark.parametrize("dimension", [2, 3])
def test_binned_equals_stepped_and_padding_changes_nothing(dimension):
    if dimension == 2:
        body = td.geometry.wedge(length=0.04, height=0.02, width=0.01, n_elements=9)
        material = dataclasses.replace(LAW2D, cohesive_offset=150.0)
        direction = np.array([np.cos(1.0), -np.sin(1.0)])
    else:
        body = td.geometry.cone(radius=0.03, height=0.04, n_around=10, n_height=3)
        body = body.transformed(rotation=Rotation.from_euler("x", 0.3).as_matrix())
        material = td.Material("cohesive-rft", RFT3DLaw(1.0e6), cohesive_offset=300.0)
        direction = np.array([0.3, 0.1, -1.0]) / np.linalg.norm([0.3, 0.1, -1.0])
    depths = np.linspace(0.0, 0.03, 23)
    binned = td.force_vs_depth(body, material, direction=direction, depths=depths,
                               shadowing=False)  # fmt: skip
    evaluator = Evaluator(body, material)
    lowest = float(body.lowest_height())
    start = np.zeros(dimension)
    start[-1] = -lowest
    scale = np.abs(binned.force).max()
    for depth, force in zip(depths, binned.force, strict=True):
        position = start + direction * depth / -direction[-1]
        if dimension == 2:
            got, _ = evaluator.evaluate(position, 0.0, direction * 0.01, 0.0)
        else:
            got, _ = evaluator.evaluate(position, np.eye(3), direction * 0.01, np.zeros(3))
        np.testing.assert_allclose(got, force, rtol=0, atol=1e-12 * scale)
    padded = td.force_vs_depth(body.padded(body.count + 5), material, direction=direction,
                               depths=depths, shadowing=False)  # fmt: skip
    np.testing.assert_allclose(padded.force, binned.force, rtol=0, atol=1e-15 * scale)
    np.testing.assert_allclose(padded.area, binned.area, rtol=0, atol=1e-18)
