"""Numbers of the line fit and the Fourier fit pinned by hand calculations."""

from __future__ import annotations

import math

import numpy as np
import pytest

import terradyn as td


def test_fit_line_by_hand():
    # x = 0, 1, 2, 3; y = 0, 1, 1, 3.  mean x = 1.5, mean y = 1.25,
    # Sxx = 2.25 + 0.25 + 0.25 + 2.25 = 5, Sxy = 1.875 + 0.125 - 0.125 + 2.625 = 4.5:
    # slope = 4.5 / 5 = 0.9, intercept = 1.25 - 0.9 * 1.5 = -0.1;
    # fitted -0.1, 0.8, 1.7, 2.6, residuals 0.1, 0.2, -0.7, 0.4, RSS = 0.70, s^2 = 0.70 / 2;
    # SE(slope) = sqrt(0.35 / 5) = 0.264575, SE(intercept) = sqrt(0.35 (1/4 + 2.25/5))
    # = sqrt(0.245) = 0.494975; TSS = 1.5625 + 0.0625 + 0.0625 + 3.0625 = 4.75,
    # R^2 = 1 - 0.70 / 4.75 = 0.852632
    fit = td.fitting.fit_line([0.0, 1.0, 2.0, 3.0], [0.0, 1.0, 1.0, 3.0])
    assert fit.slope[0] == pytest.approx(0.9, abs=1e-12)
    assert fit.intercept[0] == pytest.approx(-0.1, abs=1e-12)
    assert fit.slope_error[0] == pytest.approx(0.264575, abs=1e-6)
    assert fit.intercept_error[0] == pytest.approx(0.494975, abs=1e-6)
    assert fit.r_squared[0] == pytest.approx(0.852632, abs=1e-6)
    assert fit.count == 4


def test_fit_law_standard_errors_by_hand():
    # terms A[0,0] (column 1) and A[1,0] (column cos 2 beta) at gamma = 90 deg and
    # beta = 0, 45, 90, -45 deg: X = [[1, 1], [1, 0], [1, -1], [1, 0]], X^T X = diag(4, 2).
    # alpha_z = (1, 2, 2, 3) e5 N/m^3: A[0,0] = 2e5, A[1,0] = (1 - 2) e5 / 2 = -0.5e5;
    # fitted (1.5, 2, 2.5, 2) e5, residuals (-0.5, 0, -0.5, 1) e5, RSS = 1.5e10,
    # s^2 = RSS / (4 - 2) = 0.75e10; SE = sqrt(diag(s^2 (X^T X)^-1)):
    # SE(A[0,0]) = sqrt(0.75e10 / 4) = 0.4330127e5, SE(A[1,0]) = sqrt(0.75e10 / 2) = 0.6123724e5
    beta = np.radians([0.0, 45.0, 90.0, -45.0])
    gamma = np.full(4, math.pi / 2)
    table = td.fitting.AlphaTable(
        beta, gamma, {"alpha_x": np.zeros(4), "alpha_z": np.array([1.0, 2.0, 2.0, 3.0]) * 1e5}
    )
    fit = td.fitting.fit_law(table, ["A[0,0]", "A[1,0]"], bootstrap=0)
    assert fit.coefficients["A[0,0]"] == pytest.approx(2e5, rel=1e-12)
    assert fit.coefficients["A[1,0]"] == pytest.approx(-0.5e5, rel=1e-12)
    assert fit.standard_errors["A[0,0]"] == pytest.approx(0.4330127e5, rel=1e-7)
    assert fit.standard_errors["A[1,0]"] == pytest.approx(0.6123724e5, rel=1e-7)
    np.testing.assert_allclose(fit.residuals[:, 1], [-0.5e5, 0.0, -0.5e5, 1e5], atol=1e-6)
    # the provenance records them in N/cm^3
    assert fit.material.provenance["standard_errors_N_cm3"]["A[1,0]"] == pytest.approx(
        0.06123724, rel=1e-6
    )


def test_a_negative_cohesion_estimate_is_recorded_and_the_material_gets_zero():
    # intercepts = -100 Pa * alpha / alpha_z(0, 90 deg) exactly: the estimate is -100 Pa,
    # which a Material cannot hold (cohesive_offset >= 0): it gets 0 and the provenance says both
    beta = np.radians([0.0, 45.0, 90.0, -45.0])
    gamma = np.full(4, math.pi / 2)
    az = np.array([1.0, 2.0, 3.0, 2.0]) * 1e5  # A[0,0] = 2e5, A[1,0] = -1e5, alpha_z0 = 1e5
    repeats = {"alpha_x": np.zeros(4), "alpha_z": az, "intercept_x": np.zeros(4),
               "intercept_z": -100.0 * az / 1e5}  # fmt: skip
    fit = td.fitting.fit_law(
        td.fitting.AlphaTable(beta, gamma, repeats), ["A[0,0]", "A[1,0]"], bootstrap=0
    )
    assert fit.cohesive_offset == pytest.approx(-100.0, rel=1e-9)
    assert fit.material.cohesive_offset == 0.0
    assert fit.material.provenance["cohesive_offset_Pa"] == pytest.approx(-100.0, rel=1e-9)
    assert fit.material.provenance["cohesive_offset_in_material_Pa"] == 0.0


def test_fit_cohesion_refuses_mismatched_arrays():
    with pytest.raises(ValueError, match=r"intercepts, alphas: expected arrays of the same shape"):
        td.fitting.fit_cohesive_offset([1.0, 2.0], [1.0], 1.0)
