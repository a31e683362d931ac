#!/usr/bin/env python3
"""The time series' file, CSV against HDF5 (record_format): size and write time of the 50-step
RABBIT walk (rabbit_walk with ctc, 142 873 samples at 4 kHz, 52 columns), Run.write() into a
scratch folder, rounds interleaved, median printed. Figures: docs/performance.md ("The time
series' file").

    PYTHONPATH=build/python /usr/bin/python3 tests/benchmarks/bench_record_format.py [--rounds 5]
"""
import argparse
import os
import statistics
import tempfile
import time

import biped


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=5)
    args = parser.parse_args()
    runs = {fmt: biped.simulate("rabbit_walk", {"record_format": fmt}, controller="ctc") for fmt in ("csv", "hdf5")}
    files = {"csv": "timeseries.csv", "hdf5": "timeseries.h5"}
    times = {fmt: [] for fmt in runs}
    sizes = {}
    with tempfile.TemporaryDirectory() as scratch:
        for _ in range(args.rounds):
            for fmt, run in runs.items():
                out = os.path.join(scratch, fmt)
                start = time.perf_counter()
                run.write(out)
                times[fmt].append(time.perf_counter() - start)
                sizes[fmt] = os.path.getsize(os.path.join(out, files[fmt]))
    samples = runs["csv"].summary["samples"]
    print(f"RABBIT walk, 50 steps, {samples} samples, {len(runs['csv'].columns)} columns; median of {args.rounds} rounds")
    print("| format | file | size (MB) | write (s) | write (MB/s of CSV-equivalent) |\n|---|---|---|---|---|")
    for fmt in runs:
        t = statistics.median(times[fmt])
        print(f"| {fmt} | {files[fmt]} | {sizes[fmt] / 1e6:.1f} | {t:.2f} | {sizes['csv'] / 1e6 / t:.0f} |")
    print(f"size ratio hdf5/csv {sizes['hdf5'] / sizes['csv']:.3f}, write-time ratio "
          f"{statistics.median(times['hdf5']) / statistics.median(times['csv']):.3f}")


if __name__ == "__main__":
    main()
