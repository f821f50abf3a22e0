#!/usr/bin/env python3
"""SymPy's LagrangesMethod or KanesMethod on the chains of `eom model chain`, for
`cargo xtask bench-sympy`.

    python3 xtask/sympy_chain.py LINKS cart|wheel [absolute|relative] [lagrange|kane]
    python3 xtask/sympy_chain.py LINKS spatial two-axis|spherical kane

The chain is written exactly as eom's (crates/eom-mech/src/chain.rs): the base at (x, 0)
-- a cart (a particle of mass m_c driven by a horizontal force F), or a wheel (mass m_w,
inertia Theta_w, radius r, rolling without slip: angle psi = -x/r, driven by a torque T
on the wheel) -- and n uniform rods, link i of mass m_i, length l_i and inertia
m_i l_i^2/12 about its centre, at the absolute angle theta_i from the upward vertical,
counter-clockwise positive: link i runs from the end of link i-1 along
[-sin theta_i, cos theta_i]. Gravity is -g along y.

In relative angles (`eom model chain --angles relative`) the coordinates are q_i, link i's
angle relative to link i-1 (link 1's from the upward vertical), and link i's frame is
oriented by its absolute angle a_i = q_1 + ... + q_i, written as that sum, just as eom's
model file defines a_i.

By Kane's method the speeds are the coordinates' rates, u_x = x' and u_i = q_i' (or
theta_i'), as eom's: each link's frame gets its angular velocity and each point its
velocity by `v2pt_theory` in those speeds, gravity is a force -m_i g at each centre, and
`KanesMethod.kanes_equations` gives M and F in the speeds' rates.

The spatial chain (`spatial`, for `cargo xtask bench-sympy --spatial`, by Kane's method
only) hangs from a fixed pivot O at the origin of the ground frame N, gravity -g along
N.z. Link k = 1..n has mass m_k, length l_k, transverse moment of inertia J_k about its
centre of mass and axial moment Ja_k. Its frame L_k is oriented from its parent (N for
link 1, else L_{k-1}) by body-fixed simple rotations: about the parent's x by a_k, then
about the new frame's y by b_k, and, with `spherical` joints, about the newest frame's z
by c_k (`two-axis` joints have a_k, b_k only); the coordinates are a_1, b_1, [c_1], a_2,
... in that order, with the speeds their rates. Link k runs from its joint P_{k-1}
(P_0 = O) along -L_k.z: its centre G_k = P_{k-1} - l_k/2 L_k.z, the next joint
P_k = P_{k-1} - l_k L_k.z; its inertia about G_k is inertia(L_k, J_k, J_k, Ja_k), and
gravity -m_k g N.z acts at G_k. The JSON lines then carry "joint" in place of "angles".

Prints one JSON line as soon as the derivation is done ("derive_s": bodies, Lagrangian,
LagrangesMethod.form_lagranges_equations, mass_matrix and forcing; or the frames, points,
KanesMethod.kanes_equations, mass_matrix and forcing), then a second one with
the operation count of M (upper triangle, M is symmetric) and F after sympy.cse(): the
count_ops of every replacement and every reduced expression, with the coordinates'
functions of time replaced by plain symbols first.
"""

import json
import sys
import time


def frame_and_base(n, base, x, speed):
    """The ground frame and origin, the base at (x, 0) moving with `speed` along x (a cart,
    or a wheel rolling without slip: angle -x/r, angular velocity -speed/r) with its load,
    and the links' symbols: (N, O, base point, [base body], [load], m, l, g)."""
    import sympy as sm
    import sympy.physics.mechanics as me

    m = [sm.Symbol(f"m_{i}") for i in range(1, n + 1)]
    l = [sm.Symbol(f"l_{i}") for i in range(1, n + 1)]
    g = sm.Symbol("g")
    N = me.ReferenceFrame("N")
    O = me.Point("O")
    O.set_vel(N, 0)
    base_point = O.locatenew("P0", x * N.x)
    base_point.set_vel(N, speed * N.x)
    if base == "cart":
        m_c, F = sm.symbols("m_c F")
        return N, O, base_point, [me.Particle("cart", base_point, m_c)], [(base_point, F * N.x)], m, l, g
    m_w, Theta_w, r, T = sm.symbols("m_w Theta_w r T")
    W = N.orientnew("W", "Axis", (-x / r, N.z))
    W.set_ang_vel(N, -speed / r * N.z)
    wheel = me.RigidBody("wheel", base_point, W, m_w, (me.inertia(W, 0, 0, Theta_w), base_point))
    return N, O, base_point, [wheel], [(W, T * N.z)], m, l, g


