//! Newton–Euler (the paper's section II.A) against Lagrange: the same M and F, the
//! paper's free-body equations (5), (6) and reduced equations (7), (8), and the reaction
//! forces of the joints and contacts.

use eom_mech::{
    Contact, ContactKind, Equations, Joint, Load, LoadKind, PlanarBody, System, compare,
};
use eom_sym::{Exprs, Id, Method, Rational, Symbol};
use eom_tests::relative;

fn newton_path(path: &std::path::Path) -> Equations {
    let system = eom_model::load_file(path).unwrap_or_else(|e| panic!("{e}"));
    eom_mech::newton(&system).unwrap_or_else(|e| panic!("{}: {e}", relative(path)))
}

fn newton(name: &str) -> Equations {
    newton_path(&eom_tests::model_path(name))
}

/// Newton–Euler gives the very M and F of Lagrange, for every model with joints.
#[test]
fn newton_equals_lagrange_for_every_model() {
    for name in [
        "wheel_rod",
        "wheel_rod_motor",
        "wheel_rod_couple",
        "wheel_rod_friction",
        "cart_pole",
        "cart_pole_shapes",
        "double_pendulum",
    ] {
        let n = newton(name);
        let l = eom_tests::derive(name);
        let a = compare(&l, &n);
        assert!(a.equal, "{name}: {a:?}");
        assert_eq!(a.method, Method::Canonical, "{name}");
        // Same text too: the same canonical nodes in two stores.
        let (el, en) = (&l.system.exprs, &n.system.exprs);
        for i in 0..l.dof() {
            assert_eq!(el.to_text(l.forcing[i]), en.to_text(n.forcing[i]), "{name} F[{i}]");
            for j in 0..l.dof() {
                let (x, y) = (l.mass_matrix[i][j], n.mass_matrix[i][j]);
                assert_eq!(el.to_text(x), en.to_text(y), "{name} M[{i}][{j}]");
            }
            assert_eq!(
                el.to_text(l.generalized_forces[i]),
                en.to_text(n.generalized_forces[i]),
                "{name} Q[{i}]"
            );
        }
    }
}

/// Values of the model's parameters, with the given values of other symbols.
fn at<'a>(eq: &'a Equations, values: &'a [(&'a str, f64)]) -> impl Fn(Symbol) -> Option<f64> + 'a {
    move |s| {
        let ex = &eq.system.exprs;
        eq.system.parameter_value(s).or_else(|| {
            let name = ex.symbol_name(s);
            let order = match ex.symbol_kind(s) {
                eom_sym::SymbolKind::Derivative { order, .. } => order,
                _ => 0,
            };
            let key = match order {
                0 => name.to_string(),
                1 => format!("dot({name})"),
                _ => format!("ddot({name})"),
            };
            values.iter().find(|(n, _)| *n == key).map(|p| p.1)
        })
    }
}

