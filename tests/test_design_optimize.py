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
