"""Start-up time: ``import numpy``, ``import terradyn`` and ``terradyn --help``.

Each is run as a fresh subprocess (``python -c ...``, ``python -m terradyn
--help``) several times; the minimum and the median wall time are printed
side by side.  Targets (issue 9): ``import terradyn`` < 0.35 s and
``terradyn --help`` < 0.6 s.  Run from the project root::

    PYTHONPATH=src python benchmarks/bench_startup.py [--runs 15]
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import time

from _environment import installed_environment

CASES = {
    "import numpy": ["-c", "import numpy"],
    "import terradyn": ["-c", "import terradyn"],
    "terradyn --help": ["-m", "terradyn", "--help"],
}
TARGETS = {"import terradyn": 0.35, "terradyn --help": 0.6}


def _time(arguments, runs, environment):
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        subprocess.run(
            [sys.executable, *arguments], check=True, env=environment, stdout=subprocess.DEVNULL
        )
        times.append(time.perf_counter() - start)
    return min(times), statistics.median(times)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=15, help="runs per case (default 15)")
    args = parser.parse_args()
    environment = installed_environment()
    for arguments in CASES.values():  # warm the file cache and the .pyc files
        subprocess.run([sys.executable, *arguments], env=environment, stdout=subprocess.DEVNULL)
    print(f"{'case':18s} {'min [s]':>8s} {'median [s]':>11s} {'target [s]':>11s}")
    for name, arguments in CASES.items():
        low, middle = _time(arguments, args.runs, environment)
        target = f"{TARGETS[name]:.2f}" if name in TARGETS else "-"
        print(f"{name:18s} {low:8.3f} {middle:11.3f} {target:>11s}")


if __name__ == "__main__":
    main()
