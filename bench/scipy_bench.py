#!/usr/bin/env python3
"""The SciPy side of bench/run.sh: the same data and jobs as bench_core, timed the same way.

Usage: scipy_bench.py M            fit, sorted and random evaluation for m = M
       scipy_bench.py --points M F write the m = M points to F (.npy, rows t, p)
       scipy_bench.py --job F K O  the end-to-end job: load F, fit, sample K, write O (.f32)
"""
import sys
import time

import numpy as np
import scipy
from scipy.interpolate import BSpline, CubicSpline, make_interp_spline


def make_data(count):
    i = np.arange(count, dtype=np.float64)
    t = i + 0.5 * np.sin(i)
    return t, np.sin(t / 7) + 0.1 * np.cos(3 * t)


def best_time(repeats, f):
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        f()
        best = min(best, time.perf_counter() - start)
    return best


def main():
    if sys.argv[1] == "--points":
        t, p = make_data(int(sys.argv[2]) + 1)
        np.save(sys.argv[3], np.column_stack([t, p]))
        return
    if sys.argv[1] == "--job":
        points = np.load(sys.argv[2])
        spline = make_interp_spline(points[:, 0], points[:, 1], k=3, bc_type="natural")
        x = np.linspace(points[0, 0], points[-1, 0], int(sys.argv[3]))
        spline(x).astype(np.float32).tofile(sys.argv[4])
        return
    m = int(sys.argv[1])
    t, p = make_data(m + 1)
    fit = best_time(3, lambda: make_interp_spline(t, p, k=3, bc_type="natural"))
    cubic = best_time(3, lambda: CubicSpline(t, p, bc_type="natural"))
    spline = make_interp_spline(t, p, k=3, bc_type="natural")
    x = np.linspace(t[0], t[-1], 10 * m)
    sorted_time = best_time(3, lambda: spline(x))
    # BSpline walks linearly from the previous interval, so random order costs O(m) a sample:
    # time a subset and report the rate.
    random_count = max(1000, m // 1000)
    rng = np.random.default_rng(1)
    shuffled = rng.uniform(t[0], t[-1], random_count)
    random_time = best_time(1, lambda: spline(shuffled))
    print(f"scipy {scipy.__version__}, numpy {np.__version__}, m = {m} natural cubic")
    print(f"make_interp_spline  {fit:10.4f} s")
    print(f"CubicSpline         {cubic:10.4f} s")
    print(f"sorted eval         {sorted_time:10.4f} s  {10 * m / sorted_time / 1e6:8.1f} Msamples/s  ({10 * m} samples)")
    print(f"random eval         {random_time:10.4f} s  {random_count / random_time / 1e6:8.4f} Msamples/s  ({random_count} samples)")
    print(f"checksum            {spline(x[10 * m // 3]):.17g} {spline(2.5):.17g}")


if __name__ == "__main__":
    main()
