"""Fitting by round trip: virtual data from known coefficients, fitted back.

Tolerances (stated here, checked below):

* noise-free data: every coefficient within 5e-6 N/cm^3 (the processing is
  exact up to the 20 ms block averaging);
* seeded noise (5 % repeat scatter, 0.05 N sensor noise, 3 repeats):
  every coefficient within 0.025 N/cm^3 (10 % of the demo law's vertical
  scale 0.25 N/cm^3) and R^2 > 0.99;
* bootstrap intervals at 90 %: coverage of the truth between 0.86 and 0.94
  over 200 seeds x 18 terms.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import terradyn as td
from terradyn.laws.fourier import coefficients_in

N_CM3 = 1e6
AREA = 0.025 * 0.038


@pytest.fixture(scope="module")
def noise_free_data(demo_powder):
    # shared by the two noise-free round trips (the same virtual experiment)
    return td.experiments.simulate_experiment(
        demo_powder, output_rate=50, noise=0.0, repeat_scatter=0.0, cohesive_offset=250.0
    )


def truth_of(law, terms):
    return coefficients_in(law.law, terms)


def test_noise_free_round_trip_is_exact(demo_powder, noise_free_data):
    data = noise_free_data
    fit = td.fitting.fit_law(td.fitting.alpha_table(data), "full", bootstrap=0)
    estimate = np.array([fit.coefficients[t] for t in fit.terms])
    np.testing.assert_allclose(
        estimate, truth_of(demo_powder, fit.terms), rtol=0, atol=5e-6 * N_CM3
    )
    assert fit.r_squared > 0.999999


def test_li2013_terms_recover_the_published_coefficients(li2013_generic):
    # Li, Zhang and Goldman 2013 (literature.md s. 2), zeta = 1 N/cm^3
    published = {"A[0,0]": 0.206, "A[1,0]": 0.169, "B[1,1]": 0.212, "B[0,1]": 0.358,
                 "B[-1,1]": 0.055, "C[1,1]": -0.124, "C[0,1]": 0.253, "C[-1,1]": 0.007,
                 "D[1,0]": 0.088}  # fmt: skip
    law = li2013_generic
    data = td.experiments.simulate_experiment(
        law, output_rate=50, noise=0.0, repeat_scatter=0.0, rod_drag=80.0
    )
    fit = td.fitting.fit_law(td.fitting.alpha_table(data), terms="li2013", bootstrap=0)
    for term, value in published.items():
        assert fit.coefficients[term] / N_CM3 == pytest.approx(value, abs=5e-6)


def test_noisy_round_trip_within_tolerance(demo_powder):
    cohesive_offset = 300.0
    data = td.experiments.simulate_experiment(
        demo_powder, output_rate=50, seed=11, cohesive_offset=cohesive_offset
    )
    table = td.fitting.alpha_table(data)
    fit = td.fitting.fit_law(table, "full", bootstrap=200, seed=1)
    estimate = np.array([fit.coefficients[t] for t in fit.terms])
    np.testing.assert_allclose(estimate, truth_of(demo_powder, fit.terms), atol=0.025 * N_CM3)
    assert fit.r_squared > 0.99
    assert all(
        np.isfinite(fit.standard_errors[t]) and fit.standard_errors[t] > 0 for t in fit.terms
    )
    # the intercept of a horizontal plate pushed down is the cohesive_offset, within 10 %
    down = np.isclose(table.intrusion_angle, math.pi / 2) & np.isclose(table.attack_angle, 0)
    np.testing.assert_allclose(table.intercept_z[down], cohesive_offset, rtol=0.1)
    assert set(table.trial_count) == {3}
    # the cohesive_offset fitted back from all intercepts within 10 % (30 Pa) and within 3
    # standard errors, the standard error below 10 %; the material and provenance carry it
    assert fit.cohesive_offset == pytest.approx(cohesive_offset, rel=0.1)
    assert 0 < fit.cohesive_offset_error < 30.0
    assert abs(fit.cohesive_offset - cohesive_offset) < 3 * fit.cohesive_offset_error
    # the bootstrap interval (95 %) holds the estimate and the truth, and is wider than
    # +-1 classical standard error (x and z intercepts of a cell share their trials)
    low, high = fit.cohesive_offset_interval
    assert low < fit.cohesive_offset < high and low < cohesive_offset < high
    assert high - low > 2 * fit.cohesive_offset_error
    assert fit.material.provenance["cohesive_offset_confidence_interval_Pa"] == [low, high]
    assert fit.material.cohesive_offset == pytest.approx(fit.cohesive_offset)
    assert fit.material.provenance["cohesive_offset_Pa"] == pytest.approx(fit.cohesive_offset)
    assert fit.material.provenance["cohesive_offset_standard_error_Pa"] == pytest.approx(
        fit.cohesive_offset_error
    )


def test_noise_free_cohesion_round_trip_is_exact(noise_free_data):
    data = noise_free_data
    fit = td.fitting.fit_law(td.fitting.alpha_table(data), "full", bootstrap=0)
    assert fit.cohesive_offset == pytest.approx(250.0, abs=0.05)
    assert all(math.isnan(v) for v in fit.cohesive_offset_interval)  # bootstrap=0: no interval
    # without noise or scatter every resample is the same table: the interval is a point
    resampled = td.fitting.fit_law(td.fitting.alpha_table(data), "full", bootstrap=20)
    assert resampled.cohesive_offset_interval == pytest.approx((250.0, 250.0), abs=0.05)
    no = td.fitting.fit_law(
        td.fitting.alpha_table(data), "full", bootstrap=0, cohesive_offset=False
    )
    assert no.material.cohesive_offset == 0.0 and math.isnan(no.cohesive_offset)


def test_fit_cohesion_by_hand():
    # alpha_z0 = 2 N/m^3, alphas 1, 2, 2 -> u = alpha / alpha_z0 = 0.5, 1, 1;
    # intercepts 1, 2, 2 Pa lie on y = 2 u: c = 2 Pa, standard error 0
    c, se = td.fitting.fit_cohesive_offset([1.0, 2.0, 2.0], [1.0, 2.0, 2.0], 2.0)
    assert c == pytest.approx(2.0) and se == pytest.approx(0.0, abs=1e-12)
    # one more point y = 1.5 at u = 1: sum(u y) = 0.5 + 2 + 2 + 1.5 = 6, sum(u^2) = 3.25,
    # c = 6 / 3.25 = 1.846154 Pa; residuals 0.076923, 0.153846, 0.153846, -0.346154,
    # RSS = 0.005917 + 0.023669 + 0.023669 + 0.119822 = 0.173077, s^2 = RSS / 3 = 0.057692,
    # SE = sqrt(0.057692 / 3.25) = 0.133235 Pa
    c, se = td.fitting.fit_cohesive_offset([1.0, 2.0, 2.0, 1.5], [1.0, 2.0, 2.0, 2.0], 2.0)
    assert c == pytest.approx(1.846154, abs=1e-6)
    assert se == pytest.approx(0.133235, abs=1e-6)
    # nothing to estimate from: NaN
    assert all(math.isnan(v) for v in td.fitting.fit_cohesive_offset([np.nan], [1.0], 2.0))


def test_bootstrap_intervals_cover_at_about_their_nominal_rate(demo_powder):
    terms = td.laws.FULL_TERMS
    truth = truth_of(demo_powder, terms)
    beta = np.radians(np.tile([-60, -30, 0, 30, 60, 90], 4))
    gamma = np.radians(np.repeat([0, 30, 60, 90], 6))
    ax, az = demo_powder.alpha(beta, gamma)
    hits = 0
    seeds = 200
    for seed in range(seeds):
        rng = np.random.default_rng(seed)
        scatter = 0.01 * N_CM3
        repeats = {
            "alpha_x": ax[:, None] + scatter * rng.standard_normal((24, 3)),
            "alpha_z": az[:, None] + scatter * rng.standard_normal((24, 3)),
        }
        table = td.fitting.AlphaTable(beta, gamma, repeats)
        fit = td.fitting.fit_law(table, terms, bootstrap=300, seed=seed, confidence=0.9)
        low = np.array([fit.confidence_intervals[t][0] for t in terms])
        high = np.array([fit.confidence_intervals[t][1] for t in terms])
        hits += int(np.sum((low <= truth) & (truth <= high)))
    coverage = hits / (seeds * len(terms))
    assert 0.86 <= coverage <= 0.94, coverage


def test_rod_subtraction_changes_the_answer_by_the_rod_drag(demo_powder):
    rod_drag = 200.0  # N/m
    data = td.experiments.simulate_experiment(
        demo_powder, protocol=td.experiments.StudyProtocol(attack_angles=[0.0, 0.5],
        intrusion_angles=[math.pi / 2, math.pi / 4]), output_rate=50, noise=0.0,
        repeat_scatter=0.0, rod_drag=rod_drag,
    )  # fmt: skip
    with_rod = td.fitting.alpha_table(data)
    without = td.fitting.alpha_table(data, subtract_rod=False)
    ax, az = demo_powder.alpha(with_rod.attack_angle, with_rod.intrusion_angle)
    np.testing.assert_allclose(with_rod.alpha_z, az, rtol=1e-5)
    np.testing.assert_allclose(with_rod.alpha_x, ax, atol=1e-5 * N_CM3)
    # hand calculation: the rod adds rod_drag * sin(gamma) / A to alpha_z and
    # rod_drag * cos(gamma) / A to alpha_x (it opposes the motion)
    gamma = with_rod.intrusion_angle
    np.testing.assert_allclose(without.alpha_z - with_rod.alpha_z,
                               rod_drag * np.sin(gamma) / AREA, rtol=1e-5)  # fmt: skip
    np.testing.assert_allclose(without.alpha_x - with_rod.alpha_x,
                               rod_drag * np.cos(gamma) / AREA, rtol=1e-4, atol=1.0)  # fmt: skip
    assert np.min(without.alpha_z / with_rod.alpha_z) > 1.5  # it matters


def test_horizontal_drags_use_steady_state_at_three_depths(demo_powder):
    data = td.experiments.simulate_experiment(
        demo_powder, protocol=td.experiments.StudyProtocol(attack_angles=[0.0, 1.0],
        intrusion_angles=[0.0]), output_rate=50, noise=0.0, repeat_scatter=0.0,
    )  # fmt: skip
    drags = data.plates()
    assert sorted({round(t.drag_depth, 6) for t in drags}) == [0.03, 0.06, 0.09]
    table = td.fitting.alpha_table(data)
    ax, az = demo_powder.alpha(table.attack_angle, 0.0)
    # what is left of the transient 1 - exp(-travel / 5 mm) after 5 cm: < 1e-4
    np.testing.assert_allclose(table.alpha_x, ax, rtol=1e-4)
    np.testing.assert_allclose(table.alpha_z, az, rtol=1e-4)
    # without a steady-state window the start-up transient biases the slope low
    biased = td.fitting.alpha_table(data, steady_fraction=1.0)
    assert np.all(biased.alpha_z < az)


def test_sparse_grid_fails_naming_the_terms(li2013_generic):
    law = li2013_generic
    beta = np.radians([-60, -30, 0, 30, 60, 90])
    gamma = np.full(6, math.pi / 2)  # gamma = 90 deg only
    ax, az = law.alpha(beta, gamma)
    table = td.fitting.AlphaTable(beta, gamma, {"alpha_x": ax, "alpha_z": az})
    with pytest.raises(ValueError, match=r"cannot determine the alpha_z \(A/B\) terms") as info:
        td.fitting.fit_law(table, "full")
    assert "A[0,1]" in str(info.value)
    assert "A[0,0]" in str(info.value)  # A[0,0] and B[0,1] are both constant here
    with pytest.raises(ValueError, match=r"C/D"):
        td.fitting.fit_law(table, ["C[0,0]", "C[0,1]"])


def test_fit_options_are_checked(li2013_generic):
    law = li2013_generic
    beta = np.radians(np.tile([-60, 0, 60], 2))
    gamma = np.radians(np.repeat([45, 90], 3))
    ax, az = law.alpha(beta, gamma)
    table = td.fitting.AlphaTable(beta, gamma, {"alpha_x": ax, "alpha_z": az})
    with pytest.raises(ValueError, match="unknown term set 'fancy'"):
        td.fitting.fit_law(table, "fancy")
    with pytest.raises(ValueError, match="bootstrap"):
        td.fitting.fit_law(table, ["A[0,0]"], bootstrap=-1)
    with pytest.raises(TypeError, match="AlphaTable"):
        td.fitting.fit_law({"alpha_x": ax}, "li2013")


def test_material_json_carries_provenance_and_loads(tmp_path, demo_powder):
    data = td.experiments.simulate_experiment(
        demo_powder, protocol=td.experiments.StudyProtocol(), output_rate=25, seed=3
    )
    fit = td.fitting.fit_law(td.fitting.alpha_table(data), "full", bootstrap=50, name="demo-fit",
                             date="2026-12-13T00:00:00+00:00")  # fmt: skip
    path = td.materials.save(fit.material, tmp_path / "law.json")
    stored = json.loads(path.read_text())
    provenance = stored["provenance"]
    assert provenance["data_sha256"] == data.sha256
    assert provenance["term_set"] == "full" and len(provenance["terms"]) == 18
    assert provenance["r_squared"] == pytest.approx(fit.r_squared)
    assert provenance["date"] == "2026-12-13T00:00:00+00:00"
    assert provenance["synthetic_data"] is True and "SYNTHETIC" in stored["notes"]
    loaded = td.materials.load(path)
    for term in fit.terms:
        assert loaded.law.coefficient(term) == pytest.approx(fit.coefficients[term], rel=1e-12)
    body = td.geometry.plate(length=0.025, width=0.038)
    force = td.force_vs_depth(body, loaded, intrusion_angle=math.pi / 2, depths=[0.05]).force
    assert force[0, 1] == pytest.approx(float(loaded.alpha(0.0, math.pi / 2)[1]) * AREA * 0.05)


def test_alpha_table_csv_round_trip(tmp_path, demo_powder):
    data = td.experiments.simulate_experiment(
        demo_powder, protocol=td.experiments.StudyProtocol(attack_angles=[0.0, 0.6],
        intrusion_angles=[0.0, 1.0]), output_rate=25,
    )  # fmt: skip
    table = td.fitting.alpha_table(data)
    path = table.save(tmp_path / "alpha.csv")
    again = td.fitting.read_alpha_table(path)
    np.testing.assert_allclose(again.attack_angle, table.attack_angle, rtol=1e-9)
    for name, values in table.repeats.items():
        np.testing.assert_allclose(again.repeats[name], values, rtol=1e-9, atol=1e-12)
    assert dict(again.metadata) == dict(table.metadata)
    header = path.read_text().splitlines()
    assert header[0] == "# terradyn alpha table, version 1"
    assert any(
        line.startswith("beta_deg,gamma_deg,alpha_x_N_cm3,alpha_x_std_N_cm3") for line in header
    )


def test_too_few_samples_in_the_window_names_the_trial(demo_powder):
    data = td.experiments.simulate_experiment(
        demo_powder, protocol=td.experiments.StudyProtocol(attack_angles=[0.0],
        intrusion_angles=[math.pi / 2]), output_rate=25,
    )  # fmt: skip
    with pytest.raises(ValueError, match=r"trial 'b0_g90_r1': 0 samples between depths 20 and 30"):
        td.fitting.alpha_table(data, depth_window=(0.2, 0.3))
