"""Geometry builders: elements, orientation, resampling, splines, primitives,
and every user-facing error message (issue 2 item 3)."""

import math

import numpy as np
import pytest

import terradyn as td
from terradyn.geometry import Elements

G = td.geometry
CM = 0.01
SQUARE_CW = [[0.0, 0.0], [0.0, 1.0], [1.0, 1.0], [1.0, 0.0]]


def _flux(body):
    """Divergence theorem: sum(c . n L) = 2 x enclosed area for outward normals [m^2]."""
    return float(np.sum(np.sum(body.centres * body.normals, axis=-1) * body.lengths))


# ----------------------------------------------------------------------------- elements


def test_polyline_elements_by_hand():
    # points (0,0) -> (3,0) -> (3,4) cm: lengths 3 and 4 cm, centres at the midpoints,
    # normals to the right of travel: (0,-1) then (1,0); area = length x width
    body = G.polyline(np.array([[0, 0], [3, 0], [3, 4]]) * CM, width=0.02, element_size=np.inf)
    np.testing.assert_allclose(body.lengths, [0.03, 0.04], rtol=1e-15)
    np.testing.assert_allclose(body.centres, [[0.015, 0.0], [0.03, 0.02]], rtol=1e-15)
    np.testing.assert_allclose(body.normals, [[0.0, -1.0], [1.0, 0.0]], atol=1e-15)
    np.testing.assert_allclose(body.areas, [6e-4, 8e-4], rtol=1e-15)
    assert not body.closed and body.count == 2 and body.batch_shape == ()
    start, end = body.endpoints()
    np.testing.assert_allclose(start, [[0.0, 0.0], [0.03, 0.0]], atol=1e-15)
    np.testing.assert_allclose(end, [[0.03, 0.0], [0.03, 0.04]], atol=1e-15)
    assert body.lowest_height() == 0.0


def test_elements_are_read_only_and_inputs_untouched():
    points = np.array(SQUARE_CW)
    copy = points.copy()
    body = G.outline(points, width=1.0)
    np.testing.assert_array_equal(points, copy)  # the clockwise input is not reversed in place
    with pytest.raises(ValueError, match="read-only"):
        body.centres[0, 0] = 5.0


@pytest.mark.parametrize("clockwise", [True, False])
def test_outline_orientation_normals_outward(clockwise):
    # a 3-4-5 right triangle, area 6 cm^2, either orientation in: counter-clockwise out,
    # normals outward (flux = 2 x area > 0), first point kept first
    points = np.array([[0, 0], [4, 0], [0, 3]]) * CM
    if clockwise:
        points = points[::-1].copy()
    body = G.outline(points, width=0.01)
    assert _flux(body) == pytest.approx(2 * 6e-4, rel=1e-12)
    assert body.closed
    start, _ = body.endpoints()
    np.testing.assert_allclose(start[0], points[0], atol=1e-15)
    # each normal points away from the centroid (convex body)
    centroid = np.array([4, 3]) * CM / 3
    assert np.all(np.sum((body.centres - centroid) * body.normals, axis=-1) > 0)


def test_outline_square_clockwise_example():
    # the docstring example: clockwise square in, the first element is the bottom edge
    body = G.outline(SQUARE_CW, width=1.0)
    np.testing.assert_allclose(body.normals[0], [0.0, -1.0], atol=1e-15)
    assert _flux(body) == pytest.approx(2.0, rel=1e-12)


def test_closing_point_repeat_accepted():
    body = G.outline([*SQUARE_CW, SQUARE_CW[0]], width=1.0, element_size=np.inf)
    assert body.count == 4


def test_transformed_rotates_normals_and_centres():
    # the box turned by 90 deg counter-clockwise: its bottom normal (0,-1) becomes (1,0)
    box = G.box(length=0.04, height=0.02, width=0.01, n_elements=6)
    turned = box.transformed(angle=math.pi / 2, translation=(1.0, 2.0))
    bottom = np.isclose(box.normals[:, 1], -1.0)
    np.testing.assert_allclose(turned.normals[bottom], [[1.0, 0.0]] * bottom.sum(), atol=1e-15)
    np.testing.assert_allclose(turned.centres[bottom][:, 0], 1.0, atol=1e-15)
    np.testing.assert_allclose(turned.lengths, box.lengths)


