"""Speed and memory of the default footpad sweep against a fixed per-shape yardstick.

The default sweep: 7776 shapes x gamma = 20, 45, 90 deg, 101 depth samples
from 0 to 5 cm, 65 elements per shape, shadowing on, no output folder.

Runs, in one go:

1. the **library sweep** ``terradyn.design.sweep(spec)`` in this process
   (``workers=1``) and with 2 local worker processes (best of ``--repeat``
   runs each, after a small warm-up sweep; the times include building the
   shapes and the table);
2. the **yardstick**: a plain per-shape loop.  For each shape its elements
   are built by :func:`yardstick_elements` -- a frozen copy of the per-shape
   geometry the library had when this yardstick was set (one
   ``scipy.interpolate.PchipInterpolator`` per shape), kept here so that later
   changes to the library do not move it -- and ``terradyn.force_vs_depth``
   is called once per angle.  Both parts are timed (geometry, forces, total).
   By default every shape is looped over; with ``--loop-shapes N`` only the
   first N are, and the full-loop time is EXTRAPOLATED (N to 7776, linearly),
   which the output says.  (The forces part calls the library's
   ``force_vs_depth``, so it follows that function.)
3. the **peak memory** (``resource.getrusage(...).ru_maxrss``, imports
   included) of a fresh Python process that imports terradyn and runs only
   the one-process library sweep;
4. with ``--profile``, a cProfile of one one-process library sweep.

It prints the times, the ratios yardstick / library, the largest difference
between the two results, and the peak RSS.

Usage::

    python benchmarks/bench_sweep.py [--loop-shapes N] [--material NAME] [--repeat R]
                                     [--profile]
"""

from __future__ import annotations

import argparse
import cProfile
import dataclasses
import io
import os
import pstats
import resource
import subprocess
import sys
import time

import numpy as np

SOURCE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "src")
sys.path.insert(0, SOURCE)

import terradyn as td  # noqa: E402
from terradyn.design import SweepSpec, default_family, sweep  # noqa: E402

GAMMAS_DEG = (20.0, 45.0, 90.0)
N_DEPTHS = 101
RSS_LIMIT_MB = 400.0


# ------------------------------------------------- the yardstick (frozen, do not edit)
def _yardstick_bottom(family, free):
    """Bottom vertices of one shape, ``(n_elements + 1, 2)`` [m]: the library's
    per-shape construction when the yardstick was set (frozen copy)."""
    from scipy.interpolate import PchipInterpolator

    knots = np.array([0.0, *family.columns, family.length])
    depths = np.zeros(len(knots))
    for x, d in family.pinned:
        depths[1 + int(np.argmin(np.abs(np.asarray(family.columns) - x)))] = d
    depths[1 + np.asarray(family.free_columns)] = free
    spline = PchipInterpolator(knots, -depths)
    count = family.n_elements
    dense_x = np.linspace(0.0, family.length, 4 * count + 1)
    dense_z = spline(dense_x)
    steps = np.hypot(np.diff(dense_x), np.diff(dense_z))
    arc = np.concatenate([[0.0], np.cumsum(steps)])
    targets = arc[-1] * np.linspace(0.0, 1.0, count + 1)
    position = np.clip(np.searchsorted(arc, targets, side="right") - 1, 0, len(arc) - 2)
    fraction = (targets - arc[position]) / (arc[position + 1] - arc[position])
    x = dense_x[position] + fraction * (dense_x[position + 1] - dense_x[position])
    x[0], x[-1] = 0.0, family.length
    z = spline(x)
    z[0], z[-1] = 0.0, 0.0
    return np.stack([x, z], axis=-1)


def yardstick_elements(family, free):
    """One shape's closed outline as ``terradyn.geometry.Elements`` (frozen copy
    of the per-shape path: bottom curve, top edge back, outward normals)."""
    bottom = _yardstick_bottom(family, free)
    top_x = np.linspace(family.length, 0.0, family.top_elements + 1)[1:-1]
    vertices = np.concatenate([bottom, np.stack([top_x, np.zeros_like(top_x)], -1)])
    following = np.roll(vertices, -1, axis=0)
    delta = following - vertices
    lengths = np.hypot(delta[:, 0], delta[:, 1])
    tangents = delta / lengths[:, None]
    normals = np.stack([tangents[:, 1], -tangents[:, 0]], axis=-1)
    return _closed_elements((vertices + following) / 2, normals, lengths, family.width)


def _closed_elements(centres, normals, lengths, width):
    """``Elements`` of a closed 2D body under either constructor of the library
    (``(centres, normals, lengths, width)`` before the unified Elements,
    ``(centres, normals, areas, closed=True, width=...)`` after)."""
    fields = {f.name for f in dataclasses.fields(td.geometry.Elements)}
    if "closed" in fields:
        return td.geometry.Elements(centres, normals, lengths * width, closed=True, width=width)
    return td.geometry.Elements(centres, normals, lengths, width)


