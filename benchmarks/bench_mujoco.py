"""Benchmark: the cost of the MuJoCo coupling per step (issue 13, item 4: at most
0.2 ms beyond MuJoCo's own step for a 2,000-triangle wheel).

The single-wheel rig of ``examples/mujoco_wheel_rig.py`` with a 2,048-triangle
wheel (128 sides, 3 rings across; terradyn's parametric wheel as a MuJoCo mesh
geom) rolling at slip 0.3 under 40 N on a 3D-RFT sand, first run 0.5 s into
steady rolling.  Then, from the same state and in the same process:

* MuJoCo alone: ``mj_step`` (the bed's last wrench held in ``xfrc_applied``);
* coupled: ``GranularTerrain.step`` (``mj_step1``, :meth:`GranularTerrain.apply`,
  ``mj_step2``);
* the coupling alone: ``apply`` (gather the pose from MuJoCo, the batched
  evaluator, write ``xfrc_applied``), and the evaluator's kernel call at that
  pose for comparison;
* eight environments (eight ``MjData`` of the model) through one ``apply``;
* the wheel stopped and held at rest (the hold's path: spring, probes, caps):
  ``mj_step`` and ``GranularTerrain.step``.

Each figure is CPU time per step (``time.process_time``), the best of
``--repeats`` runs of ``--steps`` steps; the machine may be shared, so the
difference coupled - MuJoCo, measured in the same run, is the figure to read.
Compiled code is warmed up first.

Run: ``PYTHONPATH=src python benchmarks/bench_mujoco.py [--steps 2000 --repeats 5]``
"""

from __future__ import annotations

import argparse
import runpy
import time
from pathlib import Path

import mujoco
import numpy as np

from terradyn.integrations.mujoco import GranularTerrain
from terradyn.laws.rft3d import RFT3DLaw
from terradyn.material import Material

#: the rig of examples/mujoco_wheel_rig.py is the benchmark's rig (at its own mesh)
EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
#: the issue's target: coupling cost beyond MuJoCo's step [s]
TARGET = 0.2e-3


def per_step(function, steps, repeats):
    """Best CPU time per call of ``function`` over ``repeats`` runs of ``steps`` calls."""
    best = np.inf
    for _ in range(repeats):
        start = time.process_time()
        for _ in range(steps):
            function()
        best = min(best, (time.process_time() - start) / steps)
    return best


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=2000, help="steps per timed run")
    parser.add_argument("--repeats", type=int, default=5, help="timed runs (best kept)")
    options = parser.parse_args()

    model, _, outer = runpy.run_path(str(EXAMPLES / "mujoco_wheel_rig.py"))["rig_model"](
        n_around=128, n_across=3
    )  # 40 N, 5e-4 s steps
    sand = Material("bench-sand", RFT3DLaw.from_medium(bulk_density=1500.0,
                                                       internal_friction=0.5))  # fmt: skip
    rim_speed, slip = 0.2, 0.3
    speed, omega = (1 - slip) * rim_speed, rim_speed / outer
    data = mujoco.MjData(model)
    data.ctrl[:] = speed, omega
    data.qvel[0], data.qvel[2] = speed, omega
    terrain = GranularTerrain(model, ["wheel"], sand)
    elements = terrain.elements[0].count
    terrain.step(data, 1000)  # 0.5 s: warm-up and steady rolling
    submerged = int(np.sum(
        terrain.elements[0].centres @ data.ximat[model.body("wheel").id].reshape(3, 3).T
        + data.xipos[model.body("wheel").id] < 0, axis=0)[2])  # fmt: skip
    print(f"wheel: {elements} triangles ({submerged} below the surface); rig at slip {slip}, "
          f"40 N, rolling {rim_speed} m/s; MuJoCo {mujoco.__version__}, "
          f"timestep {model.opt.timestep} s")  # fmt: skip

    state = mujoco.MjData(model)  # one state for every timing
    mujoco.mj_copyData(state, model, data)

    def restart():
        mujoco.mj_copyData(data, model, state)

    restart()
    alone = per_step(lambda: mujoco.mj_step(model, data), options.steps, options.repeats)
    restart()
    coupled = per_step(lambda: terrain.step(data), options.steps, options.repeats)
    restart()
    mujoco.mj_forward(model, data)
    apply = per_step(lambda: terrain.apply(data), options.steps, options.repeats)
    evaluator = terrain.evaluator
    pose = terrain._positions, terrain._matrices, terrain._velocities, terrain._angular
    out = np.zeros((1, 3)), np.zeros((1, 3))
    kernel = per_step(lambda: evaluator.evaluate_batch(*pose, out=out), options.steps,
                      options.repeats)  # fmt: skip
    environments = [mujoco.MjData(model) for _ in range(8)]
    for each in environments:
        mujoco.mj_copyData(each, model, state)
        mujoco.mj_forward(model, each)
    batched = per_step(lambda: terrain.apply(environments), options.steps // 4, options.repeats)

    # the hold's path: both servos stopped, the wheel settled and held at rest
    restart()
    data.ctrl[:] = 0.0
    terrain.step(data, 2000)
    resting = mujoco.MjData(model)
    mujoco.mj_copyData(resting, model, data)
    held = bool(terrain.holding.all())
    mujoco.mj_copyData(data, model, resting)
    alone_rest = per_step(lambda: mujoco.mj_step(model, data), options.steps, options.repeats)
    mujoco.mj_copyData(data, model, resting)
    coupled_rest = per_step(lambda: terrain.step(data), options.steps, options.repeats)

    cost = coupled - alone
    print(f"mj_step alone          {alone * 1e3:8.4f} ms CPU per step")
    print(f"terrain.step (coupled) {coupled * 1e3:8.4f} ms CPU per step")
    print(f"coupling cost          {cost * 1e3:8.4f} ms per step beyond MuJoCo's step "
          f"({'within' if cost <= TARGET else 'OVER'} the {TARGET * 1e3:g} ms target)")  # fmt: skip
    print(f"  apply() alone        {apply * 1e3:8.4f} ms (gather, evaluate, write xfrc_applied)")
    print(f"  evaluate_batch alone {kernel * 1e3:8.4f} ms (the evaluator at that pose)")
    print(
        f"8 environments, apply  {batched * 1e3:8.4f} ms ({batched / 8 * 1e3:.4f} ms per "
        "environment)"
    )
    print(f"at rest ({'held' if held else 'NOT held'}): mj_step {alone_rest * 1e3:.4f} ms, "
          f"terrain.step {coupled_rest * 1e3:.4f} ms, coupling cost "
          f"{(coupled_rest - alone_rest) * 1e3:.4f} ms per step")  # fmt: skip


if __name__ == "__main__":
    main()
