"""The vectorised core equals a plain per-element Python loop (issue 2 item 8).

The loop (tests/_core_reference.py) is written from the formulas of
literature.md section 2 with scalar ``math`` and never calls terradyn.  The
tolerance is 1e-12 relative to the largest force (moment) magnitude of each
run: both compute the same sums in a different order.
"""

import math

import numpy as np
import pytest

import terradyn as td
from _core_reference import elements_from_vertices, loop_forces
from terradyn.kinematics import Motion
from terradyn.translation import translation_forces
from test_core_laws import GENERIC, POPPY_LP

CM = 0.01
WIDTH = 0.012


def _star(count, seed):
    """A star-shaped (hence simple) counter-clockwise polygon, concave in places [m]."""
    rng = np.random.default_rng(seed)
    angles = np.sort(rng.uniform(0, 2 * np.pi, count))
    radii = rng.uniform(1.0, 3.0, count) * CM
    return np.stack([radii * np.cos(angles), radii * np.sin(angles)], -1)


SHAPES = {
    "star": (_star(14, 1), True),
    "u-outline": (
        np.array([[0, 0], [5, 0], [5, 3], [4, 3], [4, 1], [1, 1], [1, 3], [0, 3]]) * CM,
        True,
    ),
    "w-polyline": (np.array([[0, 3], [1, 0], [2, 2], [3, 0], [4, 3]]) * CM, False),
    "wavy-polyline": (
        np.stack([np.linspace(0, 0.06, 13), 0.01 * np.sin(np.linspace(0, 7, 13))], -1),
        False,
    ),
    # right to left: stored normals point up, away from a downward motion
    "w-polyline-reversed": (np.array([[4, 3], [3, 0], [2, 2], [1, 0], [0, 3]]) * CM, False),
}
LAWS = {
    "generic": (
        lambda: td.materials.get("li2013-generic"),
        {k: v * 1e6 for k, v in GENERIC.items()},
    ),
    "poppy-lp": (lambda: td.materials.get("poppy-lp"), {k: v * 1e6 for k, v in POPPY_LP.items()}),
}
#: an arbitrary full-series law: terms beyond the generic nine (A[0,1], B[1,0], D[0,1], ...)
FULL_LAW = {name: 1e5 * (1 + 0.37 * i) * (-1) ** i for i, name in enumerate(td.laws.FULL_TERMS)}
LAWS["full"] = (lambda: td.laws.FourierLaw.from_mapping(FULL_LAW), FULL_LAW)


def _body(vertices, closed):
    if closed:
        return td.geometry.outline(vertices, width=WIDTH, element_size=np.inf)
    return td.geometry.polyline(vertices, width=WIDTH, element_size=np.inf)


def _segments(vertices, closed):
    count = len(vertices) if closed else len(vertices) - 1
    return [(tuple(vertices[i]), tuple(vertices[(i + 1) % len(vertices)])) for i in range(count)]


def _assert_close(actual, expected):
    expected = np.asarray(expected)
    scale = max(float(np.abs(expected).max()), 1e-300)
    np.testing.assert_allclose(actual, expected, rtol=1e-12, atol=1e-12 * scale)


@pytest.mark.parametrize("law_name", sorted(LAWS))
@pytest.mark.parametrize("shape", sorted(SHAPES))
def test_force_vs_depth_equals_loop(shape, law_name):
    vertices, closed = SHAPES[shape]
    make_law, coefficients = LAWS[law_name]
    law = make_law()
    body = _body(vertices, closed)
    # the builder keeps counter-clockwise input as given: same elements as the loop's
    mine = elements_from_vertices(vertices.tolist(), closed=closed)
    np.testing.assert_allclose(body.centres, [c for c, _, _ in mine], rtol=0, atol=1e-15)
    np.testing.assert_allclose(body.normals, [n for _, n, _ in mine], rtol=0, atol=1e-15)
    z_low = float(vertices[:, 1].min())
    segments = _segments(vertices.tolist(), closed)
    depths = np.linspace(0.0, 0.07, 8)
    for gamma_deg, sign in [(90.0, 1.0), (45.0, 1.0), (10.0, -1.0), (0.0, 1.0), (-30.0, -1.0)]:
        g = math.radians(gamma_deg)
        direction = (sign * math.cos(g), -math.sin(g))
        if gamma_deg == 90.0:
            direction = (0.0, -1.0)
        for shadowing in (True, False):
            hist = td.force_vs_depth(
                body, law, direction=direction, depths=depths, shadowing=shadowing
            )
            forces, moments = [], []
            for depth in depths:
                element_depths = [depth - (c[1] - z_low) for c, _, _ in mine]
                f, m = loop_forces(
                    segments,
                    [direction] * len(segments),
                    element_depths,
                    WIDTH,
                    coefficients,
                    closed=closed,
                    shadowing=shadowing,
                    surface=z_low + depth,  # each segment carries its submerged part
                )
                forces.append(f)
                moments.append(m)
            _assert_close(hist.force, forces)
            _assert_close(hist.moment, moments)