def test_padded_and_stack():
    plate = G.plate(length=0.02, width=0.01, n_elements=3)
    padded = plate.padded(5)
    np.testing.assert_array_equal(padded.lengths, [*plate.lengths, 0.0, 0.0])
    assert padded.lowest_height() == plate.lowest_height()
    other = G.plate(length=0.03, width=0.01, n_elements=5)
    batch = G.stack([plate, other])
    assert batch.batch_shape == (2,) and batch.count == 5
    np.testing.assert_allclose(batch.areas.sum(axis=-1), [2e-4, 3e-4], rtol=1e-12)


# -------------------------------------------------------------------------- resampling


def test_resampling_a_polygon_keeps_corners_and_shares_counts():
    # rectangle 4 x 2 cm (perimeter 12 cm) into 12 elements: 4 per long side, 2 per short side,
    # all 1 cm long; the corners stay vertices
    points = np.array([[0, 0], [4, 0], [4, 2], [0, 2]]) * CM
    body = G.outline(points, width=0.01, n_elements=12)
    assert body.count == 12
    np.testing.assert_allclose(body.lengths, 0.01, rtol=1e-12)
    start, _ = body.endpoints()
    for corner in points:
        assert np.min(np.hypot(*(start - corner).T)) < 1e-15
    # 10 elements: shares 10 * (4, 2, 4, 2) / 12 -> total length still the perimeter
    ten = G.outline(points, width=0.01, n_elements=10)
    assert ten.count == 10 and ten.lengths.sum() == pytest.approx(0.12, rel=1e-12)


def test_resampling_open_polyline_to_n_elements():
    body = G.polyline([[0.0, 0.0], [0.03, 0.0]], width=0.01, n_elements=6)
    np.testing.assert_allclose(body.lengths, 0.005, rtol=1e-12)
    np.testing.assert_allclose(body.centres[:, 0], 0.0025 + 0.005 * np.arange(6), atol=1e-15)


def test_resampling_dense_curve_equal_arcs():
    # 400-point circle of radius 2 cm resampled to 20 elements: equal chords
    # 2 r sin(pi/20) = 0.0062573 m, all vertices on the circle
    angles = np.linspace(0, 2 * np.pi, 400, endpoint=False)
    circle = 0.02 * np.stack([np.cos(angles), np.sin(angles)], -1)
    body = G.outline(circle, width=0.01, n_elements=20)
    assert body.count == 20
    np.testing.assert_allclose(body.lengths, 2 * 0.02 * math.sin(math.pi / 20), rtol=1e-4)


# ------------------------------------------------------------------------------ spline


def test_spline_through_collinear_points_is_straight():
    body = G.spline([[0.0, 0.0], [0.01, 0.005], [0.03, 0.015]], width=0.01, n_elements=8)
    tangent = np.array([2.0, 1.0]) / math.sqrt(5)
    np.testing.assert_allclose(np.abs(body.normals @ tangent), 0.0, atol=1e-9)
    assert body.lengths.sum() == pytest.approx(math.hypot(0.03, 0.015), rel=1e-9)
    np.testing.assert_allclose(body.lengths, body.lengths.mean(), rtol=1e-6)


def test_closed_spline_through_circle_points():
    # 12 control points on a circle of radius 2 cm: the periodic cubic is close to the circle;
    # perimeter 2 pi r = 0.1256637 m within 1e-3; the 48 equal chords enclose about the
    # inscribed 48-gon's area 24 r^2 sin(2 pi / 48) = 3.1326 r^2 (flux), within 1e-3
    angles = np.linspace(0, 2 * np.pi, 12, endpoint=False)
    points = 0.02 * np.stack([np.cos(angles), np.sin(angles)], -1)
    body = G.spline(points, width=0.01, closed=True, n_elements=48)
    assert body.count == 48 and body.closed
    assert body.lengths.sum() == pytest.approx(2 * math.pi * 0.02, rel=1e-3)
    assert _flux(body) / 2 == pytest.approx(24 * 0.02**2 * math.sin(math.pi / 24), rel=1e-3)
    # chord midpoints of a 48-gon inscribed in the circle sit at r cos(pi / 48)
    radii = np.hypot(*body.centres.T)
    np.testing.assert_allclose(radii, 0.02 * math.cos(math.pi / 48), rtol=5e-4)


def test_pchip_spline_does_not_overshoot():
    # monotone data: shape-preserving interpolant stays within [0, 1] cm in z
    points = np.array([[0, 0], [1, 0], [2, 1], [3, 1]]) * CM
    body = G.spline(points, width=0.01, method="pchip", n_elements=30)
    start, end = body.endpoints()
    z = np.concatenate([start[:, 1], end[:, 1]])
    assert z.min() >= -1e-12 and z.max() <= 0.01 + 1e-12


