"""Benchmark: the whole fitting chain at the study's full 1 kHz rate.

Virtual dataset of the default protocol (24 cells, 108 plate trials, 36 rod-only
runs, about 2.1 million rows), written to disk, read back, processed and fitted
with 1000 bootstrap resamples.  Prints the time of each step and the largest
coefficient error against the law that made the data.

    PYTHONPATH=src python benchmarks/fitting_full_rate.py
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

import numpy as np

import terradyn as td
from terradyn.laws.fourier import coefficients_in


def main():
    law = td.materials.get("demo-powder")
    with tempfile.TemporaryDirectory() as scratch:
        folder = Path(scratch) / "plates"
        steps = {}
        start = time.perf_counter()
        data = td.experiments.simulate_experiment(law, seed=7, cohesive_offset=150.0)
        steps["simulate"] = time.perf_counter() - start
        rows = sum(t.time.size for t in data.trials)
        start = time.perf_counter()
        td.experiments.write(data, folder)
        steps["write"] = time.perf_counter() - start
        size = sum(p.stat().st_size for p in folder.iterdir())
        start = time.perf_counter()
        data = td.experiments.read(folder)
        steps["read"] = time.perf_counter() - start
        start = time.perf_counter()
        table = td.fitting.alpha_table(data)
        steps["alpha_table"] = time.perf_counter() - start
        start = time.perf_counter()
        fit = td.fitting.fit_law(table, "full", bootstrap=1000)
        steps["fit_law"] = time.perf_counter() - start
    error = np.array([fit.coefficients[t] for t in fit.terms]) - coefficients_in(law.law, fit.terms)
    print(f"{len(data.trials)} trials, {rows} rows, {size / 1e6:.1f} MB on disk")
    for name, seconds in steps.items():
        print(f"{name:12s} {seconds:7.3f} s")
    print(f"R^2 = {fit.r_squared:.5f}, max |coefficient error| = {np.abs(error).max() / 1e6:.4f} "
          "N/cm^3")  # fmt: skip


if __name__ == "__main__":
    main()
