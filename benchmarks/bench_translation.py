"""Benchmark: force-depth curves of a translation, 3D and 2D, in one run.

3D: a closed sphere of 20480 triangles (``sphere(n_around=128, n_rings=81)``),
3D-RFT (Agarwal et al. 2023, ``RFT3DLaw.from_medium``), direction (0, 0, -1),
1000 depths from 0 to 5 cm; force (3), moment (3) and submerged area at every
depth.  Timed (best of ``--repeat``):

* terradyn: :func:`terradyn.force_vs_depth` (the one entry for 2D and 3D),
  shadowing off (the references below do not screen);
* sort + cumsum: a NumPy reference written here: the leading test, the law
  once per leading face (``law.stress_per_depth``), ``np.argsort`` of the
  heights at which the faces are wholly under (their highest corners),
  cumulative sums of ``w`` and ``w h`` (force and moment columns) and of the
  areas, ``searchsorted`` of the depths, ``F(D) = D W(D) - H(D)``; plus, since
  each face carries its submerged part (docs/model.md, "Depth of an element"),
  the faces crossing the surface: every (face, depth) pair inside a face's
  crossing window by ``np.repeat``, the triangle closed form on NumPy arrays
  (:func:`_triangle_clip`, written here) and ``np.bincount`` over the depths.
  The leading test and the depth handling are inside the timing.  (Until the
  clipping, this reference had no crossing part: it computed the centre rule,
  as terradyn did.);
* dense: the same law values, then one (depths x faces) matrix product per
  block of 100 depths;
* per-face loop: a Python loop over faces (leading test and law per face,
  ``w max(0, D - h)`` over all depths per face), timed on the first
  ``--loop-faces`` faces and EXTRAPOLATED linearly to all faces (the output
  says so).  The full loop is also run once (not timed) as the plain per-face
  sum that every result is checked against, to 1e-12 of max|F|.
* shadowing: ``force_vs_depth`` with ``shadowing=True`` (the default) minus
  the same call with it off, and the screening alone
  (:func:`terradyn.shadowing3d.screened_translation_3d` on the corner
  triangles); a convex sphere screens nothing, so the forces are the same.

2D: a 100-segment open arc (radius 5 cm, from 200 to 340 deg), Li 2013
generic law, straight down, 1000 depths: :func:`terradyn.force_vs_depth`
(shadowing off) against the same sort + cumsum reference in 2D (the law by
``terradyn.forces.stress_per_depth``); then with shadowing on, whose extra
cost is reported separately, with the screening alone: the parallel-ray
:func:`terradyn.shadowing.screened_translation` that ``force_vs_depth`` uses
and the general ray test :func:`terradyn.shadowing.screened` (all pairs).

Run: ``PYTHONPATH=src python benchmarks/bench_translation.py [--repeat 50]``
"""

from __future__ import annotations

import argparse
import time

import numpy as np

import terradyn as td
from terradyn.conventions import PARALLEL_TOLERANCE
from terradyn.forces import stress_per_depth
from terradyn.laws.rft3d import RFT3DLaw
from terradyn.shadowing import screened, screened_translation
from terradyn.shadowing3d import element_triangles, screened_translation_3d
from terradyn.translation import force_vs_depth


def best_time(function, repeat):
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        result = function()
        times.append(time.perf_counter() - start)
    return min(times), result


def _cumulative(columns):
    """Running sums with a zero row in front: row j sums the first j elements."""
    out = np.zeros((columns.shape[0] + 1, columns.shape[1]))
    np.cumsum(columns, axis=0, out=out[1:])
    return out


# ------------------------------------------------------------------------------- 3D


def _triangle_clip(d1, d2, d3, centre):
    """Effective depth and submerged fraction of triangles with corner depths
    ``d1, d2, d3`` (NumPy arrays): the closed forms of docs/model.md; the centre
    depth when every corner is under."""
    d = np.sort(np.stack([d1, d2, d3]), axis=0)
    d1, d2, d3 = d[0], d[1], d[2]
    with np.errstate(divide="ignore", invalid="ignore"):
        one_f = d3 * d3 / ((d3 - d1) * (d3 - d2))
        dry = d1 * d1 / ((d2 - d1) * (d3 - d1))
    one = (d2 <= 0) & (d3 > 0)
    two = (d1 < 0) & (d2 > 0)
    effective = np.where(d1 > 0, centre, 0.0)
    fraction = np.where(d1 > 0, 1.0, 0.0)
    effective = np.where(one, one_f * d3 / 3, effective)
    fraction = np.where(one, one_f, fraction)
    effective = np.where(two, (d1 + d2 + d3) / 3 - dry * d1 / 3, effective)
    fraction = np.where(two, 1.0 - dry, fraction)
    return effective, fraction


