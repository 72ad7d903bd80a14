"""Touchdown against closed forms (literature.md section 5; hand derivations inline)."""

import numpy as np
import pytest
from scipy.optimize import brentq

import terradyn as td
from terradyn.dynamics import LanderLeg, touchdown
from terradyn.gravity import SURFACE_GRAVITY, at_gravity, surface_gravity
from terradyn.laws import RFT3DLaw
from terradyn.medium import InertiaWarning

N, RADIUS = 24, 0.15
AREA = N / 2 * RADIUS**2 * np.sin(2 * np.pi / N)  # bottom polygon of the disk pad [m^2]
PAD = td.geometry.disk(diameter=2 * RADIUS, n_around=N)
GENERIC = td.materials.get("li2013-generic")  # alpha_z(0, 90 deg) = 1e6 N/m^3 at 9.81


def _k(material, g):
    return material.vertical_scale * g / material.gravity * AREA


def _plate_closed_form(m, g, k, v0):
    """Quasi-static flat plate: m z'' = m g - k z (z = depth, down positive)."""
    sinkage = (m * g + np.sqrt((m * g) ** 2 + k * m * v0**2)) / k
    omega = np.sqrt(k / m)
    z_e = m * g / k
    # z(t) = z_e (1 - cos wt) + (v0 / w) sin wt; dz/dt = 0 at wt = pi - atan(v0 / (z_e w))
    stop = (np.pi - np.arctan2(v0, z_e * omega)) / omega
    return sinkage, stop


@pytest.mark.parametrize(
    ("m", "v0", "gravity"), [(100.0, 0.5, "moon"), (30.0, 0.8, "mars"), (250.0, 1.0, "earth")]
)
def test_flat_plate_quasi_static_closed_form(m, v0, gravity):
    g = surface_gravity(gravity)
    k = _k(GENERIC, g)
    result = touchdown(
        LanderLeg(mass=m, footpad=PAD), GENERIC, velocity=[0, 0, -v0], gravity=gravity
    )
    sinkage, stop = _plate_closed_form(m, g, k, v0)
    assert result.stopped
    assert result.sinkage == pytest.approx(sinkage, rel=1e-7)
    assert result.stop_time == pytest.approx(stop, rel=1e-7)
    assert result.peak_force == pytest.approx(k * sinkage, rel=1e-7)
    assert result.peak_deceleration == pytest.approx(k * sinkage / m - g, rel=1e-7)


def test_flat_plate_with_inertia_energy_solution():
    m, v0, g = 80.0, 3.0, 1.62
    material = td.Material(
        name="sand", law=RFT3DLaw(2.0e5), density=1600.0, inertia_coefficient=1.5
    )
    k = _k(material, g)
    c = 1.5 * 1600.0 * AREA  # lambda rho A [kg/m]
    # (m/2) du/dz = m g - k z - c u with u = w^2:  u = a + b z + C exp(-2 c z / m)
    b = -k / c
    a = m * g / c + k * m / (2 * c**2)

    def u(z):
        return a + b * z + (v0**2 - a) * np.exp(-2 * c * z / m)

    expected = brentq(u, 1e-9, 10.0)
    result = touchdown(
        LanderLeg(mass=m, footpad=PAD), material, velocity=[0, 0, -v0], gravity=g, inertia=True
    )
    assert result.sinkage == pytest.approx(expected, rel=1e-7)
    quasi = (m * g + np.sqrt((m * g) ** 2 + k * m * v0**2)) / k
    assert result.sinkage < quasi
    assert result.inertia


def test_sinkage_independent_of_g_and_time_scales_as_g_to_minus_half():
    # Altshuler et al. 2014 (literature.md section 5): alpha proportional to g, v0 = 0
    m = 50.0
    leg = LanderLeg(mass=m, footpad=PAD)
    names = ("earth", "mars", "moon", "enceladus")
    results = {name: touchdown(leg, GENERIC, velocity=[0, 0, 0], gravity=name) for name in names}
    k_earth = _k(GENERIC, 9.81)
    for name, result in results.items():
        g = SURFACE_GRAVITY[name]
        # from rest: z = z_e (1 - cos wt): sinkage 2 m g / k, stop at pi / w
        assert result.sinkage == pytest.approx(2 * m * 9.81 / k_earth, rel=1e-7)
        assert result.stop_time == pytest.approx(
            np.pi * np.sqrt(m / (k_earth * g / 9.81)), rel=1e-7
        )
        ratio = result.stop_time / results["earth"].stop_time
        assert ratio == pytest.approx((g / 9.81) ** -0.5, rel=1e-7)


