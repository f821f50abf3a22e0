//! Dense output against integrating exactly to the sample points.

use eom_sim::{Dopri5, ZeroInput};

use crate::systems::{Forced, Pendulum};

#[test]
fn dense_output_matches_solving_to_each_sample() {
    let p = Pendulum { g: 9.81, l: 0.5, m: 0.3 };
    let x0 = [2.0, 0.0];
    let times: Vec<f64> = (0..=50).map(|k| k as f64 * 0.1).collect();
    let solver = || Dopri5::new().with_rtol(1e-9).with_atol(1e-12);
    let sol =
        solver().with_sample_times(times.clone()).solve(&p, &ZeroInput, 0.0, 5.0, &x0).unwrap();
    assert_eq!(sol.times(), times.as_slice());
    let mut worst: f64 = 0.0;
    for (k, &t) in times.iter().enumerate().skip(1) {
        let direct = solver().solve(&p, &ZeroInput, 0.0, t, &x0).unwrap();
        assert_eq!(direct.final_time(), t);
        for (a, b) in sol.state(k).iter().zip(direct.final_state()) {
            worst = worst.max((a - b).abs());
        }
    }
    eprintln!("dense vs direct: {worst:.3e}");
    assert!(worst < 1e-7, "{worst}");
}

#[test]
fn dense_output_matches_the_exact_solution() {
    let times: Vec<f64> = (0..=1000).map(|k| k as f64 * 0.01).collect();
    let sol = Dopri5::new()
        .with_rtol(1e-10)
        .with_atol(1e-12)
        .with_sample_times(times)
        .solve(&Forced, &ZeroInput, 0.0, 10.0, &[1.0])
        .unwrap();
    // Far fewer steps than samples: the samples really are interpolated.
    assert!(sol.stats().accepted_steps < 400, "{:?}", sol.stats());
    for (t, x) in sol.times().iter().zip(sol.states()) {
        assert!((x[0] - Forced::exact(*t)).abs() < 1e-9, "t = {t}");
    }
}

#[test]
fn repeated_and_boundary_sample_times() {
    let sol = Dopri5::new()
        .with_sample_times(vec![0.0, 0.0, 1.0, 3.0, 3.0])
        .solve(&Forced, &ZeroInput, 0.0, 3.0, &[1.0])
        .unwrap();
    assert_eq!(sol.times(), &[0.0, 0.0, 1.0, 3.0, 3.0]);
    assert_eq!(sol.state(0), &[1.0]);
    assert_eq!(sol.state(3), sol.state(4));
}