# -------------------------------------------------------------------------- primitives


def test_plate_primitive():
    b = math.radians(30)
    plate = G.plate(length=0.025, width=0.038, attack_angle=b, n_elements=5)
    assert plate.count == 5 and not plate.closed
    assert plate.areas.sum() == pytest.approx(0.025 * 0.038, rel=1e-12)
    np.testing.assert_allclose(plate.normals @ [math.cos(b), math.sin(b)], 0.0, atol=1e-15)
    assert plate.lowest_height() == pytest.approx(-0.0125 * math.sin(b), rel=1e-12)
    np.testing.assert_allclose(plate.centres.mean(axis=0), [0.0, 0.0], atol=1e-15)


def test_wedge_box_cylinder_arc_curved_plate():
    # wedge: top 4 cm, apex 3 cm below: perimeter 4 + 2 sqrt(2^2 + 3^2) cm; apex is lowest
    wedge = G.wedge(length=0.04, height=0.03, width=0.01)
    assert wedge.lengths.sum() == pytest.approx(0.04 + 2 * math.hypot(0.02, 0.03), rel=1e-12)
    assert wedge.lowest_height() == pytest.approx(-0.03, abs=1e-15)
    assert _flux(wedge) / 2 == pytest.approx(0.5 * 0.04 * 0.03, rel=1e-12)
    # box: perimeter 2 (4 + 2) cm, bottom at z = 0, area 8 cm^2
    box = G.box(length=0.04, height=0.02, width=0.01)
    assert box.lengths.sum() == pytest.approx(0.12, rel=1e-12)
    assert box.lowest_height() == 0.0 and _flux(box) / 2 == pytest.approx(8e-4, rel=1e-12)
    # cylinder: inscribed n-gon, perimeter 2 n r sin(pi/n), area n r^2 sin(2 pi/n) / 2
    n, r = 64, 0.02
    cylinder = G.cylinder(radius=r, width=0.01, n_elements=n)
    assert cylinder.lengths.sum() == pytest.approx(2 * n * r * math.sin(math.pi / n), rel=1e-12)
    assert _flux(cylinder) / 2 == pytest.approx(n * r**2 * math.sin(2 * math.pi / n) / 2, rel=1e-12)
    # arc: quarter circle in 9 chords, each 2 r sin(pi/36)
    arc = G.arc(radius=r, start_angle=0.0, end_angle=math.pi / 2, width=0.01, n_elements=9)
    np.testing.assert_allclose(arc.lengths, 2 * r * math.sin(math.pi / 36), rtol=1e-12)
    assert not arc.closed
    # curved plate: ends one chord apart, middle bowed down by the sagitta
    curved = G.curved_plate(chord=0.04, sagitta=0.01, width=0.01, n_elements=30)
    start, end = curved.endpoints()
    assert math.dist(start[0], end[-1]) == pytest.approx(0.04, rel=1e-12)
    assert start[0][1] - curved.lowest_height() == pytest.approx(0.01, rel=1e-12)
    # negative sagitta bulges upward: the ends (z = 0) are lowest, the middle 1 cm higher
    up = G.curved_plate(chord=0.04, sagitta=-0.01, width=0.01)
    up_start, up_end = up.endpoints()
    assert up.lowest_height() == pytest.approx(0.0, abs=1e-15)
    assert max(up_start[:, 1].max(), up_end[:, 1].max()) == pytest.approx(0.01, rel=1e-12)


# ------------------------------------------------------------------------------ errors