def _weights_3d(body, law, direction):
    """Force per depth [N/m] of each face and its moment about the origin."""
    dot = body.normals @ direction
    lead = dot > PARALLEL_TOLERANCE
    w = np.zeros(body.normals.shape)
    w[lead] = law.stress_per_depth(body.normals[lead], direction) * body.areas[lead, None]
    return w, np.cross(body.centres, w), lead


def sort_cumsum_3d(body, law, direction, depths):
    w, m, _ = _weights_3d(body, law, direction)
    lowest = body.lowest_height()
    heights = body.centres[:, 2] - lowest
    corners = body.corners[..., 2] - lowest  # (n, 3)
    top, bottom = corners.max(axis=1), corners.min(axis=1)
    order = np.argsort(top)
    columns = np.column_stack([w[order], m[order]])  # (n, 6)
    linear = _cumulative(columns)
    moments = _cumulative(columns * heights[order, None])
    areas = np.concatenate([[0.0], np.cumsum(body.areas[order])])
    under = np.searchsorted(top[order], depths, side="left")  # faces wholly under at D
    values = depths[:, None] * linear[under] - moments[under]
    area = areas[under]
    # the crossing windows: depths D with bottom < D <= top, per face
    first = np.searchsorted(depths, bottom, side="right")
    last = np.searchsorted(depths, top, side="right")
    counts = last - first
    face = np.repeat(np.arange(len(top)), counts)
    starts = np.repeat(first - np.cumsum(counts) + counts, counts)
    index = np.arange(len(face)) + starts  # the depth index of each pair
    depth = depths[index]
    effective, fraction = _triangle_clip(*(depth - corners[face].T), depth - heights[face])
    k = len(depths)
    weights = np.column_stack([w, m])[face] * effective[:, None]
    for q in range(6):
        values[:, q] += np.bincount(index, weights=weights[:, q], minlength=k)
    area = area + np.bincount(index, weights=body.areas[face] * fraction, minlength=k)
    return values[:, :3], values[:, 3:], area


def dense_3d(body, law, direction, depths, block=100):
    w, m, _ = _weights_3d(body, law, direction)
    lowest = body.lowest_height()
    heights = body.centres[:, 2] - lowest
    corners = body.corners[..., 2] - lowest
    columns = np.column_stack([w, m])
    values = np.empty((len(depths), 6))
    areas = np.empty(len(depths))
    for first in range(0, len(depths), block):
        part = slice(first, first + block)
        d = depths[part, None]
        effective, fraction = _triangle_clip(*(d - corners.T[:, None, :]), d - heights[None, :])
        values[part] = effective @ columns
        areas[part] = fraction @ body.areas
    return values[:, :3], values[:, 3:], areas


def per_face_loop_3d(body, law, direction, depths, faces):
    force = np.zeros((len(depths), 3))
    moment = np.zeros((len(depths), 3))
    area = np.zeros(len(depths))
    lowest = body.lowest_height()
    for i in range(faces):
        normal, centre, a = body.normals[i], body.centres[i], body.areas[i]
        corner = body.corners[i, :, 2] - lowest
        under, fraction = _triangle_clip(*(depths[None, :] - corner[:, None]),
                                         depths - (centre[2] - lowest))  # fmt: skip
        area += a * fraction
        if float(normal @ direction) <= PARALLEL_TOLERANCE:
            continue
        w = law.stress_per_depth(normal, direction) * a
        force += under[:, None] * w
        moment += under[:, None] * np.cross(centre, w)
    return force, moment, area


