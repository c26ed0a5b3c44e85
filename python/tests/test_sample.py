"""sample() on lavapipe (or whatever Vulkan device there is) against the CPU's s(linspace):
float64 equal bit for bit, float32 within the GPU tests' bound; out=, devices, batches."""
import numpy as np
import pytest

import bspline_vk as bv
from conftest import relative_error, requires_vulkan, smooth_points

F32_BOUND = 2e-6  # of max |f^(nu)| over the samples, degrees 1..7 (tests/test_float32.cpp's bound)


def grid(s, count, a=None, b=None):
    lo, hi = s.domain
    return np.linspace(lo if a is None else a, hi if b is None else b, count)


@requires_vulkan
@pytest.mark.parametrize("k,bc,d", [(1, None, None), (3, None, 2), (3, "periodic", 3), (5, "natural", None),
                                    (7, "clamped", 1)])
def test_device_samples_match_cpu(k, bc, d):
    x, y = smooth_points(200, d=d, periodic=bc == "periodic", seed=k)
    s = bv.make_interp_spline(x, y, k=k, bc_type=bc)
    h = x[1] - x[0]
    a, b = x[0] - 2 * h, x[-1] + 2 * h
    worst = 0.0
    for nu in range(k + 1):
        want = s(grid(s, 5001, a, b), nu)
        got64 = s.sample(5001, a, b, nu=nu, device="gpu", precision="f64")
        assert got64.dtype == np.float64 and got64.shape == want.shape
        np.testing.assert_array_equal(got64, want)
        got32 = s.sample(5001, a, b, nu=nu, device="gpu", precision="f32")
        assert got32.dtype == np.float32 and got32.shape == want.shape
        worst = max(worst, relative_error(got32.astype(np.float64), want))
    print(f"k={k} bc={bc} d={d}: float32 worst {worst:.3g} of max |f^(nu)|")
    assert worst <= F32_BOUND


@requires_vulkan
def test_complex_and_shaped_values_on_the_device():
    x, y = smooth_points(50, d=4)
    z = (y[:, :2] + 1j * y[:, 2:]).reshape(51, 2, 1)
    s = bv.make_interp_spline(x, z)
    want = s(grid(s, 1000))
    got = s.sample(1000, device="gpu", precision="f64")
    assert got.dtype == np.complex128 and got.shape == (1000, 2, 1)
    np.testing.assert_array_equal(got, want)
    got32 = s.sample(1000, device="gpu", precision="f32")
    assert got32.dtype == np.complex64
    assert relative_error(got32.astype(np.complex128), want) <= F32_BOUND
    wide = bv.make_interp_spline(x, y.T, axis=1)  # the value shape is (4,) whatever the axis
    np.testing.assert_array_equal(wide.sample(300, device="gpu", precision="f64"), wide(grid(wide, 300)).T)


def test_cpu_samples_and_defaults():
    x, y = smooth_points(30)
    s = bv.make_interp_spline(x, y)
    np.testing.assert_array_equal(s.sample(777, device="cpu"), s(grid(s, 777)))
    np.testing.assert_array_equal(s.sample(50, 20.0, 3.0, nu=1, device="cpu"), s(np.linspace(20.0, 3.0, 50), 1))
    single = s.sample(100, device="cpu", precision="f32")
    assert single.dtype == np.float32
    np.testing.assert_array_equal(single, s(grid(s, 100)).astype(np.float32))
    assert s.sample(0, device="cpu").shape == (0,)
    np.testing.assert_array_equal(s.sample(1, 2.5, 9.0, device="cpu"), s(np.array([2.5])))
    auto = s.sample(64)  # a device if there is one, else the CPU: float64 either way where it can
    assert auto.shape == (64,) and relative_error(auto.astype(np.float64), s(grid(s, 64))) <= F32_BOUND


@pytest.mark.parametrize("device", ["cpu", pytest.param("gpu", marks=requires_vulkan)])
def test_out_is_filled_in_place(device):
    x, y = smooth_points(40, d=3)
    s = bv.make_interp_spline(x, y)
    for dtype, precision in [(np.float64, "f64"), (np.float32, "f32")]:
        out = np.full((500, 3), np.nan, dtype=dtype)
        assert s.sample(500, device=device, precision=precision, out=out) is out
        assert not np.isnan(out).any()
        again = np.empty((500, 3), dtype=dtype)
        assert s.sample(500, device=device, out=again) is again  # the precision from out's dtype
        np.testing.assert_array_equal(again, out)
    with pytest.raises(ValueError, match=r"out: expected dtype float64, got float32"):
        s.sample(500, device=device, precision="f64", out=np.empty((500, 3), np.float32))
    with pytest.raises(ValueError, match=r"out: expected shape \(500, 3\), got \(500, 2\)"):
        s.sample(500, device=device, out=np.empty((500, 2)))
    with pytest.raises(ValueError, match="out: must be C-contiguous"):
        s.sample(500, device=device, out=np.empty((3, 500)).T)
    with pytest.raises(ValueError, match="out: is read-only"):
        frozen = np.empty((500, 3))
        frozen.flags.writeable = False
        s.sample(500, device=device, out=frozen)


@requires_vulkan
def test_device_names():
    x, y = smooth_points(20)
    s = bv.make_interp_spline(x, y)
    want = s.sample(100, device="cpu")
    for name in ("gpu", "gpu:0", "auto"):
        got = s.sample(100, device=name, precision="f64")
        np.testing.assert_array_equal(got, want)
    with pytest.raises(bv.VulkanError) as raised:
        s.sample(100, device="gpu:99")
    assert raised.value.failure == "no_device" and isinstance(raised.value, RuntimeError)
    listed = bv.devices()
    assert listed[0]["device"] == "gpu:0" and {"name", "type", "float64", "api_version"} <= set(listed[0])


@pytest.mark.parametrize("device", ["cpu", pytest.param("gpu", marks=requires_vulkan)])
def test_batches_sample_every_curve(device):
    problems = [smooth_points(m, d=d, seed=m) for m, d in [(10, None), (40, 2), (7, 3), (100, None)]]
    batch = bv.make_interp_splines([p[0] for p in problems], [p[1] for p in problems], k=3)
    assert len(batch) == 4 and batch[-1].k == 3
    counts = [5, 100, 33, 1000]
    results = batch.sample(counts, device=device, precision="f64")
    for i, (result, count) in enumerate(zip(results, counts)):
        alone = batch[i]
        np.testing.assert_array_equal(result, alone(grid(alone, count)))
    singles = batch.sample(64, a=2.0, b=[5.0, 6.0, 7.0, 8.0], nu=1, device=device, precision="f32")
    for i, result in enumerate(singles):
        assert result.dtype == np.float32
        assert relative_error(result.astype(np.float64), batch[i](np.linspace(2.0, 5.0 + i, 64), 1)) <= F32_BOUND
    with pytest.raises(ValueError, match="count: 3 values for 4 curves"):
        batch.sample([1, 2, 3], device=device)
    with pytest.raises(ValueError, match=r"curve 2: t = 100 \(sample 1\) is outside the domain"):
        batch.sample(10, b=[None, None, 100.0, None], device=device, extrapolate="error")
    assert len(batch.sample(10, device=device, extrapolate="error")) == 4
