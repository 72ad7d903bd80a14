"""The dynamic-RFT term on an oblique, tilted element (not only n parallel to v)."""

from __future__ import annotations

import numpy as np
import pytest

from terradyn.forces import element_stresses
from terradyn.laws import RFT3DLaw


def test_inertial_stress_is_minus_lambda_rho_normal_speed_squared_along_n():
    # plate tilted 30 deg about y, outward normal n = (sin 30, 0, -cos 30) = (0.5, 0, -0.8660);
    # velocity v = (1.0, 0.5, -2.0) m/s: v . n = 0.5 + 1.7321 = 2.2321 m/s (leading)
    # lambda rho = 1500 kg/m^3: extra stress = -1500 * 2.2321^2 * n
    #   = -7473.1 * (0.5, 0, -0.8660) = (-3736.5, 0, +6471.9) Pa (hand calculation)
    n = np.array([[np.sin(np.radians(30)), 0.0, -np.cos(np.radians(30))]])
    v = np.array([[1.0, 0.5, -2.0]])
    law = RFT3DLaw(1.0e6)
    quasi, lead = element_stresses(n, v, [0.04], law)
    dynamic, _ = element_stresses(n, v, [0.04], law, inertia=1500.0)
    assert lead.tolist() == [True]
    extra = dynamic - quasi
    assert extra[0] == pytest.approx([-3736.5, 0.0, 6471.9], abs=0.2)
    # it depends on (v . n)^2, not |v|^2 = 5.25 m^2/s^2, and acts along n, not along -v
    assert np.linalg.norm(extra[0]) == pytest.approx(1500 * (0.5 + np.sqrt(3)) ** 2, rel=1e-12)


def test_inertial_stress_vanishes_on_trailing_and_dry_elements():
    n = np.array([[0.0, 0.0, -1.0], [0.0, 0.0, -1.0]])
    v = np.array([[0.0, 0.0, 1.0], [0.0, 0.0, -1.0]])  # first trails (moves up)
    law = RFT3DLaw(1.0e6)
    dynamic, lead = element_stresses(n, v, [0.05, 0.0], law, inertia=1500.0)  # second dry
    assert lead.tolist() == [False, True]
    assert dynamic.tolist() == [[0.0, 0.0, 0.0], [0.0, 0.0, 0.0]]
