"""SciPy's numbers for tests/test_scipy.cpp: reads `t,p` rows, a degree and a boundary name, and
prints, one per line, f, f', f'' and F - F(t_0) (F the antiderivative) at the sample positions,
then the integral over [a, b] (extrapolating the end pieces)."""
import sys

import numpy as np
from scipy.interpolate import make_interp_spline

data, degree, name, a, b = sys.argv[1], int(sys.argv[2]), sys.argv[3], float(sys.argv[4]), float(sys.argv[5])
t, p = np.loadtxt(data, delimiter=",", unpack=True)
k = (degree + 1) // 2
bc = {
    "not-a-knot": None,
    "periodic": "periodic",
    "clamped": ([(q, 0.0) for q in range(1, k)], [(q, 0.0) for q in range(1, k)]),
}[name]
s = make_interp_spline(t, p, k=degree, bc_type=bc)
x = np.linspace(t[0] - 0.5, t[-1] + 0.5, 401) if name != "periodic" else np.linspace(t[0], t[-1], 401)
F = s.antiderivative()
for values in (s(x), s(x, 1), s(x, 2), F(x) - F(t[0])):
    print(" ".join(repr(float(v)) for v in values))
print(repr(float(s.integrate(a, b, extrapolate=True))))
