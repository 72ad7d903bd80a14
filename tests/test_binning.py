"""Translation at the physical limit: the binning core against its definition, the
3D translation path against the stepping simulation, the 2D path against the dense
depths x elements computation it replaced."""

from __future__ import annotations

import dataclasses
import tracemalloc

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import terradyn as td
from terradyn.binning import Submersion, binned_sums
from terradyn.forces import cohesive_depth, stress_per_depth
from terradyn.geometry.elements import Elements
from terradyn.geometry.mesh import from_triangles
from terradyn.kinematics import translation
from terradyn.laws import RFT3DLaw
from terradyn.laws.projection import ProjectedLaw
from terradyn.medium import InertiaWarning
from terradyn.shadowing import screened
from terradyn.stepping import simulate
from terradyn.translation import force_vs_depth, translation_forces

# ----------------------------------------------------------------------------- binning


def _definition(heights, depths, linear, steps, offset):
    """``sum_n w_n max(0, D - h_n) (+ offset when under)`` and ``sum_n a_n [D > h_n]``
    term by term."""
    under = depths[..., None, :] > heights[..., :, None]  # (..., n, k)
    lever = np.where(under, depths[..., None, :] - heights[..., :, None] + offset, 0.0)
    return (
        np.einsum("...nc,...nk->...kc", linear, lever),
        np.einsum("...nc,...nk->...kc", steps, under.astype(float)),
    )


def test_binned_sums_equal_the_definition():
    # unsorted depths, ties between depths, depths equal to heights (not under yet),
    # depths above the surface, an offset, padding (zero weights) and a padding-only row
    rng = np.random.default_rng(0)
    heights = rng.uniform(0.0, 0.03, (5, 11))
    heights[:, 3] = heights[:, 4]  # elements at the same height
    linear = rng.normal(size=(5, 11, 4))
    steps = rng.uniform(0.0, 2.0, (5, 11, 2))
    linear[:, -2:] = 0.0  # padding
    steps[:, -2:] = 0.0
    linear[4] = 0.0  # a body that is all padding
    steps[4] = 0.0
    depths = rng.uniform(-0.01, 0.05, 17)
    depths[5] = depths[9]  # a tie between depths
    depths[2] = heights[1, 2]  # a tie with an element: not under yet
    depths[7] = heights[0, 3]
    got_linear, got_steps = binned_sums(heights, depths, linear, steps, offset=0.002)
    want_linear, want_steps = _definition(heights, depths, linear, steps, 0.002)
    scale = np.abs(want_linear).max()
    assert scale > 0.1
    np.testing.assert_allclose(got_linear, want_linear, rtol=0, atol=1e-12 * scale)
    np.testing.assert_allclose(got_steps, want_steps, rtol=0, atol=1e-12 * np.abs(want_steps).max())
    assert np.all(got_linear[4] == 0.0) and np.all(got_steps[4] == 0.0)
    # the tie: element (1, 2) contributes nothing at depths[2] and its weight just after
    alone = np.zeros_like(linear[1:2])
    alone[0, 2] = 1.0
    single, _ = binned_sums(heights[1:2], depths, alone)
    assert single[0, 2, 0] == 0.0


def test_binned_sums_keep_batch_axes_and_any_column_count():
    rng = np.random.default_rng(1)
    heights = rng.uniform(0.0, 0.02, (2, 3, 6))
    linear = rng.normal(size=(2, 3, 6, 7))
    depths = np.linspace(0.03, 0.0, 5)  # descending
    got, steps = binned_sums(heights, depths, linear)
    want, _ = _definition(heights, depths, linear, np.zeros((2, 3, 6, 0)), 0.0)
    assert got.shape == (2, 3, 5, 7) and steps.shape == (2, 3, 5, 0)
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-12 * np.abs(want).max())


def test_submersion_force_and_area_helpers():
    heights = np.array([[0.0, 0.01, 0.02]])
    submersion = Submersion(heights, [0.015, 0.0, 0.05])
    force = submersion.force(np.array([[[1.0, 2.0], [3.0, 4.0], [5.0, 6.0]]]))
    # at 0.015: 1 * 0.015 + 3 * 0.005; at 0: nothing; at 0.05: 0.05 + 3 * 0.04 + 5 * 0.03
    np.testing.assert_allclose(force[0, :, 0], [0.03, 0.0, 0.32], rtol=1e-13)
    np.testing.assert_array_equal(submersion.area([[1.0, 2.0, 4.0]]), [[3.0, 0.0, 7.0]])
    with pytest.raises(ValueError, match=r"linear: expected shape \(1, 3, 'c'\), got \(1, 2, 2\)"):
        submersion.force(np.zeros((1, 2, 2)))


# ------------------------------------------------------------------------------- 3D