/// At rest upright with T = 0, the ground carries the whole weight and no friction is
/// needed: F_N = (m_w + m_r) g, F_T = 0; the axle carries the rod's weight.
#[test]
fn at_rest_upright_the_ground_carries_the_weight() {
    for name in ["wheel_rod", "wheel_rod_motor"] {
        let mut eq = newton(name);
        let rest = [("x", 0.3), ("phi", 0.0), ("dot(x)", 0.0), ("dot(phi)", 0.0), ("T", 0.0)];
        let value = |eq: &Equations, r: &str| eq.reaction(r).unwrap().value.unwrap();
        let (f_n, f_t, f_x, f_y) =
            (value(&eq, "F_N"), value(&eq, "F_T"), value(&eq, "F_x"), value(&eq, "F_y"));
        {
            let ex = &eq.system.exprs;
            let lookup = at(&eq, &rest);
            let weight = (5.0 + 2.0) * 9.81;
            assert!((ex.eval(f_n, &lookup).unwrap() - weight).abs() < 1e-12, "{name}");
            assert!(ex.eval(f_t, &lookup).unwrap().abs() < 1e-12, "{name}");
            assert!(ex.eval(f_x, &lookup).unwrap().abs() < 1e-12, "{name}");
            assert!((ex.eval(f_y, &lookup).unwrap() - 2.0 * 9.81).abs() < 1e-12, "{name}");
        }

        // And symbolically: D F_N = D (m_w + m_r) g at rest, as a canonical identity.
        let nt = eq.newton_terms().cloned().unwrap();
        let numerator = eq.reaction("F_N").unwrap().numerator.unwrap();
        let tn = eq.reaction("F_T").unwrap().numerator.unwrap();
        let ex = &mut eq.system.exprs;
        let zero = ex.zero();
        let mut rest_map = std::collections::HashMap::new();
        for (what, value) in [("phi", zero), ("T", zero)] {
            rest_map.insert(ex.parse(what).unwrap(), value);
        }
        rest_map.insert(ex.parse("dot(phi)").unwrap(), zero);
        let n_rest = ex.subs(numerator, &rest_map);
        let d_rest = ex.subs(nt.determinant.unwrap(), &rest_map);
        let w = ex.parse("(m_w + m_r)*g").unwrap();
        let want = ex.mul2(d_rest, w);
        let v = ex.equivalent(n_rest, want);
        assert!(v.equal && v.method == Method::Canonical, "{name}: {}", ex.to_text(n_rest));
        let t_rest = ex.subs(tn, &rest_map);
        assert_eq!(ex.canonical(t_rest), zero, "{name}: F_T at rest");
    }
}

/// The free-body equations of wheel_rod are the paper's (5) and (6), the reactions are
/// substituted in its order, and the equations left are (7) and (8), rod first.
#[test]
fn wheel_rod_free_bodies_are_eq_5_to_8() {
    let mut eq = newton("wheel_rod");
    let nt = eq.newton_terms().cloned().unwrap();
    let names: Vec<String> = eq.reactions().iter().map(|r| r.name.clone()).collect();
    let ex = &mut eq.system.exprs;
    // ψ̈ = −ẍ/r (eq. 2), ẍ_r and ÿ_r from eq. (1).
    let eq5_6 = [
        ("m_w*ddot(x)", "F_T + F_x"),
        ("0", "F_N - F_y - m_w*g"),
        ("-Theta_w*ddot(x)/r", "F_T*r + T"),
        ("m_r*(ddot(x) - l*ddot(phi)*cos(phi) + l*dot(phi)^2*sin(phi))", "-F_x"),
        ("m_r*(-l*ddot(phi)*sin(phi) - l*dot(phi)^2*cos(phi))", "F_y - m_r*g"),
        ("Theta_r*ddot(phi)", "-F_x*l*cos(phi) + F_y*l*sin(phi)"),
    ];
    assert_eq!(nt.equations.len(), 6);
    for (k, (lhs, rhs)) in eq5_6.iter().enumerate() {
        let (l, r) = (ex.parse_declaring(lhs).unwrap(), ex.parse_declaring(rhs).unwrap());
        for (got, want, side) in [(nt.equations[k].lhs, l, lhs), (nt.equations[k].rhs, r, rhs)] {
            let v = ex.equivalent(got, want);
            assert!(
                v.equal && v.method == Method::Canonical,
                "(N{}) {side}: {}",
                k + 1,
                ex.to_text(got)
            );
        }
    }
    // F_x from (6)₁, F_y from (6)₂, F_T from (5)₁, F_N from (5)₂.
    let order: Vec<(&str, usize)> =
        nt.substitutions.iter().map(|s| (names[s.reaction].as_str(), s.equation)).collect();
    assert_eq!(order, [("F_x", 3), ("F_y", 4), ("F_T", 0), ("F_N", 1)]);
    // (7) from the rod's moment, then (8) from the wheel's.
    assert_eq!(nt.reduced.iter().map(|r| r.equation).collect::<Vec<_>>(), [5, 2]);
    let eq7 = ex.parse("m_r*l*ddot(x)*cos(phi) - m_r*l^2*ddot(phi) + m_r*g*l*sin(phi)").unwrap();
    let v = ex.equivalent(nt.reduced[0].rhs, eq7);
    assert!(v.equal && v.method == Method::Canonical, "(7): {}", ex.to_text(nt.reduced[0].rhs));
    // (8) as the paper writes it: Θ_w/r ẍ = m_r r l (φ̈ cos φ − φ̇² sin φ) − (m_w + m_r) r ẍ − T,
    // our wheel's moment equation times −1.
    let lhs8 = ex.parse("Theta_w/r*ddot(x)").unwrap();
    let rhs8 = ex
        .parse("m_r*r*l*(ddot(phi)*cos(phi) - dot(phi)^2*sin(phi)) - (m_w + m_r)*r*ddot(x) - T")
        .unwrap();
    let e = &nt.equations[nt.reduced[1].equation];
    let ours = ex.sub(e.lhs, nt.reduced[1].rhs);
    let paper = ex.sub(lhs8, rhs8);
    let paper = ex.neg(paper);
    let v = ex.equivalent(ours, paper);
    assert!(v.equal && v.method == Method::Canonical, "(8): {}", ex.to_text(ours));
}

