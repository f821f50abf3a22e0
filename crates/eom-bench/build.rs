//! Generates the Rust dynamics of the chains that `eom_bench::compiled` times: the same
//! code `eom codegen` writes, compiled into the benchmark (without the Jacobians, which
//! `rhs` does not use).

use std::fmt::Write;

use eom_mech::chain::{Base, chain, name};

/// Keep in step with `compiled::LINKS`.
const LINKS: [usize; 4] = [1, 2, 4, 8];

fn main() {
    let out = std::env::var("OUT_DIR").expect("OUT_DIR is set for build scripts");
    let opts = eom_codegen::Options { jacobians: false, ..eom_codegen::Options::default() };
    let mut text = String::new();
    let mut arms = String::new();
    let mut eval_arms = String::new();
    let mut call_arms = String::new();
    for base in [Base::Cart, Base::Wheel] {
        for links in LINKS {
            let sys = chain(links, base).expect("a chain");
            let eq = eom_mech::lagrange(&sys).expect("a chain derives");
            text.push_str(&eom_codegen::generate(&eq, &opts).expect("a chain generates"));
            let module = name(links, base);
            let ty = eom_codegen::camel_case(&module);
            let _ = writeln!(
                arms,
                "({links}, Base::{base:?}) => {{ let m = {module}::{ty}::<f64>::default(); Some(time_generated({links}, move |x, u| m.rhs(x, u))) }}"
            );
            let _ = writeln!(
                call_arms,
                "({links}, Base::{base:?}) => {{ let m = {module}::{ty}::<f64>::default(); let mut x = [0.0; {module}::NX]; x.copy_from_slice(&crate::sample_state({links})); let u = [0.1; {module}::NU]; Some(Box::new(move || {{ std::hint::black_box(m.rhs(std::hint::black_box(&x), &u)); }})) }}"
            );
            let _ = writeln!(
                eval_arms,
                "({links}, Base::{base:?}) => Some({module}::{ty}::<f64>::default().rhs(x.try_into().ok()?, u.try_into().ok()?).to_vec()),"
            );
        }
    }
    // One chain with its Jacobians too, to test them (the rows of a chain of more than
    // three coordinates are factored, and so differentiated as factored).
    let mut sys = chain(4, Base::Cart).expect("a chain");
    sys.name = "cart_chain_4_jacobians".into();
    let eq = eom_mech::lagrange(&sys).expect("a chain derives");
    let with = eom_codegen::Options::default();
    text.push_str(&eom_codegen::generate(&eq, &with).expect("a chain generates"));
    let _ = writeln!(
        text,
        "/// Nanoseconds per `rhs` call of the compiled chain, if it is compiled in.\npub fn rhs_ns(links: usize, base: Base) -> Option<f64> {{\n    match (links, base) {{\n{arms}        _ => None,\n    }}\n}}"
    );
    let _ = writeln!(
        text,
        "/// `rhs` of the compiled chain at `(x, u)`, if it is compiled in (and the lengths fit).\npub fn rhs(links: usize, base: Base, x: &[f64], u: &[f64]) -> Option<Vec<f64>> {{\n    match (links, base) {{\n{eval_arms}        _ => None,\n    }}\n}}"
    );
    let _ = writeln!(
        text,
        "/// One `rhs` call of the compiled chain at [`crate::sample_state`], as a closure to time.\npub fn rhs_call(links: usize, base: Base) -> Option<Box<dyn FnMut()>> {{\n    match (links, base) {{\n{call_arms}        _ => None,\n    }}\n}}"
    );
    std::fs::write(format!("{out}/chains.rs"), text).expect("writing OUT_DIR/chains.rs");
    println!("cargo:rerun-if-changed=build.rs");
}
