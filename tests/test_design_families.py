"""Footpad families: size, validity, index round trip, geometry of the elements."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.interpolate import PchipInterpolator

import terradyn as td
from terradyn.design import FootpadFamily, default_family

CM = 0.01


@pytest.fixture(scope="module")
def family():
    return default_family()


@pytest.fixture(scope="module")
def all_vertices(family):
    return family.outline_vertices(family.control_depths(np.arange(family.size)))


def test_default_family_reading_of_the_study(family):
    # Kerimoglu et al.: grid 6 cm x 3 cm, 1 cm columns, 0.25 cm levels, 7776 = 6^5 shapes
    assert family.size == 7776 == 6**5
    assert family.length == pytest.approx(6 * CM) and family.depth == pytest.approx(3 * CM)
    assert np.allclose(family.columns, np.arange(1, 6) * CM)
    levels_in_quarters = np.asarray(family.levels) / (0.25 * CM)
    assert np.allclose(levels_in_quarters, np.round(levels_in_quarters))  # on the 0.25 cm grid
    assert np.allclose(family.levels, [0.5 * CM, 1 * CM, 1.5 * CM, 2 * CM, 2.5 * CM, 3 * CM])
    assert family.width == pytest.approx(1 * CM)
    assert family.element_count >= 60


def test_every_member_is_distinct(family, all_vertices):
    depths = family.control_depths(np.arange(family.size))
    assert len({tuple(row) for row in depths.round(12).tolist()}) == 7776
    flat = all_vertices.reshape(len(all_vertices), -1).round(12)
    assert len(np.unique(flat, axis=0)) == 7776


def test_every_member_is_a_simple_counter_clockwise_outline(family, all_vertices):
    bottom = all_vertices[:, : family.n_elements + 1]
    # the bottom curve is a graph over x (x strictly increasing) ...
    assert np.all(np.diff(bottom[..., 0], axis=1) > 0)
    # ... strictly below the top edge between its pinned ends, which sit on it
    assert np.all(bottom[:, 1:-1, 1] < 0)
    assert np.all(bottom[:, [0, -1], 1] == 0)
    assert np.all(bottom[:, 1:-1, 1] >= -family.depth - 1e-12)
    # top edge at z = 0 going back from x = length to 0
    top = all_vertices[:, family.n_elements + 1 :]
    assert np.all(top[..., 1] == 0) and np.all(np.diff(top[..., 0], axis=1) < 0)
    # shoelace: positive (counter-clockwise)
    assert np.all(family.cross_section_area(family.control_depths(np.arange(7776))) > 0)


def test_sample_outlines_pass_the_core_self_intersection_check(family, all_vertices):
    rng = np.random.default_rng(4)
    for index in rng.choice(family.size, 25, replace=False):
        body = td.geometry.outline(all_vertices[index], width=family.width, element_size=np.inf)
        ours = family.elements([index])
        np.testing.assert_allclose(body.centres, ours.centres[0], atol=1e-15)
        np.testing.assert_allclose(body.normals, ours.normals[0], atol=1e-15)
        np.testing.assert_allclose(body.lengths, ours.lengths[0], atol=1e-15)


def test_index_round_trip(family):
    indices = np.arange(family.size)
    np.testing.assert_array_equal(family.index_of(family.control_depths(indices)), indices)
    # hand: first free column is the most significant base-6 digit
    assert family.index_of([1.0 * CM, 0.5 * CM, 0.5 * CM, 0.5 * CM, 0.5 * CM]) == 6**4
    assert family.control_depths_cm(1).tolist() == [0.5, 0.5, 0.5, 0.5, 1.0]
    assert family.control_depths_cm(0).tolist() == [0.5] * 5


def test_elements_geometry(family):
    body = family.elements(np.arange(0, 7776, 97))
    assert body.centres.shape == (81, family.element_count, 2)
    assert body.width == pytest.approx(0.01) and body.closed
    np.testing.assert_allclose(np.hypot(*np.moveaxis(body.normals, -1, 0)), 1.0, atol=1e-14)
    # a closed polygon: sum of outward normal x length vanishes
    closure = np.sum(body.normals * body.lengths[..., None], axis=1)
    np.testing.assert_allclose(closure, 0.0, atol=1e-15)
    bottom = body.normals[:, : family.n_elements]
    assert np.all(bottom[..., 1] < 0)  # a graph traversed left to right: normals point down
    assert np.all(body.normals[:, family.n_elements :] == [0.0, 1.0])
    # bottom elements of nearly equal length (equal arc length on a dense polyline with
    # 4 samples per element in x: steep parts are sampled more coarsely in arc length)
    lengths = body.lengths[:, : family.n_elements]
    assert np.all(np.ptp(lengths, axis=1) <= 0.3 * lengths.mean(axis=1))


def test_flat_member_is_flat_between_the_end_columns(family):
    # PCHIP with equal neighbouring values has zero slopes there: exactly flat
    body = family.outline_vertices(family.control_depths([7775]))[0]
    inside = (body[:, 0] >= 1 * CM) & (body[:, 0] <= 5 * CM) & (body[:, 1] < 0)
    np.testing.assert_allclose(body[inside, 1], -3 * CM, atol=1e-15)


@settings(max_examples=30, deadline=None)
@given(
    st.lists(st.floats(0.05, 3.0), min_size=1, max_size=6).map(lambda v: sorted(set(v))),
    st.integers(0, 10**6),
)
def test_pchip_curve_stays_between_control_points(levels_cm, seed):
    family = FootpadFamily(levels=tuple(np.asarray(levels_cm) * CM), n_elements=60)
    index = seed % family.size
    heights = -family.full_control_depths(family.control_depths(index))
    curve = PchipInterpolator(family.knots, heights)
    for left, right, z0, z1 in zip(
        family.knots[:-1], family.knots[1:], heights[:-1], heights[1:], strict=True
    ):
        z = curve(np.linspace(left, right, 401)[1:-1])
        assert np.all(z >= min(z0, z1) - 1e-15) and np.all(z <= max(z0, z1) + 1e-15)
        assert np.all(z < 0)
    vertices = family.bottom_vertices(family.control_depths(index))[0]
    assert np.all(vertices[1:-1, 1] < 0) and np.all(np.diff(vertices[:, 0]) > 0)


def test_configurable_family_with_a_pinned_column():
    family = FootpadFamily(levels=(0.01, 0.02, 0.03), pinned=((0.03, 0.02),), width=0.038)
    assert family.size == 3**4 and family.n_free == 4
    full = family.full_control_depths(family.control_depths(5))
    np.testing.assert_allclose(full[[0, 3, 6]], [0.0, 0.02, 0.0])
    assert family.elements([0, 80]).width == pytest.approx(0.038)
    assert FootpadFamily.from_dict(family.to_dict()) == family


def test_iteration_is_lazy_and_in_index_order():
    family = FootpadFamily(levels=(0.01, 0.02), columns=(0.02, 0.04))
    assert [row.tolist() for row in family] == [
        [0.01, 0.01], [0.01, 0.02], [0.02, 0.01], [0.02, 0.02],
    ]  # fmt: skip


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"levels": (0.0, 0.01)}, "levels"),
        ({"levels": (0.01, 0.04)}, "levels"),
        ({"levels": (0.02, 0.01)}, "levels"),
        ({"columns": (0.0, 0.03)}, "columns"),
        ({"columns": (0.03, 0.07)}, "columns"),
        ({"pinned": ((0.025, 0.01),)}, "pinned"),
        ({"pinned": ((0.03, 0.0),)}, "pinned"),
        ({"width": -1.0}, "width"),
        ({"n_elements": 1}, "n_elements"),
        ({"columns": (0.03,), "pinned": ((0.03, 0.01),)}, "pinned"),
    ],
)
def test_bad_family_options_name_the_argument(changes, message):
    with pytest.raises(ValueError, match=message):
        FootpadFamily(**changes)


def test_bad_indices_and_depths(family):
    with pytest.raises(ValueError, match="indices"):
        family.elements([7776])
    with pytest.raises(TypeError, match="indices"):
        family.control_depths(0.5)
    with pytest.raises(ValueError, match="control_depths"):
        family.index_of([0.007] * 5)
    with pytest.raises(ValueError, match="free_depths"):
        family.elements_from_depths([[0.01, 0.01, 0.0, 0.01, 0.01]])


def test_enclosed_area_of_elements_equals_the_shoelace_area(family):
    from terradyn.design.families import enclosed_area

    indices = np.arange(0, 7776, 131)
    shoelace = family.cross_section_area(family.control_depths(indices))
    np.testing.assert_allclose(enclosed_area(family.elements(indices)), shoelace, rtol=1e-12)
    # hand: a 6 cm x 2 cm box encloses 12 cm^2
    box = td.geometry.box(length=0.06, height=0.02, width=0.01)
    assert float(enclosed_area(box)) == pytest.approx(12e-4, rel=1e-12)
