"""Against SciPy's make_interp_spline and BSpline: fits of every bc_type form, derivatives,
antiderivatives, integrals, shapes and axes, complex y, extrapolation; 1e-10 relative."""
import numpy as np
import pytest

import bspline_vk as bv
from conftest import relative_error, smooth_points

si = pytest.importorskip("scipy.interpolate", reason="SciPy (python3-scipy) is not installed")

BOUND = 1e-10
# Derivatives of order 3 and above amplify both libraries' rounding of the coefficients by
# about h^-nu (h the spacing; up to 1.3e-8 seen for nu = 7): a wider bound for them.
HIGH_ORDER_BOUND = 1e-7

# (k, bc_type) pairs both libraries read the same way.
FORMS = [
    (1, None), (3, None), (5, None), (7, None), (3, "not-a-knot"),
    (3, "natural"), (3, "clamped"),
    (3, "periodic"), (5, "periodic"),
    (3, ([(1, 0.5)], [(2, -1.0)])), (3, ("clamped", "natural")), (3, ([(2, 0.0)], "clamped")),
    (5, ([(1, 0.0), (2, 1.0)], [(3, 0.5), (4, 0.0)])),
    (2, ([(1, 0.3)], None)), (2, (None, [(2, -0.4)])), (4, ([(1, 0.1)], [(1, 0.0), (2, 2.0)])),
]


def samples(x, extra=2):
    h = x[1] - x[0]
    return np.linspace(x[0] - extra * h, x[-1] + extra * h, 2001)


@pytest.mark.parametrize("k,bc", FORMS, ids=[f"k{k}-{bc}" for k, bc in FORMS])
def test_fit_and_derivatives_match_scipy(k, bc):
    periodic = bc == "periodic"
    # 41 intervals: even-degree periodic interpolation at the knots is singular for an even number.
    x, y = smooth_points(41, periodic=periodic, seed=k)
    s, r = bv.make_interp_spline(x, y, k=k, bc_type=bc), si.make_interp_spline(x, y, k=k, bc_type=bc)
    xs = samples(x)
    for nu in range(k + 1):
        bound = BOUND if nu <= 2 else HIGH_ORDER_BOUND
        assert relative_error(s(xs, nu), r(xs, nu)) < bound, f"nu={nu}"
        if nu:
            assert relative_error(s.derivative(nu)(xs), r.derivative(nu)(xs)) < bound, f"derivative({nu})"
    # The knots and coefficients are a spline SciPy evaluates to the same values.
    assert relative_error(si.BSpline(s.t, s.c, s.k, extrapolate=s.extrapolate)(xs), r(xs)) < BOUND
    assert s.extrapolate == r.extrapolate


@pytest.mark.parametrize("k,bc", [(3, None), (5, None), (3, "natural"), (3, "periodic"), (4, ([(1, 0.0), (3, 0.2)], "clamped"))])
def test_antiderivatives_and_integrals_match_scipy(k, bc):
    x, y = smooth_points(30, periodic=bc == "periodic", seed=3)
    s, r = bv.make_interp_spline(x, y, k=k, bc_type=bc), si.make_interp_spline(x, y, k=k, bc_type=bc)
    xs = samples(x)
    for nu in (1, 2):
        mine, theirs = s.antiderivative(nu), r.antiderivative(nu)
        assert mine.extrapolate == theirs.extrapolate
        # SciPy's constant of integration follows its first knot, ours is zero at x[0].
        offset = theirs(x[0]) if nu == 1 else theirs(x[0]) + theirs(x[0], 1) * (xs - x[0])
        assert relative_error(mine(xs), theirs(xs) - offset) < BOUND, f"antiderivative({nu})"
        assert abs(mine(x[0])) <= 1e-15 * np.nanmax(np.abs(mine(xs)))
    span = x[-1] - x[0]
    for a, b in [(x[0], x[-1]), (x[3] + 0.1, x[20]), (x[20], x[3]), (x[0] - 2, x[-1] + 3), (x[0] - 3, x[0] - 1)]:
        for extrapolate in (True, False) if bc != "periodic" else ("periodic", False):
            want = r.integrate(a, b, extrapolate=extrapolate)
            assert abs(s.integrate(a, b, extrapolate=extrapolate) - want) <= BOUND * span * np.abs(y).max(), (a, b)


