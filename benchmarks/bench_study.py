"""Wall and CPU time of ``terradyn study`` (the default run, into a temporary folder).

Each run is a fresh ``python -m terradyn study -o TMP --no-progress`` subprocess,
after one warm-up run (numba's cache and the bytecode files filled, as on a
user's second run).  Printed per run: wall time, CPU time (user + system of
the study and of its figure process, from ``getrusage``), and the stages the
study reports in its summary ("Run time"); then the minimum and median, beside
``python -c "import numpy"`` timed in the same way as a yardstick of the
machine's load (the machine is shared: compare CPU times and ratios, and
read the load averages printed).  Target (issue 9): wall time under 6 s.

``--inline`` runs the study as a library call (``run_study(out)``, figures
drawn in the same process, as before the figure process existed) for a
comparison in one session.  ``--compare DIR`` checks that the last run's
tables equal those of the study folder ``DIR`` to 1e-12 of each column's
largest magnitude and that its summary says the same apart from the run
times.  Run from the project root::

    PYTHONPATH=src python benchmarks/bench_study.py [--runs 3] [--inline] [--compare DIR]
"""

from __future__ import annotations

import argparse
import os
import re
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from _environment import installed_environment

TARGET_S = 6.0
INLINE = "import sys; from terradyn.study.runner import run_study; run_study(sys.argv[1])"


def _children_cpu():
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def _run(arguments, environment):
    """Wall and CPU time [s] of one subprocess."""
    cpu, start = _children_cpu(), time.perf_counter()
    subprocess.run(
        [sys.executable, *arguments],
        check=True,
        env=environment,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    return time.perf_counter() - start, _children_cpu() - cpu


def _stages(folder):
    text = (Path(folder) / "summary.md").read_text(encoding="utf-8")
    match = re.search(r"## Run time\s+(.*)", text)
    return match.group(1).strip() if match else "?"


def compare(first, second, tolerance=1e-12):
    """Largest relative difference of the two study folders' tables; raises
    AssertionError when they differ beyond ``tolerance`` or their summaries
    differ apart from the run times."""
    import numpy as np
    import pyarrow.parquet as pq

    worst = 0.0
    for name in ("sweep.parquet", "comparison/sweep.parquet"):
        a, b = pq.read_table(Path(first) / name), pq.read_table(Path(second) / name)
        assert a.column_names == b.column_names and a.num_rows == b.num_rows, name
        for column in a.column_names:
            x, y = a.column(column).to_numpy(), b.column(column).to_numpy()
            if x.dtype.kind not in "fi":
                assert (x == y).all(), (name, column)
                continue
            assert np.array_equal(np.isnan(x), np.isnan(y)), (name, column)
            scale = max(float(np.nanmax(np.abs(x))), 1e-300) if len(x) else 1.0
            difference = float(np.nanmax(np.abs(x - y))) / scale if len(x) else 0.0
            worst = max(worst, difference)
            assert difference <= tolerance, (name, column, difference)

    def text(folder):
        summary = (Path(folder) / "summary.md").read_text(encoding="utf-8")
        return re.sub(r"## Run time.*", "", summary, flags=re.S)

    assert text(first) == text(second), "the summaries differ (apart from the run time)"
    return worst


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=3, help="timed runs (default 3)")
    parser.add_argument("--inline", action="store_true", help="run_study(out) in one process")
    parser.add_argument("--compare", metavar="DIR", help="a study folder to compare tables with")
    parser.add_argument("--keep", metavar="DIR", help="write the last run's study folder here")
    args = parser.parse_args()
    environment = installed_environment()
    with tempfile.TemporaryDirectory(prefix="bench-study-") as scratch:

        def study(folder):
            if args.inline:
                return ["-c", INLINE, str(folder)]
            return ["-m", "terradyn", "study", "-o", str(folder), "--no-progress"]

        print(f"load average before: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
        _run(study(Path(scratch) / "warm-up"), environment)
        numpy_runs = [_run(["-c", "import numpy"], environment) for _ in range(5)]
        runs = []
        for k in range(args.runs):
            folder = Path(args.keep) if args.keep and k == args.runs - 1 else Path(scratch) / f"{k}"
            wall, cpu = _run(study(folder), environment)
            runs.append((wall, cpu))
            print(f"run {k + 1}: wall {wall:.2f} s, CPU {cpu:.2f} s; stages: {_stages(folder)}")
        print(f"load average after: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
        walls, cpus = [w for w, _ in runs], [c for _, c in runs]
        numpy_wall = min(w for w, _ in numpy_runs)
        mode = "run_study(out), figures inline" if args.inline else "terradyn study"
        print(f"{mode}: wall min {min(walls):.2f} s, median {statistics.median(walls):.2f} s "
              f"(target < {TARGET_S:g} s); CPU min {min(cpus):.2f} s, "
              f"median {statistics.median(cpus):.2f} s")  # fmt: skip
        print(f"python -c 'import numpy': wall min {numpy_wall:.3f} s "
              f"(study / numpy import: {min(walls) / numpy_wall:.0f}x)")  # fmt: skip
        if args.compare:
            worst = compare(args.compare, folder)
            print(f"tables equal to {args.compare}'s (largest relative difference {worst:.1e}); "
                  "summary the same apart from the run time")  # fmt: skip


if __name__ == "__main__":
    main()
