//! Observed orders of convergence.

use eom_sim::{Dopri5, FixedStep, Tableau, ZeroInput};

use crate::systems::{Forced, Oscillator, log_log_slope};

fn sci(v: &[f64]) -> String {
    let parts: Vec<String> = v.iter().map(|x| format!("{x:.2e}")).collect();
    parts.join(" ")
}

/// Errors at `t = 5` of `y' = −y + sin t`.
fn forced_errors(tableau: &'static Tableau, hs: &[f64]) -> Vec<f64> {
    let t_end = 5.0;
    hs.iter()
        .map(|&h| {
            let sol =
                FixedStep::new(tableau, h).solve(&Forced, &ZeroInput, 0.0, t_end, &[1.0]).unwrap();
            assert_eq!(sol.final_time(), t_end);
            (sol.final_state()[0] - Forced::exact(t_end)).abs()
        })
        .collect()
}

#[test]
fn rk4_is_fourth_order() {
    let hs = [0.2, 0.1, 0.05, 0.025, 0.0125];
    let errors = forced_errors(&Tableau::RK4, &hs);
    let slope = log_log_slope(&hs, &errors);
    eprintln!("RK4 errors {}, slope {slope:.3}", sci(&errors));
    assert!((3.7..4.3).contains(&slope), "slope {slope}");
    for w in errors.windows(2) {
        let local = (w[0] / w[1]).log2();
        assert!((3.7..4.3).contains(&local), "local order {local}");
    }
}

#[test]
fn dopri5_solution_is_fifth_order_at_fixed_step() {
    // The oscillator over ten periods' worth of radians keeps the errors well above
    // rounding down to the smallest step.
    let osc = Oscillator { omega: 1.0 };
    let t_end = 10.0;
    let hs = [0.2, 0.1, 0.05, 0.025];
    let errors: Vec<f64> = hs
        .iter()
        .map(|&h| {
            let sol = FixedStep::new(&Tableau::DOPRI5, h)
                .solve(&osc, &ZeroInput, 0.0, t_end, &[1.0, 0.0])
                .unwrap();
            let exact = osc.exact(t_end);
            let x = sol.final_state();
            (x[0] - exact[0]).hypot(x[1] - exact[1])
        })
        .collect();
    let slope = log_log_slope(&hs, &errors);
    eprintln!("DOPRI5 fixed-step errors {}, slope {slope:.3}", sci(&errors));
    assert!((4.7..5.3).contains(&slope), "slope {slope}");
}

#[test]
fn dopri5_global_error_is_proportional_to_tolerance() {
    let osc = Oscillator { omega: 1.0 };
    let t_end = 10.0;
    let tols = [1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11];
    let mut errors = Vec::new();
    let mut evals = Vec::new();
    for &tol in &tols {
        let sol = Dopri5::new()
            .with_rtol(tol)
            .with_atol(tol)
            .solve(&osc, &ZeroInput, 0.0, t_end, &[1.0, 0.0])
            .unwrap();
        let exact = osc.exact(t_end);
        let x = sol.final_state();
        errors.push((x[0] - exact[0]).hypot(x[1] - exact[1]));
        evals.push(sol.stats().rhs_evals as f64);
    }
    let slope = log_log_slope(&tols, &errors);
    let work = log_log_slope(&tols, &evals);
    eprintln!(
        "DOPRI5 errors {}, slope {slope:.3}; evaluations {evals:?}, slope {work:.3}",
        sci(&errors)
    );
    assert!((0.7..1.2).contains(&slope), "slope {slope}");
    // Fifth order: the work grows like tol^(−1/5).
    assert!((-0.3..-0.15).contains(&work), "work slope {work}");
    for w in errors.windows(2) {
        assert!(w[1] < w[0], "error does not decrease with tolerance: {errors:?}");
    }
}
