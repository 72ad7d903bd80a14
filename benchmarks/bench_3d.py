"""Benchmark: 3D-RFT forces on a 10^4-triangle body along 1000 steps.

The library's path (:func:`terradyn.simulate`; for the 3D-RFT
law one compiled pass over steps x elements, ``terradyn.jit``; warmed up once
before timing, so compilation is not timed) is timed on all steps.  A plain
per-element Python loop (pure ``math`` on floats, the local (r, theta, z)
frame of Agarwal et al. 2023) is timed on a subset of steps and EXTRAPOLATED
linearly to all steps; the output says so.  The loop's forces on the subset
are checked against the library's.

Run: ``PYTHONPATH=src python benchmarks/bench_3d.py [--loop-steps 5]``
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np
from scipy.spatial.transform import Rotation

from terradyn.geometry import sphere
from terradyn.kinematics import Motion
from terradyn.laws.rft3d import AGARWAL2023_COEFFICIENTS, RFT3DLaw
from terradyn.stepping import simulate

C = AGARWAL2023_COEFFICIENTS.tolist()


def _basis(x1, x2, x3):
    return (
        1.0,
        x1,
        x2,
        x3,
        x1 * x1,
        x2 * x2,
        x3 * x3,
        x1 * x2,
        x2 * x3,
        x3 * x1,
        x1**3,
        x2**3,
        x3**3,
        x1 * x2 * x2,
        x2 * x1 * x1,
        x2 * x3 * x3,
        x3 * x2 * x2,
        x3 * x1 * x1,
        x1 * x3 * x3,
        x1 * x2 * x3,
    )


def loop_forces(body, motion, scale, steps):
    """Plain per-element loop: the reference the vectorised path must beat."""
    centres, normals, areas = body.centres.tolist(), body.normals.tolist(), body.areas.tolist()
    out = []
    for step in steps:
        m = motion.orientations[step].tolist()
        pz = float(motion.positions[step, 2])
        vx0, vy0, vz0 = motion.velocities[step].tolist()
        wx, wy, wz = motion.angular_velocities[step].tolist()
        fx = fy = fz = 0.0
        for (cx, cy, cz), (nx0, ny0, nz0), area in zip(centres, normals, areas, strict=True):
            rx = m[0][0] * cx + m[0][1] * cy + m[0][2] * cz
            ry = m[1][0] * cx + m[1][1] * cy + m[1][2] * cz
            rz = m[2][0] * cx + m[2][1] * cy + m[2][2] * cz
            nx = m[0][0] * nx0 + m[0][1] * ny0 + m[0][2] * nz0
            ny = m[1][0] * nx0 + m[1][1] * ny0 + m[1][2] * nz0
            nz = m[2][0] * nx0 + m[2][1] * ny0 + m[2][2] * nz0
            depth = -(rz + pz)
            vx = vx0 + wy * rz - wz * ry
            vy = vy0 + wz * rx - wx * rz
            vz = vz0 + wx * ry - wy * rx
            speed = math.sqrt(vx * vx + vy * vy + vz * vz)
            if depth <= 0 or nx * vx + ny * vy + nz * vz <= 1e-9 * speed:
                continue
            vx, vy, vz = vx / speed, vy / speed, vz / speed
            if nz > 1e-9:  # the plate's lower normal (terradyn.laws.rft3d notes)
                nx, ny, nz = -nx, -ny, -nz
            h = math.hypot(vx, vy)
            if h > 1e-9:
                ex, ey = vx / h, vy / h
            else:
                hn = math.hypot(nx, ny)
                ex, ey = (nx / hn, ny / hn) if hn > 1e-9 else (1.0, 0.0)
            tx, ty = -ey, ex  # theta = z x r
            gamma = math.atan2(-vz, vx * ex + vy * ey)
            beta = math.acos(max(-1.0, min(1.0, -nz)))
            psi = math.atan2(nx * tx + ny * ty, nx * ex + ny * ey)
            sb, cb, sg, cg = math.sin(beta), math.cos(beta), math.sin(gamma), math.cos(gamma)
            t = _basis(sg, cb, math.cos(psi) * cg * sb + sg * cb)
            f1, f2, f3 = (sum(c * b for c, b in zip(row, t, strict=True)) for row in C)
            a_r = f1 * sb * math.cos(psi) + f2 * cg
            a_t = f1 * sb * math.sin(psi)
            a_z = -f1 * cb - f2 * sg - f3
            w = scale * depth * area
            fx += (a_r * ex + a_t * tx) * w
            fy += (a_r * ey + a_t * ty) * w
            fz += a_z * w
        out.append((fx, fy, fz))
    return np.array(out)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=1000)
    parser.add_argument("--loop-steps", type=int, default=5, help="steps timed for the loop")
    args = parser.parse_args()
    body = sphere(radius=0.05, n_around=100, n_rings=51)
    k = args.steps
    t = np.linspace(0.0, 1.0, k)
    positions = np.stack([0.05 * t, np.zeros(k), 0.02 - 0.12 * t], axis=-1)
    orientations = Rotation.from_euler("y", 2.0 * t[:, None])
    motion = Motion(positions, orientations, [0.05, 0.0, -0.12], [0.0, 2.0, 0.0], t)
    law = RFT3DLaw(1.0e6)
    simulate(body, law, motion)  # warm-up
    start = time.perf_counter()
    history = simulate(body, law, motion)
    vector_time = time.perf_counter() - start
    subset = np.linspace(k // 4, k - 1, args.loop_steps).astype(int)
    start = time.perf_counter()
    loop = loop_forces(body, motion, law.scale, subset)
    loop_subset_time = time.perf_counter() - start
    loop_time = loop_subset_time / len(subset) * k
    error = np.abs(loop - history.force[subset]).max() / np.abs(history.force[subset]).max()
    print(f"body: sphere, {body.count} triangles; {k} steps ({body.count * k:.3g} element-steps)")
    print(f"simulate, all {k} steps: {vector_time:.3f} s")
    print(
        f"plain per-element loop, {len(subset)} steps timed: {loop_subset_time:.2f} s; "
        f"EXTRAPOLATED to {k} steps: {loop_time:.1f} s"
    )
    print(f"speed-up: {loop_time / vector_time:.0f}x (target >= 100x)")
    print(f"max relative force difference loop vs vectorised on the timed steps: {error:.2e}")


if __name__ == "__main__":
    main()
