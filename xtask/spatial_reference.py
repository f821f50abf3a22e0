#!/usr/bin/env python3
"""Reference equations of motion of eom's three spatial models, derived by SymPy, for the
project's tests.

    python3 xtask/spatial_reference.py

Derives, independently of eom, with `sympy.physics.mechanics` (ReferenceFrame
orientations, Point positions and their time derivatives, RigidBody / Particle with
`inertia()`, KanesMethod with the speeds u = q'), the mass matrix M(q) and the forcing
F(q, q', inputs) of M q'' = F for

    models/heavy_top.toml            (psi, theta, phi: body-fixed z-x-z Euler angles)
    models/spherical_pendulum.toml   (psi, theta: z then x)
    models/rrr_arm.toml              (q_1, q_2, q_3: waist z, shoulder y, elbow y; T_1..T_3)

and evaluates them at three fixed states per model (seeded, so the file is reproducible),
writing `tests/data/spatial_reference.json`:

    {"generated_by": "xtask/spatial_reference.py", "sympy": "<version>",
     "models": {"<name>": {"coordinates": [...], "inputs": [...],
                           "states": [{"q": [...], "qd": [...], "u": [...],
                                       "M": [[...], ...], "F": [...]}, ...]}, ...}}

M is row-major n x n, rows and columns in the model's coordinate order; "u" holds the
inputs' values in the model's input order (empty when it has none). Numbers are written
with full double precision (the expressions are evaluated at 30 digits, then rounded).

The mechanics are written here by hand from the model files' conventions (the parameter
values, coordinate and input names are read from the TOML files, so a change there is
picked up, but the geometry is not): ground frame N, gravity -g along N.z at every centre
of mass; a frame's `rotations = [[a1, t1], [a2, t2], ...]` gives C = C_a1(t1) C_a2(t2) ...
with v_parent = C v_frame and right-hand simple rotations; points are offsets in a frame
from another point; bodies have principal central moments along their frame's axes; a
motor torque T about a frame's axis acts on its body `on` and -T on its `reaction` body.

The script also checks itself: SymPy's orient_body_fixed(..., 'ZXZ') against the product
C_z C_x C_z, the top's M against the textbook form, the pendulum's M and F against the
hand-derived Lagrange equations, the top's steady precession (q'' = 0), and every model's
M and F against a second derivation by LagrangesMethod.

The project's tests read the JSON only; they never need Python or SymPy. Rerun this
script (and check in the JSON) only when a model file changes.
"""

import json
import math
import pathlib
import random
import tomllib

import sympy as sm
import sympy.physics.mechanics as me

ROOT = pathlib.Path(__file__).resolve().parent.parent
OUT = ROOT / "tests" / "data" / "spatial_reference.json"
SEED = 20240611
DIGITS = 30


def simple_rotation(axis, t):
    """C_axis(t), with v_parent = C v_frame (right-hand rule)."""
    c, s = sm.cos(t), sm.sin(t)
    return {
        "x": sm.Matrix([[1, 0, 0], [0, c, -s], [0, s, c]]),
        "y": sm.Matrix([[c, 0, s], [0, 1, 0], [-s, 0, c]]),
        "z": sm.Matrix([[c, -s, 0], [s, c, 0], [0, 0, 1]]),
    }[axis]


def load_model(name):
    model = tomllib.loads((ROOT / "models" / f"{name}.toml").read_text())
    params = {p["name"]: sm.Symbol(p["name"]) for p in model["parameters"]}
    values = {params[p["name"]]: float(p["value"]) for p in model["parameters"]}
    coords = [c["name"] for c in model["coordinates"]]
    inputs = [i["name"] for i in model.get("inputs", [])]
    return model, params, values, coords, inputs


