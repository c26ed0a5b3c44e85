"""bspline_vk against SciPy in one process, the two alternating round by round (best of the rounds):

    PYTHONPATH=build/python python3 bench/python_bench.py [ROUNDS]

1. fit + evaluate: an m = 1e6 natural cubic, fitted and evaluated at 1e7 sorted points (s(xs)),
   against make_interp_spline + BSpline.__call__;
2. sample: s.sample(10_000_000, precision="f32") on the Vulkan device "auto" picks, against
   SciPy's s(np.linspace(...)), for that spline (10 samples an interval) and for a dense one
   (m = 1e4: 1000 samples an interval); the first call (which opens the device) apart;
3. call overhead: one scalar s(0.5), against SciPy's.
Single thread on SciPy's side (OPENBLAS_NUM_THREADS=1, set by bench/run.sh).
"""
import platform
import sys
import time

import numpy as np
import scipy
from scipy import interpolate as si

import bspline_vk as bv


def cpu_model():
    try:
        with open("/proc/cpuinfo") as info:
            for line in info:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown CPU"


def seconds(work):
    start = time.perf_counter()
    work()
    return time.perf_counter() - start


def per_call(function, calls=200_000):
    start = time.perf_counter()
    for _ in range(calls):
        function(0.5)
    return (time.perf_counter() - start) / calls


def main():
    rounds = int(sys.argv[1]) if len(sys.argv) > 1 else 3
    # The data of bench/scipy_bench.py and bench_core: the same m = 1e6 natural cubic.
    m = 1_000_000
    i = np.arange(m + 1, dtype=np.float64)
    x = i + 0.5 * np.sin(i)
    y = np.sin(x / 7) + 0.1 * np.cos(3 * x)
    xs = np.linspace(x[0], x[-1], 10_000_000)
    listed = bv.devices()
    print(f"machine: {cpu_model()}; Python {platform.python_version()}, numpy {np.__version__}, SciPy {scipy.__version__}")
    print(f"device for 'auto': {listed[0]['name'] if listed else 'none (the CPU)'}")

    s = bv.make_interp_spline(x, y, bc_type="natural")
    r = si.make_interp_spline(x, y, bc_type="natural")
    first = seconds(lambda: s.sample(10_000_000, precision="f32"))
    xd = np.linspace(0.0, 100.0, 10_001)
    dense, dense_scipy = bv.make_interp_spline(xd, np.sin(xd)), si.make_interp_spline(xd, np.sin(xd))
    dense.sample(1000, precision="f32")
    grid = s.sample(10_000_000, precision="f32")
    worst = np.abs(grid - r(xs)).max() / np.abs(r(xs)).max()

    best = {}

    def keep(name, value):
        best[name] = min(best.get(name, value), value)

    for _ in range(rounds):
        keep("ours_fit_eval", seconds(lambda: bv.make_interp_spline(x, y, bc_type="natural")(xs)))
        keep("scipy_fit_eval", seconds(lambda: si.make_interp_spline(x, y, bc_type="natural")(xs)))
        keep("ours_sample", seconds(lambda: s.sample(10_000_000, precision="f32")))
        keep("scipy_sample", seconds(lambda: r(np.linspace(x[0], x[-1], 10_000_000))))
        keep("ours_dense", seconds(lambda: dense.sample(10_000_000, precision="f32")))
        keep("scipy_dense", seconds(lambda: dense_scipy(np.linspace(0.0, 100.0, 10_000_000))))
        keep("ours_call", per_call(s))
        keep("scipy_call", per_call(r))

    def line(name, ours, theirs, unit=" s", scale=1.0):
        print(f"{name:<14} {ours * scale:.4g}{unit}   SciPy {theirs * scale:.4g}{unit}   ({theirs / ours:.1f}x)")

    print(f"best of {rounds} rounds, alternating with SciPy")
    line("fit + s(xs)", best["ours_fit_eval"], best["scipy_fit_eval"])
    line("sample f32", best["ours_sample"], best["scipy_sample"])
    line("  dense", best["ours_dense"], best["scipy_dense"])
    print(f"{'':<14} first sample call {first:.4g} s (opens the device, compiles, uploads); float32 worst "
          f"{worst:.3g} of max |f|")
    line("s(0.5)", best["ours_call"], best["scipy_call"], unit=" us", scale=1e6)


if __name__ == "__main__":
    main()