BOWTIE = [[0, 0], [1, 1], [1, 0], [0, 1]]
ERRORS = [
    (
        lambda: G.polyline([[0, 0]], width=1),
        ValueError,
        r"points: a polyline needs at least 2 points, got 1",
    ),
    (
        lambda: G.outline([[0, 0], [1, 0]], width=1),
        ValueError,
        r"points: a closed outline needs at least 3 points, got 2",
    ),
    (
        lambda: G.polyline([[0, 0], [np.nan, 1], [2, 2]], width=1),
        ValueError,
        r"points: non-finite coordinates at point indices \[1\]",
    ),
    (
        lambda: G.outline([[0, 0], [1, 0], [np.inf, 1]], width=1),
        ValueError,
        r"points: non-finite coordinates at point indices \[2\]",
    ),
    (
        lambda: G.polyline([[0, 0], [1, 1], [1, 1], [2, 2]], width=1),
        ValueError,
        r"points: zero-length segments between points \[\(1, 2\)\]",
    ),
    (
        lambda: G.outline(BOWTIE, width=1),
        ValueError,
        r"points: the outline intersects itself; crossing segments",
    ),
    (
        lambda: G.outline([[0, 0], [2, 0], [2, 2], [1, 2], [1, -1]], width=1),
        ValueError,
        r"points: the outline intersects itself; crossing segments .* \[\(0, 3\)\]",
    ),
    (
        lambda: G.outline([[0, 0], [1, 0], [2, 0]], width=1),
        ValueError,
        r"points: the outline encloses no area",
    ),
    (
        lambda: G.polyline([0, 0, 1, 1], width=1),
        ValueError,
        r"points: expected an \(n, 2\) array of \(x, z\) \[m\], got shape \(4,\)",
    ),
    (
        lambda: G.polyline([[0, 0], [1, 1]], width=0),
        ValueError,
        r"width: expected a positive out-of-plane width \[m\], got 0.0",
    ),
    (lambda: G.outline(SQUARE_CW, width=-1), ValueError, r"width: expected a positive"),
    (
        lambda: G.polyline([[0, 0], [1, 1]], width=float("nan")),
        ValueError,
        r"width: expected a positive out-of-plane width \[m\], got nan",
    ),
    (
        lambda: G.polyline([[0, 0], [1, 1]], width="wide"),
        TypeError,
        r"width: expected a number \[m\], got 'wide'",
    ),
    (
        lambda: G.polyline([[0, 0], [1, 1]], width=1, n_elements=0),
        ValueError,
        r"n_elements: expected at least 1, got 0",
    ),
    (
        lambda: G.outline(SQUARE_CW, width=1, n_elements=2),
        ValueError,
        r"n_elements: expected at least 3, got 2",
    ),
    (
        lambda: G.spline([[0, 0], [1, 1]], width=1, method="linear"),
        ValueError,
        r"method: expected one of \['cubic', 'pchip'\], got 'linear'",
    ),
    (
        lambda: G.spline([[0, 0], [1, 1], [2, 0]], width=1, closed=True, method="pchip"),
        ValueError,
        r"method: 'pchip' is for open profiles",
    ),
    (
        lambda: G.spline([[0, 0], [0, 0], [1, 1]], width=1),
        ValueError,
        r"control_points: zero-length segments between points \[\(0, 1\)\]",
    ),
    (
        lambda: G.spline([[0, 0]], width=1),
        ValueError,
        r"control_points: a polyline needs at least 2 points",
    ),
    (
        lambda: G.plate(length=0, width=1),
        ValueError,
        r"length: expected a positive finite value, got 0.0",
    ),
    (lambda: G.plate(length=1, width=0), ValueError, r"width: expected a positive"),
    (
        lambda: G.plate(length=1, width=1, attack_angle=math.inf),
        ValueError,
        r"attack_angle: expected a finite angle \[rad\], got inf",
    ),
    (
        lambda: G.wedge(length=1, height=-1, width=1),
        ValueError,
        r"height: expected a positive finite value, got -1.0",
    ),
    (
        lambda: G.box(length=1, height=0, width=1),
        ValueError,
        r"height: expected a positive finite value, got 0.0",
    ),
    (lambda: G.cylinder(radius=-1, width=1), ValueError, r"radius: expected a positive"),
    (
        lambda: G.cylinder(radius=1, width=1, n_elements=2),
        ValueError,
        r"n_elements: expected at least 3, got 2",
    ),
    (
        lambda: G.arc(radius=1, start_angle=0, end_angle=0, width=1),
        ValueError,
        r"start_angle, end_angle: expected two different finite angles",
    ),
    (
        lambda: G.curved_plate(chord=1, sagitta=0.6, width=1),
        ValueError,
        r"sagitta: expected 0 < \|sagitta\| <= chord/2, got 0.6",
    ),
    (lambda: G.curved_plate(chord=1, sagitta=0, width=1), ValueError, r"sagitta: expected"),
    (lambda: G.stack([]), ValueError, r"bodies: nothing to stack"),
    (
        lambda: G.stack([G.plate(length=1, width=1), G.plate(length=1, width=2)]),
        ValueError,
        r"bodies: all bodies of a batch need the same width and closed flag",
    ),
    (
        lambda: G.plate(length=1, width=1).padded(3),
        ValueError,
        r"count: body has 10 elements, cannot pad to 3",
    ),
    (
        lambda: Elements(np.zeros(3), np.zeros(3), np.zeros(3), width=1),
        ValueError,
        r"centres: expected shape \(\.\.\., n, 2\) or \(\.\.\., n, 3\), got \(3,\)",
    ),
    (
        lambda: Elements(np.zeros((3, 2)), np.zeros((2, 2)), np.zeros(3), width=1),
        ValueError,
        r"normals: expected shape \(3, 2\), got \(2, 2\)",
    ),
    (
        lambda: Elements(np.zeros((3, 2)), np.zeros((3, 2)), np.zeros(2), width=1),
        ValueError,
        r"areas: expected shape \(3,\), got \(2,\)",
    ),
    (
        lambda: Elements(np.zeros((3, 2)), np.zeros((3, 2)), np.zeros(3), width=0),
        ValueError,
        r"width: expected a positive out-of-plane width",
    ),
]