class System:
    """Coordinates q(t), speeds u(t) = q'(t), the ground frame N and origin O."""

    def __init__(self, coords, inputs):
        self.coords = coords
        self.inputs = inputs
        self.q = [me.dynamicsymbols(c) for c in coords]
        self.u = [me.dynamicsymbols(f"u_{c}") for c in coords]
        self.qd = [qi.diff(me.dynamicsymbols._t) for qi in self.q]
        self.qd_to_u = dict(zip(self.qd, self.u))
        self.ins = [sm.Symbol(i) for i in inputs]
        self.N = me.ReferenceFrame("N")
        self.O = me.Point("O")
        self.O.set_vel(self.N, 0)

    def frame(self, name, parent, rotations):
        """A frame oriented from `parent` by body-fixed simple rotations, through
        intermediate frames; its angular velocity is set in the speeds u."""
        if len(rotations) == 3:
            F = me.ReferenceFrame(name)
            axes = "".join(a.upper() for a, _ in rotations)
            F.orient_body_fixed(parent, tuple(t for _, t in rotations), axes)
        else:
            F = parent
            for k, (axis, t) in enumerate(rotations):
                G = me.ReferenceFrame(name if k == len(rotations) - 1 else f"{name}_{k}")
                G.orient_axis(F, getattr(F, axis), t)
                F = G
        # Check the convention: v_parent = C_a1 C_a2 ... v_frame.
        C = sm.eye(3)
        for axis, t in rotations:
            C = C * simple_rotation(axis, t)
        assert sm.simplify(parent.dcm(F) - C) == sm.zeros(3), f"orientation of {name}"
        F.set_ang_vel(self.N, F.ang_vel_in(self.N).subs(self.qd_to_u))
        return F

    def point(self, name, base, offset):
        P = base.locatenew(name, offset)
        v = P.pos_from(self.O).dt(self.N).subs(self.qd_to_u)
        P.set_vel(self.N, v)
        return P

    def kane(self, bodies, loads):
        kd = [ui - qdi for ui, qdi in zip(self.u, self.qd)]
        km = me.KanesMethod(self.N, q_ind=self.q, u_ind=self.u, kd_eqs=kd)
        km.kanes_equations(bodies, loads)
        to_qd = dict(zip(self.u, self.qd))
        M = km.mass_matrix.subs(to_qd)
        F = km.forcing.subs(to_qd)
        return M, F

    def lagrange(self, bodies, loads, g, gravity_bodies):
        """A second derivation: L = T - V (V from gravity), loads as generalized forces.
        Velocities here are in q' (undo the u substitution)."""
        to_qd = dict(zip(self.u, self.qd))
        for b in bodies:
            frame = getattr(b, "frame", None)
            if frame is not None:
                frame.set_ang_vel(self.N, frame.ang_vel_in(self.N).subs(to_qd))
            p = b.masscenter
            p.set_vel(self.N, p.vel(self.N).subs(to_qd))
        for b in gravity_bodies:
            b.potential_energy = b.mass * g * b.masscenter.pos_from(self.O).dot(self.N.z)
        L = me.Lagrangian(self.N, *bodies)
        lm = me.LagrangesMethod(L, self.q, forcelist=loads or None, frame=self.N)
        lm.form_lagranges_equations()
        M = lm.mass_matrix
        F = lm.forcing
        # restore the u velocities for anyone else
        for b in bodies:
            frame = getattr(b, "frame", None)
            if frame is not None:
                frame.set_ang_vel(self.N, frame.ang_vel_in(self.N).subs(self.qd_to_u))
            p = b.masscenter
            p.set_vel(self.N, p.vel(self.N).subs(self.qd_to_u))
        return M, F


def rigid(name, P, F, m, moments):
    return me.RigidBody(name, P, F, m, (me.inertia(F, *moments), P))


def gravity(sys, bodies, g):
    return [(b.masscenter, -b.mass * g * sys.N.z) for b in bodies]


# --- the three models --------------------------------------------------------------------