@pytest.mark.parametrize("shape", sorted(SHAPES))
def test_simulate_with_rotation_equals_loop(shape):
    # rigid motion with rotation: element velocity = v + omega x r = v + omega (-r_z, r_x)
    vertices, closed = SHAPES[shape]
    body = _body(vertices, closed)
    law = td.materials.get("li2013-generic")
    coefficients = {k: v * 1e6 for k, v in GENERIC.items()}
    k = 9
    t = np.linspace(0.0, 1.0, k)
    positions = np.stack([0.01 * t, -0.01 - 0.05 * t], -1)
    angles = 0.6 * t - 0.2
    velocities = np.stack([0.01 + 0.02 * np.cos(3 * t), -0.05 + 0.01 * t], -1)
    omegas = 0.8 * np.sin(4 * t) - 0.3
    motion = Motion(positions, angles, velocities, omegas)
    for shadowing in (True, False):
        hist = td.simulate(body, law, motion, shadowing=shadowing, surface=0.004)
        forces, moments = [], []
        for step in range(k):
            c, s = math.cos(angles[step]), math.sin(angles[step])
            px, pz = positions[step]

            def place(point, c=c, s=s, px=px, pz=pz):
                x, z = point
                return (px + c * x - s * z, pz + s * x + c * z)

            segments = [(place(a), place(b)) for a, b in _segments(vertices.tolist(), closed)]
            centres = [((a[0] + b[0]) / 2, (a[1] + b[1]) / 2) for a, b in segments]
            offsets = [(x - px, z - pz) for x, z in centres]
            element_velocities = [
                (velocities[step][0] - omegas[step] * rz, velocities[step][1] + omegas[step] * rx)
                for rx, rz in offsets
            ]
            element_depths = [0.004 - z for _, z in centres]
            f, m = loop_forces(
                segments,
                element_velocities,
                element_depths,
                WIDTH,
                coefficients,
                closed=closed,
                shadowing=shadowing,
                moment_origin=(px, pz),
                surface=0.004,  # each segment carries its submerged part
            )
            forces.append(f)
            moments.append(m)
        _assert_close(hist.force, forces)
        _assert_close(hist.moment, moments)
        assert np.abs(np.asarray(forces)).max() > 0  # the run is not trivially zero


def test_batched_translation_forces_equal_single_bodies():
    # geometry.stack pads with zero-length elements; the batched core gives each body's force
    law = td.materials.get("poppy-cp")
    bodies = [_body(*SHAPES[name]) for name in ("star", "u-outline")]
    bodies.append(td.geometry.outline(_star(5, 3), width=WIDTH, element_size=np.inf))
    batch = td.geometry.stack(bodies)
    direction = td.kinematics.direction_from_intrusion_angle(math.radians(35.0))
    depths = np.linspace(0.0, 0.06, 7)
    batched = translation_forces(batch, law, direction, depths)
    for index, body in enumerate(bodies):
        single = td.force_vs_depth(body, law, direction=direction, depths=depths)
        _assert_close(batched.force[index], single.force)
        _assert_close(batched.moment[index], single.moment)
        np.testing.assert_allclose(batched.area[index], single.area, rtol=1e-12)
