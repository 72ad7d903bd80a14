"""The three MuJoCo examples run headless and their cross-checks hold (issue 13,
item 3): (a) the single-wheel rig against dynamics.wheel.steady_state within 3 %,
(b) the lander leg against dynamics.touchdown within 2 % (tested to 0.4 %), (c) the
RHex-like robot walks forward on sand."""

from __future__ import annotations

import pytest

from _examples import example

pytest.importorskip("mujoco", reason="the MuJoCo examples need terradyn[mujoco]")


@pytest.mark.parametrize(("slip", "duration"), [(0.3, 1.0), (-0.3, 1.0), (0.6, 2.0)])
def test_wheel_rig_matches_the_steady_state(slip, duration):
    """Driving, braking and high slip, 40 N on a 0.1 m smooth wheel: the rig's
    time-averaged drawbar pull and sinkage within 3 % of steady_state at the slip
    the rig ran (seen, pull and sinkage: 0.5 % and 0.3 % at 0.3, 1.3 % and 1.3 % at
    -0.3, 0.1 % and 0.4 % at 0.6; the deeper-sinking high slip needs 2 s to settle).
    Zero slip is not a cross-check: docs/mujoco.md, "Examples"."""
    result = example("mujoco_wheel_rig").main(slip=slip, duration=duration)
    assert result["slip"] == pytest.approx(slip, abs=0.002)
    assert result["load_N"] == pytest.approx(40.0)
    assert result["drawbar_pull_error"] < 0.03
    assert result["sinkage_error"] < 0.03
    assert (result["drawbar_pull_mujoco_N"] > 0) == (slip > 0)  # driving pulls, braking drags


def test_lander_leg_matches_touchdown():
    """20 kg on a 0.2 m pad at 0.5 m/s: sinkage within 0.4 % of touchdown (the issue
    asks 2 %; seen 0.1 %: a coupling that lagged one step, mj_step then apply, gives
    0.7 % at this 0.2 ms step and would pass 2 %), then at rest under its load (no
    chatter, no creep)."""
    result = example("mujoco_lander_leg").main()
    assert result["relative_error"] < 0.004
    assert 0.02 < result["sinkage_mujoco_m"] < 0.03
    assert abs(result["rest_drift_m"]) < 1e-9
    assert result["rest_force_spread"] < 1e-9


def test_rhex_like_robot_walks_on_sand():
    """Three leg turns in 3 s: the robot moves forward (seen 0.20 m), stays upright and
    on the surface (its torso centre never below half its height, 2 cm, by more than
    the 4 mm its belly may sink)."""
    result = example("mujoco_rhex_walk").main()
    assert result["turns"] == pytest.approx(3.0, rel=0.01)
    assert result["distance_m"] > 0.1
    assert abs(result["lateral_m"]) < 0.3 * result["distance_m"]
    assert result["upright"]
    assert result["lowest_height_m"] > 0.015
