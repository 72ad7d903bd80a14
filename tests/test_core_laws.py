"""Stress laws and presets against the numbers of literature.md section 2.

Sources: Li, Zhang and Goldman (2013), Science 339:1408, as transcribed in
/work/shared/reference/literature.md section 2 ("LIT2" below).
"""

import math

import numpy as np
import pytest

import terradyn as td
from _core_reference import alpha_reference
from terradyn.laws import FULL_TERMS, LI2013_TERMS, FourierLaw, parse_term, term_set

N_PER_CM3 = 1.0e6  # 1 N/cm^3 in N/m^3

#: LIT2 generic table, dimensionless (typed here, not read from terradyn)
GENERIC = {
    "A[0,0]": 0.206, "A[1,0]": 0.169, "B[1,1]": 0.212, "B[0,1]": 0.358, "B[-1,1]": 0.055,
    "C[1,1]": -0.124, "C[0,1]": 0.253, "C[-1,1]": 0.007, "D[1,0]": 0.088,
}  # fmt: skip
#: LIT2 poppy tables [N/cm^3]
POPPY_LP = {
    "A[0,0]": 0.051, "A[1,0]": 0.047, "B[1,1]": 0.053, "B[0,1]": 0.083, "B[-1,1]": 0.020,
    "C[1,1]": -0.026, "C[0,1]": 0.057, "C[-1,1]": 0.000, "D[1,0]": 0.025,
}  # fmt: skip
POPPY_CP = {
    "A[0,0]": 0.094, "A[1,0]": 0.092, "B[1,1]": 0.092, "B[0,1]": 0.151, "B[-1,1]": 0.035,
    "C[1,1]": -0.039, "C[0,1]": 0.086, "C[-1,1]": 0.018, "D[1,0]": 0.046,
}  # fmt: skip

#: LIT2 check values of the generic law, zeta = 1: (beta, gamma) deg -> (alpha_x, alpha_z),
#: published to 4 decimals, so the tolerance is half a unit of the 4th decimal
CHECK_VALUES = [
    ((0.0, 90.0), (0.0, 1.0)),
    ((0.0, 45.0), (0.0962, 0.8169)),
    ((30.0, 45.0), (0.2940, 0.7342)),
    ((90.0, 0.0), (0.3700, 0.0370)),
]


@pytest.mark.parametrize(("angles_deg", "expected"), CHECK_VALUES)
def test_generic_law_check_values(li2013_generic, angles_deg, expected):
    law = li2013_generic
    alpha_x, alpha_z = law.alpha(*np.radians(angles_deg))
    assert float(alpha_x) / N_PER_CM3 == pytest.approx(expected[0], abs=5e-5)
    assert float(alpha_z) / N_PER_CM3 == pytest.approx(expected[1], abs=5e-5)


def test_generic_law_hand_calculation_30_45(li2013_generic):
    # beta = 30, gamma = 45 deg, written out term by term (2 beta = 60 deg):
    # alpha_z = 0.206 + 0.169 cos60 + 0.212 sin105 + 0.358 sin45 + 0.055 sin(-15)
    #         = 0.206 + 0.0845 + 0.2047763 + 0.2531442 - 0.0142350 = 0.7341855
    # alpha_x = -0.124 cos105 + 0.253 cos45 + 0.007 cos(-15) + 0.088 sin60
    #         = 0.0320936 + 0.1788980 + 0.0067615 + 0.0762102 = 0.2939633
    law = li2013_generic
    alpha_x, alpha_z = law.alpha(math.radians(30), math.radians(45))
    assert float(alpha_z) / N_PER_CM3 == pytest.approx(0.7341855, abs=1e-7)
    assert float(alpha_x) / N_PER_CM3 == pytest.approx(0.2939633, abs=1e-7)


def test_horizontal_plate_dragged_sideways_hand_value():
    # LIT6: alpha_z(0, 0) = A00 + A10 = 0.375 zeta; alpha_x(0, 0) = C11 + C01 + C-11 = 0.136 zeta
    law = td.materials.get("li2013-generic", zeta=2.0)
    alpha_x, alpha_z = law.alpha(0.0, 0.0)
    assert float(alpha_z) == pytest.approx(2.0 * 0.375 * N_PER_CM3, rel=1e-12)
    assert float(alpha_x) == pytest.approx(2.0 * 0.136 * N_PER_CM3, rel=1e-12)


def test_generic_vertical_terms_sum_to_one():
    # LIT2: A00 + A10 + B11 + B01 + B-11 = 1, so zeta = alpha_z(0, 90 deg)
    total = sum(
        td.materials.LI2013_GENERIC[k] for k in ("A[0,0]", "A[1,0]", "B[1,1]", "B[0,1]", "B[-1,1]")
    )
    assert total == pytest.approx(1.0, abs=1e-12)
    assert td.materials.LI2013_GENERIC == GENERIC


