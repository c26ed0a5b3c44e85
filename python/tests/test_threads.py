"""One spline evaluated from several threads at once, with the GIL released while the core
works: every thread gets the single-threaded bits, and other Python code runs meanwhile."""
import threading

import numpy as np
import pytest

import bspline_vk as bv
from conftest import requires_vulkan, smooth_points


def in_threads(work, count=4):
    results, errors = [None] * count, []

    def run(i):
        try:
            results[i] = work(i)
        except Exception as e:  # reported below, with the thread's index
            errors.append((i, e))

    threads = [threading.Thread(target=run, args=(i,)) for i in range(count)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors, errors
    return results


def agree_in_threads(work):
    """work() (a list of arrays) in four threads at once, each equal to a run of its own."""
    want = work()
    for result in in_threads(lambda i: work()):
        for got, expected in zip(result, want, strict=True):
            np.testing.assert_array_equal(got, expected)


def test_calls_from_several_threads_agree():
    x, y = smooth_points(10000, d=2)
    s = bv.make_interp_spline(x, y)
    xs = np.linspace(x[0], x[-1], 300000)
    agree_in_threads(lambda: [s(xs, nu) for nu in range(3)])


@pytest.mark.parametrize("device", ["cpu", pytest.param("gpu", marks=requires_vulkan)])
def test_samples_from_several_threads_agree(device):
    x, y = smooth_points(2000)
    s = bv.make_interp_spline(x, y)
    agree_in_threads(lambda: [s.sample(200000, device=device, precision="f64")])
    batch = bv.make_interp_splines([x, x[:100]], [y, y[:100]])
    agree_in_threads(lambda: batch.sample(5000, device=device))


@pytest.mark.parametrize("device", ["cpu", pytest.param("gpu", marks=requires_vulkan)])
def test_the_gil_is_released_while_sampling(device):
    # While another thread samples into `out` block by block, this thread looks at `out`: it
    # can only see a partly written array if the sampling thread let go of the GIL.
    x, y = smooth_points(1000)
    s = bv.make_interp_spline(x, y)
    count = 20_000_000
    out = np.full(count, np.nan)
    worker = threading.Thread(target=lambda: s.sample(count, device=device, precision="f64", out=out))
    probes = out[::count // 64]
    partial = False
    worker.start()
    while worker.is_alive() and not partial:
        written = np.count_nonzero(~np.isnan(probes))
        partial = 0 < written < probes.size
    worker.join()
    assert partial, "no partly written output seen: the GIL was held while sampling"
    assert not np.isnan(out).any()
