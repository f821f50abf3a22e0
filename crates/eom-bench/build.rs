//! Generates the Rust dynamics of the chains that `eom_bench::compiled` times and tests:
//! the same code `eom codegen` writes, compiled into this crate (without the Jacobians,
//! which `rhs` does not use), and a table of them that takes parameter values at run time.
//!
//! Chains of 1, 2, 4 and 8 uniform rods on either base always, in absolute and in
//! relative angles; 16, 32 and 64 (absolute angles) only in optimized builds (`cargo
//! bench`, `cargo xtask bench`), where their time is measured (in a debug build for the
//! tests they would only lengthen the build); and two chains whose links have inertias of
//! their own, for the property tests.

use std::fmt::Write;

use eom_mech::chain::{Angles, Base, Link, chain_in};

/// Chain sizes compiled in every build.
const LINKS: [usize; 4] = [1, 2, 4, 8];
/// Chain sizes compiled in optimized builds only.
const LINKS_OPTIMIZED: [usize; 3] = [16, 32, 64];

fn main() {
    let out = std::env::var("OUT_DIR").expect("OUT_DIR is set for build scripts");
    let optimized = std::env::var("PROFILE").is_ok_and(|p| p == "release");
    let opts = eom_codegen::Options { jacobians: false, ..eom_codegen::Options::default() };
    let mut chains: Vec<(Base, Angles, Vec<Link>)> = Vec::new();
    for base in [Base::Cart, Base::Wheel] {
        let sizes = LINKS.iter().chain(if optimized { &LINKS_OPTIMIZED[..] } else { &[] });
        for &links in sizes {
            chains.push((base, Angles::Absolute, vec![Link::default(); links]));
        }
        for links in LINKS {
            chains.push((base, Angles::Relative, vec![Link::default(); links]));
        }
    }
    let own = Link { inertia: Some(0.01), ..Link::default() };
    chains.push((Base::Cart, Angles::Absolute, vec![own; 3]));
    chains.push((Base::Wheel, Angles::Absolute, vec![own; 2]));
    chains.push((Base::Cart, Angles::Relative, vec![own; 3]));

    let mut text = String::new();
    let mut table = String::new();
    for (base, angles, links) in &chains {
        let own_inertias = links.iter().any(|l| l.inertia.is_some());
        let mut sys = chain_in(*base, *angles, links).expect("a chain");
        if own_inertias {
            sys.name = format!("{}_own_inertias", sys.name);
        }
        let eq = eom_mech::lagrange(&sys).expect("a chain derives");
        text.push_str(&eom_codegen::generate(&eq, &opts).expect("a chain generates"));
        let module = sys.name.clone();
        let ty = eom_codegen::camel_case(&module);
        let names: Vec<&str> = sys.parameters.iter().map(|p| p.quantity.name.as_str()).collect();
        let fields: String =
            names.iter().enumerate().map(|(k, name)| format!("{name}: p[{k}], ")).collect();
        let _ = writeln!(
            text,
            "mod {module}_table {{
    use super::{module}::{{{ty}, Params, NX, NU}};
    fn model(p: &[f64]) -> Option<{ty}<f64>> {{
        let p: &[f64; {np}] = p.try_into().ok()?;
        Some({ty}::new(Params {{ {fields} }}))
    }}
    pub fn rhs(p: &[f64], x: &[f64], u: &[f64]) -> Option<Vec<f64>> {{
        Some(model(p)?.rhs(x.try_into().ok()?, u.try_into().ok()?).to_vec())
    }}
    pub fn energy(p: &[f64], x: &[f64]) -> Option<f64> {{
        Some(model(p)?.energy(x.try_into().ok()?))
    }}
    pub fn call() -> Box<dyn FnMut()> {{
        let m = {ty}::<f64>::default();
        let mut x = [0.0; NX];
        x.copy_from_slice(&crate::sample_state(NX / 2 - 1));
        let u = [0.1; NU];
        Box::new(move || {{
            std::hint::black_box(m.rhs(std::hint::black_box(&x), &u));
        }})
    }}
}}",
            np = names.len(),
        );
        let _ = writeln!(
            table,
            "    Compiled {{ links: {links}, base: Base::{base:?}, angles: Angles::{angles:?}, own_inertias: {own_inertias}, parameters: &{names:?}, rhs: {module}_table::rhs, energy: {module}_table::energy, call: {module}_table::call }},",
            links = links.len(),
        );
    }
    // One chain with its Jacobians too, to test them (the rows of a chain of more than
    // three coordinates are factored, and so differentiated as factored).
    let mut sys = eom_mech::chain::chain(4, Base::Cart).expect("a chain");
    sys.name = "cart_chain_4_jacobians".into();
    let eq = eom_mech::lagrange(&sys).expect("a chain derives");
    let with = eom_codegen::Options::default();
    text.push_str(&eom_codegen::generate(&eq, &with).expect("a chain generates"));
    let _ = writeln!(
        text,
        "/// Every chain compiled into this build.\npub const COMPILED: &[Compiled] = &[\n{table}];"
    );
    std::fs::write(format!("{out}/chains.rs"), text).expect("writing OUT_DIR/chains.rs");
    println!("cargo:rerun-if-changed=build.rs");
}
