#!/usr/bin/env python3
"""pandas.read_csv on an OpenFOAM force.dat, for scripts/bench_forces.sh.

usage: bench_forces.py FILE MODE
  MODE c      : sep=r"\\s+", comment="#", C engine; the plain (v2206+) layout only
  MODE regex  : sep=r"[()\\s]+", engine="python" - how foamlib's TableReader reads the
                parenthesised (<= v2112, e.g. v1912) layout, the only way pandas splits it
Both keep the columns our benchmark keeps (time, total_x, total_y, total_z: usecols 0-3).
Prints rows, wall and CPU time, MB/s, peak RSS, and mean total_z (to compare with ours).
"""
import os
import resource
import sys
import time

import pandas as pd


def main():
    path, mode = sys.argv[1], sys.argv[2]
    mb = os.path.getsize(path) / 1e6
    w0, c0 = time.perf_counter(), time.process_time()
    if mode == "c":
        df = pd.read_csv(path, sep=r"\s+", comment="#", header=None, usecols=[0, 1, 2, 3])
        fz = df[3]
    elif mode == "regex":
        # Lines start with the time, then TAB "(" : the regex splits "\t(" as one separator.
        df = pd.read_csv(path, sep=r"[()\s]+", comment="#", header=None, engine="python",
                         usecols=[0, 1, 2, 3])
        fz = df[3]
    else:
        sys.exit(f"unknown mode {mode}")
    w, c = time.perf_counter() - w0, time.process_time() - c0
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(f"pandas {pd.__version__} mode {mode}: {len(df)} rows in {w:.2f} s wall = {mb / w:.1f} MB/s, "
          f"{c:.2f} s CPU = {mb / c:.1f} MB/s; peak RSS {peak:.0f} MB; mean Fz {fz.mean():.6f}")


if __name__ == "__main__":
    main()
