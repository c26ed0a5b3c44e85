"""bspline-vk: interpolating B-splines with SciPy's conventions, fitted and evaluated by a C++
core, sampled densely on any Vulkan device.

    >>> import numpy as np, bspline_vk as bv
    >>> x = np.linspace(0, 10, 11)
    >>> s = bv.make_interp_spline(x, np.sin(x))     # not-a-knot cubic, as SciPy's
    >>> ys = s.sample(1_000_000, precision="f32")   # on the GPU (or lavapipe, or the CPU)

This file reads SciPy's arguments (shapes, axis, complex values, bc_type's forms) and hands the
core plain arrays; everything numerical happens in bspline_vk._core.
"""
import operator

import numpy as np

from ._core import BSpline, SplineBatch, VulkanError, devices, max_degree, _fit, _fit_all

__all__ = ["BSpline", "SplineBatch", "VulkanError", "devices", "make_interp_spline", "make_interp_splines"]


def make_interp_spline(x, y, k=3, t=None, bc_type=None, axis=0, check_finite=True):
    """The interpolating B-spline of degree k through (x, y), as scipy.interpolate.make_interp_spline.

    x: strictly increasing, shape (m + 1,). y: any shape with m + 1 entries along `axis`, real or
    complex. bc_type: None or "not-a-knot" (the default), "natural", "clamped", "periodic" (these
    four for odd k), or a pair (left, right) of lists of (order, value) pairs (k - 1 in all), either
    of which may also be "natural", "clamped" or None. Knots follow the seed's rule (one at every x and k
    beyond each end), so `t` must be None; inputs are always checked (check_finite is accepted
    for SciPy's signature). Raises ValueError naming what is wrong.
    """
    if t is not None:
        raise ValueError("t: custom knots are not supported; the knots are the data sites x (and k beyond each end)")
    k = _degree(k)
    x, values, shape, is_complex, axis = _points(x, y, axis)
    boundary = _boundary(bc_type, k, shape, is_complex)
    return _fit(x, values, k, boundary, list(shape), is_complex, axis)


def make_interp_splines(xs, ys, k=3, bc_type=None):
    """Many interpolating splines at once: make_interp_spline(xs[i], ys[i], k, bc_type=bc_type)
    for every i (along axis 0), fitted on all cores. Returns a SplineBatch, whose sample() evaluates
    every curve in one Vulkan dispatch. Errors name the curve ("curve 3: ...")."""
    k = _degree(k)
    xs, ys = list(xs), list(ys)
    if len(xs) != len(ys):
        raise ValueError(f"make_interp_splines: {len(xs)} x arrays but {len(ys)} y arrays")
    problems = []
    for i, (x, y) in enumerate(zip(xs, ys)):
        try:
            x, values, shape, is_complex, _ = _points(x, y, 0)
            problems.append((x, values, _boundary(bc_type, k, shape, is_complex), list(shape), is_complex))
        except ValueError as e:
            raise ValueError(f"curve {i}: {e}") from None
    return _fit_all(problems, k)


def _degree(k):
    try:
        k = operator.index(k)
    except TypeError:
        raise ValueError(f"k: expected an integer degree, got {k!r}") from None
    if k == 0:
        raise ValueError("k=0: piecewise constant interpolation is not offered (SciPy's puts a knot at every x "
                         "and none beyond, which the seed's knot vector cannot give); use k=1 or higher")
    if not 1 <= k <= max_degree:
        raise ValueError(f"k={k}: the degree must be 1..{max_degree}")
    return k


def _points(x, y, axis):
    """x as a 1-D array; y with `axis` first, as (m + 1, d) doubles (complex as re, im pairs)."""
    x = np.asarray(x)
    if x.ndim != 1:
        raise ValueError(f"x: expected a 1-D array, got shape {x.shape}")
    y = np.asarray(y)
    if y.ndim == 0:
        raise ValueError("y: expected an array with one entry per x, got a scalar")
    try:
        axis = operator.index(axis)
    except TypeError:
        raise ValueError(f"axis: expected an integer, got {axis!r}") from None
    if not -y.ndim <= axis < y.ndim:
        raise ValueError(f"axis {axis} is out of bounds for y with {y.ndim} dimension(s)")
    axis %= y.ndim
    y = np.moveaxis(y, axis, 0)
    if y.shape[0] != x.size:
        raise ValueError(f"x and y: {x.size} sites but {y.shape[0]} values along axis {axis} (y's shape "
                         f"{np.moveaxis(y, 0, axis).shape})")
    shape = y.shape[1:]
    if int(np.prod(shape)) == 0:
        raise ValueError(f"y: no values at each site (shape {np.moveaxis(y, 0, axis).shape})")
    if y.dtype.kind == "c":
        values = np.ascontiguousarray(y, dtype=np.complex128).view(np.float64).reshape(y.shape[0], -1)
        return x, values, shape, True, axis
    if y.dtype.kind not in "fiu":
        raise ValueError(f"y: expected real or complex numbers, got dtype {y.dtype}")
    return x, np.ascontiguousarray(y, dtype=np.float64).reshape(y.shape[0], -1), shape, False, axis