def bench_3d(repeat, loop_faces):
    body = td.geometry.sphere(radius=0.05, n_around=128, n_rings=81)
    law = RFT3DLaw.from_medium(bulk_density=1500.0, internal_friction=0.5)
    direction = np.array([0.0, 0.0, -1.0])
    depths = np.linspace(0.0, 0.05, 1000)
    print(
        f"3D: sphere of {body.count} triangles, 3D-RFT (xi_n = {law.scale:.4g} N/m^3), "
        f"direction (0, 0, -1), {len(depths)} depths 0..5 cm; force, moment and area"
    )
    for shadowing in (False, True):  # compile / warm
        force_vs_depth(body, law, direction=direction, depths=depths, shadowing=shadowing)

    def terradyn_path(shadowing=False):
        h = force_vs_depth(body, law, direction=direction, depths=depths, shadowing=shadowing)
        return h.force, h.moment, h.area

    results = {}
    timings = {}
    timings["terradyn force_vs_depth"], results["terradyn"] = best_time(terradyn_path, repeat)
    timings["NumPy sort + cumsum"], results["sort"] = best_time(
        lambda: sort_cumsum_3d(body, law, direction, depths), repeat
    )
    timings["NumPy dense (depths x faces) products"], results["dense"] = best_time(
        lambda: dense_3d(body, law, direction, depths), max(1, repeat // 10)
    )
    subset = min(loop_faces, body.count)
    part, _ = best_time(lambda: per_face_loop_3d(body, law, direction, depths, subset), 1)
    loop_label = f"per-face Python loop (EXTRAPOLATED from {subset} faces)"
    timings[loop_label] = part * body.count / subset
    plain = per_face_loop_3d(body, law, direction, depths, body.count)  # the check, untimed
    shadowed_time, results["shadowed"] = best_time(lambda: terradyn_path(True), repeat)
    leading = body.normals @ direction > PARALLEL_TOLERANCE

    def screening():
        triangles, owner = element_triangles(body.corners, body.normals, body.areas)
        return screened_translation_3d(body.centres, triangles, owner, direction, leading)

    screen_time, screen = best_time(screening, repeat)

    reference = timings["NumPy sort + cumsum"]
    for label, seconds in timings.items():
        print(f"  {label:<58s} {seconds * 1e3:10.3f} ms   {seconds / reference:8.2f} x sort")
    ours = timings["terradyn force_vs_depth"]
    print(
        f"  terradyn / sort+cumsum = {ours / reference:.3f} (target <= 1.2); "
        f"per-face loop / terradyn = {timings[loop_label] / ours:.0f} (target >= 100)"
    )
    print(
        f"  shadowing on: {shadowed_time * 1e3:.3f} ms, i.e. "
        f"{(shadowed_time - ours) * 1e3:.3f} ms more than off; the screening alone "
        f"(triangles + screened_translation_3d) {screen_time * 1e3:.3f} ms; "
        f"{int(screen.sum())} faces screened (convex: expected 0)"
    )
    # the moments about the sphere's axis cancel to rounding noise: they are compared on
    # the scale of max|F| times the body's size, the forces on max|F|, the areas on max A
    scale = np.abs(plain[0]).max()
    size = float(body.size())
    for name, (force, moment, area) in results.items():
        errors = (
            np.abs(force - plain[0]).max() / scale,
            np.abs(moment - plain[1]).max() / (scale * size),
            np.abs(area - plain[2]).max() / plain[2].max(),
        )
        status = "ok" if max(errors) <= 1e-12 else "MISMATCH"
        print(
            f"  {name:<9s} vs per-face sum: |dF|/max|F| = {errors[0]:.2e}, "
            f"|dM|/(max|F| L) = {errors[1]:.2e}, |dA|/max A = {errors[2]:.2e}  {status}"
        )
    return timings


# ------------------------------------------------------------------------------- 2D


def sort_cumsum_2d(body, law, direction, depths):
    velocities = np.broadcast_to(direction, body.centres.shape)
    per_depth, _ = stress_per_depth(body.normals, velocities, law, closed=body.closed)
    w = per_depth * body.areas[:, None]
    r = body.centres
    lever = r[:, 0] * w[:, 1] - r[:, 1] * w[:, 0]
    lowest = body.lowest_height()
    heights = body.centres[:, 1] - lowest
    ends = body.corners[..., 1] - lowest  # (n, 2)
    top, bottom = ends.max(axis=1), ends.min(axis=1)
    order = np.argsort(top)
    columns = np.column_stack([w, lever])  # (n, 3)
    linear = _cumulative(columns[order])
    moments = _cumulative(columns[order] * heights[order, None])
    areas = np.concatenate([[0.0], np.cumsum(body.areas[order])])
    under = np.searchsorted(top[order], depths, side="left")
    values = depths[:, None] * linear[under] - moments[under]
    area = areas[under]
    # the crossing windows (bottom < D <= top): D_eff = hi^2 / (2 (hi - lo)), f = hi / (hi - lo)
    first = np.searchsorted(depths, bottom, side="right")
    counts = np.searchsorted(depths, top, side="right") - first
    face = np.repeat(np.arange(len(top)), counts)
    index = np.arange(len(face)) + np.repeat(first - np.cumsum(counts) + counts, counts)
    hi = depths[index] - bottom[face]
    fraction = hi / (top[face] - bottom[face])
    effective = 0.5 * hi * fraction
    k = len(depths)
    for q in range(3):
        values[:, q] += np.bincount(index, weights=columns[face, q] * effective, minlength=k)
    area = area + np.bincount(index, weights=body.areas[face] * fraction, minlength=k)
    return values[:, :2], values[:, 2], area


def bench_2d(repeat):
    body = td.geometry.arc(
        radius=0.05,
        start_angle=np.radians(200.0),
        end_angle=np.radians(340.0),
        width=0.01,
        n_elements=100,
    )
    law = td.materials.get("li2013-generic")
    gamma = np.pi / 2
    direction = td.kinematics.direction_from_intrusion_angle(gamma)
    depths = np.linspace(0.0, 0.05, 1000)
    print(
        f"\n2D: open arc of {body.count} segments, {law.name}, straight down, "
        f"{len(depths)} depths 0..5 cm"
    )

    def ours(shadowing):
        h = td.force_vs_depth(body, law, intrusion_angle=gamma, depths=depths, shadowing=shadowing)
        return h.force, h.moment, h.area

    ours(False), ours(True), sort_cumsum_2d(body, law, direction, depths)  # warm
    timings = {}
    timings["terradyn force_vs_depth, shadowing off"], off = best_time(lambda: ours(False), repeat)
    timings["NumPy sort + cumsum"], reference = best_time(
        lambda: sort_cumsum_2d(body, law, direction, depths), repeat
    )
    timings["terradyn force_vs_depth, shadowing on"], _ = best_time(lambda: ours(True), repeat)
    velocities = np.broadcast_to(direction, body.centres.shape)
    leading = stress_per_depth(body.normals, velocities, law, closed=body.closed)[1]
    batch = (body.centres[None], body.normals[None], body.lengths[None])
    timings["screening alone: shadowing.screened_translation"], fast = best_time(
        lambda: screened_translation(*batch, direction, leading[None], closed=body.closed), repeat
    )
    timings["screening alone: shadowing.screened (general rays)"], general = best_time(
        lambda: screened(body.centres, body.normals, body.lengths, velocities) & leading, repeat
    )
    assert np.array_equal(fast[0], general), "the two screening tests disagree"
    base = timings["NumPy sort + cumsum"]
    for label, seconds in timings.items():
        print(f"  {label:<58s} {seconds * 1e6:10.1f} us   {seconds / base:8.2f} x sort")
    off_time = timings["terradyn force_vs_depth, shadowing off"]
    print(
        f"  terradyn (shadowing off) / sort+cumsum = {off_time / base:.3f} (target <= 1.2); "
        f"shadowing costs {(timings['terradyn force_vs_depth, shadowing on'] - off_time) * 1e6:.1f}"
        f" us more ({int(fast.sum())} of {body.count} segments screened)"
    )
    scale = np.abs(reference[0]).max()
    error = np.abs(off[0] - reference[0]).max() / scale
    print(
        f"  terradyn vs sort+cumsum: |dF|/max|F| = {error:.2e}"
        f"  {'ok' if error <= 1e-12 else 'MISMATCH'}"
    )
    return timings


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=50, help="runs per timing (best kept)")
    parser.add_argument("--loop-faces", type=int, default=2048)
    args = parser.parse_args(argv)
    bench_3d(args.repeat, args.loop_faces)
    bench_2d(args.repeat * 20)


if __name__ == "__main__":
    main()
