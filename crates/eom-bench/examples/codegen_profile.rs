//! Code generation of one chain, `reps` times after one derivation: an entry point for
//! profilers.
//!
//! ```text
//! cargo build --release -p eom-bench --example codegen_profile
//! perf record -g target/release/examples/codegen_profile 64 3
//! ```

use std::time::Instant;

fn main() {
    let mut args = std::env::args().skip(1);
    let n: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(16);
    let reps: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(3);
    let eq = eom_bench::derive(n, eom_mech::chain::Base::Cart).expect("derives");
    for _ in 0..reps {
        let t = Instant::now();
        let (src, stats) =
            eom_codegen::generate_with_stats(&eq, &eom_bench::options(false)).expect("generates");
        println!(
            "n = {n}: generate {:.3} s, {} bytes, rhs {} operations",
            t.elapsed().as_secs_f64(),
            src.len(),
            stats.rhs_ops.total()
        );
    }
}
