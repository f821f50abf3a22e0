#!/usr/bin/env python3
"""Reference motion of eom's two nonholonomic models, derived by SymPy, for the project's
tests.

    python3 xtask/rolling_reference.py

Derives, independently of eom, with `sympy.physics.mechanics.KanesMethod` (dependent
speeds `u_dependent` and their `velocity_constraints`), the equations of motion of

    models/rolling_disc.toml       (x, y, psi, theta, phi; speeds u = q'; the wheel rolls
                                    without slip: independent psi', theta', phi',
                                    dependent x', y')
    models/chaplygin_sleigh.toml   (x, y, theta; speeds u, v, w with the files' `rate`s;
                                    the blade: v = 0, independent u, w, dependent v)

and evaluates them at four fixed states per model (seeded, so the file is reproducible),
writing `tests/data/rolling_reference.json`:

    {"generated_by": "xtask/rolling_reference.py", "sympy": "<version>",
     "models": {"<name>": {"coordinates": [...], "speeds": [...],
                           "independent": [...], "dependent": [...],
                           "states": [{"q": [...], "u_independent": [...],
                                       "u_dependent": [...], "u_dot": [...],
                                       "energy": E}, ...]}, ...}}

"q" is in the model's coordinate order, "u_independent" and "u_dependent" in the orders of
"independent" and "dependent"; "u_dependent" holds the dependent speeds solved from the
velocity constraints at (q, u_independent); "u_dot" holds the rates of all the speeds in
the order of "speeds": the independent ones from Kane's (reduced) equations, the dependent
ones from the differentiated constraints. "energy" is K + Pi at the state (Pi = m g z_G for
the disc, 0 for the sleigh). Numbers are written with full double precision (the
expressions are evaluated at 30 digits, then rounded).

The mechanics are written here by hand from the model files' conventions (the parameter
values and the coordinate and speed names are read from the TOML files, and the script
asserts that the files' frames, points, moments, rates and constraint are the ones written
here, so a change there stops it rather than passing silently): ground frame N; a frame's
`rotations = [[a1, t1], [a2, t2]]` gives C = C_a1(t1) C_a2(t2) with v_parent = C v_frame,
right-hand simple rotations about the new frame's axes; a frame with `parent` is oriented
from it; a point's `offset` is in its `frame`'s components from its `from` point; bodies
have principal central moments along their frame's axes; gravity -g N.z at the centre of
mass. The disc: L = C_z(psi) C_x(theta) from N, D = C_y(phi) from L, contact C = (x, y, 0),
centre G = C + r L.z; the rolling constraints are the N.x and N.y components of the
velocity of the disc's material point at C, v_G + w_D x (C - G) = 0 (its N.z component
vanishes identically), which give x' = r phi' cos psi, y' = r phi' sin psi. The sleigh
(planar: x right, y up, the angle about z): the blade P = (x, y), B = C_z(theta), the
centre of mass G = P + a B.x, inertia I about G; the speeds are P's velocity in B's axes,
u B.x + v B.y, and w = theta'.

Steady circular rolling of the disc (theta' = 0, psi' = Omega and phi' constant): with
I_a = m r^2/4 (the diametral moment), I_s = m r^2/2 (about the axle), the moment of
momentum about G gives

    I_a Omega^2 sin(theta) cos(theta)
        - (I_s + m r^2) Omega cos(theta) (phi' + Omega sin(theta))
        - m g r sin(theta) = 0,

i.e. for this disc (r/4) psi'^2 sin(theta) cos(theta)
                  - (3 r/2) psi' cos(theta) (phi' + psi' sin(theta)) - g sin(theta) = 0.
(Derivation: L turns at w_L = Omega N.z = Omega (sin(theta) L.y + cos(theta) L.z); the
disc's w_D = (0, w_y, Omega cos(theta)) in L with w_y = phi' + Omega sin(theta); v_G =
r w_y L.x, a_G = r w_y Omega (cos(theta) L.y - sin(theta) L.z); the contact force is
F = m a_G + m g N.z; dH_G/dt = w_L x H_G = Omega cos(theta) (I_a Omega sin(theta) -
I_s w_y) L.x equals the moment (-r L.z) x F = r F.L.y L.x.) The contact then runs on a
circle of signed radius r phi'/psi' about the turn's centre, at the speed r phi'. The
script checks that this relation, solved for phi' at given theta and psi', makes the
rates of theta', psi' and phi' vanish (to 1e-12).

The script also checks itself: the constraints solve to the closed forms above; the disc's
five accelerations from Kane against a second derivation, Lagrange's equations with
multipliers (LagrangesMethod with nonhol_coneqs); the steady rolling above; the sleigh's
rates against the known equations m u' = m a w^2, (I + m a^2) w' = -m a u w, v' = 0
(symbolically and at the states); and dE/dt = 0 at every state (the constraint forces do
no work).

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
OUT = ROOT / "tests" / "data" / "rolling_reference.json"
SEED = 20240612
DIGITS = 30
N_STATES = 4
t = me.dynamicsymbols._t


def simple_rotation(axis, a):
    """C_axis(a), with v_parent = C v_frame (right-hand rule)."""
    c, s = sm.cos(a), sm.sin(a)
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
    speeds = [s["name"] for s in model.get("speeds", [])]
    return model, params, values, coords, speeds


def parse(text, names):
    """A model file's expression, with `names` (name -> SymPy object) for its symbols."""
    return sm.sympify(text.replace("^", "**"), locals=dict(names))