def heavy_top():
    model, p, values, coords, inputs = load_model("heavy_top")
    assert coords == ["psi", "theta", "phi"] and inputs == []
    s = System(coords, inputs)
    psi, theta, phi = s.q
    m, l, A, C, g = p["m"], p["l"], p["A"], p["C"], p["g"]
    B = s.frame("B", s.N, [("z", psi), ("x", theta), ("z", phi)])
    G = s.point("G", s.O, l * B.z)
    top = rigid("top", G, B, m, (A, A, C, 0, 0, 0))
    bodies = [top]
    loads = gravity(s, bodies, g)
    M, F = s.kane(bodies, loads)

    # Textbook mass matrix of the symmetric top about its fixed point (z-x-z angles).
    Ap = A + m * l**2
    M_book = sm.Matrix([
        [Ap * sm.sin(theta)**2 + C * sm.cos(theta)**2, 0, C * sm.cos(theta)],
        [0, Ap, 0],
        [C * sm.cos(theta), 0, C],
    ])
    assert sm.simplify(M - M_book) == sm.zeros(3), "heavy top: M is not the textbook form"

    # Steady precession: theta' = 0, m g l = psi' (C n - A' psi' cos theta) with
    # n = phi' + psi' cos theta, gives q'' = 0.
    th0, psid0 = 0.7, 1.3
    n = (values[m] * values[g] * values[l] / psid0
         + (values[A] + values[m] * values[l]**2) * psid0 * math.cos(th0)) / values[C]
    phid0 = n - psid0 * math.cos(th0)
    qdd = numeric_qdd(s, M, F, values, [0.2, th0, 0.4], [psid0, 0.0, phid0], [])
    assert max(abs(x) for x in qdd) < 1e-12, f"heavy top: steady precession gives {qdd}"

    return s, M, F, values, bodies, [], bodies, g


def spherical_pendulum():
    model, p, values, coords, inputs = load_model("spherical_pendulum")
    assert coords == ["psi", "theta"] and inputs == []
    s = System(coords, inputs)
    psi, theta = s.q
    psid, thetad = s.qd
    m, l, g = p["m"], p["l"], p["g"]
    A = s.frame("A", s.N, [("z", psi), ("x", theta)])
    P = s.point("bob", s.O, -l * A.z)
    bob = me.Particle("bob", P, m)
    bodies = [bob]
    loads = gravity(s, bodies, g)
    M, F = s.kane(bodies, loads)

    # By hand: T = m l^2 (theta'^2 + sin^2 theta psi'^2) / 2, V = -m g l cos theta.
    M_hand = sm.diag(m * l**2 * sm.sin(theta)**2, m * l**2)
    F_hand = sm.Matrix([
        -2 * m * l**2 * sm.sin(theta) * sm.cos(theta) * psid * thetad,
        m * l**2 * sm.sin(theta) * sm.cos(theta) * psid**2 - m * g * l * sm.sin(theta),
    ])
    assert sm.simplify(M - M_hand) == sm.zeros(2), "spherical pendulum: M"
    assert sm.simplify(F - F_hand) == sm.zeros(2, 1), "spherical pendulum: F"
    return s, M, F, values, bodies, [], bodies, g


def rrr_arm():
    model, p, values, coords, inputs = load_model("rrr_arm")
    assert coords == ["q_1", "q_2", "q_3"] and inputs == ["T_1", "T_2", "T_3"]
    s = System(coords, inputs)
    q1, q2, q3 = s.q
    T1, T2, T3 = s.ins
    P = p
    L1 = s.frame("L1", s.N, [("z", q1)])
    L2 = s.frame("L2", L1, [("y", q2)])
    L3 = s.frame("L3", L2, [("y", q3)])
    G1 = s.point("G1", s.O, P["h"] / 2 * L1.z)
    shoulder = s.point("shoulder", s.O, P["d"] * L1.y + P["h"] * L1.z)
    G2 = s.point("G2", shoulder, P["l_2"] / 2 * L2.x)
    elbow = s.point("elbow", shoulder, P["l_2"] * L2.x)
    G3 = s.point("G3", elbow, P["l_3"] / 2 * L3.x)
    column = rigid("column", G1, L1, P["m_1"], (P["J_1t"], P["J_1t"], P["J_1"], 0, 0, 0))
    upper = rigid("upper_arm", G2, L2, P["m_2"], (P["J_2a"], P["J_2"], P["J_2"], 0, 0, 0))
    fore = rigid("forearm", G3, L3, P["m_3"], (P["J_3a"], P["J_3"], P["J_3"], 0, 0, 0))
    bodies = [column, upper, fore]
    g = P["g"]
    loads = gravity(s, bodies, g) + [
        (L1, T1 * L1.z),                      # waist, stator on the ground
        (L2, T2 * L2.y), (L1, -T2 * L2.y),    # shoulder, stator on the column
        (L3, T3 * L3.y), (L2, -T3 * L3.y),    # elbow, stator on the upper arm
    ]
    M, F = s.kane(bodies, loads)
    torques = [ld for ld in loads if isinstance(ld[0], me.ReferenceFrame)]
    return s, M, F, values, bodies, torques, bodies, g


