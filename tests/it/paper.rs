//! The paper's equations typed by hand, against what eom derives from the model files.

use eom_mech::Equations;
use eom_sym::{Id, Method};

/// The paper's eq. (15): with state z = [φ, x, φ̇, ẋ],
/// M(z₁) z̈ = f(z₁, z₃) − [b, 1]ᵀ T, rows φ first and the x row multiplied by r.
const M_15: [[&str; 2]; 2] =
    [["Theta_r + m_r*l^2", "-m_r*l*cos(phi)"], ["-m_r*r*l*cos(phi)", "Theta_w/r + (m_w + m_r)*r"]];

fn f_15(b: u8) -> [String; 2] {
    [format!("g*m_r*l*sin(phi) - {b}*T"), "-r*dot(phi)^2*m_r*l*sin(phi) - T".to_string()]
}

/// Our equations in the paper's arrangement: rows and columns as [φ, x], x row times r.
fn paper_arrangement(eq: &mut Equations) -> ([[Id; 2]; 2], [Id; 2]) {
    let ex = &mut eq.system.exprs;
    let r = ex.parse("r").unwrap();
    let (x, phi) = (0, 1);
    let m = &eq.mass_matrix;
    let rows = [[m[phi][phi], m[phi][x]], [ex.mul2(r, m[x][phi]), ex.mul2(r, m[x][x])]];
    let f = [eq.forcing[phi], ex.mul2(r, eq.forcing[x])];
    (rows, f)
}

fn check_against_eq_15(model: &str, b: u8) {
    let mut eq = eom_tests::derive(model);
    let (m, f) = paper_arrangement(&mut eq);
    let ex = &mut eq.system.exprs;
    let f15 = f_15(b);
    for i in 0..2 {
        for j in 0..2 {
            let want = ex.parse(M_15[i][j]).unwrap();
            let v = ex.equivalent(m[i][j], want);
            assert!(v.equal, "{model}: M[{i}][{j}] = {} ≠ {}", ex.to_text(m[i][j]), M_15[i][j]);
            assert_eq!(v.method, Method::Canonical);
        }
        let want = ex.parse(&f15[i]).unwrap();
        let v = ex.equivalent(f[i], want);
        assert!(v.equal, "{model}: f[{i}] = {} ≠ {}", ex.to_text(f[i]), f15[i]);
        assert_eq!(v.method, Method::Canonical);
    }
    // A second check that does not rely on the canonical form: values at random points.
    let mut symbols: Vec<_> = ["x", "phi", "m_r", "m_w", "Theta_r", "Theta_w", "l", "r", "g", "T"]
        .iter()
        .map(|n| ex.lookup(n).unwrap())
        .collect();
    for q in [symbols[0], symbols[1]] {
        symbols.push(ex.derivative(q, 1).unwrap());
    }
    let mut state = 0x2545_f491_4f6c_dd1d_u64;
    for _ in 0..200 {
        let values: Vec<f64> = symbols
            .iter()
            .map(|_| {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                0.2 + 2.0 * (state >> 11) as f64 / (1u64 << 53) as f64
            })
            .collect();
        let at = |s| symbols.iter().position(|&t| t == s).map(|k| values[k]);
        for i in 0..2 {
            let want = ex.parse(&f15[i]).unwrap();
            let (a, b) = (ex.eval(f[i], &at).unwrap(), ex.eval(want, &at).unwrap());
            assert!((a - b).abs() <= 1e-12 * (1.0 + b.abs()), "{model}: f[{i}] {a} vs {b}");
            for j in 0..2 {
                let want = ex.parse(M_15[i][j]).unwrap();
                let (a, b) = (ex.eval(m[i][j], &at).unwrap(), ex.eval(want, &at).unwrap());
                assert!(
                    (a - b).abs() <= 1e-12 * (1.0 + b.abs()),
                    "{model}: M[{i}][{j}] {a} vs {b}"
                );
            }
        }
    }
}

/// The torque on the wheel alone gives the paper's corrected model, b = 0.
#[test]
fn wheel_rod_is_the_corrected_model() {
    check_against_eq_15("wheel_rod", 0);
}

