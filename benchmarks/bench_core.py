"""Speed of the terradyn core against a plain per-element Python loop (issue 2 item 9).

Run from the repository root::

    PYTHONPATH=src python benchmarks/bench_core.py

Two measurements, each printed beside a plain per-element loop and as a ratio:

1. element evaluations per second of ``terradyn.forces.element_stresses`` on
   10^6 elements (random normals, velocities and depths, the Li 2013 generic
   law).  For a first-order Fourier law this is one compiled loop
   (``terradyn.jit``); the first call, which compiles or loads the cache, is
   made before timing;
2. the time of a force-vs-depth curve of a 100-element shape (a closed wedge
   with shadowing on) at 1000 depths (``terradyn.force_vs_depth``).

The loops are written here with scalar ``math`` from the formulas of
literature.md section 2 and the documented tie rules.  They are too slow to
run in full, so each is timed on a subset and extrapolated linearly (the loop
cost is linear in the number of elements, resp. depths); the output says so.
Before timing, the loop's results on the subset are checked against the core
(1e-12 relative), so both sides compute the same thing.
"""

from __future__ import annotations

import argparse
import math
import sys
import time

import numpy as np

import terradyn as td

TOLERANCE = 1e-9  # terradyn.conventions.PARALLEL_TOLERANCE / VERTICAL_TOLERANCE


def _alpha(coefficients, beta, gamma):
    ax = az = 0.0
    for component, m, n, value in coefficients:
        phi = 2 * m * beta + n * gamma
        if component == "A":
            az += value * math.cos(phi)
        elif component == "B":
            az += value * math.sin(phi)
        elif component == "C":
            ax += value * math.cos(phi)
        else:
            ax += value * math.sin(phi)
    return ax, az


def _angles(nx, nz, vx, vz):
    speed = math.hypot(vx, vz)
    if abs(vx) <= TOLERANCE * speed:
        e = (1.0 if nx > 0 else -1.0) if abs(nx) > TOLERANCE else 1.0
        v_e = 0.0
    else:
        e = 1.0 if vx > 0 else -1.0
        v_e = abs(vx)
    t_e = -nz * e
    beta = math.pi / 2 if t_e == 0 else math.atan(nx / t_e)
    return beta, math.atan2(-vz, v_e), e


def loop_element_stresses(normals, velocities, depths, coefficients):
    """Per-element Python loop: stress (sx, sz) [Pa] of each closed-body element."""
    out = []
    for (nx, nz), (vx, vz), depth in zip(normals, velocities, depths, strict=True):
        speed = math.hypot(vx, vz)
        if not (nx * vx + nz * vz > TOLERANCE * speed) or not depth > 0:
            out.append((0.0, 0.0))
            continue
        beta, gamma, e = _angles(nx, nz, vx, vz)
        ax, az = _alpha(coefficients, beta, gamma)
        out.append((-ax * e * depth, az * depth))
    return out


def _ray_hits(origin, direction, start, end, size):
    dx, dz = direction
    ex, ez = end[0] - start[0], end[1] - start[1]
    denom = dx * ez - dz * ex
    if abs(denom) <= TOLERANCE * math.hypot(ex, ez):
        return False
    gx, gz = start[0] - origin[0], start[1] - origin[1]
    t = (gx * ez - gz * ex) / denom
    s = (gx * dz - gz * dx) / denom
    return t > 1e-9 * size and -1e-9 <= s <= 1 + 1e-9