def chain(n, base, angles="absolute"):
    import sympy as sm
    import sympy.physics.mechanics as me

    t = me.dynamicsymbols._t
    x = me.dynamicsymbols("x")
    if angles == "absolute":
        coordinates = [me.dynamicsymbols(f"theta_{i}") for i in range(1, n + 1)]
        theta = coordinates
    else:
        coordinates = [me.dynamicsymbols(f"q_{i}") for i in range(1, n + 1)]
        theta = [sum(coordinates[: i + 1], sm.S.Zero) for i in range(n)]
    N, O, base_point, bodies, forces, m, l, g = frame_and_base(n, base, x, x.diff(t))
    bodies[0].potential_energy = 0
    joint = base_point
    for i in range(n):
        A = N.orientnew(f"A_{i + 1}", "Axis", (theta[i], N.z))
        A.set_ang_vel(N, theta[i].diff(t) * N.z)
        centre = joint.locatenew(f"G_{i + 1}", l[i] / 2 * A.y)
        centre.set_vel(N, centre.pos_from(O).dt(N))
        rod = me.RigidBody(
            f"link_{i + 1}", centre, A, m[i], (me.inertia(A, 0, 0, m[i] * l[i] ** 2 / 12), centre)
        )
        rod.potential_energy = m[i] * g * centre.pos_from(O).dot(N.y)
        bodies.append(rod)
        joint = joint.locatenew(f"P_{i + 1}", l[i] * A.y)
    L = me.Lagrangian(N, *bodies)
    lm = me.LagrangesMethod(L, [x] + coordinates, forcelist=forces, frame=N)
    lm.form_lagranges_equations()
    return lm.mass_matrix, lm.forcing, [x] + coordinates


def chain_kane(n, base, angles="absolute"):
    import sympy as sm
    import sympy.physics.mechanics as me

    t = me.dynamicsymbols._t
    x, u_x = me.dynamicsymbols("x u_x")
    if angles == "absolute":
        coordinates = [me.dynamicsymbols(f"theta_{i}") for i in range(1, n + 1)]
    else:
        coordinates = [me.dynamicsymbols(f"q_{i}") for i in range(1, n + 1)]
    speeds = [me.dynamicsymbols(f"u_{i}") for i in range(1, n + 1)]
    if angles == "absolute":
        theta, rate = coordinates, speeds
    else:
        theta = [sum(coordinates[: i + 1], sm.S.Zero) for i in range(n)]
        rate = [sum(speeds[: i + 1], sm.S.Zero) for i in range(n)]
    kinematic = [x.diff(t) - u_x] + [q.diff(t) - u for q, u in zip(coordinates, speeds)]
    N, O, base_point, bodies, forces, m, l, g = frame_and_base(n, base, x, u_x)
    joint = base_point
    for i in range(n):
        A = N.orientnew(f"A_{i + 1}", "Axis", (theta[i], N.z))
        A.set_ang_vel(N, rate[i] * N.z)
        centre = joint.locatenew(f"G_{i + 1}", l[i] / 2 * A.y)
        centre.v2pt_theory(joint, N, A)
        bodies.append(
            me.RigidBody(f"link_{i + 1}", centre, A, m[i], (me.inertia(A, 0, 0, m[i] * l[i] ** 2 / 12), centre))
        )
        forces.append((centre, -m[i] * g * N.y))
        end = joint.locatenew(f"P_{i + 1}", l[i] * A.y)
        end.v2pt_theory(joint, N, A)
        joint = end
    km = me.KanesMethod(N, q_ind=[x] + coordinates, u_ind=[u_x] + speeds, kd_eqs=kinematic)
    km.kanes_equations(bodies, forces)
    return km.mass_matrix, km.forcing, [x] + coordinates + [u_x] + speeds


