"""The rest rule of the MuJoCo coupling (docs/mujoco.md, "The rest rule"): a
pad resting under load neither chatters nor sinks for ever; the ramp alone
creeps; the hold yields to a load the bed cannot carry and lets go of a body
that leaves (issue 13, item 3)."""

from __future__ import annotations

import numpy as np
import pytest

from _examples import example

mujoco = pytest.importorskip("mujoco", reason="the MuJoCo coupling needs terradyn[mujoco]")

from terradyn.integrations.mujoco import GranularTerrain  # noqa: E402
from terradyn.laws import RFT3DLaw  # noqa: E402

LAW = RFT3DLaw(1.0e6)
MASS, RADIUS, HALF = 5.0, 0.05, 0.01
PAD = f"""
<mujoco>
  <option timestep="0.001"/>
  <worldbody>
    <body name="pad" pos="0 0 {HALF}"><freejoint/>
      <geom type="cylinder" size="{RADIUS} {HALF}" mass="{MASS}"/></body>
  </worldbody>
</mujoco>
"""


def settle(*, hold, seconds=0.4):
    model = mujoco.MjModel.from_xml_string(PAD)
    data = mujoco.MjData(model)
    terrain = GranularTerrain(model, ["pad"], LAW, hold=hold)
    terrain.step(data, round(seconds / model.opt.timestep))
    return model, data, terrain


def trace(model, data, terrain, seconds):
    heights, forces = [], []
    for _ in range(round(seconds / model.opt.timestep)):
        terrain.step(data)
        heights.append(data.xipos[1, 2])
        forces.append(terrain.forces[0, 0, 2])
    return np.array(heights), np.array(forces)


def test_a_loaded_pad_rests_without_chatter_or_creep():
    """After settling, one more second: the height does not change (to 1e-9 m)
    and the bed carries the weight exactly, every step."""
    model, data, terrain = settle(hold=True)
    heights, forces = trace(model, data, terrain, 1.0)
    weight = MASS * 9.81
    assert terrain.holding.all()
    assert np.ptp(heights) < 1e-9
    assert np.abs(forces - weight).max() < 1e-6 * weight
    # released at rest on the surface, the pad stops where the bed's work equals the
    # drop's: (1/2) K d^2 = W d with K = 0.8758 xi_n A (3D-RFT, flat face pushed straight
    # down: the Agarwal et al. 2023 coefficients; bottom face of the 24-gon), d = 2 W / K;
    # the hold keeps it there (quasi-static RFT is rigid-plastic: no rebound)
    depth = HALF - heights[-1]
    area = 0.5 * 24 * RADIUS**2 * np.sin(2 * np.pi / 24)
    assert depth == pytest.approx(2 * weight / (0.875760758 * 1e6 * area), rel=0.01)


def test_the_ramp_alone_creeps():
    """Without the hold the force at rest is 0: the pad keeps sinking (at the speed
    at which the ramped force carries it) and, at this step, chatters about it."""
    model, data, terrain = settle(hold=False)
    heights, forces = trace(model, data, terrain, 1.0)
    assert heights[0] - heights[-1] > 1e-4  # [m] in one second
    assert heights[-1] < heights[-101]  # still sinking in the last 0.1 s
    assert np.std(forces[-100:]) > 0.01 * MASS * 9.81


def test_the_hold_yields_to_a_load_the_bed_cannot_carry():
    """Triple the gravity: the held pad sinks on (at the RFT force) and stops where
    the bed's work from the first depth equals the drop's, (1/2) K (d2^2 - d1^2) =
    3 W (d2 - d1): d2 = 6 W / K - d1 = 2 d1; then it rests again."""
    model, data, terrain = settle(hold=True)
    first = HALF - data.xipos[1, 2]
    model.opt.gravity[2] *= 3.0
    heights, forces = trace(model, data, terrain, 0.3)
    second = HALF - heights[-1]
    assert second == pytest.approx(2 * first, rel=0.01)
    assert np.ptp(heights[-100:]) < 1e-9
    assert forces[-1] == pytest.approx(3 * MASS * 9.81, rel=1e-6)