def yardstick(family, material, gammas, depths, count):
    """The per-shape loop over the first ``count`` shapes.

    Returns
    -------
    fz : numpy.ndarray, shape (count, len(gammas))
        Vertical force at the last depth [N].
    geometry_time, force_time : float
        Seconds spent building the shapes and in ``force_vs_depth``.
    """
    free = family.control_depths(np.arange(count))
    fz = np.empty((count, len(gammas)))
    geometry_time = force_time = 0.0
    for i in range(count):
        start = time.perf_counter()
        body = yardstick_elements(family, free[i])
        middle = time.perf_counter()
        for j, gamma in enumerate(gammas):
            history = td.force_vs_depth(
                body, material, intrusion_angle=gamma, depths=depths, shadowing=True
            )
            fz[i, j] = history.force[-1, 1]
        end = time.perf_counter()
        geometry_time += middle - start
        force_time += end - middle
    return fz, geometry_time, force_time


# ------------------------------------------------------------------ the library
def _spec(material_name):
    material = td.materials.get(material_name)
    return SweepSpec(
        default_family(), material, intrusion_angles=np.radians(GAMMAS_DEG), n_depths=N_DEPTHS
    )


def _warm(spec):
    """A one-shape sweep: imports (pyarrow, scipy) and compiled kernels loaded."""
    sweep(dataclasses.replace(spec, family=spec.family.__class__(levels=(0.01,))))


def peak_rss_of_sweep(material_name):
    """Peak RSS [MB] of a fresh process that imports terradyn and runs only the
    one-process default sweep (``ru_maxrss``, imports included)."""
    code = (
        "import resource, sys\n"
        f"sys.path.insert(0, {SOURCE!r})\n"
        f"sys.path.insert(0, {os.path.dirname(os.path.abspath(__file__))!r})\n"
        "import bench_sweep\n"
        "from terradyn.design import sweep\n"
        f"result = sweep(bench_sweep._spec({material_name!r}))\n"
        "assert result.table.num_rows == 7776 * 3\n"
        "print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)\n"
    )
    output = subprocess.run(
        [sys.executable, "-c", code], check=True, capture_output=True, text=True
    ).stdout
    return int(output.split()[-1]) / 1024  # Linux: kilobytes


def profile_sweep(spec, lines=25):
    """cProfile of one one-process sweep: the top functions by own time."""
    profiler = cProfile.Profile()
    profiler.enable()
    sweep(spec)
    profiler.disable()
    text = io.StringIO()
    stats = pstats.Stats(profiler, stream=text)
    stats.sort_stats("tottime").print_stats(lines)
    stats.sort_stats("cumulative").print_stats(lines)
    return text.getvalue()


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--loop-shapes", type=int, default=None)
    parser.add_argument("--material", default="demo-powder")
    parser.add_argument("--repeat", type=int, default=5, help="library runs (best is kept)")
    parser.add_argument("--profile", action="store_true")
    args = parser.parse_args(argv)

    spec = _spec(args.material)
    family = spec.family
    print(
        f"default sweep: {family.size} shapes x {len(spec.intrusion_angles)} angles, "
        f"{spec.n_depths} depths, {family.element_count} elements/shape, shadowing on, "
        f"material {spec.material.name}, {os.cpu_count()} CPUs"
    )
    _warm(spec)

    timings = {}
    result = None
    for label, workers in (("library, 1 process", 1), ("library, 2 processes", 2)):
        best = np.inf
        for _ in range(args.repeat):
            start = time.perf_counter()
            result = sweep(spec, workers=workers)
            best = min(best, time.perf_counter() - start)
        timings[label] = best
        print(f"{label:28s} {best:8.3f} s   (best of {args.repeat})")

    count = family.size if args.loop_shapes is None else min(family.size, args.loop_shapes)
    loop_fz, geometry_time, force_time = yardstick(
        family, spec.material, spec.intrusion_angles, spec.depths, count
    )
    scale = family.size / count
    loop_time = (geometry_time + force_time) * scale
    how = (
        "measured on all shapes"
        if count == family.size
        else (f"EXTRAPOLATED linearly from the first {count} shapes")
    )
    print(
        f"{'yardstick (per-shape loop)':28s} {loop_time:8.3f} s   ({how}: geometry "
        f"{geometry_time * scale:.3f} s + force_vs_depth {force_time * scale:.3f} s)"
    )

    library_fz = result.table.column("fz_N").to_numpy().reshape(family.size, -1)[:count]
    difference = np.max(np.abs(library_fz - loop_fz) / np.maximum(np.abs(loop_fz), 1e-12))
    for label, value in timings.items():
        print(f"ratio yardstick / {label:21s} {loop_time / value:8.1f} x")
    print(f"largest relative difference in Fz(5 cm), library vs yardstick: {difference:.2e}")

    rss = peak_rss_of_sweep(args.material)
    verdict = "under" if rss < RSS_LIMIT_MB else "OVER"
    print(
        f"peak RSS of a fresh process running the 1-process sweep (imports included): "
        f"{rss:.0f} MB ({verdict} {RSS_LIMIT_MB:.0f} MB)"
    )
    # this process: for reference only (it also held the yardstick and 2-worker runs)
    own = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(f"peak RSS of this benchmark process: {own:.0f} MB")

    if args.profile:
        print("\ncProfile of one 1-process library sweep:")
        print(profile_sweep(spec))


if __name__ == "__main__":
    main()
