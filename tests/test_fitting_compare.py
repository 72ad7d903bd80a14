"""Comparing media and the superposition check, against published and hand values."""

from __future__ import annotations

import math

import numpy as np
import pytest

import terradyn as td
from terradyn.fitting.compare import horizontal_vertical_ratio, law_maps, scaled_coefficients
from terradyn.fitting.validation import validate_forces


def test_ratio_of_the_li_generic_law(li2013_generic):
    # literature.md s. 2: alpha_x(90, 0) = 0.3700 and alpha_z(0, 90) = 1 (zeta = 1)
    assert horizontal_vertical_ratio(li2013_generic) == pytest.approx(0.3700, abs=5e-5)
    # zeta cancels in the ratio
    assert horizontal_vertical_ratio(
        td.materials.get("li2013-generic", zeta=0.33)
    ) == pytest.approx(0.3700, abs=5e-5)


def test_ratio_of_the_demo_powder_is_larger(demo_powder):
    # hand calculation from the preset: alpha_x(90, 0) = 0.25 (C11 (-1) + C01 + C-11 (-1))
    # = 0.25 (0.08 + 0.42 - 0.01) and alpha_z(0, 90) = 0.25 (0.30 + 0.10 + 0.18 + 0.38 + 0.04)
    # -> 0.49 / 1.00
    assert horizontal_vertical_ratio(demo_powder) == pytest.approx(0.49)


def test_scaled_coefficients_divide_by_the_vertical_scale():
    scaled = scaled_coefficients(td.materials.get("poppy-lp"))
    # poppy seeds, loosely packed: alpha_z(0, 90) = 0.254 N/cm^3 (literature.md s. 2)
    assert scaled["A[0,0]"] == pytest.approx(0.051 / 0.254)
    assert scaled["C[0,1]"] == pytest.approx(0.057 / 0.254)
    assert scaled["A[0,1]"] == 0.0  # a term the law does not hold
    generic = scaled_coefficients(td.materials.get("li2013-generic", zeta=0.5))
    assert generic["B[0,1]"] == pytest.approx(0.358)


def test_law_maps_and_their_difference(demo_powder, li2013_generic):
    first, second = demo_powder, li2013_generic
    difference = law_maps(first) - law_maps(second)
    assert difference.alpha_z.shape == (91, 181)
    j, i = 90, 90  # gamma = 90 deg, beta = 0
    assert difference.alpha_z[j, i] == pytest.approx(0.25e6 - 1.0e6)


def test_validation_of_an_exact_and_a_scaled_curve(demo_powder):
    law = demo_powder
    body = td.geometry.curved_plate(chord=0.06, sagitta=0.015, width=0.038)
    depth = np.linspace(0.0, 0.05, 26)
    exact = td.force_vs_depth(body, law, intrusion_angle=math.radians(45), depths=depth).force
    same = validate_forces(body, law, depth=depth, force=exact, intrusion_angle=math.radians(45))
    assert same.rmse == {"fx": 0.0, "fz": 0.0} and same.r_squared["fz"] == 1.0
    scaled = validate_forces(
        body, law, depth=depth, force=1.1 * exact, intrusion_angle=math.radians(45)
    )
    # hand calculation: residual 0.1 F -> RMSE = 0.1 rms(F), normalised = 0.1 rms(F) / (1.1 max F)
    fz = exact[:, 1]
    assert scaled.rmse["fz"] == pytest.approx(0.1 * np.sqrt(np.mean(fz**2)))
    assert scaled.normalised_error["fz"] == pytest.approx(
        0.1 * np.sqrt(np.mean(fz**2)) / (1.1 * np.max(np.abs(fz)))
    )
    with pytest.raises(ValueError, match="force: expected shape"):
        validate_forces(body, law, depth=depth, force=exact[:5], intrusion_angle=1.0)


def test_figures_are_made_without_a_display(tmp_path, demo_grid_dataset):
    """The one fitting figure no command draws: the stress lines of the drag trials
    (gamma = 0).  Every other figure of :mod:`terradyn.plotting.fitting` is drawn in
    its own figure and saved headless by the commands' tests (``fit --report``: trial
    forces, stress lines at the report's angle, alpha maps, residuals, coefficients in
    test_fitting_cli.py and test_fitting_trust.py; ``compare -o``: both law comparisons
    and the scaled coefficients in test_fitting_cli.py), and into given axes by
    test_plotting_figures.py."""
    from terradyn.plotting import fitting as figures
    from terradyn.plotting._backend import save

    data = demo_grid_dataset
    table = td.fitting.alpha_table(data)
    drawn = figures.plot_stress_lines(data, table, attack_angle=0.0, intrusion_angle=0.0)
    path = save(drawn.figure, tmp_path / "drag_lines.png")
    assert path.stat().st_size > 1000
