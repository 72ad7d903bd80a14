"""Sinkage is measured at the body's lowest point, not its lowest element centroid."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import terradyn as td


def test_cone_knows_its_tip():
    # cone(apex="down") puts the tip at the origin (its docstring); the lowest element
    # centroid sits a third of the first band higher, so it must not be used
    pad = td.geometry.cone(radius=0.1, height=0.1, n_height=2)
    assert pad.lowest_height() == 0.0
    assert pad.centres[:, 2].min() > 0.01
    turned = pad.transformed(
        rotation=Rotation.from_euler("x", 180, degrees=True), translation=(0, 0, 1.0)
    )
    assert turned.lowest_height() == pytest.approx(0.9)  # the base, now 0.1 below z = 1


@pytest.mark.filterwarnings("ignore::UserWarning")
def test_cone_sinkage_does_not_depend_on_the_mesh():
    # before the fix the sinkage went 7.8, 9.7, 10.7, 11.2 cm for n_height = 2, 4, 8, 16
    moon = td.gravity.at_gravity(td.materials.get("li2013-generic"), "moon")
    sinkage = []
    for n_height in (2, 8):
        pad = td.geometry.cone(radius=0.1, height=0.1, n_height=n_height)
        leg = td.dynamics.LanderLeg(mass=20.0, footpad=pad)
        sinkage.append(td.dynamics.touchdown(leg, moon, velocity=[0, 0, -0.5]).sinkage)
    assert sinkage[0] == pytest.approx(sinkage[1], rel=0.02)


def test_extruded_and_revolved_profiles_keep_their_lowest_point():
    wedge = td.geometry.wedge(length=0.06, height=0.03, width=0.02, n_elements=6)
    assert td.geometry.extrude(wedge).lowest_height() == pytest.approx(-0.03)
    pad = td.geometry.revolve(wedge)
    assert pad.lowest_height() == pytest.approx(float(np.min(wedge.endpoints()[0][:, 1])))
