//! The chains of `eom model chain`: the model file and the system built in code give the
//! same equations, and the generated code, compiled, computes what the tape computes.

use eom_bench::compiled;
use eom_mech::chain::{Angles, Base, Link, chain, chain_in};
use eom_sim::Dynamics;

const BASES: [Base; 2] = [Base::Cart, Base::Wheel];
const ANGLES: [Angles; 2] = [Angles::Absolute, Angles::Relative];

fn texts(eq: &eom_mech::Equations) -> Vec<String> {
    let ex = &eq.system.exprs;
    let mut out: Vec<String> = eq.mass_matrix.iter().flatten().map(|&m| ex.to_text(m)).collect();
    out.extend(eq.forcing.iter().map(|&f| ex.to_text(f)));
    out.push(ex.to_text(eq.kinetic_energy));
    out.push(ex.to_text(eq.potential_energy));
    out
}

#[test]
fn the_model_file_and_the_system_in_code_agree() {
    for base in BASES {
        for angles in ANGLES {
            for links in 1..=4 {
                let sys = chain_in(base, angles, &vec![Link::default(); links]).unwrap();
                let from_code = eom_mech::lagrange(&sys).unwrap();
                let text = eom_model::chain_file_in(links, base, angles).unwrap();
                let sys =
                    eom_model::load_str(&text, "chain.toml").unwrap_or_else(|e| panic!("{e}"));
                let from_file = eom_mech::lagrange(&sys).unwrap();
                assert_eq!(
                    texts(&from_code),
                    texts(&from_file),
                    "{links} links on a {base:?}, {angles:?}"
                );
                assert_eq!(from_file.dof(), links + 1);
            }
        }
    }
}

#[test]
fn a_wheel_chain_has_the_rolling_wheel_of_wheel_rod() {
    // One link on a wheel is the paper's wheel–rod with a uniform rod: the wheel's terms
    // in M[x][x] and F[x] are those of models/wheel_rod.toml.
    let eq = eom_mech::lagrange(&chain(1, Base::Wheel).unwrap()).unwrap();
    let ex = &eq.system.exprs;
    assert_eq!(ex.to_text(eq.mass_matrix[0][0]), "Theta_w/r^2 + m_1 + m_w");
    assert_eq!(ex.to_text(eq.forcing[0]), "-T/r - l_1*m_1*sin(theta_1)*dot(theta_1)^2/2");
}

#[test]
fn compiled_generated_code_computes_what_the_tape_computes() {
    for base in BASES {
        for angles in ANGLES {
            for links in compiled::LINKS {
                let eq = eom_bench::derive_in(links, base, angles).unwrap();
                let tape = eom_tape::TapeModel::new(&eq).unwrap();
                for k in 0..4 {
                    let x: Vec<f64> = eom_bench::sample_state(links)
                        .iter()
                        .map(|v| v * (1.0 + 3.0 * k as f64))
                        .collect();
                    let u = [0.3 - 0.2 * k as f64];
                    let mut expected = vec![0.0; x.len()];
                    tape.rhs(0.0, &x, &u, &mut expected);
                    let got = compiled::rhs(links, base, angles, &x, &u).expect("compiled in");
                    for (i, (a, b)) in got.iter().zip(&expected).enumerate() {
                        let scale = 1.0 + b.abs();
                        assert!(
                            (a - b).abs() <= 1e-9 * scale,
                            "{links} {base:?} {angles:?} x'[{i}]: {a} vs {b}"
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn the_jacobians_of_a_factored_model_match_finite_differences() {
    let model = compiled::cart_chain_4_jacobians::CartChain4Jacobians::<f64>::default();
    let mut x = [0.0; 10];
    x.copy_from_slice(&eom_bench::sample_state(4).iter().map(|v| 4.0 * v).collect::<Vec<_>>());
    let u = [0.7];
    let ja = model.state_jacobian(&x, &u);
    let jb = model.input_jacobian(&x, &u);
    let h = 1e-6;
    for k in 0..10 {
        let (mut xp, mut xm) = (x, x);
        xp[k] += h;
        xm[k] -= h;
        let (fp, fm) = (model.rhs(&xp, &u), model.rhs(&xm, &u));
        for i in 0..10 {
            let fd = (fp[i] - fm[i]) / (2.0 * h);
            assert!(
                (ja[i][k] - fd).abs() <= 1e-5 * (1.0 + fd.abs()),
                "A[{i}][{k}]: {} vs {fd}",
                ja[i][k]
            );
        }
    }
    let (fp, fm) = (model.rhs(&x, &[u[0] + h]), model.rhs(&x, &[u[0] - h]));
    for i in 0..10 {
        let fd = (fp[i] - fm[i]) / (2.0 * h);
        assert!((jb[i][0] - fd).abs() <= 1e-5 * (1.0 + fd.abs()), "B[{i}]: {} vs {fd}", jb[i][0]);
    }
}

#[test]
fn longer_chains_derive_and_pass_the_checks() {
    for base in BASES {
        let eq = eom_bench::derive(16, base).unwrap();
        assert_eq!(eq.dof(), 17);
        let (source, stats) =
            eom_codegen::generate_with_stats(&eq, &eom_bench::options(true)).unwrap();
        assert!(source.contains("pub fn rhs"));
        assert!(stats.rhs_ops.total() < 5_000, "{:?}", stats.rhs_ops);
    }
}
