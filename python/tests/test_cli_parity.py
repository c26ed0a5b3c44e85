"""The module and the `bspline` tool (the C++ library's front end) give the same bits on the
same data: knots and coefficients of the fit, CPU samples, and Vulkan samples in both precisions."""
import json
import subprocess

import numpy as np
import pytest

import bspline_vk as bv
from conftest import requires_vulkan, smooth_points

# (k, bc_type for the module, --bc for the CLI)
FITS = [(3, None, "not-a-knot"), (3, "natural", "natural"), (5, "clamped", "clamped"), (3, "periodic", "periodic"),
        (3, ([(1, 0.5)], [(2, -1.0)]), "L1=0.5 R2=-1"), (2, ([(1, 0.25)], None), "L1=0.25"), (1, None, "not-a-knot")]


def run(exe, *args):
    done = subprocess.run([exe, *args], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    return done


def points_file(tmp_path, x, y):
    path = tmp_path / "points.npy"
    np.save(path, np.column_stack([x, y]))
    return str(path)


@pytest.mark.parametrize("k,bc,cli_bc", FITS, ids=[f"k{k}-{cli}" for k, _, cli in FITS])
def test_fit_equals_the_cli_bit_for_bit(tmp_path, bspline_exe, k, bc, cli_bc):
    x, y = smooth_points(60, d=2, periodic=cli_bc == "periodic", seed=k)
    s = bv.make_interp_spline(x, y, k=k, bc_type=bc)
    pts = points_file(tmp_path, x, y)
    fitted = json.loads(run(bspline_exe, "fit", pts, "--degree", str(k), "--bc", cli_bc).stdout)
    np.testing.assert_array_equal(s.t, np.array(fitted["knots"]))
    np.testing.assert_array_equal(s.c, np.array(fitted["coefficients"]))
    out = tmp_path / "cpu.npy"
    run(bspline_exe, "sample", pts, "--degree", str(k), "--bc", cli_bc, "--count", "4001", "--range", "-3:70",
        "--derivative", "1", "--device", "cpu", "-o", str(out))
    table = np.load(out)
    np.testing.assert_array_equal(table[:, 0], np.linspace(-3, 70, 4001))
    np.testing.assert_array_equal(table[:, 1:], s(np.linspace(-3, 70, 4001), 1))
    np.testing.assert_array_equal(table[:, 1:], s.sample(4001, -3, 70, nu=1, device="cpu"))


@requires_vulkan
@pytest.mark.parametrize("precision,suffix,dtype", [("f64", "f64", np.float64), ("f32", "f32", np.float32)])
def test_vulkan_samples_equal_the_cli_bit_for_bit(tmp_path, bspline_exe, precision, suffix, dtype):
    x, y = smooth_points(500, d=3)
    s = bv.make_interp_spline(x, y, bc_type="natural")
    pts = points_file(tmp_path, x, y)
    out = tmp_path / f"gpu.{suffix}"
    run(bspline_exe, "sample", pts, "--bc", "natural", "--count", "100000", "--device", "gpu", "--precision",
        precision, "-o", str(out))
    from_cli = np.fromfile(out, dtype=dtype).reshape(100000, 3)
    np.testing.assert_array_equal(s.sample(100000, device="gpu", precision=precision), from_cli)
