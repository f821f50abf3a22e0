//! From model file to equations of motion: `load_str` (parse, check, build the system) and
//! `eom_mech::lagrange` (energies, virtual work, Lagrange's equations, canonical forms), on
//! the paper's wheel–rod model and on the double pendulum.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use eom_model::load_str;

const MODELS: [(&str, &str); 2] = [
    ("wheel_rod", include_str!("../../../models/wheel_rod.toml")),
    ("double_pendulum", include_str!("../../../models/double_pendulum.toml")),
];

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("derive");
    for (name, source) in MODELS {
        let path = format!("models/{name}.toml");
        let system = load_str(source, &path).unwrap_or_else(|e| panic!("{path}: {e:?}"));
        let eq = eom_mech::lagrange(&system).unwrap_or_else(|e| panic!("{path}: {e}"));
        eprintln!(
            "{name}: {} nodes after loading, {} after deriving; M and F {} nodes",
            system.exprs.len(),
            eq.system.exprs.len(),
            eq.system.exprs.dag_size(
                &eq.mass_matrix.iter().flatten().chain(&eq.forcing).copied().collect::<Vec<_>>()
            )
        );
        group.bench_function(format!("{name}/load"), |b| {
            b.iter(|| black_box(load_str(black_box(source), &path).unwrap()))
        });
        // `lagrange` works on its own copy of the system's store, so nothing is cached from
        // one iteration to the next.
        group.bench_function(format!("{name}/lagrange"), |b| {
            b.iter(|| black_box(eom_mech::lagrange(black_box(&system)).unwrap()))
        });
        group.bench_function(format!("{name}/load_and_lagrange"), |b| {
            b.iter(|| {
                let system = load_str(black_box(source), &path).unwrap();
                black_box(eom_mech::lagrange(&system).unwrap())
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