COHESIVE = td.Material(
    "cohesive-3d", RFT3DLaw(8e5), cohesive_offset=300.0, density=1500.0, inertia_coefficient=1.2
)
PROJECTED = ProjectedLaw(td.materials.get("li2013-generic"))


def _open_disk(radius=0.025, n_around=16):
    phi = np.linspace(0.0, 2 * np.pi, n_around, endpoint=False)
    vertices = np.vstack([[0.0, 0.0, 0.0], np.stack([radius * np.cos(phi),
                          radius * np.sin(phi), np.zeros(n_around)], -1)])  # fmt: skip
    j = np.arange(n_around)
    faces = np.stack([np.zeros(n_around, int), 1 + j, 1 + (j + 1) % n_around], -1)
    tilt = Rotation.from_euler("xy", [0.4, -0.3])
    return from_triangles(vertices, faces, closed=False).transformed(rotation=tilt)


BODIES = {
    "sphere": lambda: td.geometry.sphere(radius=0.03, n_around=24, n_rings=12),
    "tilted box": lambda: td.geometry.solid_box(length=0.04, width=0.03, height=0.02).transformed(
        rotation=Rotation.from_euler("xyz", [0.3, 0.5, 0.2])
    ),
    "open disk": _open_disk,
}


def _stepped(body, law, direction, depths, *, moment_point, inertia=False, speed=0.02):
    """The same translation by the stepping simulation (``return_stresses=True``
    makes a 3D translation step instead of taking the binned path): the lowest
    vertex starts on the surface and sinks by ``depths``."""
    start = (0.0, 0.0, -float(body.lowest_height()))
    motion = translation(
        direction=direction, distances=depths / -direction[2], start=start, speed=speed
    )
    return simulate(body, law, motion, moment_point=moment_point, inertia=inertia, shadowing=True,
                    return_stresses=True)  # fmt: skip


@pytest.mark.parametrize("name", sorted(BODIES))
@pytest.mark.parametrize("law", [COHESIVE, PROJECTED], ids=["rft3d-cohesion", "projected"])
def test_3d_translation_equals_the_stepping_simulation(name, law):
    body = BODIES[name]()
    direction = np.array([0.3, -0.2, -1.0]) / np.linalg.norm([0.3, -0.2, -1.0])
    depths = np.random.default_rng(2).uniform(0.0, 0.06, 40)  # unsorted, no ties
    point = [0.01, -0.005, 0.02]
    got = force_vs_depth(body, law, direction=direction, depths=depths, moment_point=point)
    want = _stepped(body, law, direction, depths, moment_point=point)
    np.testing.assert_allclose(want.depth, depths, rtol=0, atol=1e-15)  # same convention
    scale = np.abs(want.force).max()
    assert scale > 1.0
    np.testing.assert_allclose(got.force, want.force, rtol=0, atol=1e-12 * scale)
    np.testing.assert_allclose(
        got.moment, want.moment, rtol=0, atol=1e-12 * np.abs(want.moment).max()
    )
    np.testing.assert_allclose(got.area, want.area, rtol=0, atol=1e-12 * body.total_area)
    np.testing.assert_array_equal(got.leading, want.leading[0])
    np.testing.assert_array_equal(got.depth, depths)


@pytest.mark.parametrize("name", sorted(BODIES))
def test_3d_translation_with_inertia_is_a_step_per_leading_face(name):
    # dynamic RFT at constant speed: -lambda rho v^2 (n . d)^2 n on each submerged leading
    # face, depth-independent; the stepping simulation with inertia=True gives the same
    body = BODIES[name]()
    direction = np.array([-0.2, 0.1, -1.0]) / np.linalg.norm([-0.2, 0.1, -1.0])
    depths = np.random.default_rng(3).uniform(0.0, 0.05, 25)
    got = force_vs_depth(body, COHESIVE, direction=direction, depths=depths, inertia=True,
                            speed=0.8, moment_point=[0.0, 0.01, 0.0])  # fmt: skip
    want = _stepped(body, COHESIVE, direction, depths, moment_point=[0.0, 0.01, 0.0],
                    inertia=True, speed=0.8)  # fmt: skip
    quasi = force_vs_depth(body, COHESIVE, direction=direction, depths=depths)
    scale = np.abs(want.force).max()
    np.testing.assert_allclose(got.force, want.force, rtol=0, atol=1e-12 * scale)
    np.testing.assert_allclose(
        got.moment, want.moment, rtol=0, atol=1e-12 * np.abs(want.moment).max()
    )
    assert np.abs(got.force - quasi.force).max() > 1e-3 * scale  # the term is really there


