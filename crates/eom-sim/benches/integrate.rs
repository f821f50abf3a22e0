//! Integrating a pendulum for 10 s: adaptive DOPRI5 at two tolerances, the RK4 driver, and
//! the bare allocation-free RK4 stepper.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use eom_sim::{Dopri5, Dynamics, FixedStep, Rk4, ZeroInput};

/// `φ̈ = −(g/l) sin φ`, state `[φ, φ̇]`.
struct Pendulum {
    g_over_l: f64,
}

impl Dynamics for Pendulum {
    fn n_states(&self) -> usize {
        2
    }
    fn n_inputs(&self) -> usize {
        0
    }
    fn rhs(&self, _t: f64, x: &[f64], _u: &[f64], dx: &mut [f64]) {
        dx[0] = x[1];
        dx[1] = -self.g_over_l * x[0].sin();
    }
}

const PENDULUM: Pendulum = Pendulum { g_over_l: 9.81 / 0.5 };
const X0: [f64; 2] = [2.0, 0.0];
const T_END: f64 = 10.0;

fn integrate(c: &mut Criterion) {
    for rtol in [1e-6, 1e-10] {
        let solver = Dopri5::new().with_rtol(rtol).with_atol(rtol * 1e-3);
        let stats = solver.solve(&PENDULUM, &ZeroInput, 0.0, T_END, &X0).unwrap().stats();
        eprintln!("dopri5 rtol {rtol:e}: {stats:?}");
        c.bench_function(&format!("pendulum 10 s dopri5 rtol {rtol:e}"), |b| {
            b.iter(|| {
                solver.solve(black_box(&PENDULUM), &ZeroInput, 0.0, T_END, black_box(&X0)).unwrap()
            })
        });
    }
    let rk4 = FixedStep::rk4(1e-3);
    c.bench_function("pendulum 10 s rk4 h 1e-3 (driver, every step sampled)", |b| {
        b.iter(|| rk4.solve(black_box(&PENDULUM), &ZeroInput, 0.0, T_END, black_box(&X0)).unwrap())
    });
    c.bench_function("pendulum 10 s rk4 h 1e-3 (bare stepper, stack buffer)", |b| {
        b.iter(|| {
            let mut rk = Rk4::with_buffer([0.0; 10]);
            let mut x = X0;
            let h = 1e-3;
            for i in 0..10_000 {
                rk.step(black_box(&PENDULUM), i as f64 * h, &mut x, &[], h).unwrap();
            }
            x
        })
    });
}

criterion_group!(benches, integrate);
criterion_main!(benches);
