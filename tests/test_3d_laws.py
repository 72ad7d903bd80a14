"""3D-RFT (Agarwal et al. 2023) and the 2D-in-3D projection (Treers et al. 2021)."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

import terradyn as td
from terradyn.laws import ProjectedLaw, RFT3DLaw, as_law3d
from terradyn.laws.rft3d import (
    AGARWAL2023_COEFFICIENTS,
    BASIS_ORDER,
    basis,
    local_alpha,
    medium_scale,
)

angles = st.floats(-np.pi, np.pi, allow_nan=False)


def test_check_value_horizontal_plate_down():
    # literature.md section 3: (beta, gamma, psi) = (0, 90, 0) deg -> (0, 0, 0.8758)
    alpha = local_alpha(0.0, np.radians(90), 0.0)
    assert alpha == pytest.approx([0.0, 0.0, 0.8758], abs=5e-5)


def test_coefficient_typo_regressions():
    # MATLAB 1-based c2[17] and c3[16] (literature.md sections 3 and 6)
    assert AGARWAL2023_COEFFICIENTS[1, 16] == 0.18519256
    assert AGARWAL2023_COEFFICIENTS[2, 15] == -0.027300985
    # the copied typo c3[16] = -0.20770 would raise alpha_z of a horizontal plate
    # pushed down by 0.20770 - 0.027300985 = 0.180399015 (all basis terms are 1 there)
    typo = AGARWAL2023_COEFFICIENTS.copy()
    typo[2, 15] = -0.20770
    wrong = local_alpha(0.0, np.pi / 2, 0.0, coefficients=typo)[2]
    assert wrong == pytest.approx(0.875760758 + 0.180399015, abs=1e-8)
    assert wrong / 0.875760758 == pytest.approx(1.206, abs=1e-3)  # "about 21 %"


def test_basis_order_hand_values():
    x1, x2, x3 = 2.0, 3.0, 5.0
    expected = [1, 2, 3, 5, 4, 9, 25, 6, 15, 10, 8, 27, 125, 18, 12, 75, 45, 20, 50, 30]
    assert basis(x1, x2, x3).tolist() == expected
    assert BASIS_ORDER[15] == "x2x3^2" and BASIS_ORDER[16] == "x3x2^2"


def test_vertical_wall_pushed_along_its_normal_is_resisted():
    # literature.md section 6, basis-order pitfall.  n = v = +x: x1 = 0, x2 = 0, x3 = 1,
    # so f_k = c_k[1] + c_k[x3] + c_k[x3^2] + c_k[x3^3] (0-based 0, 3, 6, 12); by hand:
    f1 = 0.0021231923 - 0.4308302 - 0.0041537655 + 0.40799421
    f2 = -0.067959406 - 0.069135453 - 0.11984567 + 0.089964959
    f3 = -0.026339162 + 0.0083481212 - 0.055316533 - 0.0013060591
    alpha = RFT3DLaw(1.0).stress_per_depth([1.0, 0.0, 0.0], [1.0, 0.0, 0.0])
    assert alpha == pytest.approx([f1 + f2, 0.0, -f3], abs=1e-12)
    assert alpha[0] < 0  # against the motion, never along it
    assert alpha[1] == 0.0


def test_medium_scale_hand_value():
    # 1500 kg/m^3 * 9.81 m/s^2 * (894/8 - 386/4 + 89/2) = 14715 * 59.75
    assert medium_scale(bulk_density=1500.0, internal_friction=0.5) == pytest.approx(879221.25)
    law = RFT3DLaw.from_medium(bulk_density=1500.0, internal_friction=0.5, gravity=1.62)
    assert law.scale == pytest.approx(1500 * 1.62 * 59.75)
    with pytest.raises(ValueError, match="internal_friction"):
        medium_scale(bulk_density=1500.0, internal_friction=-0.1)


def _local_frame_vectors(beta, gamma, psi):
    n = np.array([np.cos(psi) * np.sin(beta), np.sin(psi) * np.sin(beta), -np.cos(beta)])
    v = np.array([np.cos(gamma), 0.0, -np.sin(gamma)])
    return n, v


@settings(max_examples=60, deadline=None)
@given(
    beta=st.floats(0.0, np.pi),
    gamma=st.floats(-np.pi / 2 + 1e-3, np.pi / 2 - 1e-3),
    psi=angles,
    turn=angles,
)
def test_vector_form_matches_local_frame_and_rotates(beta, gamma, psi, turn):
    n, v = _local_frame_vectors(beta, gamma, psi)
    rotation = Rotation.from_euler("z", turn)
    law = RFT3DLaw(1.0)
    # an upward normal (beta > pi/2) is evaluated on the lower normal: pi - beta, psi + pi
    local = (local_alpha(beta, gamma, psi) if beta <= np.pi / 2
             else local_alpha(np.pi - beta, gamma, psi + np.pi))  # fmt: skip
    assert law.stress_per_depth(n, v) == pytest.approx(local, abs=1e-12)
    turned = law.stress_per_depth(rotation.apply(n), rotation.apply(v))
    assert turned == pytest.approx(rotation.apply(local), abs=1e-12)


@settings(max_examples=40, deadline=None)
@given(beta=st.floats(0.0, np.pi), gamma=st.floats(-1.5, 1.5), psi=angles)
def test_mirror_symmetry_across_the_plane_of_motion(li2013_generic, beta, gamma, psi):
    n, v = _local_frame_vectors(beta, gamma, psi)
    mirror = np.array([1.0, -1.0, 1.0])
    for law in (RFT3DLaw(1.0), ProjectedLaw(li2013_generic)):
        a = law.stress_per_depth(n, v)
        b = law.stress_per_depth(n * mirror, v * mirror)
        assert b == pytest.approx(a * mirror, abs=1e-6 * max(1.0, np.abs(a).max()))


def test_surface_friction_cap():
    n = np.array([1.0, 0.0, -1.0]) / np.sqrt(2)
    v = np.array([1.0, 0.0, -0.2]) / np.hypot(1.0, 0.2)
    free = RFT3DLaw(1.0).stress_per_depth(n, v)
    assert RFT3DLaw(1.0, surface_friction=100.0).stress_per_depth(n, v) == pytest.approx(free)
    along = free @ n
    stuck = RFT3DLaw(1.0, surface_friction=0.0).stress_per_depth(n, v)
    assert stuck == pytest.approx(along * n, abs=1e-15)
    capped = RFT3DLaw(1.0, surface_friction=0.1).stress_per_depth(n, v)
    tangential = capped - (capped @ n) * n
    assert capped @ n == pytest.approx(along)
    assert np.linalg.norm(tangential) <= 0.1 * abs(along) * (1 + 1e-12)


def test_compiled_law_equals_the_basis_and_the_cap_on_arrays():
    # the compiled per-element law against the NumPy basis (BASIS_ORDER) and friction_cap,
    # on random unit normals (up and down: the lower-normal rule) and directions
    from terradyn.laws.rft3d import AGARWAL2023_COEFFICIENTS, basis, friction_cap

    rng = np.random.default_rng(11)
    n = rng.normal(size=(500, 3))
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    v = rng.normal(size=(500, 3))
    v /= np.linalg.norm(v, axis=1, keepdims=True)
    lower = np.where(n[:, 2:3] > 1e-9, -n, n)
    t = basis(-v[:, 2], -lower[:, 2], np.sum(lower * v, axis=1))
    f1, f2, f3 = (t @ AGARWAL2023_COEFFICIENTS.T * 2.5).T
    want = f1[:, None] * lower + f2[:, None] * v - f3[:, None] * [0.0, 0.0, 1.0]
    got = RFT3DLaw(2.5).stress_per_depth(n, v)
    np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-13)
    capped = RFT3DLaw(2.5, surface_friction=0.2).stress_per_depth(n, v)
    np.testing.assert_allclose(capped, friction_cap(want, lower, 0.2), rtol=1e-12, atol=1e-13)
    assert not np.allclose(capped, want)  # the cap acts on some of these elements
    assert RFT3DLaw(2.5).stress_per_depth(n[:6].reshape(2, 3, 3), v[0]).shape == (2, 3, 3)


def test_rft3d_as_2d_law():
    law = RFT3DLaw(2.0)
    ax, az = law.alpha(0.0, np.pi / 2)
    assert az == pytest.approx(2 * 0.875760758)
    assert ax == pytest.approx(0.0, abs=1e-12)
    material = td.Material(name="rft3d-test", law=law)
    assert material.vertical_scale == pytest.approx(2 * 0.875760758)


def _f1(s):
    return 0.440850096954369 * (math.tanh(3.62263982880971 * s - 1.60910808139526)
                                + math.tanh(1.60910808139526)) / 0.832324700111401  # fmt: skip


def _f23(s):
    return 1.99392673405210 * (math.atanh(1.61146827229181 * s - 0.973746396532650)
                               + math.atanh(0.973746396532650)) / 5.81083560370960  # fmt: skip


def test_projection_hand_case_wall_moving_obliquely(li2013_generic):
    # wall facing +x moving along (1, 1, 0)/sqrt 2: e2 = +x, e1 = e2 x z = -y,
    # v.e1 = -1/sqrt 2, v23 = (1/sqrt 2, 0, 0); the 2D law at (beta, gamma) = (90, 0) deg
    # is alpha_x = 0.37, alpha_z = 0.037 (literature.md section 2, zeta = 1 N/cm^3)
    law = ProjectedLaw(li2013_generic)
    s = 1 / np.sqrt(2)
    stress = law.stress_per_depth([1.0, 0.0, 0.0], [s, s, 0.0]) / 1e6
    expected = [-0.37 * _f23(s), -0.2035 * _f1(s), 0.037 * _f23(s)]
    assert stress == pytest.approx(expected, abs=2e-5)


def test_projection_weights_are_the_published_ones():
    s = np.linspace(0, 1, 11)
    from terradyn.laws.projection import edge_weight, plane_weight

    assert edge_weight(s) == pytest.approx([_f1(x) for x in s], abs=1e-14)
    assert plane_weight(s) == pytest.approx([_f23(x) for x in s], abs=1e-14)


def test_as_law3d(li2013_generic):
    generic = li2013_generic
    assert isinstance(as_law3d(generic), ProjectedLaw)
    law = RFT3DLaw(1.0)
    assert as_law3d(law) is law
    assert as_law3d(td.Material(name="x", law=law)) is law
    with pytest.raises(TypeError, match="law"):
        as_law3d(3.0)


def test_rft3d_material_json_round_trip(tmp_path):
    law = RFT3DLaw.from_medium(bulk_density=1600.0, internal_friction=0.6, surface_friction=0.4)
    material = td.Material(
        name="sand-3d", law=law, citation=law.citation, density=1600.0,
        inertia_coefficient=1.2, cohesive_offset=150.0,
    )  # fmt: skip
    path = td.materials.save(material, tmp_path / "sand.json")
    back = td.materials.load(path)
    assert back.law.kind == "rft3d"
    assert back.law.scale == pytest.approx(law.scale, rel=1e-15)
    assert back.law.surface_friction == 0.4
    assert np.array_equal(back.law.coefficients, AGARWAL2023_COEFFICIENTS)
    assert (back.density, back.inertia_coefficient, back.cohesive_offset) == (1600.0, 1.2, 150.0)


def test_old_material_files_still_load(tmp_path, li2013_generic):
    path = td.materials.save(li2013_generic, tmp_path / "generic.json")
    back = td.materials.load(path)
    assert back.density is None and back.inertia_coefficient is None and back.cohesive_offset == 0.0


def test_bad_new_fields_are_named(tmp_path, li2013_generic):
    import json

    from terradyn.io.material_json import material_from_dict, material_to_dict

    data = material_to_dict(li2013_generic)
    for key, value in (("density_kg_m3", -1.0), ("inertia_coefficient", "x"),
                       ("cohesive_offset_Pa", float("nan"))):  # fmt: skip
        bad = dict(data, **{key: value})
        with pytest.raises(ValueError, match=f"field '{key}'"):
            material_from_dict(json.loads(json.dumps(bad, allow_nan=True)))
    with pytest.raises(ValueError, match="density"):
        td.Material(name="x", law=RFT3DLaw(1.0), density=0.0)
    rft = material_to_dict(td.Material(name="x", law=RFT3DLaw(1.0)))
    del rft["coefficients"]["xi"]
    with pytest.raises(ValueError, match="xi"):
        material_from_dict(rft)


def test_upward_leading_face_uses_the_plates_lower_normal():
    # literature.md section 6: one documented rule for faces that lead pointing up
    law = RFT3DLaw(1.0)
    up = law.stress_per_depth([0.0, 0.0, 1.0], [0.0, 0.0, 1.0])
    lower = local_alpha(0.0, -np.pi / 2, 0.0)  # lower normal (beta = 0), moving up
    assert up == pytest.approx(lower, abs=1e-15)
    assert up[2] < 0  # a plate pulled up is held back, never pushed out
    n = np.array([0.3, 0.2, 0.9]) / np.linalg.norm([0.3, 0.2, 0.9])
    v = np.array([1.0, 0.0, 0.5]) / np.hypot(1.0, 0.5)
    assert law.stress_per_depth(n, v) == pytest.approx(law.stress_per_depth(-n, v))
