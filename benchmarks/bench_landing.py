"""Benchmark: 200 Monte Carlo landings of a four-legged lander (issue 12, item 7:
"the dispersion run of 200 cases takes under 60 s on 2 cores").

Lander: 1500 kg, four legs on a 4 m circle, centre of mass 1 m above the pads,
40 cm disk pads (24-gon), legs of 1e5 N/m and 8e3 N s/m with a 3 kN crushable
stroke of 20 cm, lunar gravity, 1.5 m/s vertical touchdown on a 10 deg slope.
Dispersions (:func:`terradyn.dynamics.dispersions`, seed 0): vertical and
horizontal speed 0.1 m/s, attitude 2 deg, rate 1 deg/s, slope 2 deg, downhill
direction uniform.  Medium: 3D-RFT (Agarwal et al. 2023, ``RFT3DLaw.from_medium``,
bulk density 1600 kg/m^3, internal friction 0.6; the compiled evaluator path).

Timed: one landing in this process (after a warm-up that compiles the kernels),
then the 200 cases on ``--workers`` processes (default 2), wall and CPU time of
this process and its children; the ratio of the 200-case wall time to 200 x the
single landing is the parallel efficiency.  Also: one landing with the
li2013-generic law (a 2D law through the Treers projection, the evaluator's
compiled projected-law path, warmed up first), to state what a 2D-law
dispersion run would cost.

Run: ``PYTHONPATH=src python benchmarks/bench_landing.py [--cases 200] [--workers 2]``
"""

from __future__ import annotations

import argparse
import os
import resource
import time
import warnings

import numpy as np

import terradyn as td
from terradyn.dynamics import CompliantLeg, dispersions, land, symmetric_lander
from terradyn.laws import RFT3DLaw
from terradyn.surface import PlaneSurface


def _cpu():
    own = resource.getrusage(resource.RUSAGE_SELF)
    children = resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--cases", type=int, default=200)
    parser.add_argument("--workers", type=int, default=min(2, os.cpu_count() or 1))
    args = parser.parse_args()
    warnings.simplefilter("ignore")
    pad = td.geometry.disk(diameter=0.4, n_around=24)
    leg = CompliantLeg(pad, stiffness=1e5, damping=8e3, crush_force=3e3, stroke=0.2)
    lander = symmetric_lander(legs=4, span=4.0, mass=1500.0, footpad=pad, leg=leg,
                              centre_height=1.0)  # fmt: skip
    law = RFT3DLaw.from_medium(bulk_density=1600.0, internal_friction=0.6, gravity=1.62)
    material = td.Material(name="regolith-3d", law=law, gravity=1.62)
    slope = np.radians(10.0)
    options = dict(gravity="moon", max_time=5.0)
    land(lander, material, velocity=[0, 0, -1.5], surface=PlaneSurface(slope=slope),
         max_time=0.05)  # fmt: skip  (compiles the kernels)

    start = time.perf_counter()
    one = land(lander, material, velocity=[0, 0, -1.5], surface=PlaneSurface(slope=slope),
               **options)  # fmt: skip
    single = time.perf_counter() - start
    print(f"one landing (3D-RFT): {single:.3f} s wall; sinkages "
          f"{np.round(one.sinkages * 100, 2).tolist()} cm, tipped {one.tipped}, "
          f"at rest {one.at_rest} at {one.end_time:.3g} s")  # fmt: skip

    cpu, start = _cpu(), time.perf_counter()
    result = dispersions(lander, material, count=args.cases, seed=0, velocity=[0, 0, -1.5],
                         slope=slope, workers=args.workers, **options)  # fmt: skip
    wall, cpu = time.perf_counter() - start, _cpu() - cpu
    low, high = result.tip_interval
    p05, p50, p95 = result.sinkage_quantiles()
    print(f"{args.cases} dispersion cases on {args.workers} workers: {wall:.1f} s wall, "
          f"{cpu:.1f} s CPU (this process and its workers); target < 60 s")  # fmt: skip
    print(f"  per case {wall / args.cases * 1e3:.0f} ms wall; 200-case wall / (cases x one "
          f"landing) = {wall / (args.cases * single):.2f}")  # fmt: skip
    print(f"  P(tip) = {result.tip_probability:.3f} (95% {low:.3f}..{high:.3f}); deepest pad "
          f"{p50 * 100:.2f} cm (5-95%: {p05 * 100:.2f}..{p95 * 100:.2f} cm); "
          f"{int(result.at_rest.sum())} at rest")  # fmt: skip

    generic = td.materials.get("li2013-generic")
    land(lander, generic, velocity=[0, 0, -1.5], surface=PlaneSurface(slope=slope),
         max_time=0.05)  # fmt: skip  (compiles the projected law's kernels)
    start = time.perf_counter()
    land(lander, generic, velocity=[0, 0, -1.5], surface=PlaneSurface(slope=slope), **options)
    projected = time.perf_counter() - start
    print(f"one landing (li2013-generic, 2D law projected): {projected:.3f} s wall = "
          f"{projected / single:.1f} x the 3D-RFT landing")  # fmt: skip


if __name__ == "__main__":
    main()
