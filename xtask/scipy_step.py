"""The 2 s step response of the paper's wheel-rod (T = 1 N m from rest) with SciPy's
solve_ivp (RK45) and a SymPy-lambdified right-hand side of eq. (15), at rtol 1e-6 and 1e-10.
Prints one line per tolerance: `rtol seconds_per_solve`. Used by `cargo xtask bench-scipy`."""
import sys
import timeit

try:
    import numpy as np
    import sympy as sp
    from scipy.integrate import solve_ivp
except ImportError as e:  # the xtask says what to install
    print(f"missing: {e.name}", file=sys.stderr)
    sys.exit(3)

m_r, th_r, m_w, th_w, l, r, g = 2.0, 0.15, 5.0, 0.04, 0.4, 0.1, 9.81
z1, z3, T = sp.symbols("z1 z3 T")
M = sp.Matrix([[th_r + m_r * l**2, -m_r * l * sp.cos(z1)], [-m_r * r * l * sp.cos(z1), th_w / r + (m_w + m_r) * r]])
f = sp.Matrix([g, -r * z3**2]) * m_r * l * sp.sin(z1) - sp.Matrix([0, 1]) * T  # b = 0
acc = sp.lambdify((z1, z3, T), list(M.LUsolve(f)), "math")


def rhs(t, z):
    a = acc(z[0], z[2], 1.0)
    return [z[2], z[3], a[0], a[1]]


for rtol in (1e-6, 1e-10):
    def run():
        solve_ivp(rhs, (0.0, 2.0), [0.0, 0.0, 0.0, 0.0], rtol=rtol, atol=rtol * 1e-2)
    n = 20 if rtol > 1e-8 else 3
    best = min(timeit.repeat(run, number=n, repeat=5)) / n
    print(f"{rtol:g} {best:.6e}")
