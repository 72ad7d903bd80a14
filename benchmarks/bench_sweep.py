"""Speed of the default footpad sweep: batched vs a plain per-shape loop.

Runs, in one go:

1. the batched sweep (``terradyn.design.sweep``) of the default family
   (7776 shapes x gamma = 20, 45, 90 deg, 101 depth samples from 0 to 5 cm,
   65 elements per shape, shadowing on), in this process and with 2 local
   worker processes; the times include building the shapes and the table;
2. a plain loop over the core API: ``td.force_vs_depth`` once per shape and
   angle.  The single-shape bodies are cut from the batch beforehand (not
   timed), so the loop is timed on the force calls alone.  By default every
   shape is looped over; with ``--loop-shapes N`` only the first N are, and
   the full-loop time is EXTRAPOLATED (N to 7776, linearly), which the output
   says;

and prints both times, their ratio, and the largest difference between the
two results.

Usage::

    python benchmarks/bench_sweep.py [--loop-shapes N] [--material NAME]
"""

from __future__ import annotations

import argparse
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "src"))

import terradyn as td
from terradyn.design import SweepSpec, default_family, sweep


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--loop-shapes", type=int, default=None)
    parser.add_argument("--material", default="demo-powder")
    parser.add_argument("--repeat", type=int, default=3, help="batched runs (best is kept)")
    args = parser.parse_args(argv)

    family = default_family()
    law = td.materials.get(args.material)
    spec = SweepSpec(family, law, gammas=np.radians([20.0, 45.0, 90.0]), n_depths=101)
    print(
        f"default sweep: {family.size} shapes x {len(spec.gammas)} angles, "
        f"{spec.n_depths} depths, {family.element_count} elements/shape, shadowing on, "
        f"material {law.name}, {os.cpu_count()} CPUs"
    )
    sweep(SweepSpec(family.__class__(levels=(0.01,)), law))  # warm imports (pyarrow, scipy)

    timings = {}
    result = None
    for label, workers in (("batched, 1 process", 1), ("batched, 2 processes", 2)):
        best = np.inf
        for _ in range(args.repeat):
            start = time.perf_counter()
            result = sweep(spec, workers=workers)
            best = min(best, time.perf_counter() - start)
        timings[label] = best
        print(f"{label:28s} {best:8.2f} s   (best of {args.repeat})")

    count = family.size if args.loop_shapes is None else min(family.size, args.loop_shapes)
    batch = family.elements(np.arange(count))
    bodies = [
        td.geometry.Elements(
            batch.centres[i],
            batch.normals[i],
            batch.areas[i],
            corners=batch.corners[i],
            width=batch.width,
        )
        for i in range(count)
    ]
    depths = spec.depths
    loop_fz = np.empty((count, len(spec.gammas)))
    start = time.perf_counter()
    for i, body in enumerate(bodies):
        for j, gamma in enumerate(spec.gammas):
            history = td.force_vs_depth(body, law, gamma=gamma, depths=depths, shadowing=True)
            loop_fz[i, j] = history.force[-1, 1]
    loop_time = time.perf_counter() - start
    if count < family.size:
        full_loop = loop_time * family.size / count
        print(
            f"{'per-shape loop':28s} {loop_time:8.2f} s for {count} shapes; EXTRAPOLATED "
            f"linearly to {family.size} shapes: {full_loop:.2f} s"
        )
    else:
        full_loop = loop_time
        print(f"{'per-shape loop':28s} {loop_time:8.2f} s   (all {count} shapes, measured)")

    batched_fz = result.table.column("fz_N").to_numpy().reshape(family.size, -1)[:count]
    difference = np.max(np.abs(batched_fz - loop_fz) / np.maximum(np.abs(loop_fz), 1e-12))
    for label, value in timings.items():
        print(f"ratio loop / {label:15s} {full_loop / value:8.1f} x")
    print(f"largest relative difference in Fz(5 cm), batched vs loop: {difference:.2e}")


if __name__ == "__main__":
    main()