@pytest.mark.parametrize("zeta", [0.33, 1.0, 2.5])
def test_generic_law_is_zeta_times_generic(zeta):
    law = td.materials.get("li2013-generic", zeta=zeta)
    assert law.vertical_scale == pytest.approx(zeta * N_PER_CM3, rel=1e-12)
    for name, value in GENERIC.items():
        assert law.law.coefficient(name) == pytest.approx(value * zeta * N_PER_CM3, rel=1e-12)


@pytest.mark.parametrize(
    ("name", "table", "implied"),
    [("poppy-lp", POPPY_LP, 0.254), ("poppy-cp", POPPY_CP, 0.464)],
)
def test_poppy_presets_and_implied_vertical_scale(name, table, implied):
    # LIT2: "implies alpha_z(0, 90) = 0.254 N/cm^3" (loose) and 0.464 (close);
    # hand sums 0.051+0.047+0.053+0.083+0.020 = 0.254, 0.094+0.092+0.092+0.151+0.035 = 0.464
    material = td.materials.get(name)
    assert material.vertical_scale / N_PER_CM3 == pytest.approx(implied, abs=1e-12)
    assert set(material.law.terms) == set(table)
    for term, value in table.items():
        assert material.law.coefficient(term) == pytest.approx(value * N_PER_CM3, rel=1e-12)


def test_glass_beads_is_033_times_generic():
    # LIT2: glass beads (Treers et al. 2021) zeta = 0.33 N/cm^3 times generic
    beads = td.materials.get("glass-beads")
    beta, gamma = np.radians([30.0, 45.0])
    ax, az = beads.alpha(beta, gamma)
    assert float(az) / N_PER_CM3 == pytest.approx(0.33 * 0.7341855, abs=1e-7)
    assert float(ax) / N_PER_CM3 == pytest.approx(0.33 * 0.2939633, abs=1e-7)


@pytest.mark.parametrize("name", td.materials.names())
def test_every_preset_keeps_the_vertical_motion_mirror_symmetry(name):
    # LIT2 mirror symmetry: alpha_z(b, g) = alpha_z(-b, pi - g),
    # alpha_x(b, g) = -alpha_x(-b, pi - g).
    # At g = 90 deg both descriptions of one motion occur (e is then a free choice), so a
    # law must satisfy it there, or a symmetric body pushed straight down drifts sideways.
    material = td.materials.get(name)
    beta = np.radians(np.linspace(-90.0, 90.0, 37))
    ax, az = material.alpha(beta, np.pi / 2)
    ax_m, az_m = material.alpha(-beta, np.pi / 2)
    scale = material.vertical_scale
    np.testing.assert_allclose(az, az_m, rtol=0, atol=1e-12 * scale)
    np.testing.assert_allclose(ax, -ax_m, rtol=0, atol=1e-12 * scale)


@pytest.mark.parametrize("name", ["li2013-generic", "poppy-lp", "poppy-cp", "glass-beads"])
def test_literature_laws_mirror_symmetry_and_pi_periodicity(name):
    # LIT2: pi-periodic in beta and mirror-symmetric (b, g) -> (-b, pi - g)
    law = td.materials.get(name)
    beta = np.radians(np.linspace(-90, 90, 19))[:, None]
    gamma = np.radians(np.linspace(-90, 90, 13))[None, :]
    ax, az = law.alpha(beta, gamma)
    ax_m, az_m = law.alpha(-beta, np.pi - gamma)
    ax_p, az_p = law.alpha(beta + np.pi, gamma)
    atol = 1e-12 * law.vertical_scale
    np.testing.assert_allclose(az_m, az, rtol=0, atol=atol)
    np.testing.assert_allclose(ax_m, -ax, rtol=0, atol=atol)
    np.testing.assert_allclose(ax_p, ax, rtol=0, atol=atol)
    np.testing.assert_allclose(az_p, az, rtol=0, atol=atol)


def test_alpha_broadcasts_and_takes_radians(li2013_generic):
    law = li2013_generic
    ax, az = law.alpha(np.zeros((3, 1)), np.radians([0.0, 45.0, 90.0, 45.0]))
    assert ax.shape == az.shape == (3, 4)
    # degrees-twice pitfall (LIT6): radians(radians(45)) is 0.0137 rad, where alpha_z is
    # 0.375 + 0.625 sin(0.0137) = 0.3836, far from the check value 0.8169
    assert float(az[0, 1]) / N_PER_CM3 == pytest.approx(0.8169, abs=5e-5)
    wrong = float(law.alpha(0.0, np.radians(np.radians(45.0)))[1]) / N_PER_CM3
    assert wrong == pytest.approx(0.375 + 0.625 * math.sin(math.radians(math.radians(45))))
    assert abs(wrong - 0.8169) > 0.4


def test_term_sets():
    assert len(LI2013_TERMS) == 9
    # powder study eqs 1-2, m = -1..1, n = 0..1: 5 cosine + 4 sine independent functions
    # per component (cos(-2b) = cos 2b, sin(-2b) = -sin 2b, sin 0 = 0) -> 18
    assert len(FULL_TERMS) == 18 and len(set(FULL_TERMS)) == 18
    assert set(LI2013_TERMS) <= set(FULL_TERMS)
    assert term_set("li2013") == LI2013_TERMS
    assert term_set(["A[ 0, 0]", "D[1,0]"]) == ("A[0,0]", "D[1,0]")