@pytest.mark.parametrize(("call", "kind", "match"), ERRORS)
def test_geometry_errors_name_the_field(call, kind, match):
    with pytest.raises(kind, match=match):
        call()


def _plate():
    return G.plate(length=0.02, width=0.01)


LAW = td.materials.get("li2013-generic")
FORCE_ERRORS = [
    (
        lambda: td.force_vs_depth(_plate(), LAW, depths=[0.01]),
        ValueError,
        r"give exactly one of intrusion_angle .* and direction",
    ),
    (
        lambda: td.force_vs_depth(
            _plate(), LAW, intrusion_angle=1.0, direction=(1, 0), depths=[0.01]
        ),
        ValueError,
        r"give exactly one of intrusion_angle",
    ),
    (
        lambda: td.force_vs_depth(_plate(), LAW, intrusion_angle=2.0, depths=[0.01]),
        ValueError,
        r"intrusion_angle: expected an intrusion angle in \[-pi/2, pi/2\] rad",
    ),
    (
        lambda: td.force_vs_depth(_plate(), LAW, intrusion_angle=math.nan, depths=[0.01]),
        ValueError,
        r"intrusion_angle: expected an intrusion angle",
    ),
    (
        lambda: td.force_vs_depth(_plate(), LAW, direction=(0, 0), depths=[0.01]),
        ValueError,
        r"direction: expected a non-zero finite \(dx, dz\), got \[0.0, 0.0\]",
    ),
    (
        lambda: td.force_vs_depth(_plate(), LAW, direction=(1, 0, 0), depths=[0.01]),
        ValueError,
        r"direction: expected two finite numbers \(dx, dz\) for a 2D body",
    ),
    (
        lambda: td.force_vs_depth(_plate(), LAW, intrusion_angle=1.0, depths=[]),
        ValueError,
        r"depths: expected a non-empty 1D array \[m\], got shape \(0,\)",
    ),
    (
        lambda: td.force_vs_depth(_plate(), LAW, intrusion_angle=1.0, depths=[[0.1]]),
        ValueError,
        r"depths: expected a non-empty 1D array",
    ),
    (
        lambda: td.force_vs_depth(_plate(), LAW, intrusion_angle=1.0, depths=[0.0, math.nan]),
        ValueError,
        r"depths: non-finite values at indices \[1\]",
    ),
    (
        lambda: td.force_vs_depth("plate", LAW, intrusion_angle=1.0, depths=[0.1]),
        TypeError,
        r"body: expected terradyn.geometry.Elements, got str",
    ),
    (
        lambda: td.force_vs_depth(_plate(), "sand", intrusion_angle=1.0, depths=[0.1]),
        TypeError,
        r"material: a 2D body needs a Material or 2D stress law",
    ),
    (
        lambda: td.force_vs_depth(
            G.stack([_plate(), _plate()]), LAW, intrusion_angle=1.0, depths=[0.1]
        ),
        ValueError,
        r"body: expected a single body, got a batch of shape \(2,\)",
    ),
    (
        lambda: td.simulate(_plate(), LAW, "down"),
        TypeError,
        r"motion: expected terradyn.kinematics.Motion, got str",
    ),
    (
        lambda: td.kinematics.Motion([[0.0, 0.0], [0.0, math.nan]], 0.0, [0.0, -1.0], 0.0),
        ValueError,
        r"positions: non-finite values at steps \[1\]",
    ),
    (
        lambda: td.kinematics.Motion([0.0, 0.0], 0.0, [0.0, -1.0], 0.0),
        ValueError,
        r"positions: expected shape \(k, 2\) or \(k, 3\) \[m\], got \(2,\)",
    ),
]


@pytest.mark.parametrize(("call", "kind", "match"), FORCE_ERRORS)
def test_force_and_motion_errors_name_the_argument(call, kind, match):
    with pytest.raises(kind, match=match):
        call()
