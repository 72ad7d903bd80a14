"""The 6-DOF lander on compliant legs (terradyn.dynamics.lander, legs): the single
rigid leg reproduces touchdown, energy balance, symmetry, tip-over on slopes,
static support at rest (issue 12, items 1, 2 and 5)."""

import numpy as np
import pytest
from scipy.optimize import brentq
from scipy.spatial.transform import Rotation

import terradyn as td
from terradyn.dynamics import CompliantLeg, Lander, LanderLeg, land, symmetric_lander, touchdown
from terradyn.dynamics.legs import series_force
from terradyn.evaluator import Evaluator
from terradyn.gravity import at_gravity
from terradyn.laws import RFT3DLaw
from terradyn.surface import PlaneSurface

PAD = td.geometry.disk(diameter=0.3, n_around=12)
#: a compiled 3D-RFT medium (fast) at lunar gravity
SOIL = td.Material(name="soil", law=RFT3DLaw(1e6), gravity=1.62)


def _one_leg(leg, mass=100.0):
    return Lander(mass=mass, inertia=np.diag([5.0, 5.0, 3.0]), legs=[leg],
                  attachments=[[0.0, 0.0, 0.0]], axes=[[0.0, 0.0, -1.0]],
                  lengths=[0.5])  # fmt: skip


@pytest.mark.parametrize(("crush", "stroke"), [(None, 0.0), (400.0, 0.05)])
def test_the_single_rigid_leg_is_todays_touchdown(crush, stroke):
    reference = touchdown(LanderLeg(mass=100.0, footpad=PAD, crush_force=crush, stroke=stroke),
                          SOIL, velocity=[0, 0, -0.8])  # fmt: skip
    result = land(_one_leg(CompliantLeg(PAD, crush_force=crush, stroke=stroke)), SOIL,
                  velocity=[0, 0, -0.8], rtol=1e-10, method="DOP853", rest_speed=1e-7)  # fmt: skip
    assert result.at_rest and not result.tipped
    assert result.sinkages[0] == pytest.approx(reference.sinkage, rel=1e-7)
    assert result.peak_forces[0] == pytest.approx(reference.peak_force, rel=1e-7)
    assert result.strokes_used[0] == pytest.approx(reference.stroke_used, rel=1e-6, abs=1e-12)
    assert result.time_to_rest == pytest.approx(reference.stop_time, rel=1e-5)
    assert result.peak_deceleration == pytest.approx(reference.peak_deceleration, rel=1e-7)


def test_energy_balance_of_an_oblique_spinning_landing():
    """kinetic + potential at the start = at the end + soil + dampers + strokes (1e-3)."""
    leg = CompliantLeg(PAD, stiffness=1e5, damping=4e3, crush_force=900.0, stroke=0.05,
                       rotational_stiffness=50.0)  # fmt: skip
    lander = symmetric_lander(legs=3, span=2.5, mass=400.0, footpad=PAD, leg=leg, splay=0.2)
    result = land(lander, SOIL, velocity=[0.4, -0.2, -1.5], angular_velocity=[0.2, -0.1, 0.05],
                  attitude=Rotation.from_euler("xy", [0.05, -0.04]), max_time=0.6)  # fmt: skip
    energy = result.energy
    assert energy["soil"] > 0 and energy["dampers"] > 0 and energy["strokes"] > 0
    assert abs(energy["residual"]) < 1e-3 * energy["initial"]
    assert result.strokes_used.max() > 0


def test_a_symmetric_four_leg_landing_gives_four_equal_sinkages():
    leg = CompliantLeg(PAD, stiffness=1e5, damping=5e3)
    lander = symmetric_lander(legs=4, span=3.0, mass=600.0, footpad=PAD, leg=leg)
    result = land(lander, SOIL, velocity=[0, 0, -1.2])
    assert result.at_rest and not result.tipped
    assert result.sinkages.min() > 0.01
    assert np.ptp(result.sinkages) < 1e-9 * result.sinkages.mean()
    assert np.ptp(result.peak_forces) < 1e-9 * result.peak_forces.mean()
    assert result.final_tilt < 1e-8


@pytest.mark.parametrize(("slope_deg", "tips"), [(20.0, False), (40.0, True)])
def test_a_lander_at_rest_on_a_slope_tips_only_beyond_its_tip_angle(slope_deg, tips):
    """Static tip angle atan(r / h) = atan(1 / 1.5) = 33.7 deg (pads at radius 1 m,
    centre of mass 1.5 m above them, slope along a leg)."""
    leg = CompliantLeg(PAD, stiffness=2e5, damping=1e4)
    lander = symmetric_lander(legs=4, span=2.0, mass=500.0, footpad=PAD, leg=leg,
                              centre_height=1.5)  # fmt: skip
    slope = np.radians(slope_deg)
    result = land(lander, SOIL, velocity=[0, 0, 0], attitude=Rotation.from_euler("y", slope),
                  surface=PlaneSurface(slope=slope), max_time=1.5)  # fmt: skip
    assert result.tipped is tips
    if tips:
        assert result.tip_reason == "attitude"  # already outside at the start: it falls over
    else:
        assert result.final_tilt < np.radians(30.0)