def loop_force_vs_depth(segments, direction, depths, width, coefficients, *, hoisted):
    """Per-depth, per-element Python loop of a translating closed body with shadowing.

    ``hoisted=False`` is the plain loop (every depth re-evaluates every element);
    ``hoisted=True`` computes leading/screened/alpha once per element, as the
    core's fast path does, and loops over depths and elements for the sums only.
    """
    size = max(math.dist(p, q) for p, q in segments) * len(segments)
    low = min(min(p[1], q[1]) for p, q in segments)
    elements = []
    for i, (p, q) in enumerate(segments):
        length = math.dist(p, q)
        normal = ((q[1] - p[1]) / length, -(q[0] - p[0]) / length)
        centre = ((p[0] + q[0]) / 2, (p[1] + q[1]) / 2)
        elements.append((i, centre, normal, length))

    def stress_per_depth(i, centre, normal):
        if not normal[0] * direction[0] + normal[1] * direction[1] > TOLERANCE:
            return None
        if any(_ray_hits(centre, direction, a, b, size) for j, (a, b) in enumerate(segments)
               if j != i):
            return None
        beta, gamma, e = _angles(normal[0], normal[1], direction[0], direction[1])
        ax, az = _alpha(coefficients, beta, gamma)
        return -ax * e, az

    cache = {}
    if hoisted:
        cache = {i: stress_per_depth(i, c, n) for i, c, n, _ in elements}
    forces = []
    for depth in depths:
        fx = fz = 0.0
        for i, centre, normal, length in elements:
            per_depth = cache[i] if hoisted else stress_per_depth(i, centre, normal)
            element_depth = depth - (centre[1] - low)
            if per_depth is None or not element_depth > 0:
                continue
            area = length * width
            fx += per_depth[0] * element_depth * area
            fz += per_depth[1] * element_depth * area
        forces.append((fx, fz))
    return forces


def _best_time(function, repeat):
    best = math.inf
    for _ in range(repeat):
        start = time.perf_counter()
        function()
        best = min(best, time.perf_counter() - start)
    return best


def _check(core, loop, what):
    core, loop = np.asarray(core), np.asarray(loop)
    scale = float(np.abs(core).max())
    error = float(np.abs(core - loop).max()) / scale
    if not error <= 1e-12:
        raise SystemExit(f"{what}: loop and core differ by {error:.2e} relative; not timed")
    return error


def bench_element_stresses(law, coefficients, *, count, subset, repeat):
    rng = np.random.default_rng(2013)
    theta = rng.uniform(0, 2 * np.pi, count)
    phi = rng.uniform(-np.pi / 2, np.pi / 2, count)
    normals = np.stack([np.cos(theta), np.sin(theta)], -1)
    velocities = np.stack([np.cos(phi) * rng.choice([-1.0, 1.0], count), -np.sin(phi)], -1)
    depths = rng.uniform(0.0, 0.1, count)

    result = {}

    def run_core():
        result["stresses"] = td.element_stresses(normals, velocities, depths, law)[0]

    core_time = _best_time(run_core, repeat)
    loop_inputs = (normals[:subset].tolist(), velocities[:subset].tolist(),
                   depths[:subset].tolist())
    loop_result = {}

    def run_loop():
        loop_result["stresses"] = loop_element_stresses(*loop_inputs, coefficients)

    loop_subset_time = _best_time(run_loop, 3)
    error = _check(result["stresses"][:subset], loop_result["stresses"], "element_stresses")
    loop_time = loop_subset_time * count / subset
    print(f"1. element_stresses on {count:,} elements (Li 2013 generic law, random normals, "
          "velocities, depths)")
    print(f"   vectorised core : {core_time:9.4f} s  -> {count / core_time:14,.0f} elements/s "
          f"(best of {repeat}; loops: best of 3)")
    print(f"   plain loop      : {loop_time:9.4f} s  -> {count / loop_time:14,.0f} elements/s "
          f"(timed on {subset:,} elements = {loop_subset_time:.3f} s, extrapolated x"
          f"{count / subset:g})")
    print(f"   ratio           : {loop_time / core_time:9.1f} x   (loop == core on the subset "
          f"to {error:.1e} relative)")
    # for reference only (not the target comparison): the core called once per element
    calls = min(subset, 2000)

    def run_calls():
        for i in range(calls):
            td.element_stresses(normals[i:i + 1], velocities[i:i + 1], depths[i:i + 1], law)

    calls_time = _best_time(run_calls, 3) * count / calls
    print(f"   (reference: element_stresses called once per element: {calls_time:9.1f} s, "
          f"timed on {calls:,} elements, extrapolated; ratio {calls_time / core_time:.0f} x)")
    return loop_time / core_time