def test_3d_batch_with_padding_equals_single_bodies():
    sphere = td.geometry.sphere(radius=0.02, n_around=12, n_rings=6)
    box = td.geometry.solid_box(length=0.03, width=0.02, height=0.01, divisions=(2, 2, 1))
    n = max(sphere.count, box.count)

    def padded(body):
        extra = n - body.count
        return (np.pad(body.centres, [(0, extra), (0, 0)], mode="edge"),
                np.pad(body.normals, [(0, extra), (0, 0)], mode="edge"),
                np.pad(body.areas, (0, extra)))  # fmt: skip

    parts = [padded(sphere), padded(box)]
    batch = Elements(*(np.stack(p) for p in zip(*parts, strict=True)))
    direction = np.array([0.0, 0.6, -0.8])
    depths = np.linspace(0.0, 0.04, 9)
    got = translation_forces(batch, PROJECTED, direction, depths, shadowing=False)  # no corners
    assert got.force.shape == (2, 9, 3) and got.leading.shape == (2, n)
    for i, body in enumerate((sphere, box)):
        alone = Elements(body.centres, body.normals, body.areas)  # lowest centroid, as batch
        want = translation_forces(alone, PROJECTED, direction, depths, shadowing=False)
        np.testing.assert_allclose(got.force[i], want.force, rtol=0,
                                   atol=1e-12 * np.abs(want.force).max())  # fmt: skip
        np.testing.assert_allclose(got.area[i], want.area, rtol=1e-14)


def test_3d_errors_name_the_argument():
    body = td.geometry.disk(diameter=0.05, n_around=8)
    law = RFT3DLaw(1e6)
    with pytest.raises(ValueError, match="speed: the inertial term needs the speed"):
        force_vs_depth(body, COHESIVE, direction=[0, 0, -1], depths=[0.01], inertia=True)
    with pytest.raises(ValueError, match=r"direction: expected a non-zero finite \(dx, dy, dz\)"):
        force_vs_depth(body, law, direction=[0, 0, 0], depths=[0.01])
    with pytest.raises(ValueError, match=r"direction: expected three finite numbers"):
        force_vs_depth(body, law, direction=[0, -1], depths=[0.01])
    with pytest.raises(ValueError, match=r"depths: non-finite values at indices \[1\]"):
        force_vs_depth(body, law, direction=[0, 0, -1], depths=[0.01, np.nan])
    with pytest.raises(ValueError, match="density: the inertial term needs"):
        force_vs_depth(body, law, direction=[0, 0, -1], depths=[0.01], inertia=True, speed=1)
    # one force_vs_depth for 2D and 3D: a 2D body wants a 2D law and a 2D direction
    plate = td.geometry.plate(length=0.02, width=0.01)
    with pytest.raises(TypeError, match=r"material: a 2D body needs a Material or 2D stress law"):
        force_vs_depth(plate, "sand", direction=[0, -1], depths=[0.01])
    with pytest.raises(ValueError, match=r"direction: expected two finite numbers \(dx, dz\)"):
        force_vs_depth(plate, LAW2D, direction=[0, 0, -1], depths=[0.01])
    with pytest.raises(TypeError, match=r"body: expected terradyn\.geometry\.Elements"):
        force_vs_depth("disk", law, direction=[0, 0, -1], depths=[0.01])
    with pytest.raises(ValueError, match="give exactly one of intrusion_angle"):
        force_vs_depth(body, law, direction=[0, 0, -1], intrusion_angle=1.0, depths=[0.01])
    with pytest.warns(InertiaWarning, match="Froude number"):
        force_vs_depth(body, law, direction=[0, 0, -1], depths=[0.01], speed=5.0)


def test_3d_memory_is_bounded():
    # 20480 faces x 4000 depths would be 650 MB as a dense float array
    body = td.geometry.sphere(radius=0.05, n_around=128, n_rings=81)
    assert body.count == 20480
    depths = np.linspace(0.0, 0.1, 4000)
    force_vs_depth(body, RFT3DLaw(1e6), direction=[0, 0, -1], depths=depths[:2])  # warm
    tracemalloc.start()
    force_vs_depth(body, RFT3DLaw(1e6), direction=[0, 0, -1], depths=depths)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert peak < 20e6, peak


# ------------------------------------------------------------------------------- 2D

LAW2D = td.materials.get("li2013-generic")
COHESIVE2D = dataclasses.replace(LAW2D, cohesive_offset=150.0)