def same(a, b):
    return sm.simplify(sm.expand_trig(a - b)) == 0


def orient(name, parent, rotations):
    """A frame oriented from `parent` by successive simple rotations about the new frame's
    axes (through intermediate frames), checked against C = C_a1 C_a2 ..."""
    F = parent
    for k, (axis, a) in enumerate(rotations):
        G = me.ReferenceFrame(name if k == len(rotations) - 1 else f"{name}_{k}")
        G.orient_axis(F, getattr(F, axis), a)
        F = G
    C = sm.eye(3)
    for axis, a in rotations:
        C = C * simple_rotation(axis, a)
    assert sm.simplify(parent.dcm(F) - C) == sm.zeros(3), f"orientation of {name}"
    return F


# --- numbers -----------------------------------------------------------------------------


def numbers(values, expr, sub):
    """expr at the state, to DIGITS digits: `sub` (derivatives first, then functions of
    time) and the parameters."""
    rates = {k: sm.Float(v, DIGITS) for k, v in sub.items() if isinstance(k, sm.Derivative)}
    rest = {k: sm.Float(v, DIGITS) for k, v in sub.items() if not isinstance(k, sm.Derivative)}
    rest.update({k: sm.Float(v, DIGITS) for k, v in values.items()})
    out = sm.sympify(expr).subs(rates).subs(rest).evalf(DIGITS)
    assert not out.free_symbols, f"unsubstituted: {out.free_symbols}"
    return out


class Nonholonomic:
    """Kane's equations with dependent speeds, and their numbers at a state."""

    def __init__(self, N, q, u_ind, u_dep, kd, constraints, bodies, loads, values):
        self.q, self.u_ind, self.u_dep = q, u_ind, u_dep
        self.values = values
        self.km = me.KanesMethod(N, q_ind=q, u_ind=u_ind, u_dependent=u_dep, kd_eqs=kd,
                                 velocity_constraints=constraints)
        self.km.kanes_equations(bodies, loads)
        # The full system: Kane's reduced equations for u_ind', then the differentiated
        # constraints for u_dep'; unknowns in the order km.u = u_ind + u_dep.
        assert list(self.km.u) == list(u_ind) + list(u_dep)
        self.M = self.km.mass_matrix
        self.F = self.km.forcing
        n = len(u_ind) + len(u_dep)
        assert self.M.shape == (n, n) and self.F.shape == (n, 1)
        self.dep = sm.solve(constraints, u_dep, dict=True)
        assert len(self.dep) == 1
        self.dep = self.dep[0]

    def dependent(self, q, ui):
        sub = dict(zip(self.q, q)) | dict(zip(self.u_ind, ui))
        return [numbers(self.values, self.dep[d], sub) for d in self.u_dep]

    def rates(self, q, ui, ud):
        """The speeds' rates, at 30 digits, keyed by the speed."""
        sub = dict(zip(self.q, q)) | dict(zip(self.u_ind, ui)) | dict(zip(self.u_dep, ud))
        Mn = numbers(self.values, self.M, sub)
        Fn = numbers(self.values, self.F, sub)
        return dict(zip(self.km.u, Mn.LUsolve(Fn)))


