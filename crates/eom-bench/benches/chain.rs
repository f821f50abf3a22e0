//! The scale benchmark under criterion: n-link chains on a cart, n = 1, 2, 4, …, 64 in
//! absolute angles (group `chain_cart`), and n = 8, 32, 64 in relative joint angles (group
//! `chain_cart_relative`, the same chains as `eom model chain --angles relative` writes).
//!
//! - `derive`: the model file (as `eom model chain` prints it) → `Equations` (loading and
//!   the Lagrange derivation);
//! - `codegen`: `Equations` → the Rust module, without the Jacobians;
//! - `tape_rhs`: one `rhs` call through the compiled tape (eom-tape);
//! - `compiled_rhs`: one `rhs` call of the generated code compiled into this crate
//!   (the chains of `build.rs`: absolute angles up to 64 links, relative up to 8).
//!
//! `cargo xtask bench` prints the same stages as a table, each size in its own process
//! (for its peak memory), and the operation counts.

use std::hint::black_box;
use std::time::Duration;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use eom_bench::{Angles, SIZES, compiled, derive_in, model_file_in, options, sample_state};
use eom_mech::chain::Base;
use eom_sim::Dynamics;

/// The chain sizes of the relative-angle group.
const RELATIVE_SIZES: [usize; 3] = [8, 32, 64];

fn group(c: &mut Criterion, name: &str, angles: Angles, sizes: &[usize]) {
    let mut group = c.benchmark_group(name);
    group.sample_size(10);
    group.warm_up_time(Duration::from_millis(500));
    for &n in sizes {
        let text = model_file_in(n, Base::Cart, angles).expect("a chain");
        group.measurement_time(Duration::from_secs(if n >= 32 { 20 } else { 3 }));
        group.bench_with_input(BenchmarkId::new("derive", n), &text, |b, text| {
            b.iter(|| {
                let sys = eom_model::load_str(black_box(text), "chain.toml").expect("loads");
                black_box(eom_mech::lagrange(&sys).expect("derives"))
            })
        });
        let eq = derive_in(n, Base::Cart, angles).expect("derives");
        group.bench_with_input(BenchmarkId::new("codegen", n), &eq, |b, eq| {
            b.iter(|| {
                black_box(eom_codegen::generate_with_stats(eq, &options(false)).expect("generates"))
            })
        });
        let tape = eom_tape::TapeModel::new(&eq).expect("compiles");
        let x = sample_state(n);
        let u = [0.1];
        let mut dx = vec![0.0; x.len()];
        group.measurement_time(Duration::from_secs(2));
        group.bench_with_input(BenchmarkId::new("tape_rhs", n), &n, |b, _| {
            b.iter(|| {
                tape.rhs(0.0, black_box(&x), &u, &mut dx);
                black_box(&dx);
            })
        });
        if let Some(mut call) = compiled::rhs_call(n, Base::Cart, angles) {
            group.bench_function(BenchmarkId::new("compiled_rhs", n), |b| b.iter(&mut call));
        }
    }
    group.finish();
}

fn bench(c: &mut Criterion) {
    group(c, "chain_cart", Angles::Absolute, &SIZES);
    group(c, "chain_cart_relative", Angles::Relative, &RELATIVE_SIZES);
}

criterion_group!(benches, bench);
criterion_main!(benches);