def test_value_shapes_and_axes_match_scipy():
    x, _ = smooth_points(25)
    rng = np.random.default_rng(7)
    for shape, axis in [((26,), 0), ((26, 3), 0), ((4, 26, 2), 1), ((3, 2, 26), -1), ((2, 26), 1)]:
        y = rng.normal(size=shape)
        s, r = bv.make_interp_spline(x, y, axis=axis), si.make_interp_spline(x, y, axis=axis)
        for xs in (samples(x), samples(x).reshape(3, 667), np.float64(x[4] + 0.3), x[5]):
            got, want = s(xs), r(xs)
            assert got.shape == want.shape, (shape, axis)
            assert relative_error(got, want) < BOUND
        assert s.c.shape[1:] == r.c.shape[1:] and s.axis == r.axis
        scipy_form = si.BSpline(s.t, np.moveaxis(s.c, 0, s.axis), s.k, axis=s.axis)  # SciPy's c has the axis in place
        assert relative_error(scipy_form(samples(x)), r(samples(x))) < BOUND
        assert s.sample(11).shape == (11,) + r.c.shape[1:]
        assert s.integrate(x[0], x[-1]).shape == r.integrate(x[0], x[-1]).shape


def test_complex_values_match_scipy():
    x, y = smooth_points(30, d=2)
    z = y[:, 0] + 1j * y[:, 1] ** 2
    for bc in (None, "natural", ([(1, 1 + 2j)], [(1, -0.5j)])):
        s, r = bv.make_interp_spline(x, z, bc_type=bc), si.make_interp_spline(x, z, bc_type=bc)
        xs = samples(x)
        assert s(xs).dtype == np.complex128 and s.c.dtype == np.complex128
        assert relative_error(s(xs), r(xs)) < BOUND
        assert relative_error(s(xs, 2), r(xs, 2)) < BOUND
        assert abs(s.integrate(x[1], x[-2]) - r.integrate(x[1], x[-2])) < BOUND * 30
    zz = np.stack([z, 2j * z], axis=1)
    assert relative_error(bv.make_interp_spline(x, zz)(samples(x)), si.make_interp_spline(x, zz)(samples(x))) < BOUND


def test_extrapolation_modes():
    x, y = smooth_points(20)
    s, r = bv.make_interp_spline(x, y), si.make_interp_spline(x, y)
    xs = samples(x, extra=3)
    assert relative_error(s(xs, extrapolate=False), r(xs, extrapolate=False)) < BOUND
    assert np.isnan(s(xs, extrapolate=False)).sum() == np.isnan(r(xs, extrapolate=False)).sum() > 0
    assert relative_error(s(xs, extrapolate=True), r(xs, extrapolate=True)) < BOUND
    inside = np.clip(xs, x[0], x[-1])
    assert relative_error(s(xs, extrapolate="clamp"), r(inside)) < BOUND
    with pytest.raises(ValueError, match="outside the domain"):
        s(xs, extrapolate="error")
    assert relative_error(s(x, extrapolate="error"), y) < BOUND
    s.extrapolate = False
    assert np.isnan(s(x[0] - 1)) and not np.isnan(s(x[0]))
    xp, yp = smooth_points(20, periodic=True)
    p, q = bv.make_interp_spline(xp, yp, bc_type="periodic"), si.make_interp_spline(xp, yp, bc_type="periodic")
    far = np.linspace(xp[0] - 3 * (xp[-1] - xp[0]), xp[-1] + 2 * (xp[-1] - xp[0]), 3001)
    assert relative_error(p(far), q(far)) < BOUND


def test_roots_match_ppoly():
    x, y = smooth_points(60, seed=5)
    for value in (0.0, 0.4):
        s, r = bv.make_interp_spline(x, y), si.make_interp_spline(x, y)
        want = si.PPoly.from_spline(r).solve(value, extrapolate=False)
        got = s.roots(value)
        assert got.shape == want.shape and len(got) >= 2
        assert np.abs(got - want).max() < 1e-9 * (x[-1] - x[0])
    flat = bv.make_interp_spline(np.arange(6.0), [1.0, 0, 0, 0, 0, 1.0], k=1)
    np.testing.assert_array_equal(flat.roots(), [1.0, np.nan])
    two = bv.make_interp_spline(x, np.stack([y, -y], axis=1))
    assert two.roots().shape == (2,) and np.allclose(two.roots()[0], two.roots()[1], atol=1e-12)
