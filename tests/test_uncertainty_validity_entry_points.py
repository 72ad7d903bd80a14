"""The entry points check the material's measured range (issue 11, item 3): a sweep at an
extraction angle and a touchdown faster than the plates were pushed warn, naming it."""

import warnings

import numpy as np

import terradyn as td
from terradyn.validity import ValidityWarning, forget_warnings


def _messages(caught):
    return [str(w.message) for w in caught if issubclass(w.category, ValidityWarning)]


def test_a_sweep_at_an_extraction_angle_warns_once():
    forget_warnings()
    family = td.design.FootpadFamily(levels=(0.01, 0.02), columns=(0.02, 0.04))
    material = td.materials.get("demo-powder")  # measured at gamma 0..90 deg
    spec = td.design.SweepSpec(family, material, intrusion_angles=np.radians([-30.0, 45.0]))
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        td.design.sweep(spec)
        td.design.sweep(spec)
    messages = _messages(caught)
    assert len(messages) == 1
    assert "intrusion angle -30 deg" in messages[0] and "demo-powder" in messages[0]


def test_a_touchdown_faster_than_the_measured_speed_warns():
    forget_warnings()
    material = td.materials.get("demo-powder")  # pushed at 1 cm/s
    leg = td.dynamics.LanderLeg(mass=5.0, footpad=td.geometry.disk(diameter=0.1))
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        td.dynamics.touchdown(leg, material, velocity=[0.0, 0.0, -0.3])
    messages = _messages(caught)
    assert any("speed" in m and "demo-powder" in m for m in messages), messages
