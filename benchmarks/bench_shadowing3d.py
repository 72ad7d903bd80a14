"""Benchmark: 3D shadowing under translation, grid path against brute force.

:func:`terradyn.shadowing3d.screened_translation_3d` (projected ray points in a
uniform grid, the exact test on candidates; closed bodies test entering faces
only) is timed against :func:`terradyn.shadowing3d.screened_3d` with the same
single direction (the compiled brute-force loop over every ray-triangle
pair), on

* a sphere of 20480 triangles (convex: nothing is screened), and
* a bumpy sphere of the same mesh, each vertex moved radially by
  ``1 + 0.35 sin(6 phi) sin(5 theta)`` (concave: part of it is screened),

for three directions each.  Both are warmed up once (compilation is not
timed); each timing is the best of ``--repeat`` runs.  The two answers are
checked equal.

Run: ``PYTHONPATH=src python benchmarks/bench_shadowing3d.py [--repeat 3]``
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from terradyn.geometry3d import revolution_mesh

from terradyn.conventions import PARALLEL_TOLERANCE
from terradyn.shadowing3d import screened_3d, screened_translation_3d

DIRECTIONS = {
    "+x": np.array([1.0, 0.0, 0.0]),
    "down": np.array([0.0, 0.0, -1.0]),
    "oblique": np.array([0.6, -0.3, -0.74]) / np.linalg.norm([0.6, -0.3, -0.74]),
}


def sphere_mesh(radius=0.05, n_around=128, n_rings=81):
    """The mesh of ``terradyn.geometry3d.sphere``: 2 n_around (n_rings - 1) triangles."""
    polar = np.linspace(0.0, np.pi, n_rings + 1)
    r = radius * np.sin(polar)
    r[0] = r[-1] = 0.0
    z = radius * (1 - np.cos(polar))
    return revolution_mesh(r, z, n_around=n_around)


def bumpy(vertices, radius=0.05):
    centre = np.array([0.0, 0.0, radius])
    radial = vertices - centre
    phi = np.arctan2(radial[:, 1], radial[:, 0])
    theta = np.arccos(np.clip(radial[:, 2] / np.linalg.norm(radial, axis=1), -1, 1))
    return centre + radial * (1 + 0.35 * np.sin(6 * phi) * np.sin(5 * theta))[:, None]


def best(function, repeat):
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        result = function()
        times.append(time.perf_counter() - start)
    return min(times), result


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    vertices, faces = sphere_mesh()
    bodies = {"sphere": vertices, "bumpy sphere": bumpy(vertices)}
    print(f"{len(faces)} triangles per body; best of {args.repeat}")
    print(
        f"{'body':<13} {'direction':<8} {'rays':>6} {'screened':>8} "
        f"{'grid [s]':>9} {'brute [s]':>9} {'ratio':>7}"
    )
    for name, points in bodies.items():
        triangles = points[faces]
        owner = np.arange(len(faces))
        centres = triangles.mean(axis=1)
        normal = np.cross(triangles[:, 1] - triangles[:, 0], triangles[:, 2] - triangles[:, 0])
        normal /= np.linalg.norm(normal, axis=1)[:, None]
        for label, direction in DIRECTIONS.items():
            leading = normal @ direction > PARALLEL_TOLERANCE
            args_ = (centres, triangles, owner, direction, leading)
            screened_translation_3d(*args_)  # warm-up (compilation)
            screened_3d(*args_)
            fast_time, fast = best(lambda a=args_: screened_translation_3d(*a), args.repeat)
            brute_time, brute = best(lambda a=args_: screened_3d(*a), args.repeat)
            if not np.array_equal(fast, brute):
                raise AssertionError(f"{name} {label}: grid and brute force disagree")
            print(
                f"{name:<13} {label:<8} {leading.sum():>6} {fast.sum():>8} "
                f"{fast_time:>9.4f} {brute_time:>9.3f} {brute_time / fast_time:>6.0f}x"
            )


if __name__ == "__main__":
    main()
