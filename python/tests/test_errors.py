"""Bad input: each case a ValueError (or VulkanError) whose message names the problem, next to
the good case it differs from, which is accepted."""
import numpy as np
import pytest

import bspline_vk as bv
from conftest import smooth_points

X, Y = smooth_points(12)


def spline():
    return bv.make_interp_spline(X, Y)


# (what, bad call, message pattern, the good call beside it)
CASES = [
    ("x 2-D", lambda: bv.make_interp_spline(X.reshape(1, -1), Y), r"x: expected a 1-D array, got shape \(1, 13\)",
     lambda: bv.make_interp_spline(X, Y)),
    ("x repeated", lambda: bv.make_interp_spline(np.r_[X[:3], X[2], X[4:]], Y), r"x\[3\] = .* is not greater than x\[2\]",
     lambda: bv.make_interp_spline(np.r_[X[:3], X[2] + 0.5, X[4:]], Y)),
    ("x decreasing", lambda: bv.make_interp_spline(X[::-1], Y), r"x\[1\] = .* is not greater than x\[0\]",
     lambda: bv.make_interp_spline(X, Y[::-1])),
    ("x NaN", lambda: bv.make_interp_spline(np.r_[X[:4], np.nan, X[5:]], Y), r"x\[4\] = nan is not finite",
     lambda: bv.make_interp_spline(X.astype(np.float32), Y)),
    ("y inf", lambda: bv.make_interp_spline(X, np.r_[Y[:6], np.inf, Y[7:]]), r"y\[6\] = inf is not finite",
     lambda: bv.make_interp_spline(X, np.r_[Y[:6], 1e300, Y[7:]])),
    ("sizes", lambda: bv.make_interp_spline(X, Y[:-1]), r"x and y: 13 sites but 12 values along axis 0",
     lambda: bv.make_interp_spline(X[:-1], Y[:-1])),
    ("x strings", lambda: bv.make_interp_spline([str(v) for v in X], Y), r"x: expected real numbers, got dtype <U",
     lambda: bv.make_interp_spline(list(X), list(Y))),
    ("x complex", lambda: bv.make_interp_spline(X + 0j, Y), r"x: expected real numbers, got complex",
     lambda: bv.make_interp_spline(np.arange(13), Y)),
    ("y objects", lambda: bv.make_interp_spline(X, np.array([None] * 13)), r"y: expected real or complex numbers",
     lambda: bv.make_interp_spline(X, Y.astype(np.float32))),
    ("y scalar", lambda: bv.make_interp_spline(X, 1.0), r"y: expected an array with one entry per x",
     lambda: bv.make_interp_spline(X, np.ones(13))),
    ("axis", lambda: bv.make_interp_spline(X, np.ones((13, 2)), axis=2), r"axis 2 is out of bounds for y with 2",
     lambda: bv.make_interp_spline(X, np.ones((2, 13)), axis=-1)),
    ("k=0", lambda: bv.make_interp_spline(X, Y, k=0), r"k=0: piecewise constant", lambda: bv.make_interp_spline(X, Y, k=1)),
    ("k=16", lambda: bv.make_interp_spline(X, Y, k=16), r"k=16: the degree must be 1\.\.15",
     lambda: bv.make_interp_spline(np.arange(20.0), np.arange(20.0) ** 2 / 400, k=15, bc_type="natural")),
    ("k text", lambda: bv.make_interp_spline(X, Y, k="3"), r"k: expected an integer degree",
     lambda: bv.make_interp_spline(X, Y, k=np.int64(3))),
    ("t", lambda: bv.make_interp_spline(X, Y, t=X), r"t: custom knots are not supported",
     lambda: bv.make_interp_spline(X, Y, t=None)),
    ("even not-a-knot", lambda: bv.make_interp_spline(X, Y, k=2), r"k=2 with bc_type=None.*midpoint|k=2 with bc_type=None.*between the data sites",
     lambda: bv.make_interp_spline(X, Y, k=2, bc_type=([(1, 0.0)], None))),
    ("even periodic", lambda: bv.make_interp_spline(X, np.r_[Y[:-1], Y[0]], k=4, bc_type="periodic"),
     r"k=4 with bc_type='periodic'", lambda: bv.make_interp_spline(X, np.r_[Y[:-1], Y[0]], k=5, bc_type="periodic")),
    ("even natural", lambda: bv.make_interp_spline(X, Y, k=2, bc_type="natural"), r"bc_type='natural' needs an odd k",
     lambda: bv.make_interp_spline(X, Y, k=3, bc_type="natural")),
    ("bc name", lambda: bv.make_interp_spline(X, Y, bc_type="free"), r"bc_type 'free': expected None, 'not-a-knot'",
     lambda: bv.make_interp_spline(X, Y, bc_type="not-a-knot")),
    ("bc count", lambda: bv.make_interp_spline(X, Y, bc_type=([(1, 0.0)], None)),
     r"bc_type: k=3 needs k - 1 = 2 derivative condition\(s\) in all, got 1 \+ 0",
     lambda: bv.make_interp_spline(X, Y, bc_type=([(1, 0.0)], [(1, 0.0)]))),
    ("bc pair", lambda: bv.make_interp_spline(X, Y, bc_type=([1], [(1, 0.0)])), r"left end: 1 is not an \(order, value\) pair",
     lambda: bv.make_interp_spline(X, Y, bc_type=([(1, 2)], [(1, 0.0)]))),
    ("bc order", lambda: bv.make_interp_spline(X, Y, bc_type=([(4, 0.0)], [(1, 0.0)])), r"order must be 1\.\.3",
     lambda: bv.make_interp_spline(X, Y, bc_type=([(3, 0.0)], [(1, 0.0)]))),
    ("bc value shape", lambda: bv.make_interp_spline(X, np.ones((13, 2)), bc_type=([(1, [0.0, 1.0, 2.0])], [(1, 0.0)])),
     r"a value of shape \(3,\) does not fit y's value shape \(2,\)",
     lambda: bv.make_interp_spline(X, np.ones((13, 2)), bc_type=([(1, [0.0, 1.0])], [(1, 0.0)]))),
    ("bc complex value", lambda: bv.make_interp_spline(X, Y, bc_type=([(1, 1j)], [(1, 0.0)])), r"complex but y is real",
     lambda: bv.make_interp_spline(X, Y + 0j, bc_type=([(1, 1j)], [(1, 0.0)]))),
    ("periodic ends", lambda: bv.make_interp_spline(X, Y + X, bc_type="periodic"), r"periodic interpolation needs y\[12\] = y\[0\]",
     lambda: bv.make_interp_spline(X, np.r_[Y[:-1], Y[0]], bc_type="periodic")),
    ("too few", lambda: bv.make_interp_spline(X[:2], Y[:2]), r"need at least 3 points, got 2",
     lambda: bv.make_interp_spline(X[:2], Y[:2], k=1)),
    ("nu", lambda: spline()(1.0, nu=-1), r"nu: must be >= 0, got -1", lambda: spline()(1.0, nu=5)),
    ("nu huge", lambda: spline().derivative(2**40), r"nu: 1099511627776 is not a derivative order",
     lambda: spline().derivative(np.int64(2))),
    ("count huge", lambda: spline().sample(2**70), r"count: 1180591620717411303424 is too large",
     lambda: spline().sample(2, device="cpu")),
    ("x of a call", lambda: spline()(["a"]), r"x: expected real numbers, got dtype <U1", lambda: spline()([1, 2])),
    ("extrapolate", lambda: spline()(1.0, extrapolate="sideways"), r"extrapolate 'sideways': expected True, False",
     lambda: spline()(1.0, extrapolate="clamp")),
    ("periodic mode", lambda: spline()(1.0, extrapolate="periodic"), r"periodic extrapolation needs a periodic spline",
     lambda: spline()(1.0, extrapolate=True)),
    ("error mode", lambda: spline()(X[0] - 1, extrapolate="error"), r"t = .* \(sample 0\) is outside the domain",
     lambda: spline()(X[0], extrapolate="error")),
    ("derivative", lambda: spline().derivative(4), r"derivative order 4 of a degree-3 spline: expected 0\.\.3",
     lambda: spline().derivative(3)),
    ("antiderivative", lambda: spline().antiderivative(13), r"has degree 16, above the largest, 15",
     lambda: spline().antiderivative(12)),
    ("integral", lambda: spline().integrate(np.nan, 1.0), r"limits must be finite",
     lambda: spline().integrate(0.0, 1.0)),
    ("roots complex", lambda: bv.make_interp_spline(X, Y + 1j).roots(), r"roots: the spline is complex",
     lambda: bv.make_interp_spline(X, Y).roots()),
    ("roots value", lambda: spline().roots(np.nan), r"the value nan is not finite", lambda: spline().roots(0.25)),
    ("count", lambda: spline().sample(-1), r"count: must be >= 0, got -1", lambda: spline().sample(0)),
    ("count type", lambda: spline().sample(1.5), r"count: expected an integer, got 1.5", lambda: spline().sample(np.int32(3))),
    ("a", lambda: spline().sample(3, a=np.inf), r"a: must be finite, got inf", lambda: spline().sample(3, a=-5.0, device="cpu")),
    ("b", lambda: spline().sample(3, b="x"), r"b: expected a number, got 'x'", lambda: spline().sample(3, b=5, device="cpu")),
    ("device", lambda: spline().sample(3, device="tpu"), r"device 'tpu': expected 'auto', 'cpu', 'gpu' or 'gpu:N'",
     lambda: spline().sample(3, device="cpu")),
    ("precision", lambda: spline().sample(3, precision="f16"), r"precision 'f16': expected None, 'f32' or 'f64'",
     lambda: spline().sample(3, device="cpu", precision="float32")),
    ("out type", lambda: spline().sample(3, out=[0.0, 0.0, 0.0]), r"out: expected a numpy.ndarray",
     lambda: spline().sample(3, device="cpu", out=np.zeros(3))),
    ("batch sizes", lambda: bv.make_interp_splines([X, X], [Y]), r"2 x arrays but 1 y arrays",
     lambda: bv.make_interp_splines([X], [Y])),
    ("batch curve", lambda: bv.make_interp_splines([X, X], [Y, Y[:5]]), r"curve 1: x and y: 13 sites but 5 values",
     lambda: bv.make_interp_splines([X, X[:5]], [Y, Y[:5]])),
    ("batch fit", lambda: bv.make_interp_splines([X, np.r_[X[:3], X[2], X[4:]]], [Y, Y]), r"curve 1: x\[3\]",
     lambda: bv.make_interp_splines([X, X + 1], [Y, Y])),
    ("batch empty", lambda: bv.make_interp_splines([], []), r"make_interp_splines: no curves",
     lambda: bv.make_interp_splines([X], [Y])),
]


@pytest.mark.parametrize("what,bad,message,good", CASES, ids=[c[0] for c in CASES])
def test_refused_with_a_message_and_the_good_case_accepted(what, bad, message, good):
    with pytest.raises(ValueError, match=message):
        bad()
    good()


def test_the_interpreter_survives_hostile_input():
    s = spline()
    for value in (None, object(), {"a": 1}, np.array([1, 2], dtype=object), b"bytes", [[1.0], [2.0, 3.0]]):
        with pytest.raises(ValueError):
            s(value)
        with pytest.raises(ValueError):
            bv.make_interp_spline(value, Y)
    assert s(np.empty(0)).shape == (0,)
    assert np.isnan(s(np.nan))
