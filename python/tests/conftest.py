"""Shared by the module's tests: test data, the CLI (for parity), and whether a Vulkan device
is there (ctest points the loader at lavapipe)."""
import os

import numpy as np
import pytest

import bspline_vk as bv


def smooth_points(m, d=None, seed=0, periodic=False):
    """m + 1 random, strictly increasing sites and smooth values of shape (m + 1,) or (m + 1, d)."""
    rng = np.random.default_rng(seed)
    x = np.cumsum(rng.uniform(0.5, 1.5, m + 1))
    columns = []
    for j in range(d or 1):
        w = 2 * np.pi * (j + 1) / (x[-1] - x[0])
        columns.append(np.sin(w * (x - x[0]) + j) + 0.5 * np.cos(2 * w * (x - x[0])))
    y = np.stack(columns, axis=1)
    if periodic:
        y[-1] = y[0]
    return x, (y if d else y[:, 0])


def relative_error(got, want):
    """max |got - want| over max |want| (1 where want vanishes), NaNs required in the same places."""
    got, want = np.asarray(got), np.asarray(want)
    assert got.shape == want.shape
    assert np.array_equal(np.isnan(got), np.isnan(want))
    finite = ~np.isnan(want)
    scale = max(np.abs(want[finite]).max(initial=0.0), 1e-300)
    return np.abs(got[finite] - want[finite]).max(initial=0.0) / scale


requires_vulkan = pytest.mark.skipif(not bv.devices(), reason="no Vulkan device (lavapipe: mesa-vulkan-drivers)")


@pytest.fixture
def bspline_exe():
    path = os.environ.get("BSPLINE_EXE")
    if not path or not os.path.exists(path):
        pytest.skip("BSPLINE_EXE is not set to the bspline tool (ctest sets it)")
    return path
