#!/usr/bin/env python3
"""SymPy's KanesMethod, with dependent speeds, on the two-wheeled inverted pendulum robot
of `models/two_wheeled_robot.toml`, for comparison with eom's derivation of that model.

    python3 xtask/sympy_robot.py [--check]

The robot is written as a SymPy user would write it, in the model file's terms. Frames:
N the ground; H oriented from N about N.z by `heading` (x forward, y along the axle to
the left, z up); the body's B from H about H.y by `pitch`; the wheels' WL and WR from H
about H.y by `wheel_l` and `wheel_r`. Points: O fixed, C = O + x N.x + y N.y on the ground
below the axle's midpoint, the axle's midpoint A = C + r H.z, the wheels' centres
L = A + d H.y and R = A - d H.y, the body's centre of mass G = A + l B.z. Bodies, each
with its principal central inertia: the body (m_b; I_bx, Theta_b, I_bz along B at G) and
each wheel (m_w; K_w, J_w, K_w along its frame at its centre). Loads: gravity -m g N.z at
each centre of mass; the motors' torques T_l H.y on the left wheel and -T_l H.y on the
body, T_r H.y on the right wheel and -T_r H.y on the body.

The speeds are the coordinates' rates, u_q = q' for q in [x, y, heading, pitch, wheel_l,
wheel_r] (kinematic equations q' - u_q = 0); each frame's angular velocity in its parent
and each point's velocity (`v2pt_theory`) are set in them. The independent speeds are
[u_pitch, u_wheel_l, u_wheel_r], the dependent ones [u_x, u_y, u_heading]. The velocity
constraints are those of eom's `[[wheels]]`: the velocity of each wheel's material point
at its contact P = centre - r N.z (v of the centre + omega_wheel x (-r N.z)) is zero
along the rolling direction H.x and sideways along H.y. Of the four rows three are
independent (both sideways rows say the same); KanesMethod gets left rolling, left
sideways and right rolling.

`KanesMethod.kanes_equations` then gives SymPy's `mass_matrix` and `forcing` of a
nonholonomic system, 6 x 6 and 6 in the rates of km.u = [u_pitch, u_wheel_l, u_wheel_r,
u_x, u_y, u_heading]: three rows of Kane's equations reduced to the independent speeds
(fr + A_rs^T fr_dep, SymPy's F_r-tilde, with the dependent speeds' rates still as unknowns)
stacked on the three velocity constraints differentiated along the motion. The forcing
holds the dependent speeds too, which follow from the constraints. Solved together, the
six rows are eom's T^T M T u_i' = T^T (F - M [0; beta]) and u_d' = C u_i' + beta.

Prints one JSON line as soon as the derivation is done ("derive_s": the frames, points,
bodies, loads, KanesMethod and kanes_equations, mass_matrix and forcing, by
time.perf_counter), then a second one with the operation count of that M and F after
sympy.cse(): the count_ops of every replacement and every reduced expression, over all 36
entries of M (it is not symmetric: its constraint rows) and the 6 of F, with the
coordinates, speeds and inputs (functions of time) replaced by plain symbols first.

With `--check`, it then evaluates the independent speeds' rates at one fixed state, the
parameters at the model file's values (read with tomllib): q = [x, y, heading, pitch,
wheel_l, wheel_r] = [0.3, -0.2, 0.7, 0.2, 1.0, -2.0], independent speeds [pitch',
wheel_l', wheel_r'] = [0.5, 3.0, -1.0], inputs T_l = 0.4, T_r = -0.1. The dependent speeds
are solved numerically from the three constraints and substituted into M and F, and
M u' = F solved; the independent speeds' rates are printed as a third line
{"check": [pitch'', wheel_l'', wheel_r'']}.

With `--write`, it writes that check, with its state, to
`tests/data/two_wheeled_robot_sympy.json`, which `tests/it/rolling.rs` reads (the
project's tests never run Python; rerun this only when the model file changes).
"""

import json
import pathlib
import sys
import time
import tomllib

MODEL = pathlib.Path(__file__).resolve().parent.parent / "models" / "two_wheeled_robot.toml"
NAMES = ["x", "y", "heading", "pitch", "wheel_l", "wheel_r"]