def bench_force_vs_depth(law, coefficients, *, elements, depth_count, subset, repeat):
    # a closed wedge, 4 cm top and 3 cm deep, cut into `elements` elements; gamma = 30 deg,
    # depth of the apex from 0 to 5 cm; shadowing on (the default)
    body = td.geometry.wedge(length=0.04, height=0.03, width=0.01, n_elements=elements)
    gamma = math.radians(30.0)
    depths = np.linspace(0.0, 0.05, depth_count)
    result = {}

    def run_core():
        result["force"] = td.force_vs_depth(body, law, intrusion_angle=gamma, depths=depths).force

    core_time = _best_time(run_core, repeat)
    start, end = body.endpoints()
    segments = list(zip(map(tuple, start.tolist()), map(tuple, end.tolist()), strict=True))
    direction = (math.cos(gamma), -math.sin(gamma))
    picked = depths[:: depth_count // subset][:subset]
    picked_index = np.arange(depth_count)[:: depth_count // subset][:subset]
    lines = []
    ratios = {}
    for hoisted in (False, True):
        loop_result = {}

        def run_loop(hoisted=hoisted, loop_result=loop_result):
            loop_result["force"] = loop_force_vs_depth(segments, direction, picked, body.width,
                                                       coefficients, hoisted=hoisted)

        subset_time = _best_time(run_loop, 3)
        error = _check(result["force"][picked_index], loop_result["force"], "force_vs_depth")
        if hoisted:
            # the once-per-element part does not grow with depths: time it alone
            setup = _best_time(lambda: loop_force_vs_depth(segments, direction, [], body.width,
                                                           coefficients, hoisted=True), 3)
            loop_time = setup + (subset_time - setup) * depth_count / len(picked)
            label = "hoisted loop    "
            how = (f"angles/law/shadowing once ({setup:.3f} s) + depth sums timed on "
                   f"{len(picked)} depths, extrapolated x{depth_count / len(picked):g}")
        else:
            loop_time = subset_time * depth_count / len(picked)
            label = "plain loop      "
            how = (f"timed on {len(picked)} of {depth_count} depths = {subset_time:.3f} s, "
                   f"extrapolated x{depth_count / len(picked):g}")
        ratios[hoisted] = loop_time / core_time
        lines.append(f"   {label}: {loop_time:9.4f} s  ({how}; == core to {error:.1e})")
        lines.append(f"   ratio           : {loop_time / core_time:9.1f} x")
    print(f"2. force_vs_depth: {body.count}-element closed wedge, gamma = 30 deg, shadowing on, "
          f"{depth_count} depths")
    print(f"   vectorised core : {core_time:9.4f} s  (best of {repeat}; loops: best of 3)")
    print("\n".join(lines))
    return ratios[False]


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--elements", type=int, default=1_000_000)
    parser.add_argument("--loop-elements", type=int, default=50_000,
                        help="subset of elements the plain loop is timed on")
    parser.add_argument("--shape-elements", type=int, default=100)
    parser.add_argument("--depths", type=int, default=1000)
    parser.add_argument("--loop-depths", type=int, default=50,
                        help="subset of depths the plain loops are timed on")
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args(argv)
    law = td.materials.get("li2013-generic")
    coefficients = []
    for name, value in law.law.to_mapping().items():
        component, m, n = td.laws.parse_term(name)
        coefficients.append((component, m, n, value))
    print(f"terradyn {td.__version__}, numpy {np.__version__}, python {sys.version.split()[0]}")
    first = bench_element_stresses(law, coefficients, count=args.elements,
                                   subset=args.loop_elements, repeat=args.repeat)
    second = bench_force_vs_depth(law, coefficients, elements=args.shape_elements,
                                  depth_count=args.depths, subset=args.loop_depths,
                                  repeat=args.repeat)
    target = 100.0
    verdict = "met" if min(first, second) >= target else "NOT met"
    print(f"target >= {target:g}x vectorised vs plain loop: {verdict} "
          f"({first:.0f}x and {second:.0f}x)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
