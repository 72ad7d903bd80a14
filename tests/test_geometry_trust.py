"""Geometry you can trust (issue 10): polygon validity through shapely in bounded
memory, default element sampling of user shapes, mesh units, placement on the surface
and plausibility warnings."""

from __future__ import annotations

import tracemalloc

import numpy as np
import pytest

import terradyn as td

G = td.geometry
CM = 0.01


def _circle(count, radius=0.05):
    angles = np.linspace(0.0, 2 * np.pi, count, endpoint=False)
    return radius * np.stack([np.cos(angles), np.sin(angles)], axis=-1)


# ------------------------------------------------------------------ validity (shapely)


def test_a_20k_point_outline_validates_in_bounded_memory():
    # the old all-pairs test held (n, n) arrays: 10k points used 4.8 GB, 20k failed
    points = _circle(20_000)
    tracemalloc.start()
    try:
        body = G.outline(points, width=0.01)
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert body.count >= 20_000
    assert peak < 200e6, f"peak {peak / 1e6:.0f} MB"


def test_a_20k_point_outline_that_crosses_itself_names_the_segments():
    points = _circle(20_000)
    points[10_000] = [0.06, 0.0]  # a spike out of the left side, across the right side
    tracemalloc.start()
    try:
        with pytest.raises(ValueError, match=r"points: the outline intersects itself") as error:
            G.outline(points, width=0.01)
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert "[(0, 9999), (10000, 19999)]" in str(error.value)
    assert peak < 200e6


def test_outline_validity_messages_name_the_problem():
    with pytest.raises(ValueError, match=r"crossing segments .* \[\(0, 3\)\] \(shapely: "):
        G.outline([[0, 0], [2, 0], [2, 2], [1, 2], [1, -1]], width=1)
    # a vertex touching a non-adjacent side (a pinched outline) counts as a crossing
    with pytest.raises(ValueError, match=r"intersects itself; .* \[\(0, 2\), \(0, 3\)\]"):
        G.outline([[0, 0], [2, 0], [2, 2], [1, 0], [0, 2]], width=1)
    with pytest.raises(ValueError, match=r"points: the outline encloses no area"):
        G.outline([[0, 0], [1, 0], [2, 0]], width=1)


def test_a_polyline_that_crosses_or_folds_on_itself_is_refused():
    with pytest.raises(ValueError, match=r"the polyline intersects itself; .* \[\(0, 2\)\]"):
        G.polyline([[0, 0], [1, 0], [1, 1], [0.5, -1]], width=1)
    with pytest.raises(ValueError, match=r"the polyline folds back on itself; .* \[\(0, 1\)\]"):
        G.polyline([[0, 0], [1, 0], [0.5, 0]], width=1)
    G.polyline(_circle(20_000)[:15_000], width=0.01)  # a long simple arc passes


# ------------------------------------------------------- default sampling of user shapes

LAW = td.materials.get("li2013-generic")
TRIANGLE = np.array([[-3.0, 0.0], [0.0, -3.0], [3.0, 0.0]]) * CM  # apex down, 3 corners


def _force_at(body, depth, gamma_deg):
    return td.force_vs_depth(
        body, LAW, intrusion_angle=np.radians(gamma_deg), depths=[depth]
    ).force[0]


@pytest.mark.parametrize("gamma_deg", [90.0, 45.0])
def test_outline_without_n_elements_converges_at_half_a_centimetre(gamma_deg):
    # before: one element per side, the triangle's elements have their centres 1.5 cm
    # above the apex, so nothing is submerged at 0.5 cm and the force was 0
    fine = _force_at(G.outline(TRIANGLE, width=0.01, element_size=1e-5), 0.005, gamma_deg)
    default = _force_at(G.outline(TRIANGLE, width=0.01), 0.005, gamma_deg)
    assert np.linalg.norm(fine) > 0.05
    assert np.linalg.norm(default - fine) < 0.01 * np.linalg.norm(fine)


def test_polyline_without_n_elements_converges_at_half_a_centimetre():
    points = np.array([[0.0, 0.0], [3.0, 3.0]]) * CM  # a 45 deg plate, one segment
    fine = _force_at(G.polyline(points, width=0.01, element_size=1e-5), 0.005, 90.0)
    default = _force_at(G.polyline(points, width=0.01), 0.005, 90.0)
    assert np.linalg.norm(default - fine) < 0.01 * np.linalg.norm(fine)