# --- numbers -----------------------------------------------------------------------------


def numbers(s, values, expr, q, qd, u):
    """expr at the state, to DIGITS digits: the rates q'(t) first (they contain q(t)),
    then q(t), the inputs and the parameters."""
    rates = {qdi: sm.Float(x, DIGITS) for qdi, x in zip(s.qd, qd)}
    rest = {k: sm.Float(v, DIGITS) for k, v in values.items()}
    rest.update({qi: sm.Float(x, DIGITS) for qi, x in zip(s.q, q)})
    rest.update({ui: sm.Float(x, DIGITS) for ui, x in zip(s.ins, u)})
    out = expr.subs(rates).subs(rest).evalf(DIGITS)
    assert not out.free_symbols, f"unsubstituted: {out.free_symbols}"
    return out


def evaluate(s, M, F, values, q, qd, u):
    Mn = numbers(s, values, M, q, qd, u)
    Fn = numbers(s, values, F, q, qd, u)
    n = len(s.q)
    return ([[float(Mn[i, j]) for j in range(n)] for i in range(n)],
            [float(Fn[i]) for i in range(n)])


def numeric_qdd(s, M, F, values, q, qd, u):
    Mn = numbers(s, values, M, q, qd, u)
    Fn = numbers(s, values, F, q, qd, u)
    return [float(x) for x in Mn.LUsolve(Fn)]


def states(rng, n, n_inputs):
    out = []
    for _ in range(3):
        q = [rng.uniform(0.3, 1.2) for _ in range(n)]
        qd = [rng.choice((-1, 1)) * rng.uniform(0.5, 2.0) for _ in range(n)]
        u = [rng.choice((-1, 1)) * rng.uniform(0.5, 2.0) for _ in range(n_inputs)]
        out.append((q, qd, u))
    return out


def main():
    rng = random.Random(SEED)
    result = {"generated_by": "xtask/spatial_reference.py", "sympy": sm.__version__,
              "models": {}}
    for name, build in [("heavy_top", heavy_top), ("spherical_pendulum", spherical_pendulum),
                        ("rrr_arm", rrr_arm)]:
        s, M, F, values, bodies, lag_loads, grav_bodies, g = build()
        assert M.shape == (len(s.q), len(s.q)) and F.shape == (len(s.q), 1)
        assert sm.simplify(M - M.T) == sm.zeros(len(s.q)), f"{name}: M not symmetric"
        ML, FL = s.lagrange(bodies, lag_loads, g, grav_bodies)
        entry = {"coordinates": s.coords, "inputs": s.inputs, "states": []}
        print(f"{name}: coordinates {s.coords}, inputs {s.inputs}")
        for q, qd, u in states(rng, len(s.q), len(s.ins)):
            Mv, Fv = evaluate(s, M, F, values, q, qd, u)
            MLv, FLv = evaluate(s, ML, FL, values, q, qd, u)
            scale = max(1.0, max(abs(x) for row in Mv for x in row), max(abs(x) for x in Fv))
            err = max([abs(a - b) for ra, rb in zip(Mv, MLv) for a, b in zip(ra, rb)]
                      + [abs(a - b) for a, b in zip(Fv, FLv)])
            assert err <= 1e-13 * scale, f"{name}: Kane and Lagrange differ by {err}"
            entry["states"].append({"q": q, "qd": qd, "u": u, "M": Mv, "F": Fv})
            print(f"  q = {[round(x, 4) for x in q]}  qd = {[round(x, 4) for x in qd]}"
                  f"  u = {[round(x, 4) for x in u]}")
            print(f"    M = {[[round(x, 6) for x in row] for row in Mv]}")
            print(f"    F = {[round(x, 6) for x in Fv]}   (Kane vs Lagrange: {err:.1e})")
        result["models"][name] = entry
    OUT.parent.mkdir(parents=True, exist_ok=True)
    OUT.write_text(json.dumps(result, indent=1) + "\n")
    print(f"wrote {OUT.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