def _crush_closed_form(m, g, k, v0, crush_force, stroke):
    z_c = crush_force / k  # soil force reaches the crush force
    w_c2 = v0**2 + 2 * g * z_c - k * z_c**2 / m
    a = crush_force / m - g
    if w_c2 / (2 * a) <= stroke:
        return z_c, w_c2 / (2 * a)
    w_e2 = w_c2 - 2 * a * stroke  # leg rigid again at depth z_c
    # w^2 = w_e2 + 2 g (z - z_c) - k (z^2 - z_c^2) / m = 0
    qa, qb, qc = k / m, -2 * g, -(w_e2 - 2 * g * z_c + k * z_c**2 / m)
    return (-qb + np.sqrt(qb**2 - 4 * qa * qc)) / (2 * qa), stroke


@pytest.mark.parametrize("stroke", [0.5, 0.02])
def test_crushable_stroke_force_limiter(stroke):
    m, v0, g, crush_force = 100.0, 1.0, 9.81, 2500.0
    k = _k(GENERIC, g)
    leg = LanderLeg(mass=m, footpad=PAD, crush_force=crush_force, stroke=stroke)
    result = touchdown(leg, GENERIC, velocity=[0, 0, -v0], gravity=g)
    sinkage, used = _crush_closed_form(m, g, k, v0, crush_force, stroke)
    assert result.sinkage == pytest.approx(sinkage, rel=1e-7)
    assert result.stroke_used == pytest.approx(used, rel=1e-7)
    if stroke == 0.5:
        assert result.peak_force == pytest.approx(crush_force, rel=1e-9)


def test_oblique_touchdown_is_mirror_symmetric():
    m = 60.0
    a = touchdown(
        LanderLeg(mass=m, footpad=PAD), GENERIC, velocity=[0.2, 0.1, -0.6], gravity="moon"
    )
    b = touchdown(
        LanderLeg(mass=m, footpad=PAD), GENERIC, velocity=[0.2, -0.1, -0.6], gravity="moon"
    )
    assert a.stopped and b.stopped
    assert b.sinkage == pytest.approx(a.sinkage, rel=1e-9)
    assert b.final_velocity == pytest.approx(a.final_velocity * [1, -1, 1], abs=1e-9)
    assert abs(a.final_velocity[0]) < 0.2  # the ground drags the sliding pad


def test_fast_quasi_static_touchdown_warns():
    with pytest.warns(InertiaWarning, match="Fr = v\\^2/\\(g L\\) = "):
        touchdown(
            LanderLeg(mass=100.0, footpad=PAD), GENERIC, velocity=[0, 0, -3.0], gravity="moon"
        )


def test_gravity_presets_and_scaling():
    # literature.md section 5
    assert SURFACE_GRAVITY == {
        "earth": 9.81,
        "mars": 3.71,
        "moon": 1.62,
        "titan": 1.35,
        "europa": 1.31,
        "enceladus": 0.113,
    }
    cohesive = td.Material(name="c", law=GENERIC.law, cohesive_offset=300.0)
    moon = at_gravity(cohesive, "moon")
    assert moon.vertical_scale == pytest.approx(1e6 * 1.62 / 9.81)
    assert moon.cohesive_offset == 300.0  # cohesion does not scale with g
    assert moon.gravity == 1.62
    rft = td.Material(
        name="r", law=RFT3DLaw.from_medium(bulk_density=1500.0, internal_friction=0.5)
    )
    assert at_gravity(rft, "mars").law.scale == pytest.approx(1500 * 3.71 * 59.75)
    with pytest.raises(ValueError, match="gravity: unknown body 'pluto'"):
        surface_gravity("pluto")
    with pytest.raises(ValueError, match="gravity"):
        surface_gravity(-1.0)


def test_touchdown_errors_name_the_argument():
    leg = LanderLeg(mass=10.0, footpad=PAD)
    with pytest.raises(ValueError, match="velocity: expected v_z <= 0"):
        touchdown(leg, GENERIC, velocity=[0, 0, 1.0])
    with pytest.raises(ValueError, match="mass"):
        LanderLeg(mass=0.0, footpad=PAD)
    with pytest.raises(TypeError, match="footpad"):
        LanderLeg(mass=1.0, footpad=td.geometry.plate(length=0.1, width=0.1))
    with pytest.raises(ValueError, match="stroke"):
        LanderLeg(mass=1.0, footpad=PAD, crush_force=100.0)
    crushable = LanderLeg(mass=10.0, footpad=PAD, crush_force=100.0, stroke=0.1)
    with pytest.raises(ValueError, match="vertical touchdown"):
        touchdown(crushable, GENERIC, velocity=[0.1, 0, -1.0])
    with pytest.raises(ValueError, match="density"):
        touchdown(leg, GENERIC, velocity=[0, 0, -0.1], inertia=True)
    with pytest.raises(TypeError, match="material"):
        touchdown(leg, GENERIC.law, velocity=[0, 0, -0.1])