/// Numerically, at random states: the equations left after elimination give the same q̈
/// as M q̈ = F, and the reactions in q, q̇, u are the reactions in q̈ at that q̈.
#[test]
fn reduced_equations_and_reactions_agree_with_m_and_f() {
    for name in
        ["wheel_rod", "wheel_rod_motor", "wheel_rod_friction", "cart_pole", "double_pendulum"]
    {
        let eq = newton(name);
        let nt = eq.newton_terms().unwrap();
        let ex = &eq.system.exprs;
        let n = eq.dof();
        let mut seed = 0x9e37_79b9_u64;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            -1.0 + 2.0 * (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..5 {
            let mut vals: Vec<(Symbol, f64)> = Vec::new();
            for (i, c) in eq.system.coordinates.iter().enumerate() {
                vals.push((c.symbol, next()));
                vals.push((eq.state.speeds[i], next()));
            }
            for u in &eq.system.inputs {
                vals.push((u.symbol, next()));
            }
            let base = |s: Symbol| {
                vals.iter().find(|p| p.0 == s).map(|p| p.1).or_else(|| eq.system.parameter_value(s))
            };
            // q̈ from M q̈ = F.
            let m: Vec<Vec<f64>> =
                eq.mass_matrix.iter().map(|r| ex.eval_many(r, &base).unwrap()).collect();
            let f = ex.eval_many(&eq.forcing, &base).unwrap();
            let qdd = solve(m, f);
            let full = |s: Symbol| {
                eq.state
                    .speed_rates
                    .iter()
                    .position(|&a| a == s)
                    .map(|j| qdd[j])
                    .or_else(|| base(s))
            };
            // Each equation left holds at that q̈.
            for r in &nt.reduced {
                let e = &nt.equations[r.equation];
                let (l, rr) = (ex.eval(e.lhs, &full).unwrap(), ex.eval(r.rhs, &full).unwrap());
                assert!((l - rr).abs() < 1e-9 * (1.0 + l.abs()), "{name}: (N{})", r.equation + 1);
            }
            assert_eq!(nt.reduced.len(), n);
            for r in eq.reactions() {
                let a = ex.eval(r.in_accelerations, &full).unwrap();
                let b = ex.eval(r.value.unwrap(), &base).unwrap();
                assert!((a - b).abs() < 1e-9 * (1.0 + a.abs()), "{name}: {} {a} vs {b}", r.name);
            }
        }
    }
}

/// Gaussian elimination with partial pivoting, for the small checks here.
fn solve(mut a: Vec<Vec<f64>>, mut b: Vec<f64>) -> Vec<f64> {
    let n = b.len();
    for c in 0..n {
        let p = (c..n).max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs())).unwrap();
        a.swap(c, p);
        b.swap(c, p);
        for r in c + 1..n {
            let k = a[r][c] / a[c][c];
            let pivot = a[c].clone();
            for (x, p) in a[r].iter_mut().zip(&pivot).skip(c) {
                *x -= k * p;
            }
            b[r] -= k * b[c];
        }
    }
    let mut x = vec![0.0; n];
    for r in (0..n).rev() {
        let s: f64 = (r + 1..n).map(|j| a[r][j] * x[j]).sum();
        x[r] = (b[r] - s) / a[r][r];
    }
    x
}

