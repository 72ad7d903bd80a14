"""Treers et al. (2021) projection on a tilted plate moving obliquely (v1 and v23 both
non-zero), against a hand calculation from literature.md section 4."""

from __future__ import annotations

import math

import numpy as np
import pytest

import terradyn as td
from terradyn.laws import ProjectedLaw


def _f1(s):  # Treers et al. 2021, as transcribed in literature.md section 4
    return (
        0.440850096954369
        * (math.tanh(3.62263982880971 * s - 1.60910808139526) + math.tanh(1.60910808139526))
        / 0.832324700111401
    )


def _f23(s):
    return (
        1.99392673405210
        * (math.atanh(1.61146827229181 * s - 0.973746396532650) + math.atanh(0.973746396532650))
        / 5.81083560370960
    )


def test_tilted_plate_oblique_motion_hand_value():
    # plate tilted 30 deg: n = (sin 30, 0, -cos 30); e2 = (1, 0, 0); e1 = e2 x z = (0, -1, 0)
    # unit velocity v = (0.48, 0.6, -0.64): v . e1 = -0.6 -> |v1| = 0.6, sign -1;
    # v23 = (0.48, 0, -0.64), |v23| = 0.8, in the (e2, z) plane along (0.6, -0.8):
    # gamma = atan2(0.8, 0.6) = 53.130 deg, beta = atan(0.5 / 0.866) = 30 deg.
    # Li 2013 generic law (zeta = 1 N/cm^3) at (30, 53.130) deg, term by term:
    g = math.atan2(0.8, 0.6)
    b = math.radians(30)
    alpha_z = (
        0.206
        + 0.169 * math.cos(2 * b)
        + 0.212 * math.sin(2 * b + g)
        + 0.358 * math.sin(g)
        + 0.055 * math.sin(-2 * b + g)
    )  # = 0.765280
    alpha_x = (
        -0.124 * math.cos(2 * b + g)
        + 0.253 * math.cos(g)
        + 0.007 * math.cos(-2 * b + g)
        + 0.088 * math.sin(2 * b)
    )  # = 0.283670
    assert alpha_z == pytest.approx(0.765280, abs=1e-6)
    assert alpha_x == pytest.approx(0.283670, abs=1e-6)
    alpha_y = 0.2  # chosen lateral coefficient [N/cm^3]
    # stress / depth = -f1 alpha_y e1 sign(v.e1) - f23 alpha_x e2 + f23 alpha_z z
    #                = (-f23 ax, -f1 ay * (-1) * (-1), f23 az) with e1 = (0, -1, 0)
    expected = np.array([-_f23(0.8) * alpha_x, -_f1(0.6) * alpha_y, _f23(0.8) * alpha_z]) * 1e6
    law = ProjectedLaw(td.materials.get("li2013-generic"), lateral=alpha_y * 1e6)
    n = [math.sin(b), 0.0, -math.cos(b)]
    got = law.stress_per_depth(n, [0.48, 0.6, -0.64])
    np.testing.assert_allclose(got, expected, rtol=1e-9)
    # the lateral part opposes the sideways motion (v_y > 0 -> stress_y < 0)
    assert got[1] < 0
