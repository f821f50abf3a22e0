//! What the canonical second pass of `eom_mech::lagrange` costs against the working form,
//! on cart chains of 2–8 links in both conventions, next to the estimate that decides it
//! (`Exprs::expanded_size` of the working form's M and F, against `CANONICAL_MAX_TERMS`)
//! and the size of the canonical result: the measurement behind that bound.
//! `cargo run --release -p eom-bench --example canonical_cost`
use eom_mech::Form;
use eom_mech::chain::{Angles, Base};
use std::time::Instant;
fn main() {
    for n in [2usize, 3, 4, 5, 6, 8] {
        for angles in [Angles::Absolute, Angles::Relative] {
            let text = eom_model::chain_file_in(n, Base::Cart, angles).unwrap();
            let sys = eom_model::load_str(&text, "c.toml").unwrap();
            let time = |f: Option<Form>| {
                let mut best = f64::MAX;
                for _ in 0..5 {
                    let t = Instant::now();
                    let _ = eom_mech::lagrange_in(&sys, f).unwrap();
                    best = best.min(t.elapsed().as_secs_f64());
                }
                best
            };
            let w = eom_mech::lagrange_in(&sys, Some(Form::Working)).unwrap();
            let mut roots: Vec<_> = w.mass_matrix.iter().flatten().copied().collect();
            roots.extend(&w.forcing);
            let est = w.system.exprs.expanded_size(&roots);
            let c = eom_mech::lagrange_in(&sys, Some(Form::Canonical)).unwrap();
            let mut croots: Vec<_> = c.mass_matrix.iter().flatten().copied().collect();
            croots.extend(&c.forcing);
            let csize = c.system.exprs.expanded_size(&croots);
            println!(
                "{n} {angles:?}: working {:.2} ms, canonical {:.2} ms, estimate {est}, canonical terms {csize}",
                time(Some(Form::Working)) * 1e3,
                time(Some(Form::Canonical)) * 1e3
            );
        }
    }
}