def test_default_sampling_keeps_every_corner_and_the_documented_size():
    body = G.outline(TRIANGLE, width=0.01)
    # sides 6 cm and 2 x 4.24 cm: 60 + 2 x 43 elements of at most 1 mm
    assert body.count == 60 + 43 + 43
    assert body.lengths.max() <= G.DEFAULT_ELEMENT_SIZE * (1 + 1e-12)
    starts = body.corners[:, 0, :]
    for corner in TRIANGLE:
        assert np.min(np.linalg.norm(starts - corner, axis=1)) < 1e-15
    assert body.total_area == pytest.approx(0.01 * (0.06 + 2 * 0.03 * np.sqrt(2)), rel=1e-12)
    # a small shape gets at least 60 elements; a huge one at most 10 000
    assert G.outline(TRIANGLE / 10, width=0.01).count >= G.DEFAULT_MIN_ELEMENTS
    assert G.polyline([[0.0, 0.0], [1000.0, 0.0]], width=1.0).count == G.DEFAULT_MAX_ELEMENTS
    # points denser than the default are kept as given
    assert G.outline(_circle(500, radius=0.01), width=0.01).count == 500


def test_element_size_and_n_elements_options():
    assert G.outline(TRIANGLE, width=0.01, element_size=np.inf).count == 3
    assert G.outline(TRIANGLE, width=0.01, element_size=0.01).count == 6 + 5 + 5
    assert G.outline(TRIANGLE, width=0.01, n_elements=12).count == 12
    with pytest.raises(ValueError, match=r"n_elements, element_size: give one of them"):
        G.outline(TRIANGLE, width=0.01, n_elements=12, element_size=0.01)
    with pytest.raises(ValueError, match=r"element_size: expected a positive length \[m\]"):
        G.polyline(TRIANGLE, width=0.01, element_size=0.0)
    with pytest.raises(TypeError, match=r"element_size: expected a length \[m\], got 'x'"):
        G.polyline(TRIANGLE, width=0.01, element_size="x")


def test_named_shapes_keep_their_documented_sampling():
    assert G.plate(length=0.03, width=0.01).count == 10
    assert G.wedge(length=0.06, height=0.03, width=0.01).count == 30
    assert G.box(length=0.06, height=0.02, width=0.01).count == 40
    assert G.cylinder(radius=0.015, width=0.01).count == 64
    assert G.arc(radius=0.02, start_angle=0.0, end_angle=1.0, width=0.01).count == 30
    assert G.curved_plate(chord=0.06, sagitta=0.015, width=0.01).count == 30
    assert G.spline([[0, 0], [0.02, -0.01], [0.04, 0]], width=0.01, closed=True).count == 64


# ------------------------------------------------------------------ meshes: unit rule

trimesh = pytest.importorskip("trimesh")


def read_mesh(path, **options):
    from terradyn.io.mesh_file import read_mesh as read

    return read(path, **options)


def _box_file(path, *, size=200.0, shift=(0.0, 0.0, 0.0), units=None):
    """A closed box of edge ``size`` in file units, moved by ``shift``."""
    vertices, faces = G.box_mesh(length=size, width=size, height=size, divisions=(1, 1, 1))
    mesh = trimesh.Trimesh(np.asarray(vertices) + shift, faces, process=False)
    if units is not None:
        mesh.units = units
    mesh.export(path)
    return path


def test_read_mesh_needs_a_length_unit_for_a_file_without_one(tmp_path):
    # before: read as metres without a word
    path = _box_file(tmp_path / "pad.stl")
    with pytest.raises(ValueError, match=r"length_unit: pad.stl does not say its length unit"):
        read_mesh(path)
    body = read_mesh(path, length_unit="mm")
    assert body.total_area == pytest.approx(6 * 0.2**2)


def test_read_mesh_takes_the_unit_the_file_carries(tmp_path):
    path = _box_file(tmp_path / "pad.glb", units="mm")
    body = read_mesh(path)  # the file says millimetres: 200 mm, not 200 m
    assert body.total_area == pytest.approx(6 * 0.2**2)
    assert read_mesh(path, length_unit="mm").total_area == pytest.approx(6 * 0.2**2)
    with pytest.raises(ValueError, match=r"says its unit is 'mm', but length_unit='m'"):
        read_mesh(path, length_unit="m")