def robot():
    """The robot by Kane's method: (KanesMethod, q, u_ind, u_dep, constraints, symbols)."""
    import sympy as sm
    import sympy.physics.mechanics as me

    t = me.dynamicsymbols._t
    q = me.dynamicsymbols(" ".join(NAMES))
    u = me.dynamicsymbols(" ".join(f"u_{n}" for n in NAMES))
    x, y, heading, pitch, wheel_l, wheel_r = q
    u_x, u_y, u_heading, u_pitch, u_wheel_l, u_wheel_r = u
    m_b, Theta_b, I_bx, I_bz, m_w, J_w, K_w, l, r, d, g = sm.symbols(
        "m_b Theta_b I_bx I_bz m_w J_w K_w l r d g"
    )
    T_l, T_r = me.dynamicsymbols("T_l T_r")

    N = me.ReferenceFrame("N")
    H = me.ReferenceFrame("H")
    B = me.ReferenceFrame("B")
    WL = me.ReferenceFrame("WL")
    WR = me.ReferenceFrame("WR")
    H.orient_axis(N, N.z, heading)
    B.orient_axis(H, H.y, pitch)
    WL.orient_axis(H, H.y, wheel_l)
    WR.orient_axis(H, H.y, wheel_r)
    H.set_ang_vel(N, u_heading * N.z)
    B.set_ang_vel(H, u_pitch * H.y)
    WL.set_ang_vel(H, u_wheel_l * H.y)
    WR.set_ang_vel(H, u_wheel_r * H.y)

    O = me.Point("O")
    O.set_vel(N, 0)
    C = O.locatenew("C", x * N.x + y * N.y)
    C.set_vel(N, u_x * N.x + u_y * N.y)
    A = C.locatenew("A", r * H.z)
    A.v2pt_theory(C, N, H)
    L = A.locatenew("L", d * H.y)
    L.v2pt_theory(A, N, H)
    R = A.locatenew("R", -d * H.y)
    R.v2pt_theory(A, N, H)
    G = A.locatenew("G", l * B.z)
    G.v2pt_theory(A, N, B)

    # each wheel's material point at its contact, below its centre
    P_L = L.locatenew("P_L", -r * N.z)
    P_L.v2pt_theory(L, N, WL)
    P_R = R.locatenew("P_R", -r * N.z)
    P_R.v2pt_theory(R, N, WR)
    constraints = [
        P_L.vel(N).dot(H.x),  # left rolling
        P_L.vel(N).dot(H.y),  # left sideways (the right's is the same row)
        P_R.vel(N).dot(H.x),  # right rolling
    ]

    body = me.RigidBody("body", G, B, m_b, (me.inertia(B, I_bx, Theta_b, I_bz), G))
    wheel_left = me.RigidBody("wheel_left", L, WL, m_w, (me.inertia(WL, K_w, J_w, K_w), L))
    wheel_right = me.RigidBody("wheel_right", R, WR, m_w, (me.inertia(WR, K_w, J_w, K_w), R))
    loads = [
        (G, -m_b * g * N.z),
        (L, -m_w * g * N.z),
        (R, -m_w * g * N.z),
        (WL, T_l * H.y),
        (B, -T_l * H.y),
        (WR, T_r * H.y),
        (B, -T_r * H.y),
    ]

    km = me.KanesMethod(
        N,
        q_ind=q,
        u_ind=[u_pitch, u_wheel_l, u_wheel_r],
        u_dependent=[u_x, u_y, u_heading],
        kd_eqs=[qi.diff(t) - ui for qi, ui in zip(q, u)],
        velocity_constraints=constraints,
    )
    km.kanes_equations([body, wheel_left, wheel_right], loads)
    symbols = {s.name: s for s in (m_b, Theta_b, I_bx, I_bz, m_w, J_w, K_w, l, r, d, g)}
    return km, km.mass_matrix, km.forcing, q, u, constraints, symbols, (T_l, T_r)


def op_count(M, F, functions):
    import sympy as sm
    import sympy.physics.mechanics as me

    plain = {f: sm.Symbol(f.func.__name__) for f in functions}
    exprs = [me.msubs(e, plain) for e in M] + [me.msubs(e, plain) for e in F]
    replacements, reduced = sm.cse(exprs)
    ops = sum(sm.count_ops(e) for _, e in replacements) + sum(sm.count_ops(e) for e in reduced)
    return int(ops), len(replacements)


def check(km, M, F, q, u, constraints, symbols, inputs):
    """The independent speeds' rates at the fixed state, the parameters at the model's values."""
    import sympy as sm
    import sympy.physics.mechanics as me

    with open(MODEL, "rb") as f:
        model = tomllib.load(f)
    values = {symbols[p["name"]]: sm.Float(p["value"], 30) for p in model["parameters"]}
    state = dict(zip(q, [0.3, -0.2, 0.7, 0.2, 1.0, -2.0]))
    state.update(zip(u[3:], [0.5, 3.0, -1.0]))
    state.update(zip(inputs, [0.4, -0.1]))
    values.update({k: sm.Float(v, 30) for k, v in state.items()})
    # the dependent speeds from the three constraints, linear in them
    u_dep = u[:3]
    rows = [me.msubs(c, values) for c in constraints]
    A_d = sm.Matrix([[row.diff(ud) for ud in u_dep] for row in rows])
    rest = sm.Matrix([me.msubs(row, {ud: 0 for ud in u_dep}) for row in rows])
    dep = A_d.LUsolve(-rest)
    values.update(zip(u_dep, dep))
    Mn = me.msubs(M, values).evalf(30)
    Fn = me.msubs(F, values).evalf(30)
    rates = dict(zip(km.u, Mn.LUsolve(Fn)))
    return [float(rates[ui]) for ui in u[3:]]


def main():
    import sympy
    import sympy.physics.mechanics  # noqa: F401 (imported before the clock starts)

    start = time.perf_counter()
    km, M, F, q, u, constraints, symbols, inputs = robot()
    derive_s = time.perf_counter() - start
    print(json.dumps({"model": "two_wheeled_robot", "derive_s": derive_s, "sympy": sympy.__version__}), flush=True)
    start = time.perf_counter()
    ops, subexpressions = op_count(M, F, list(q) + list(u) + list(inputs))
    cse_s = time.perf_counter() - start
    print(json.dumps({"model": "two_wheeled_robot", "cse_ops": ops, "cse_subexpressions": subexpressions, "cse_s": cse_s}), flush=True)
    if "--check" in sys.argv[1:] or "--write" in sys.argv[1:]:
        rates = check(km, M, F, q, u, constraints, symbols, inputs)
        print(json.dumps({"check": rates}), flush=True)
        if "--write" in sys.argv[1:]:
            out = pathlib.Path(__file__).resolve().parent.parent / "tests" / "data" / "two_wheeled_robot_sympy.json"
            data = {
                "generated_by": "xtask/sympy_robot.py --write",
                "sympy": sympy.__version__,
                "q": [0.3, -0.2, 0.7, 0.2, 1.0, -2.0],
                "u_independent": [0.5, 3.0, -1.0],
                "inputs": [0.4, -0.1],
                "rates_independent": rates,
            }
            out.write_text(json.dumps(data, indent=1) + "\n")


if __name__ == "__main__":
    main()
