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


def test_force_vs_depth_flags_depths_in_cm_and_an_extraction():
    """Regression (issue 10): ``depths=[5]`` for a 3 cm plate (5 cm meant) gave 730 N
    without a word; and (issue 11) an extraction outside the measured gamma range warns."""
    from terradyn.geometry.plausibility import PlausibilityWarning

    forget_warnings()
    plate = td.geometry.plate(length=0.03, width=0.03)
    material = td.materials.get("demo-powder")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        td.force_vs_depth(plate, material, intrusion_angle=np.pi / 2, depths=[5.0])
        td.force_vs_depth(plate, material, intrusion_angle=-np.pi / 4, depths=[0.02])
    plausibility = [str(w.message) for w in caught if issubclass(w.category, PlausibilityWarning)]
    assert len(plausibility) == 1 and "5 m" in plausibility[0]
    assert any("intrusion angle -45 deg" in m for m in _messages(caught))