# --- the rolling disc --------------------------------------------------------------------


def rolling_disc():
    model, p, values, coords, speeds = load_model("rolling_disc")
    assert coords == ["x", "y", "psi", "theta", "phi"] and speeds == []
    m, r, g = p["m"], p["r"], p["g"]
    q = [me.dynamicsymbols(c) for c in coords]
    x, y, psi, theta, phi = q
    u = [me.dynamicsymbols(f"{c}_dot") for c in coords]
    ux, uy, upsi, utheta, uphi = u
    qd = [qi.diff(t) for qi in q]
    qd_to_u = dict(zip(qd, u))
    u_to_qd = dict(zip(u, qd))

    # The file is the geometry written here.
    names = {c: sm.Symbol(c) for c in coords} | {k: v for k, v in p.items()}
    frames = {f["name"]: f for f in model["frames"]}
    assert [parse(g_, names) for g_ in model["gravity"]] == [0, 0, -g]
    assert frames["L"].get("parent") is None
    assert frames["L"]["rotations"] == [["z", "psi"], ["x", "theta"]]
    assert frames["D"]["parent"] == "L" and frames["D"]["rotations"] == [["y", "phi"]]
    points = {pt["name"]: pt for pt in model["points"]}
    assert [parse(e, names) for e in points["C"]["offset"]] == [names["x"], names["y"], 0]
    assert "from" not in points["C"] and "frame" not in points["C"]
    assert points["G"]["from"] == "C" and points["G"]["frame"] == "L"
    assert [parse(e, names) for e in points["G"]["offset"]] == [0, 0, r]
    (body,) = model["bodies"]
    assert body["frame"] == "D" and body["at"] == "G" and parse(body["mass"], names) == m
    moments = [parse(e, names) for e in body["moments"]]
    assert [sm.simplify(a - b) for a, b in zip(moments, [m * r**2 / 4, m * r**2 / 2,
                                                        m * r**2 / 4])] == [0, 0, 0]
    (wheel,) = model["wheels"]
    assert wheel["body"] == "disc" and wheel["axle"] == "y" and parse(wheel["radius"], names) == r

    N = me.ReferenceFrame("N")
    O = me.Point("O")
    O.set_vel(N, 0)
    L = orient("L", N, [("z", psi), ("x", theta)])
    D = orient("D", L, [("y", phi)])
    L.set_ang_vel(N, L.ang_vel_in(N).subs(qd_to_u))
    D.set_ang_vel(N, D.ang_vel_in(N).subs(qd_to_u))
    C = O.locatenew("C", x * N.x + y * N.y)
    C.set_vel(N, C.pos_from(O).dt(N).subs(qd_to_u))
    G = C.locatenew("G", r * L.z)
    G.set_vel(N, G.pos_from(O).dt(N).subs(qd_to_u))
    # The disc's material point at the contact.
    Cd = G.locatenew("Cd", -r * L.z)
    Cd.v2pt_theory(G, N, D)
    vc = Cd.vel(N)
    constraints = [vc.dot(N.x), vc.dot(N.y)]
    assert sm.simplify(vc.dot(N.z)) == 0, "the contact's vertical velocity"

    disc = me.RigidBody("disc", G, D, m, (me.inertia(D, *moments), G))
    loads = [(G, -m * g * N.z)]
    kd = [ui - qdi for ui, qdi in zip(u, qd)]
    sys = Nonholonomic(N, q, [upsi, utheta, uphi], [ux, uy], kd, constraints, [disc], loads,
                       values)
    assert same(sys.dep[ux], r * uphi * sm.cos(psi)), sys.dep[ux]
    assert same(sys.dep[uy], r * uphi * sm.sin(psi)), sys.dep[uy]

    K = disc.kinetic_energy(N)
    V = m * g * G.pos_from(O).dot(N.z)
    assert same(V, m * g * r * sm.cos(theta))
    E = K + V

    # A second route: Lagrange's equations with multipliers, in q'.
    D.set_ang_vel(N, D.ang_vel_in(N).subs(u_to_qd))
    G.set_vel(N, G.vel(N).subs(u_to_qd))
    disc.potential_energy = V
    lag = me.Lagrangian(N, disc)
    lm = me.LagrangesMethod(lag, q, nonhol_coneqs=[c.subs(u_to_qd) for c in constraints],
                            frame=N)
    lm.form_lagranges_equations()
    ML, FL = lm.mass_matrix_full, lm.forcing_full   # unknowns [q', q'', lambda]
    D.set_ang_vel(N, D.ang_vel_in(N).subs(qd_to_u))
    G.set_vel(N, G.vel(N).subs(qd_to_u))

    def lagrange_qdd(qv, uv):
        sub = dict(zip(qd, uv)) | dict(zip(q, qv))
        sol = numbers(values, ML, sub).LUsolve(numbers(values, FL, sub))
        return dict(zip(u, sol[len(q):2 * len(q)]))

    # Steady circular rolling: phi' from the closed-form relation at theta0, Omega.
    gv, rv = values[g], values[r]
    for th0, om in [(0.35, 1.7), (-0.5, -2.4), (0.2, -0.8)]:
        phid = ((rv / 4) * om**2 * math.sin(th0) * math.cos(th0) - gv * math.sin(th0)) / (
            1.5 * rv * om * math.cos(th0)) - om * math.sin(th0)
        q0, ui0 = [0.1, -0.2, 0.3, th0, 0.5], [om, 0.0, phid]
        ud0 = sys.dependent(q0, ui0)
        rates = sys.rates(q0, ui0, ud0)
        acc = [float(rates[k]) for k in (upsi, utheta, uphi)]
        assert max(abs(a) for a in acc) < 1e-12, f"disc: steady rolling gives {acc}"
        print(f"  steady rolling theta = {th0}, psi' = {om}, phi' = {phid:.6f}: "
              f"(psi'', theta'', phi'') = {[f'{a:.1e}' for a in acc]}")

    def extra_checks(qv, uv, rates):
        lq = lagrange_qdd(qv, uv)
        err = max(abs(float(rates[k] - lq[k])) for k in u)
        scale = max(1.0, max(abs(float(v)) for v in rates.values()))
        assert err <= 1e-12 * scale, f"disc: Kane and Lagrange differ by {err}"
        return f"Kane vs Lagrange {err:.1e}"

    return dict(name="rolling_disc", sys=sys, q=q, u=u, coords=coords,
                speeds=[str(ui.func) for ui in u], E=E, values=values,
                q_range=[(-1, 1), (-1, 1), (-1, 1), (-0.6, 0.6), (-1, 1)],
                extra=extra_checks)