_EVEN_HELP = ("give a pair of (order, value) lists with k - 1 = {n} condition(s) in all, "
              "e.g. bc_type=([(1, 0.0)], None), or use an odd k")


def _boundary(bc_type, k, shape, is_complex):
    """bc_type in the core's terms: a rule's name or [(end, order, values)]."""
    if bc_type is None or (isinstance(bc_type, str) and bc_type == "not-a-knot"):
        if k % 2 == 0:
            raise ValueError(f"k={k} with bc_type=None ('not-a-knot'): SciPy builds even-degree not-a-knot splines on "
                             f"knots between the data sites, which the seed's knot vector (a knot at every x) cannot "
                             f"give; " + _EVEN_HELP.format(n=k - 1))
        return "not-a-knot"
    if isinstance(bc_type, str):
        if bc_type == "periodic":
            if k % 2 == 0:
                raise ValueError(f"k={k} with bc_type='periodic': SciPy builds even-degree periodic splines on knots "
                                 f"between the data sites, which the seed's knot vector (a knot at every x) cannot "
                                 f"give; use an odd k, or a pair of (order, value) lists with k - 1 = {k - 1} "
                                 f"condition(s) in all, e.g. bc_type=([(1, 0.0)], None)")
            return "periodic"
        if bc_type not in ("natural", "clamped"):
            raise ValueError(f"bc_type {bc_type!r}: expected None, 'not-a-knot', 'natural', 'clamped', 'periodic' "
                             "or a pair of lists of (order, value)")
        if k % 2 == 0:
            raise ValueError(f"bc_type={bc_type!r} needs an odd k (it sets the same orders at both ends) but k={k}; "
                             + _EVEN_HELP.format(n=k - 1))
        return bc_type
    try:
        left, right = bc_type
    except (TypeError, ValueError):
        raise ValueError(f"bc_type {bc_type!r}: expected None, a name, or a pair (left, right) of lists of "
                         "(order, value)") from None
    at_left = _end_items("left", left, shape, is_complex)
    at_right = _end_items("right", right, shape, is_complex)
    if len(at_left) + len(at_right) != k - 1:
        raise ValueError(f"bc_type: k={k} needs k - 1 = {k - 1} derivative condition(s) in all, got "
                         f"{len(at_left)} + {len(at_right)}")
    return at_left + at_right


def _end_items(end, spec, shape, is_complex):
    """One end's conditions as (end, order, values): None, 'natural', 'clamped' or [(order, value)]."""
    if spec is None:
        return []
    if isinstance(spec, str):
        if spec not in ("natural", "clamped"):
            raise ValueError(f"bc_type: {end} end {spec!r}: expected 'natural', 'clamped' or a list of (order, value)")
        spec = [(2 if spec == "natural" else 1, 0.0)]
    items = []
    try:
        pairs = list(spec)
    except TypeError:
        raise ValueError(f"bc_type: {end} end {spec!r}: expected a list of (order, value) pairs") from None
    for pair in pairs:
        try:
            order, value = pair
            order = operator.index(order)
        except (TypeError, ValueError):
            raise ValueError(f"bc_type: {end} end: {pair!r} is not an (order, value) pair with an integer order") from None
        items.append((end, order, _condition_values(end, order, value, shape, is_complex)))
    return items


def _condition_values(end, order, value, shape, is_complex):
    """A condition's value broadcast to y's value shape, flattened as the core stores values."""
    name = f"bc_type: {end} end, order {order}"
    value = np.asarray(value)
    if value.dtype.kind not in "fiuc":
        raise ValueError(f"{name}: expected numbers, got {value!r}")
    if value.dtype.kind == "c" and not is_complex:
        raise ValueError(f"{name}: the value is complex but y is real")
    try:
        value = np.broadcast_to(value, shape)
    except ValueError:
        raise ValueError(f"{name}: a value of shape {value.shape} does not fit y's value shape {shape}") from None
    if is_complex:
        return np.ascontiguousarray(value, dtype=np.complex128).view(np.float64).ravel().tolist()
    return np.ascontiguousarray(value, dtype=np.float64).ravel().tolist()
