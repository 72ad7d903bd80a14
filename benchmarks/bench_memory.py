"""Constant memory for a sweep of about 10^6 shapes (chunking).

Sweeps a family of 16^5 = 1,048,576 shapes (levels every 0.1875 cm from
0.1875 to 3 cm) at one angle (gamma = 45 deg, 101 depths, 65 elements, shadowing
on) into a temporary folder, without loading the table, and prints the wall
time, the peak resident memory of this process, and, for comparison, the peak
after a 7776-shape sweep with the same settings.  Memory stays bounded by the
chunk size: the chunks are computed and written one at a time and the final
table is streamed chunk by chunk.

Usage::

    python benchmarks/bench_memory.py [--workers N]
"""

from __future__ import annotations

import argparse
import os
import resource
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "src"))

import pyarrow.parquet as pq

import terradyn as td
from terradyn.design import FootpadFamily, SweepSpec, sweep


def peak_mb():
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workers", type=int, default=1)
    args = parser.parse_args(argv)
    law = td.materials.get("demo-powder")
    small = SweepSpec(FootpadFamily(), law, intrusion_angles=[np.radians(45)])
    with tempfile.TemporaryDirectory() as folder:
        start = time.perf_counter()
        sweep(small, output=os.path.join(folder, "small"), load=False, workers=args.workers)
        elapsed = time.perf_counter() - start
        print(f"7776 shapes:      {elapsed:7.1f} s, peak RSS {peak_mb():7.0f} MB")
        levels = tuple(np.arange(1, 17) * 0.001875)
        big = SweepSpec(FootpadFamily(levels=levels), law, intrusion_angles=[np.radians(45)])
        start = time.perf_counter()
        result = sweep(big, output=os.path.join(folder, "big"), load=False, workers=args.workers)
        rows = pq.ParquetFile(os.path.join(folder, "big", "sweep.parquet")).metadata.num_rows
        print(
            f"{big.family.size} shapes: {time.perf_counter() - start:7.1f} s, peak RSS "
            f"{peak_mb():7.0f} MB ({result.chunks_total} chunks, {rows} rows on disk)"
        )


if __name__ == "__main__":
    main()
