"""design.optimisation: the area constraint is geometry only and equals evaluate's area."""

from __future__ import annotations

import numpy as np

import terradyn as td
from terradyn.design.optimisation import contact_area, evaluate


def test_contact_area_is_the_area_that_evaluate_reports():
    family = td.design.FootpadFamily(levels=(0.01, 0.02), columns=(0.02, 0.04))
    depths = family.control_depths(np.arange(family.size))
    _, area = evaluate(
        family, td.materials.get("demo-powder"), depths, intrusion_angles=[np.pi / 4]
    )
    np.testing.assert_array_equal(contact_area(family, depths, max_depth=0.05), area)
    assert np.all(area > 0)


def test_the_grid_read_from_a_sweep_table_is_the_grid_evaluated_here():
    """grid_objective reads the same numbers the optimiser evaluates (bit for bit),
    so handing it over changes no result; a table missing shapes is refused."""
    import pytest

    from terradyn.design.optimisation import grid_objective, optimize

    family = td.design.FootpadFamily(levels=(0.01, 0.02, 0.03), columns=(0.02, 0.04))
    material = td.materials.get("demo-powder")
    angles = np.radians([30.0, 90.0])
    table = td.design.sweep(
        td.design.SweepSpec(family, material, intrusion_angles=angles, n_depths=41)
    ).table
    for metric in ("force", "stress"):
        value, area = grid_objective(
            table, intrusion_angles=angles, size=family.size, metric=metric
        )
        expected = evaluate(family, material, family.control_depths(np.arange(family.size)),
                            intrusion_angles=angles, n_depths=41, metric=metric)  # fmt: skip
        np.testing.assert_array_equal(value, expected[0])
        np.testing.assert_array_equal(area, expected[1])
    options = dict(intrusion_angles=angles, n_depths=41, area_budget=float(np.median(area)),
                   max_iterations=4, population_size=4)  # fmt: skip
    grid = grid_objective(table, intrusion_angles=angles, size=family.size)
    handed = optimize(family, material, grid=grid, **options)
    evaluated = optimize(family, material, **options)
    for name, value in vars(evaluated).items():
        np.testing.assert_array_equal(getattr(handed, name), value, err_msg=name)
    with pytest.raises(ValueError, match="every shape"):
        grid_objective(table.slice(1), intrusion_angles=angles, size=family.size)