# --- the Chaplygin sleigh ----------------------------------------------------------------


def chaplygin_sleigh():
    model, p, values, coords, speeds = load_model("chaplygin_sleigh")
    assert coords == ["x", "y", "theta"] and speeds == ["u", "v", "w"]
    assert "gravity" not in model
    m, I, a = p["m"], p["I"], p["a"]
    q = [me.dynamicsymbols(c) for c in coords]
    x, y, theta = q
    us = [me.dynamicsymbols(s) for s in speeds]
    u, v, w = us
    qd = [qi.diff(t) for qi in q]
    rates = [u * sm.cos(theta) - v * sm.sin(theta), u * sm.sin(theta) + v * sm.cos(theta), w]

    # The file is the geometry written here.
    names = {c: sm.Symbol(c) for c in coords} | {s: sm.Symbol(s) for s in speeds} | p
    plain = dict(zip(q + us, [names[c] for c in coords + speeds]))
    for c, rate in zip(model["coordinates"], rates):
        assert same(parse(c["rate"], names), rate.subs(plain)), f"sleigh: rate of {c['name']}"
    (body,) = model["bodies"]
    assert parse(body["mass"], names) == m and parse(body["inertia"], names) == I
    assert parse(body["angle"], names) == names["theta"]
    pos = [parse(e, names) for e in body["position"]]
    assert same(pos[0], (x + a * sm.cos(theta)).subs(plain))
    assert same(pos[1], (y + a * sm.sin(theta)).subs(plain))
    (con,) = model["constraints"]
    assert parse(con["velocity"], names) == names["v"]

    N = me.ReferenceFrame("N")
    O = me.Point("O")
    O.set_vel(N, 0)
    B = orient("B", N, [("z", theta)])
    B.set_ang_vel(N, w * B.z)
    qd_to_rate = dict(zip(qd, rates))
    P = O.locatenew("P", x * N.x + y * N.y)
    P.set_vel(N, P.pos_from(O).dt(N).subs(qd_to_rate))
    assert same(P.vel(N).dot(B.x), u) and same(P.vel(N).dot(B.y), v)
    G = P.locatenew("G", a * B.x)
    G.set_vel(N, G.pos_from(O).dt(N).subs(qd_to_rate))
    sleigh = me.RigidBody("sleigh", G, B, m, (me.inertia(B, 0, 0, I), G))
    kd = [qdi - ri for qdi, ri in zip(qd, rates)]
    sys = Nonholonomic(N, q, [u, w], [v], kd, [v], [sleigh], [], values)
    assert sys.dep[v] == 0
    E = sleigh.kinetic_energy(N)

    # The known equations, symbolically on the constraint v = 0.
    sol = sys.M.LUsolve(sys.F).subs(v, 0)
    known = {u: a * w**2, v: 0, w: -m * a * u * w / (I + m * a**2)}
    for k, s_ in zip(sys.km.u, sol):
        assert sm.simplify(s_ - known[k]) == 0, f"sleigh: {k}' = {s_}"

    def extra_checks(qv, uv, rates_):
        sub = dict(zip(us, uv))
        err = max(abs(float(rates_[k] - numbers(values, known[k], sub))) for k in us)
        assert err <= 1e-14, f"sleigh: the known equations differ by {err}"
        return f"vs m u' = m a w^2, (I + m a^2) w' = -m a u w: {err:.1e}"

    return dict(name="chaplygin_sleigh", sys=sys, q=q, u=us, coords=coords, speeds=speeds,
                E=E, values=values, q_range=[(-1, 1)] * 3, extra=extra_checks)