/// The motor with its stator on the rod gives the paper's benchmark model, b = 1.
#[test]
fn wheel_rod_motor_is_the_benchmark_model() {
    check_against_eq_15("wheel_rod_motor", 1);
}

/// The force couple of eq. (13) has the generalized forces of eq. (14) and so the same
/// equations as the torque.
#[test]
fn couple_gives_eq_14() {
    let mut eq = eom_tests::derive("wheel_rod_couple");
    let ex = &mut eq.system.exprs;
    let q_x = ex.parse("-T/r").unwrap();
    assert_eq!(eq.loads[0].generalized, vec![q_x, ex.zero()]);
    assert_eq!(eq.loads[0].forces.len(), 2);
    check_against_eq_15("wheel_rod_couple", 0);
}

/// Lagrange's equation (9) for wheel_rod, term by term, is eq. (7) for φ and eq. (8)/r for x.
#[test]
fn lagrange_terms_are_eq_7_and_8() {
    let mut eq = eom_tests::derive("wheel_rod");
    let terms = eq.lagrange_terms().unwrap().to_vec();
    let ex = &mut eq.system.exprs;
    let residual = |ex: &mut eom_sym::Exprs, t: &eom_mech::LagrangeTerms| {
        let lhs = ex.sub(t.ddt_dk_dqd, t.dk_dq);
        let lhs = ex.add2(lhs, t.dpi_dq);
        ex.sub(lhs, t.generalized_force)
    };
    let eq7 = ex
        .parse(
            "Theta_r*ddot(phi) - (m_r*l*ddot(x)*cos(phi) - m_r*l^2*ddot(phi) + m_r*g*l*sin(phi))",
        )
        .unwrap();
    let eq8 = ex
        .parse(
            "(Theta_w/r*ddot(x) - (m_r*r*l*(ddot(phi)*cos(phi) - dot(phi)^2*sin(phi)) \
             - (m_w + m_r)*r*ddot(x) - T))/r",
        )
        .unwrap();
    let r_phi = residual(ex, &terms[1]);
    let r_x = residual(ex, &terms[0]);
    for (got, want, name) in [(r_phi, eq7, "(7)"), (r_x, eq8, "(8)")] {
        let v = ex.equivalent(got, want);
        assert!(v.equal && v.method == Method::Canonical, "eq. {name}: {}", ex.to_text(got));
    }
}

/// The two torque models differ in exactly one place: the φ row gets −T (the reaction).
#[test]
fn the_models_differ_only_by_the_reaction_torque() {
    let a = eom_tests::derive("wheel_rod");
    let mut b = eom_tests::derive("wheel_rod_motor");
    let ex = &mut b.system.exprs;
    let want = ex.parse("-T").unwrap();
    assert_eq!(b.generalized_forces[1], want);
    assert!(a.system.exprs.is_zero(a.generalized_forces[1]));
    assert_eq!(
        a.system.exprs.to_text(a.mass_matrix[0][1]),
        b.system.exprs.to_text(b.mass_matrix[0][1])
    );
}

/// Eq. (4), the benchmark model's form `M q̈ = f − [b, 1]ᵀ T`: the torque's column of
/// the input matrix `B = ∂F/∂T`, in the paper's arrangement (rows φ, x·r), is `−[b, 1]ᵀ`,
/// derived from the loads each model declares: b = 0 for the torque on the wheel alone
/// (and for its force couple), b = 1 for the motor whose stator is the rod.
#[test]
fn input_matrix_is_eq_4_column() {
    for (model, b) in [("wheel_rod", 0), ("wheel_rod_couple", 0), ("wheel_rod_motor", 1)] {
        let mut eq = eom_tests::derive(model);
        let column = eq.input_matrix.clone().expect("F is affine in T");
        let ex = &mut eq.system.exprs;
        let r = ex.parse("r").unwrap();
        let (x, phi) = (0, 1);
        let rx = ex.mul2(r, column[x][0]);
        let paper = [column[phi][0], ex.canonical(rx)];
        let want = [ex.int(-b), ex.int(-1)];
        assert_eq!(paper, want, "{model}: [{}, {}]", ex.to_text(paper[0]), ex.to_text(paper[1]));
    }
}