def _dense_translation(body, law, direction, depths, *, shadowing, moment_point):
    """The dense (..., k, n) computation that force_vs_depth used before the binning,
    each segment carrying its submerged part (docs/model.md, "Depth of an element"):
    ends at depths lo <= hi crossing the surface give D_eff = hi^2 / (2 (hi - lo)) and
    f = hi / (hi - lo); wholly under, the centre's depth and 1."""
    velocities = np.broadcast_to(direction, body.centres.shape)
    per_depth, leading = stress_per_depth(body.normals, velocities, law, closed=body.closed)
    shaded = (
        screened(body.centres, body.normals, body.lengths, velocities) & leading
        if shadowing
        else np.zeros_like(leading)
    )
    weights = per_depth * (body.areas * ~shaded)[..., None]
    heights = body.centres[..., 1] - body.lowest_height()[..., None]
    immersion = depths[..., :, None] - heights[..., None, :]
    ends = body.corners[..., 1] - body.lowest_height()[..., None, None]  # (..., n, 2)
    end_depths = depths[..., :, None, None] - ends[..., None, :, :]  # (..., k, n, 2)
    lo, hi = end_depths.min(axis=-1), end_depths.max(axis=-1)
    crossing = (lo <= 0) & (hi > 0)
    span = np.where(crossing, hi - lo, 1.0)
    fraction = np.where(lo > 0, 1.0, np.where(crossing, hi / span, 0.0))
    effective = np.where(lo > 0, immersion, np.where(crossing, hi * hi / (2 * span), 0.0))
    element_depth = effective + cohesive_depth(law) * fraction
    force = element_depth @ weights
    r = body.centres - np.asarray(moment_point, dtype=float)
    lever = r[..., 0] * weights[..., 1] - r[..., 1] * weights[..., 0]
    moment = np.einsum("...kn,...n->...k", element_depth, lever)
    area = (fraction @ body.areas[..., None])[..., 0]
    return force, moment, area


BODIES2D = {
    "wedge": lambda: td.geometry.wedge(length=0.06, height=0.03, width=0.01, n_elements=30),
    "arc": lambda: td.geometry.arc(radius=0.05, start_angle=np.radians(200),
                                   end_angle=np.radians(340), width=0.01, n_elements=40),
    "cylinder": lambda: td.geometry.cylinder(radius=0.02, width=0.01, n_elements=48),
}  # fmt: skip


@pytest.mark.parametrize("name", sorted(BODIES2D))
@pytest.mark.parametrize("law", [LAW2D, COHESIVE2D], ids=["plain", "cohesion"])
@pytest.mark.parametrize("shadowing", [False, True])
def test_2d_translation_equals_the_dense_computation(name, law, shadowing):
    body = BODIES2D[name]()
    direction = td.kinematics.direction_from_intrusion_angle(np.radians(55))
    depths = np.concatenate([np.random.default_rng(4).uniform(-0.01, 0.06, 30), [0.0]])
    point = (0.01, 0.02)
    got = td.force_vs_depth(body, law, direction=direction, depths=depths, shadowing=shadowing,
                            moment_point=point)  # fmt: skip
    force, moment, area = _dense_translation(body, law, direction, depths, shadowing=shadowing,
                                             moment_point=point)  # fmt: skip
    scale = np.abs(force).max()
    assert scale > 0.1
    np.testing.assert_allclose(got.force, force, rtol=0, atol=1e-12 * scale)
    np.testing.assert_allclose(got.moment, moment, rtol=0, atol=1e-12 * np.abs(moment).max())
    np.testing.assert_allclose(got.area, area, rtol=0, atol=1e-15)
    stressed = td.force_vs_depth(
        body,
        law,
        direction=direction,
        depths=depths,
        shadowing=shadowing,
        moment_point=point,
        return_stresses=True,
    )
    np.testing.assert_array_equal(stressed.force, got.force)
    summed = np.einsum("kni,n->ki", stressed.stresses, body.areas)
    np.testing.assert_allclose(summed, force, rtol=0, atol=1e-12 * scale)


def test_2d_batch_equals_the_dense_computation():
    family = td.design.FootpadFamily(levels=(0.01, 0.02), columns=(0.02, 0.04))
    body = family.elements(np.arange(family.size))
    direction = td.kinematics.direction_from_intrusion_angle(np.radians(30))
    depths = np.linspace(0.05, 0.0, 21)
    got = translation_forces(body, COHESIVE2D, direction, depths)
    force, moment, area = _dense_translation(body, COHESIVE2D, direction, depths, shadowing=True,
                                             moment_point=(0.0, 0.0))  # fmt: skip
    np.testing.assert_allclose(got.force, force, rtol=0, atol=1e-12 * np.abs(force).max())
    np.testing.assert_allclose(got.moment, moment, rtol=0, atol=1e-12 * np.abs(moment).max())
    np.testing.assert_allclose(got.area, area, rtol=0, atol=1e-15)


def test_2d_memory_is_bounded():
    # 4096 elements x 8000 depths would be 260 MB per dense float array
    body = td.geometry.cylinder(radius=0.05, width=0.01, n_elements=4096)
    depths = np.linspace(0.0, 0.1, 8000)
    td.force_vs_depth(body, LAW2D, intrusion_angle=1.0, depths=depths[:2], shadowing=False)  # warm
    tracemalloc.start()
    td.force_vs_depth(body, LAW2D, intrusion_angle=1.0, depths=depths, shadowing=False)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert peak < 10e6, peak