def test_full_term_law_hand_value():
    # a law with single full-series terms: A[0,1] cos(g) + D[0,1] sin(g) + B[1,0] sin(2b)
    # at beta = 15 deg, gamma = 60 deg: alpha_z = 2 cos60 + 3 sin30 = 1 + 1.5 = 2.5,
    # alpha_x = 4 sin60 = 3.4641016
    law = FourierLaw.from_mapping({"A[0,1]": 2.0, "B[1,0]": 3.0, "D[0,1]": 4.0})
    ax, az = law.alpha(math.radians(15), math.radians(60))
    assert float(az) == pytest.approx(2.5, rel=1e-12)
    assert float(ax) == pytest.approx(4 * math.sin(math.radians(60)), rel=1e-12)


@pytest.mark.parametrize(
    ("call", "match"),
    [
        (lambda: parse_term("E[0,0]"), "term 'E\\[0,0\\]' is not of the form"),
        (lambda: parse_term("A[0]"), "is not of the form 'X\\[m,n\\]'"),
        (lambda: term_set("quadratic"), "terms: unknown term set 'quadratic'"),
        (lambda: term_set([]), "terms: the term set is empty"),
        (lambda: term_set(["A[0,0]", "A[0, 0]"]), "term A\\[0,0\\] appears more than once"),
        (lambda: FourierLaw(("A[0,0]",), [1.0, 2.0]), "values: expected 1 coefficients"),
        (lambda: td.materials.get("cornstarch"), "material: unknown name 'cornstarch'"),
        (lambda: td.materials.get("poppy-lp", zeta=1.0), "zeta: material 'poppy-lp'"),
        (lambda: td.materials.get("li2013-generic", zeta=0.0), "zeta: expected a positive"),
        (lambda: td.materials.get("glass-beads", zeta=float("nan")), "zeta: expected a positive"),
    ],
)
def test_law_and_preset_errors_name_the_field(call, match):
    with pytest.raises(ValueError, match=match):
        call()


def test_material_errors(li2013_generic):
    law = li2013_generic.law
    with pytest.raises(ValueError, match="name: expected a non-empty string"):
        td.Material(name="", law=law)
    with pytest.raises(TypeError, match="law: expected a stress law"):
        td.Material(name="x", law=object())
    with pytest.raises(ValueError, match="gravity: expected a positive finite"):
        td.Material(name="x", law=law, gravity=-1.0)


def test_presets_have_citations_and_listing():
    listing = td.materials.describe()
    assert [row[0] for row in listing] == list(td.materials.names())
    assert {"li2013-generic", "poppy-lp", "poppy-cp", "glass-beads"} <= set(td.materials.names())
    assert all(row[2] for row in listing)


def test_alpha_equals_the_plain_formula_for_any_term_set():
    # FourierLaw.alpha takes the Li phases (|m| <= 1, n in 0, 1) by angle addition and any
    # other phase directly; both must equal sum A cos(phi) + B sin(phi) ... (LIT2) written
    # out with math.cos / math.sin, to 1e-12 relative to the sum of |coefficients|
    coefficients = {"A[0,0]": 0.3, "A[1,0]": -0.2, "B[1,1]": 0.5, "B[-1,1]": 0.1, "A[0,1]": 0.07,
                    "B[1,0]": 0.04, "C[-1,0]": 0.2, "D[0,1]": -0.3, "C[2,1]": 0.05,
                    "D[-2,3]": 0.06, "A[1,2]": -0.08, "B[0,0]": 9.0}  # fmt: skip
    law = FourierLaw.from_mapping(coefficients)
    rng = np.random.default_rng(11)
    beta = rng.uniform(-np.pi / 2, np.pi / 2, 50)
    gamma = rng.uniform(-np.pi / 2, np.pi / 2, 50)
    ax, az = law.alpha(beta, gamma)
    pairs = zip(beta.tolist(), gamma.tolist(), strict=True)
    expected = np.array([alpha_reference(coefficients, b, g) for b, g in pairs])
    scale = sum(abs(v) for v in coefficients.values())
    np.testing.assert_allclose(ax, expected[:, 0], rtol=0, atol=1e-12 * scale)
    np.testing.assert_allclose(az, expected[:, 1], rtol=0, atol=1e-12 * scale)
    # scalars in, 0-d out; NaN in, NaN out
    ax0, az0 = law.alpha(0.1, 0.2)
    assert np.shape(ax0) == np.shape(az0) == ()
    assert float(az0) == pytest.approx(alpha_reference(coefficients, 0.1, 0.2)[1], rel=1e-12)
    assert np.isnan(law.alpha(np.nan, 0.2)[1]) and np.isnan(law.alpha(0.1, np.nan)[0])