def test_at_rest_each_pad_carries_its_load_within_its_support():
    """The rest rule: at rest the legs carry the weight, and every pad's support
    (the evaluator's force for the pad pushed along its leg) at its final depth
    is at least the load of its leg."""
    mass, g = 300.0, SOIL.gravity
    leg = CompliantLeg(PAD, stiffness=5e4, damping=3e3)
    lander = symmetric_lander(legs=3, span=2.0, mass=mass, footpad=PAD, leg=leg)
    result = land(lander, SOIL, velocity=[0, 0, -0.5], rest_acceleration=1e-4 * g)
    assert result.at_rest
    loads = result.leg_axial_forces[-1]
    assert loads.sum() == pytest.approx(mass * g, rel=1e-3)
    evaluator = Evaluator(PAD, at_gravity(SOIL, g))
    low = float(PAD.lowest_height())

    def support(depth):
        force, _ = evaluator.evaluate([0, 0, -depth - low], np.eye(3), [0, 0, -1e-3], [0, 0, 0])
        return force[2]

    for sinkage, load in zip(result.sinkages, loads, strict=True):
        assert support(sinkage) >= load
    # the static sinkage under the load is where support equals it; a landing
    # (any landing: the body must decelerate) reaches at least that depth
    static = brentq(lambda z: support(z) - loads[0], 1e-6, 1.0)
    assert support(static) == pytest.approx(loads[0], rel=1e-9)
    assert result.sinkages[0] >= static


def test_the_series_rule():
    # held: the trial force k s + d q below every yield force
    assert series_force(1e4, 100.0, 800.0, 0.01, 0.0, 0.1, 0.5, 500.0, 0.0, 0.0) == (
        150.0, 0.5, 0.0, 0.0)  # fmt: skip
    # the stroke is the weakest element: it crushes at its force, the pad is held
    force, spring, crush, pad = series_force(1e4, 100.0, 300.0, 0.01, 0.0, 0.1, 10.0, 500.0,
                                             0.0, 0.0)  # fmt: skip
    assert (force, spring, pad) == (300.0, 2.0, 0.0) and crush == pytest.approx(8.0)
    # stroke used up: the soil yields instead
    assert series_force(1e4, 100.0, 300.0, 0.01, 0.1, 0.1, 10.0, 500.0, 0.0, 0.0)[0] == 500.0
    # a rigid leg carries the soil force unless it reaches the crush force
    assert series_force(np.inf, 0.0, np.inf, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 250.0) == (
        250.0, 0.0, 0.0, 1.0)  # fmt: skip


def test_bad_legs_and_landers_are_named():
    with pytest.raises(ValueError, match="stiffness"):
        CompliantLeg(PAD, stiffness=-1.0, damping=1.0)
    with pytest.raises(ValueError, match="damping"):
        CompliantLeg(PAD, stiffness=1e4, damping=0.0)
    with pytest.raises(ValueError, match="stroke"):
        CompliantLeg(PAD, crush_force=100.0)
    with pytest.raises(ValueError, match="inertia"):
        Lander(mass=1.0, inertia=-np.eye(3), legs=[CompliantLeg(PAD)],
               attachments=[[0, 0, 0]], axes=[[0, 0, -1]], lengths=[1.0])  # fmt: skip


def test_support_margin_is_the_signed_distance_to_the_pads_polygon():
    from terradyn.dynamics.lander_kernel import support_margin

    square = np.array([[1.0, 1.0], [-1.0, 1.0], [-1.0, -1.0], [1.0, -1.0]])[[2, 0, 3, 1]]
    assert support_margin(square, 0.0, 0.0) == pytest.approx(1.0, abs=1e-15)
    assert support_margin(square, 0.5, 0.25) == pytest.approx(0.5, abs=1e-15)
    assert support_margin(square, 2.0, 0.0) == pytest.approx(-1.0, abs=1e-15)
    assert support_margin(square[:2], 0.0, 0.0) == np.inf
    lander = symmetric_lander(legs=3, span=2.0, mass=100.0, footpad=td.geometry.disk(diameter=0.2))
    # an equilateral triangle of circumradius 1: its inradius is 1/2
    assert lander.support_margin() == pytest.approx(0.5, abs=1e-12)