def test_read_mesh_keeps_the_file_coordinates(tmp_path):
    path = _box_file(tmp_path / "wheel.stl", size=20.0, shift=(5.0, 0.0, -10.0))
    body = read_mesh(path, length_unit="cm")
    assert float(body.lowest_height()) == pytest.approx(-0.1)
    assert float(body.corners[..., 0].min()) == pytest.approx(0.05 - 0.1)  # box_mesh is centred


def test_a_millimetre_mesh_read_as_metres_warns_naming_its_size(tmp_path):
    path = _box_file(tmp_path / "pad.stl")
    with pytest.warns(G.PlausibilityWarning, match=r"pad.stl: size 200 m \(largest extent\) is "
                      r"larger than 5 m; check the length unit"):  # fmt: skip
        read_mesh(path, length_unit="m")
    small = _box_file(tmp_path / "tiny.stl", size=0.5)
    with pytest.warns(G.PlausibilityWarning, match=r"tiny.stl: size 0.0005 m .* smaller than 1 mm"):
        read_mesh(small, length_unit="mm")


def _land(tmp_path, capsys, *options):
    from terradyn.cli.main import main

    code = main(["land", "--pad", "mesh", "--mass-kg", "100", "--json", *options])
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def test_land_needs_the_mesh_unit_of_an_stl(tmp_path, capsys):
    path = _box_file(tmp_path / "pad.stl")
    code, out, err = _land(tmp_path, capsys, "--mesh", str(path))
    assert code == 2 and out == ""
    assert err.count("\n") == 1
    assert "--mesh-unit: pad.stl does not say its length unit" in err


def test_land_warns_about_a_millimetre_stl_read_as_metres(tmp_path, capsys):
    # before: a 200 m pad, 2e5 N and 1e4 m/s^2 printed without a word
    import json

    path = _box_file(tmp_path / "pad.stl")
    code, out, err = _land(
        tmp_path, capsys, "--mesh", str(path), "--mesh-unit", "m", "--speed-m-per-s", "3"
    )
    assert code == 0
    warnings = json.loads(out)["warnings"]
    assert any("pad.stl: size 200 m" in message for message in warnings)
    assert "terradyn: warning: pad.stl: size 200 m" in err
    code, out, err = _land(
        tmp_path, capsys, "--mesh", str(path), "--mesh-unit", "mm", "--speed-m-per-s", "3"
    )
    assert code == 0 and "size" not in err


def test_land_places_a_mesh_with_its_lowest_point_on_the_surface(tmp_path, capsys):
    import json

    at_origin = _box_file(tmp_path / "a.stl", size=20.0)
    below = _box_file(tmp_path / "b.stl", size=20.0, shift=(3.0, 0.0, -10.0))
    results = []
    for path in (at_origin, below):
        code, out, err = _land(tmp_path, capsys, "--mesh", str(path), "--mesh-unit", "cm")
        assert code == 0, err
        results.append(json.loads(out))
    assert results[1]["sinkage_m"] == pytest.approx(results[0]["sinkage_m"], rel=1e-9)
    assert results[1]["peak_force_N"] == pytest.approx(results[0]["peak_force_N"], rel=1e-9)


# --------------------------------------------------------------- placement on the surface


def test_placement_puts_the_lowest_point_on_the_surface():
    wheel = G.disk(diameter=0.2).transformed(translation=[0.3, 0.0, -0.1])
    np.testing.assert_allclose(G.placement(wheel), [0.0, 0.0, 0.1], atol=1e-15)
    placed = G.placed_on_surface(wheel, td.surface.FlatSurface(height=0.02))
    assert float(placed.lowest_height()) == pytest.approx(0.02, abs=1e-15)
    assert float(G.placed_on_surface(wheel, -0.05).lowest_height()) == pytest.approx(-0.05)
    profile = G.outline(TRIANGLE + np.array([0.0, 0.2]), width=0.01)  # 2D: apex at z = 0.17
    assert float(G.placed_on_surface(profile).lowest_height()) == pytest.approx(0.0, abs=1e-15)
    with pytest.raises(ValueError, match=r"body: expected a single body"):
        G.placement(G.stack([profile, profile]))
    with pytest.raises(TypeError, match=r"surface: expected a surface value"):
        G.placement(profile, "ground")


