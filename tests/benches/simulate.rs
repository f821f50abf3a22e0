//! The 2 s step response of wheel_rod (T = 1 N m from rest), generated code and tape side by
//! side, at rtol 1e-10 and 1e-6.

use criterion::{Criterion, criterion_group, criterion_main};
use eom_models::wheel_rod::WheelRod;
use eom_sim::{Constant, Dopri5};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let generated = WheelRod::default();
    let tape = eom_tape::TapeModel::new(&eom_tests::derive("wheel_rod")).unwrap();
    let input = Constant(vec![1.0]);
    let mut group = c.benchmark_group("step_response_2s");
    for rtol in [1e-10, 1e-6] {
        let solver = Dopri5::new().with_rtol(rtol).with_atol(rtol * 1e-2);
        group.bench_function(format!("generated rtol={rtol:e}"), |b| {
            b.iter(|| solver.solve(&generated, &input, 0.0, 2.0, black_box(&[0.0; 4])).unwrap())
        });
        group.bench_function(format!("tape rtol={rtol:e}"), |b| {
            b.iter(|| solver.solve(&tape, &input, 0.0, 2.0, black_box(&[0.0; 4])).unwrap())
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