def test_the_hold_lets_go_of_a_body_that_leaves():
    """Gravity turned upward: the bed does not hold the pad down (no suction)."""
    model, data, terrain = settle(hold=True)
    start = data.xipos[1, 2]
    model.opt.gravity[2] = 9.81
    heights, forces = trace(model, data, terrain, 0.1)
    assert not terrain.holding.any()
    free_flight = 0.5 * 9.81 * 0.1**2
    assert heights[-1] - start > 0.9 * free_flight
    assert forces[-1] == 0.0


def test_a_wheel_on_its_rig_rests_under_load_and_drives_off():
    """The articulated case (carriage, sled, wheel; examples/mujoco_wheel_rig.py)
    with both servos at zero speed: the wheel sinks, is held and carries its 40 N
    exactly, without creep; commanded to roll, it leaves the hold and rolls."""
    model, _, _ = example("mujoco_wheel_rig").rig_model()  # 40 N, 5e-4 s steps
    data = mujoco.MjData(model)
    terrain = GranularTerrain(model, ["wheel"], LAW)
    terrain.step(data, 400)
    wheel = model.body("wheel").id
    heights, forces = [], []
    for _ in range(1000):
        terrain.step(data)
        heights.append(data.xipos[wheel, 2])
        forces.append(terrain.forces[0, 0, 2])
    assert terrain.holding.all()
    assert np.ptp(heights) < 1e-9
    assert np.abs(np.array(forces) - 40.0).max() < 1e-6 * 40.0
    data.ctrl[:] = 0.07, 2.0  # slip 0.3 at 0.2 m/s rim speed
    terrain.step(data, 400)
    assert not terrain.holding.any()
    assert data.qvel[2] == pytest.approx(2.0, rel=1e-3)
    assert data.qvel[0] == pytest.approx(0.07, rel=1e-2)  # the servo gives way by pull / kv


FEET = """
<mujoco>
  <option timestep="0.001"><flag energy="enable"/></option>
  <worldbody>
    <body name="torso" pos="0 0 0.06"><freejoint/>
      <geom type="box" size="0.1 0.1 0.01" mass="2" contype="0" conaffinity="0"/>
      {feet}
    </body>
  </worldbody>
</mujoco>
"""


def test_feet_of_one_body_share_the_load_and_the_hold_adds_no_energy():
    """Four feet welded to one torso (one kinematic tree), all held: together they
    carry the weight once (to 1e-6), the body neither rises nor sinks, and its
    mechanical energy grows by no more than the springs' elastic energy.  (Each
    foot's spring loaded with the whole weight, as a per-body hold does, carried
    23.88 N for 23.54 N and lifted the body 0.44 mm in a second.)"""
    feet = "".join(
        f'<body name="f{i}" pos="{0.08 * np.cos(i * np.pi / 2):.4f} '
        f'{0.08 * np.sin(i * np.pi / 2):.4f} -0.05">'
        '<geom type="cylinder" size="0.02 0.01" mass="0.1"/></body>'
        for i in range(4)
    )
    model = mujoco.MjModel.from_xml_string(FEET.format(feet=feet))
    data = mujoco.MjData(model)
    terrain = GranularTerrain(model, [f"f{i}" for i in range(4)], LAW)
    energies, heights = [], []
    for _ in range(600):
        terrain.step(data)
        energies.append(data.energy.sum())
        heights.append(data.xipos[1, 2])
    energies, heights = np.array(energies), np.array(heights)
    assert terrain.holding.all()
    weight = model.body_mass.sum() * 9.81
    assert terrain.forces[0, :, 2].sum() == pytest.approx(weight, rel=1e-6)
    assert np.ptp(heights[-300:]) < 1e-9
    # any rise over an earlier value: at most the springs' elastic energy at the
    # static deflection g / w0^2, W g / (2 w0^2) = 1.3e-3 J (seen 9.4e-5 J while
    # settling; the per-body hold gained 1e-2 J per second), none once at rest
    gained = energies - np.minimum.accumulate(energies)
    assert gained.max() < weight * 9.81 / (2 * (0.3 / model.opt.timestep) ** 2)
    assert np.ptp(energies[-300:]) < 1e-9