def test_simulate_with_a_placed_body_starts_just_touching():
    # simulate takes absolute positions: a CAD body 10 cm under the surface is buried at
    # the first step; placed on the surface it starts just touching (force 0)
    law = td.materials.get("li2013-generic")
    wheel = G.disk(diameter=0.2).transformed(translation=[0.0, 0.0, -0.1])
    motion = td.kinematics.translation(direction=[0, 0, -1], distances=[0.0, 0.01])
    buried = td.simulate(wheel, law, motion)
    placed = td.simulate(G.placed_on_surface(wheel), law, motion)
    assert np.abs(buried.force[0]).max() > 1.0
    assert np.abs(placed.force[0]).max() == 0.0
    reference = td.force_vs_depth(G.placed_on_surface(wheel), law, direction=[0, 0, -1],
                                  depths=[0.01])  # fmt: skip
    np.testing.assert_allclose(placed.force[1], reference.force[0], rtol=1e-9)


def test_touchdown_from_a_start_above_the_surface_falls_then_lands_the_same():
    import warnings

    law = td.materials.get("li2013-generic")
    leg = td.dynamics.LanderLeg(mass=10.0, footpad=G.disk(diameter=0.1))
    height, speed, g = 0.02, 0.5, 9.81
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", td.medium.InertiaWarning)
        dropped = td.dynamics.touchdown(
            leg, law, velocity=[0, 0, -speed], gravity=g, start=[0.0, 0.0, height]
        )
        contact = np.sqrt(speed**2 + 2 * g * height)  # free fall to the surface
        landed = td.dynamics.touchdown(leg, law, velocity=[0, 0, -contact], gravity=g)
    assert dropped.sinkage == pytest.approx(landed.sinkage, rel=1e-6)
    with pytest.raises(ValueError, match=r"start: expected three finite coordinates"):
        td.dynamics.touchdown(leg, law, velocity=[0, 0, -1.0], start=[0.0, 1.0])


# ------------------------------------------------------------------ plausibility warnings


def test_depths_beyond_ten_body_sizes_warn_naming_the_depth():
    # before: depths=[5] (meant: 5 cm) for a 3 cm plate gave 730 N without a word
    plate = G.plate(length=0.03, width=0.03)
    expected = (
        r"depths: the deepest, 5 m, is 167 body sizes \(0.03 m\) below the surface, more "
        r"than 10; depths are in metres"
    )
    with pytest.warns(G.PlausibilityWarning, match=expected):
        G.check_depths(plate, [5.0])
    G.check_depths(plate, [0.0, 0.05, 0.3])  # within 10 sizes: silent


def test_touchdown_warns_above_fifty_g():
    import warnings

    law = td.materials.get("li2013-generic")
    leg = td.dynamics.LanderLeg(mass=1.0, footpad=G.disk(diameter=0.3))
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        result = td.dynamics.touchdown(leg, law, velocity=[0, 0, -3.0], gravity="earth")
    assert result.peak_deceleration > 50 * 9.80665
    messages = [str(w.message) for w in caught if w.category is G.PlausibilityWarning]
    assert len(messages) == 1
    assert messages[0].startswith(f"peak_deceleration: {result.peak_deceleration:.3g} m/s^2 (")
    assert "g) is above 50 g" in messages[0]


def test_sides_equal_but_for_rounding_are_cut_alike():
    # a diamond whose sides differ by 1e-18 rounding: each side is 15.000000001 default
    # elements long; without the slack some sides got 16 elements and the mirror copy's
    # moment differed by 1e-5 (the mirrored-motion property test)
    angles = np.arange(4) * np.pi / 2
    diamond = 0.01 * np.stack([np.cos(angles), np.sin(angles)], axis=-1)
    body = G.outline(diamond, width=0.01)
    assert body.count == 60
    law = td.materials.get("li2013-generic")
    mirror = G.outline(diamond * [-1.0, 1.0], width=0.01)
    forward = td.force_vs_depth(body, law, direction=(1.0, 0.0), depths=[0.0625])
    back = td.force_vs_depth(mirror, law, direction=(-1.0, 0.0), depths=[0.0625])
    np.testing.assert_allclose(back.moment, -forward.moment, rtol=1e-10)