# --- states ------------------------------------------------------------------------------


def main():
    rng = random.Random(SEED)
    result = {"generated_by": "xtask/rolling_reference.py", "sympy": sm.__version__,
              "models": {}}
    for build in (rolling_disc, chaplygin_sleigh):
        md = build()
        name, sys, q, u, values, E = md["name"], md["sys"], md["q"], md["u"], md["values"], md["E"]
        ind = [str(k.func) for k in sys.u_ind]
        dep = [str(k.func) for k in sys.u_dep]
        entry = {"coordinates": md["coords"], "speeds": md["speeds"], "independent": ind,
                 "dependent": dep, "states": []}
        print(f"{name}: coordinates {md['coords']}, independent {ind}, dependent {dep}")
        # dE/dt along the motion: q' from the kinematic equations, u' the rates.
        qdot = sys.km.kindiffdict()
        E_q = [sm.diff(E, qi) for qi in q]
        E_u = [sm.diff(E, ui) for ui in u]
        for _ in range(N_STATES):
            qv = [rng.uniform(lo, hi) for lo, hi in md["q_range"]]
            ui = [rng.uniform(-3, 3) for _ in sys.u_ind]
            ud = sys.dependent(qv, ui)
            rates = sys.rates(qv, ui, ud)
            uv = dict(zip(sys.u_ind, ui)) | dict(zip(sys.u_dep, ud))
            sub = dict(zip(q, qv)) | uv
            # The dependent speeds satisfy the constraints; the rates their derivative.
            energy = numbers(values, E, sub)
            dE = sum(numbers(values, eq * qdot[qi.diff(t)], sub) for eq, qi in zip(E_q, q))
            dE += sum(numbers(values, eu, sub) * rates[ui_] for eu, ui_ in zip(E_u, u))
            assert abs(float(dE)) <= 1e-12 * max(1.0, abs(float(energy))), \
                f"{name}: dE/dt = {float(dE)}"
            note = md["extra"](qv, [uv[k] for k in u], rates)
            state = {"q": qv, "u_independent": ui, "u_dependent": [float(x) for x in ud],
                     "u_dot": [float(rates[k]) for k in u], "energy": float(energy)}
            entry["states"].append(state)
            print(f"  q = {[round(x, 4) for x in qv]}  u_ind = {[round(x, 4) for x in ui]}"
                  f"  u_dep = {[round(x, 6) for x in state['u_dependent']]}")
            print(f"    u' = {[round(x, 6) for x in state['u_dot']]}  E = {state['energy']:.6f}"
                  f"  (dE/dt {float(dE):.1e}; {note})")
        result["models"][name] = entry
    OUT.parent.mkdir(parents=True, exist_ok=True)
    OUT.write_text(json.dumps(result, indent=1) + "\n")
    print(f"wrote {OUT.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
