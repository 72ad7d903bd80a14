"""A single-wheel test rig on sand in MuJoCo, against terradyn's steady state
(docs/mujoco.md, example a).

The rig: a carriage driven along x at a set speed ``v`` (velocity actuator),
a sled on it that slides freely in z and carries the load, and the wheel on
the sled, driven about its axle at a set rate ``omega`` (velocity actuator).
The slip is set by the two speeds, ``s = 1 - v / (omega R)`` (driving) or
``s = omega R / v - 1`` (braking).  The wheel is terradyn's parametric wheel
(:func:`terradyn.geometry.wheel_mesh`) given to MuJoCo as a mesh geom; the
terrain converts the model's mesh back to elements.  Once the sinkage has
settled, the drawbar pull and the sinkage, averaged over the last part of the
run, are compared with :func:`terradyn.dynamics.wheel.steady_state` at the
slip the rig actually ran (from the mean joint speeds) and the same load.

Run: ``python examples/mujoco_wheel_rig.py`` (headless, a few seconds).
"""

from __future__ import annotations

import numpy as np

MODEL = """
<mujoco model="single-wheel rig">
  <option timestep="{timestep}" gravity="0 0 -9.81" integrator="implicitfast"/>
  <asset>
    <mesh name="wheel" vertex="{vertices}" face="{faces}"/>
  </asset>
  <worldbody>
    <body name="carriage" pos="0 0 {height}">
      <joint name="travel" type="slide" axis="1 0 0"/>
      <inertial pos="0 0 0" mass="10" diaginertia="1 1 1"/>
      <body name="sled">
        <joint name="sinkage" type="slide" axis="0 0 1"/>
        <inertial pos="0 0 0" mass="{sled_mass}" diaginertia="0.01 0.01 0.01"/>
        <body name="wheel">
          <joint name="axle" type="hinge" axis="0 1 0"/>
          <geom name="wheel" type="mesh" mesh="wheel" mass="{wheel_mass}"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <velocity name="carriage" joint="travel" kv="{gain}"/>
    <velocity name="motor" joint="axle" kv="{gain}"/>
  </actuator>
</mujoco>
"""


def rig_model(*, radius=0.1, width=0.06, n_around=48, n_across=2, timestep=5e-4, load=40.0,
              wheel_mass=1.0, gain=1e5):  # fmt: skip
    """The rig as a MuJoCo model with terradyn's wheel mesh.

    Parameters
    ----------
    radius, width : float
        Wheel [m].
    n_around, n_across : int
        Sides of the rim polygon, and divisions across the tread.
    timestep : float
        MuJoCo step [s].
    load : float
        Weight of sled and wheel under g = 9.81 m/s^2 [N].
    wheel_mass : float
        [kg].
    gain : float
        Gain of both velocity actuators.

    Returns
    -------
    (mujoco.MjModel, Elements, float)
        The model, the wheel as terradyn elements, its outer radius [m] (the
        carriage's height, so the wheel starts touching the surface).
    """
    import mujoco

    import terradyn as td
    from terradyn.geometry import outer_radius, wheel_mesh

    vertices, faces = wheel_mesh(radius=radius, width=width, n_around=n_around,
                                 n_across=n_across)  # fmt: skip
    body = td.geometry.from_triangles(vertices, faces)
    outer = outer_radius(body)
    model = mujoco.MjModel.from_xml_string(MODEL.format(
        timestep=timestep, height=outer, sled_mass=load / 9.81 - wheel_mass,
        wheel_mass=wheel_mass, gain=gain,
        vertices=" ".join(f"{x:.9g}" for x in vertices.ravel()),
        faces=" ".join(str(i) for i in faces.ravel()),
    ))  # fmt: skip
    return model, body, outer


def main(*, slip=0.3, load=40.0, radius=0.1, width=0.06, rim_speed=0.2, duration=1.0,
         average=0.4, timestep=5e-4, rest_speed=5e-3, n_around=48):  # fmt: skip
    """Run the rig at one slip and compare with ``steady_state``.

    Parameters
    ----------
    slip : float
        Slip set by the two speeds, in [-1, 1].
    load : float
        Vertical load on the wheel (sled and wheel weight) [N].
    radius, width : float
        Wheel [m].
    n_around : int
        Sides of the wheel's rim polygon.
    rim_speed : float
        The larger of ``omega R`` and the carriage speed [m/s].
    duration, average : float
        Simulated time, and the final part of it averaged [s].
    timestep : float
        MuJoCo step [s].
    rest_speed : float
        The terrain's rest speed [m/s] (docs/mujoco.md, "The rest rule").

    Returns
    -------
    dict
        ``slip`` (as run), ``drawbar_pull_mujoco_N``, ``drawbar_pull_steady_N``,
        ``drawbar_pull_error`` (relative), ``sinkage_mujoco_m``,
        ``sinkage_steady_m``, ``sinkage_error`` (relative), ``load_N``,
        ``steps``.
    """
    import mujoco

    import terradyn as td
    from terradyn.dynamics.wheel import steady_state
    from terradyn.integrations.mujoco import GranularTerrain
    from terradyn.laws import RFT3DLaw

    # the sand: 3D-RFT (Agarwal et al. 2023) with xi_n for rho = 1500 kg/m^3 and mu = 0.5
    sand = td.Material(
        name="sand (3D-RFT)", law=RFT3DLaw.from_medium(bulk_density=1500.0, internal_friction=0.5)
    )
    model, body, outer = rig_model(radius=radius, width=width, n_around=n_around,
                                   timestep=timestep, load=load)  # fmt: skip
    if slip >= 0:  # driving: omega R = rim speed, v = (1 - s) omega R
        omega, speed = rim_speed / outer, (1.0 - slip) * rim_speed
    else:  # braking: v = rim speed, omega R = (1 + s) v
        omega, speed = (1.0 + slip) * rim_speed / outer, rim_speed
    data = mujoco.MjData(model)
    data.ctrl[:] = speed, omega
    data.qvel[0], data.qvel[2] = speed, omega
    terrain = GranularTerrain(model, ["wheel"], sand, rest_speed=rest_speed)
    wheel = model.body("wheel").id

    steps = round(duration / timestep)
    kept = round(average / timestep)
    pulls, sinkages, speeds, spins = [], [], [], []
    for step in range(steps):
        terrain.step(data)
        if step >= steps - kept:
            pulls.append(terrain.forces[0, 0, 0])
            sinkages.append(-(data.xipos[wheel, 2] - outer))
            speeds.append(data.qvel[0])
            spins.append(data.qvel[2])
    v, w = float(np.mean(speeds)), float(np.mean(spins))
    ran = 1.0 - v / (w * outer) if slip >= 0 else w * outer / v - 1.0
    weight = float(np.sum(model.body_mass[model.body("sled").id :]) * 9.81)
    # phase average over one facet pitch of the rim polygon (its period)
    state = steady_state(body, sand, load=weight, slip=ran, grousers=n_around, phases=8)
    pull, sinkage = float(np.mean(pulls)), float(np.mean(sinkages))
    return {
        "slip": ran,
        "drawbar_pull_mujoco_N": pull,
        "drawbar_pull_steady_N": float(state.drawbar_pull),
        "drawbar_pull_error": abs(pull - state.drawbar_pull) / abs(state.drawbar_pull),
        "sinkage_mujoco_m": sinkage,
        "sinkage_steady_m": float(state.sinkage),
        "sinkage_error": abs(sinkage - state.sinkage) / state.sinkage,
        "load_N": weight,
        "steps": steps,
    }


if __name__ == "__main__":
    for key, value in main().items():
        print(f"{key:>22}: {value:.6g}")
