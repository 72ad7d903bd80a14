"""Benchmark: uncertainty bands of a force-depth curve against one curve.

Body: a closed 2D footpad-like outline of 60 elements (a wavy bottom 4 cm wide,
flat top, 3.8 cm out-of-plane width), intrusion angle 60 deg, 101 depths from
0 to 5 cm, shadowing on.  Material: the demo plate data set fitted with the
"full" 18-term series and a 200-member trial bootstrap
(``cohesive_offset="zero"``: no offsets in the ensemble).  Timed (best of
``--repeat``, after one warm-up call of each):

* one run: :func:`terradyn.force_vs_depth`;
* linear: :func:`terradyn.bands.force_bands` with ``samples=200`` (one run per
  term, then one product for all draws; the nominal run included);
* members: the same with ``method="members"`` (one run per draw), which the
  linear bands are checked against, to 1e-10 of max|F|.

The same three with the ensemble given replicate cohesive offsets (a second
run per term: the per-term slopes) are reported too.

Run: ``PYTHONPATH=src python benchmarks/bench_bands.py [--repeat 5]``
"""

from __future__ import annotations

import argparse
import dataclasses
import time
import warnings

import numpy as np

import terradyn as td
from terradyn.bands import force_bands
from terradyn.ensemble import LawEnsemble


def best(call, repeat):
    call()
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        call()
        times.append(time.perf_counter() - start)
    return min(times)


def footpad():
    x = np.linspace(-0.02, 0.02, 30)
    bottom = np.stack([x, 0.004 * np.cos(2 * np.pi * x / 0.02) - 0.01], axis=1)
    top = np.stack([x[::-1], np.full(30, 0.01)], axis=1)
    return td.geometry.outline(np.concatenate([bottom, top]), width=0.038, n_elements=60)


def measure(body, material, depths, repeat, label):
    options = dict(depths=depths, intrusion_angle=np.radians(60), samples=200, seed=0)
    one = best(lambda: td.force_vs_depth(body, material, depths=depths,
                                         intrusion_angle=np.radians(60)), repeat)  # fmt: skip
    linear = best(lambda: force_bands(body, material, **options), repeat)
    members = best(lambda: force_bands(body, material, method="members", **options), repeat)
    a = force_bands(body, material, **options)
    b = force_bands(body, material, method="members", **options)
    scale = np.abs(b.nominal).max()
    error = max(np.abs(getattr(a, n) - getattr(b, n)).max() for n in ("median", "low", "high"))
    print(f"{label}:")
    print(f"  one force_vs_depth          {one * 1e3:8.2f} ms")
    print(f"  force_bands linear (N=200)  {linear * 1e3:8.2f} ms  = {linear / one:6.1f} x one run")
    print(
        f"  force_bands members (N=200) {members * 1e3:8.2f} ms  = {members / one:6.1f} x one run"
    )
    print(f"  linear vs members: max |difference| / max|F| = {error / scale:.1e}")
    assert error <= 1e-10 * scale


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    warnings.simplefilter("ignore")  # the demo law's validity range: not what is timed
    table = td.fitting.alpha_table(td.experiments.read(td.experiments.DEMO_PLATES))
    fit = td.fitting.fit_law(table, "full", bootstrap=200, cohesive_offset="zero")
    material = fit.material
    ensemble = material.ensemble
    print(f"{len(material.law.terms)} terms, {ensemble.size} members ({ensemble.method}); "
          f"body of {footpad().count} elements; 101 depths")  # fmt: skip
    body, depths = footpad(), np.linspace(0.0, 0.05, 101)
    measure(body, material, depths, args.repeat, "no cohesive offsets")
    offsets = np.random.default_rng(0).uniform(0.0, 400.0, ensemble.size)
    cohesive = dataclasses.replace(
        material, cohesive_offset=200.0,
        ensemble=LawEnsemble(ensemble.terms, ensemble.coefficients, offsets, seed=0),
    )  # fmt: skip
    measure(body, cohesive, depths, args.repeat, "replicate cohesive offsets 0..400 Pa")


if __name__ == "__main__":
    main()