/// An n-link pendulum of uniform rods on a cart on a frictionless track, built with the
/// System API: every link pivoted on the one below, the first on the cart.
fn pendulum_on_cart(links: usize, break_joint: Option<usize>) -> System {
    let mut sys = System::new(&format!("cart_{links}_links"), "n-link pendulum on a cart");
    let m_c = sys.add_parameter("m_c", 1.0, "kg", "cart").unwrap();
    let g = sys.add_parameter("g", 9.81, "m/s^2", "gravity").unwrap();
    let x = sys.add_coordinate("x", "m", "cart position").unwrap();
    let force = sys.add_input("F", "N", "force on the cart").unwrap();
    let zero = sys.exprs.zero();
    let down = sys.exprs.neg(g);
    sys.set_gravity([zero, down]);
    sys.add_planar_body(PlanarBody {
        name: "cart".into(),
        mass: m_c,
        inertia: None,
        position: [x, zero],
        angle: None,
        description: String::new(),
    })
    .unwrap();
    sys.add_load(Load {
        name: "drive".into(),
        description: String::new(),
        kind: LoadKind::Force {
            force: [force, zero, zero],
            frame: None,
            point: [x, zero, zero],
            on: Some("cart".into()),
        },
    });
    sys.add_contact(Contact::new("track", ContactKind::Sliding, "cart", [x, zero, zero])).unwrap();
    let mut pivot = [x, zero];
    let mut below: Option<String> = Some("cart".into());
    for k in 1..=links {
        let m = sys.add_parameter(&format!("m_{k}"), 0.5, "kg", "").unwrap();
        let l = sys.add_parameter(&format!("l_{k}"), 0.7, "m", "").unwrap();
        let th = sys.add_coordinate(&format!("theta_{k}"), "rad", "").unwrap();
        let ex: &mut Exprs = &mut sys.exprs;
        let (s, c) = (ex.sin(th), ex.cos(th));
        let dir = [ex.neg(s), c];
        let half = ex.num(Rational::frac(1, 2).unwrap());
        let twelfth = ex.num(Rational::frac(1, 12).unwrap());
        let along = |ex: &mut Exprs, f: Id| -> [Id; 2] {
            let a = ex.mul(&[f, l, dir[0]]);
            let b = ex.mul(&[f, l, dir[1]]);
            [ex.add2(pivot[0], a), ex.add2(pivot[1], b)]
        };
        let centre = along(ex, half);
        let one = ex.one();
        let end = along(ex, one);
        let inertia = ex.mul(&[twelfth, m, l, l]);
        let name = format!("link_{k}");
        sys.add_planar_body(PlanarBody {
            name: name.clone(),
            mass: m,
            inertia: Some(inertia),
            position: centre,
            angle: Some(th),
            description: String::new(),
        })
        .unwrap();
        // A broken joint sits at the link's centre instead of its lower end.
        let at = if break_joint == Some(k) { centre } else { pivot };
        let at = [at[0], at[1], zero];
        sys.add_joint(Joint::revolute(&format!("pin_{k}"), below.as_deref(), Some(&name), at))
            .unwrap();
        below = Some(name);
        pivot = end;
    }
    sys
}