def chain_spatial(n, joint="two-axis"):
    import sympy as sm
    import sympy.physics.mechanics as me

    t = me.dynamicsymbols._t
    names = "abc" if joint == "spherical" else "ab"
    coordinates, speeds = [], []
    for k in range(1, n + 1):
        coordinates += [me.dynamicsymbols(f"{a}_{k}") for a in names]
        speeds += [me.dynamicsymbols(f"u_{a}_{k}") for a in names]
    kinematic = [q.diff(t) - u for q, u in zip(coordinates, speeds)]
    g = sm.Symbol("g")
    N = me.ReferenceFrame("N")
    O = me.Point("O")
    O.set_vel(N, 0)
    bodies, forces = [], []
    parent, joint_point = N, O
    for k in range(1, n + 1):
        m, l, J, Ja = sm.symbols(f"m_{k} l_{k} J_{k} Ja_{k}")
        # body-fixed simple rotations: x of the parent, then y, then (spherical) z of the
        # newest frame, each frame's angular velocity in its parent set in the speeds
        frame = parent
        for j, axis in enumerate("xyz"[: len(names)]):
            q, u = coordinates[len(names) * (k - 1) + j], speeds[len(names) * (k - 1) + j]
            last = j == len(names) - 1
            new = frame.orientnew(f"L_{k}" if last else f"L_{k}_{j + 1}", "Axis", (q, getattr(frame, axis)))
            new.set_ang_vel(frame, u * getattr(frame, axis))
            frame = new
        L = frame
        centre = joint_point.locatenew(f"G_{k}", -l / 2 * L.z)
        centre.v2pt_theory(joint_point, N, L)
        bodies.append(me.RigidBody(f"link_{k}", centre, L, m, (me.inertia(L, J, J, Ja), centre)))
        forces.append((centre, -m * g * N.z))
        end = joint_point.locatenew(f"P_{k}", -l * L.z)
        end.v2pt_theory(joint_point, N, L)
        parent, joint_point = L, end
    km = me.KanesMethod(N, q_ind=coordinates, u_ind=speeds, kd_eqs=kinematic)
    km.kanes_equations(bodies, forces)
    return km.mass_matrix, km.forcing, coordinates + speeds


def op_count(M, F, q):
    import sympy as sm
    import sympy.physics.mechanics as me

    t = me.dynamicsymbols._t
    plain = {}
    for qi in q:
        name = qi.func.__name__
        plain[qi.diff(t, 2)] = sm.Symbol(f"ddot_{name}")
        plain[qi.diff(t)] = sm.Symbol(f"dot_{name}")
    for qi in q:
        plain[qi] = sm.Symbol(qi.func.__name__)
    n = M.shape[0]
    exprs = [me.msubs(M[i, j], plain) for i in range(n) for j in range(i, n)]
    exprs += [me.msubs(F[i], plain) for i in range(n)]
    replacements, reduced = sm.cse(exprs)
    ops = sum(sm.count_ops(e) for _, e in replacements) + sum(sm.count_ops(e) for e in reduced)
    return int(ops), len(replacements)


def main_spatial(links):
    joint = sys.argv[3] if len(sys.argv) > 3 else "two-axis"
    if joint not in ("two-axis", "spherical"):
        sys.exit(f"spatial joints are `two-axis` or `spherical`, not `{joint}`")
    method = sys.argv[4] if len(sys.argv) > 4 else "kane"
    if method != "kane":
        sys.exit(f"the spatial chain is derived by `kane` only, not `{method}`")
    import sympy
    import sympy.physics.mechanics  # noqa: F401 (imported before the clock starts)

    start = time.perf_counter()
    M, F, q = chain_spatial(links, joint)
    derive_s = time.perf_counter() - start
    print(json.dumps({"links": links, "base": "spatial", "joint": joint, "method": method, "derive_s": derive_s, "sympy": sympy.__version__}), flush=True)
    start = time.perf_counter()
    ops, subexpressions = op_count(M, F, q)
    cse_s = time.perf_counter() - start
    print(json.dumps({"links": links, "base": "spatial", "joint": joint, "cse_ops": ops, "cse_subexpressions": subexpressions, "cse_s": cse_s}), flush=True)


def main():
    links = int(sys.argv[1])
    base = sys.argv[2] if len(sys.argv) > 2 else "cart"
    if base == "spatial":
        return main_spatial(links)
    angles = sys.argv[3] if len(sys.argv) > 3 else "absolute"
    if angles not in ("absolute", "relative"):
        sys.exit(f"angles are `absolute` or `relative`, not `{angles}`")
    method = sys.argv[4] if len(sys.argv) > 4 else "lagrange"
    if method not in ("lagrange", "kane"):
        sys.exit(f"the method is `lagrange` or `kane`, not `{method}`")
    import sympy
    import sympy.physics.mechanics  # noqa: F401 (imported before the clock starts)

    start = time.perf_counter()
    M, F, q = (chain if method == "lagrange" else chain_kane)(links, base, angles)
    derive_s = time.perf_counter() - start
    print(json.dumps({"links": links, "base": base, "angles": angles, "method": method, "derive_s": derive_s, "sympy": sympy.__version__}), flush=True)
    start = time.perf_counter()
    ops, subexpressions = op_count(M, F, q)
    cse_s = time.perf_counter() - start
    print(json.dumps({"links": links, "base": base, "angles": angles, "cse_ops": ops, "cse_subexpressions": subexpressions, "cse_s": cse_s}), flush=True)


if __name__ == "__main__":
    main()