@pytest.mark.parametrize(("sideways", "slides"), [(0.2, False), (0.5, True)])
def test_a_held_pad_slides_when_the_bed_cannot_carry_its_load_sideways(sideways, slides):
    """The settled 5 kg pad (14.4 mm deep) with a sideways gravity: at 0.2 g the load
    lies inside the bed's yield polygon (moving down and sideways the bed resists
    (-26, 88) N, more than the (9.8, 49) N load) and the pad stays; at 0.5 g it does
    not, and the pad slides (26 mm in 0.3 s, as without the hold; the spring's own
    direction alone, mostly down, resists 98 N and held it)."""
    model, data, terrain = settle(hold=True)
    start = data.xipos[1, 0]
    model.opt.gravity[0] = sideways * 9.81
    terrain.step(data, 300)
    moved = data.xipos[1, 0] - start
    if slides:
        assert moved > 0.01 and not terrain.holding.any()
    else:
        assert 0 < moved < 1e-4 and terrain.holding.all()  # the spring's deflection only
        assert terrain.forces[0, 0] == pytest.approx([-sideways * MASS * 9.81, 0, MASS * 9.81])


def test_a_new_time_step_keeps_the_hold():
    """Halving the time step re-seats the springs at the new w0 = 0.3 / dt (a
    regression check: the old springs were also stable here): the pad stays within
    the spring's static deflection at the old step, g / w0^2, and carries its weight."""
    model, data, terrain = settle(hold=True)
    before = data.xipos[1, 2]
    model.opt.timestep /= 2
    heights, forces = trace(model, data, terrain, 0.1)
    assert terrain.holding.all()
    assert np.abs(heights - before).max() < 9.81 / (0.3 / 1e-3) ** 2
    assert forces[-1] == pytest.approx(MASS * 9.81, rel=1e-6)


def test_environments_keep_their_own_holds():
    """Two environments through one terrain, one pad released on the surface and one
    dropped at 0.3 m/s: each follows exactly the run it makes alone (hold state,
    joint inertia and re-seating per environment)."""
    model = mujoco.MjModel.from_xml_string(PAD)
    datas = [mujoco.MjData(model) for _ in range(2)]
    datas[1].qvel[2] = -0.3
    together = GranularTerrain(model, ["pad"], LAW)
    alone = [GranularTerrain(model, ["pad"], LAW) for _ in range(2)]
    singles = [mujoco.MjData(model) for _ in range(2)]
    singles[1].qvel[2] = -0.3
    for _ in range(300):
        together.step(datas)
        for terrain, data in zip(alone, singles, strict=True):
            terrain.step(data)
    assert together.holding.all()
    for data, single in zip(datas, singles, strict=True):
        assert data.qpos == pytest.approx(single.qpos, abs=1e-12)
    assert datas[1].qpos[2] < datas[0].qpos[2] - 1e-3  # the dropped pad sank deeper


def test_a_wheel_driven_slower_than_the_rest_speed_is_not_dragged_by_the_hold():
    """The rig wheel driven at a rim speed of 3 mm/s (slip 0.3), below the 5 mm/s rest
    speed: the hold catches it, the drive overloads the spring and the wheel is let go
    (and not caught again while it moves on), so its drawbar pull is the ramp's, as
    with hold=False (seen 1.85 and 1.91 N over the last 0.3 s of 0.6 s; held on 1 of
    those 600 steps).  Before, the wheel stayed held on 94 % of its steps and the
    spring dragged it at -50 N."""
    model, _, outer = example("mujoco_wheel_rig").rig_model()  # 40 N, 5e-4 s steps
    pulls, held = {}, {}
    for hold in (True, False):
        data = mujoco.MjData(model)
        data.ctrl[:] = data.qvel[0], data.qvel[2] = 0.7 * 0.003, 0.003 / outer
        terrain = GranularTerrain(model, ["wheel"], LAW, hold=hold)
        forces, holding = [], []
        for step in range(1200):
            terrain.step(data)
            if step >= 600:
                forces.append(terrain.forces[0, 0, 0])
                holding.append(terrain.holding[0, 0])
        pulls[hold], held[hold] = np.mean(forces), np.mean(holding)
    assert held[True] < 0.01
    assert pulls[False] > 1.0
    assert pulls[True] == pytest.approx(pulls[False], rel=0.05)