/// Newton–Euler equals Lagrange for a pendulum of 1 to 4 links on a cart, by canonical
/// form; reactions in q, q̇, u up to 3 coordinates, in q̈ above.
#[test]
fn n_link_pendulum_on_a_cart_newton_equals_lagrange() {
    for links in 1..=4 {
        let sys = pendulum_on_cart(links, None);
        let t = std::time::Instant::now();
        let l = eom_mech::lagrange(&sys).unwrap();
        let tl = t.elapsed();
        let t = std::time::Instant::now();
        let n = eom_mech::newton(&sys).unwrap_or_else(|e| panic!("{links} links: {e}"));
        let tn = t.elapsed();
        let a = compare(&l, &n);
        assert!(a.equal, "{links} links: {a:?}");
        assert_eq!(a.method, Method::Canonical, "{links} links");
        assert_eq!(n.reactions().len(), 2 * links + 1);
        let cramer = links < eom_mech::CRAMER_MAX; // links + 1 coordinates
        assert!(n.reactions().iter().all(|r| r.value.is_some() == cramer), "{links} links");
        eprintln!("{links} links: lagrange {tl:?}, newton {tn:?}");
    }
}

/// A joint that contradicts the kinematics is refused, naming the joint.
#[test]
fn a_joint_off_the_kinematics_is_named() {
    let sys = pendulum_on_cart(3, Some(2));
    let e = eom_mech::newton(&sys).unwrap_err();
    assert!(
        matches!(&e, eom_mech::MechError::JointInconsistent { joint, .. } if joint == "pin_2"),
        "{e}"
    );
    assert!(e.to_string().starts_with("joint `pin_2` contradicts the kinematics"), "{e}");
    let problems = eom_mech::check_constraints(&sys);
    assert_eq!(problems.len(), 1);
    assert_eq!(problems[0].0, eom_mech::Constraint::Joint(1));
    // Lagrange does not look at joints.
    assert!(eom_mech::lagrange(&sys).is_ok());
}

/// A model without its contact has too few unknowns; the error says how many are missing.
#[test]
fn a_missing_contact_is_counted() {
    let mut system = eom_model::load_file(&eom_tests::model_path("wheel_rod")).unwrap();
    system.contacts.clear();
    let e = eom_mech::newton(&system).unwrap_err().to_string();
    assert!(e.contains("6 equations") && e.contains("2 reaction components are missing"), "{e}");
}

/// The reactions and friction ratios in JSON parse back to the very same node (models with
/// velocity constraints are refused by Newton–Euler, saying why).
#[test]
fn json_reactions_parse_back() {
    insta::glob!("../../models", "*.toml", |path| {
        let system = eom_model::load_file(path).unwrap_or_else(|e| panic!("{e}"));
        if system.has_constraints() {
            let e = eom_mech::newton(&system).unwrap_err().to_string();
            assert!(e.contains("does not yet take velocity or configuration constraints"), "{e}");
            return;
        }
        let eq = newton_path(path);
        let json = eom_report::json(&eq);
        assert_eq!(json["method"], "newton");
        let mut ex = eq.system.exprs.clone();
        for r in eq.reactions() {
            let text = json["reactions"][&r.name].as_str().expect("an expression string");
            let value = r.value.unwrap_or(r.in_accelerations);
            assert_eq!(ex.parse(text).unwrap(), value, "{}: {text}", r.name);
        }
        for f in &eq.newton_terms().unwrap().friction {
            let text = json["friction"][&f.contact].as_str().expect("an expression string");
            assert_eq!(ex.parse(text).unwrap(), f.ratio, "{text}");
        }
    });
}

/// The Newton–Euler report of every model with joints.
#[test]
fn newton_markdown_of_every_model_with_joints() {
    insta::glob!("../../models", "*.toml", |path| {
        let system = eom_model::load_file(path).unwrap_or_else(|e| panic!("{e}"));
        if system.joints.is_empty() {
            return;
        }
        insta::assert_snapshot!(eom_report::markdown(&newton_path(path)));
    });
}
