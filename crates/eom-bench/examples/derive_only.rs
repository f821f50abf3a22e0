//! `eom_mech::lagrange` on one chain, `reps` times: an entry point for profilers.
//!
//! ```text
//! cargo build --release -p eom-bench --example derive_only
//! perf record -g target/release/examples/derive_only 64
//! ```

use std::time::Instant;

fn main() {
    let mut args = std::env::args().skip(1);
    let n: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(16);
    let reps: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(1);
    let sys = eom_mech::chain::chain(n, eom_mech::chain::Base::Cart).expect("a chain");
    for _ in 0..reps {
        let t = Instant::now();
        let eq = eom_mech::lagrange(&sys).expect("derives");
        println!(
            "n = {n}: lagrange {:.3} s, {} nodes in the store",
            t.elapsed().as_secs_f64(),
            eq.system.exprs.len()
        );
    }
}
