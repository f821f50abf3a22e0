//! Events located on the dense output.

use std::f64::consts::{FRAC_PI_2, PI};

use eom_sim::{Direction, Dopri5, Event, StopReason, ZeroInput};

use crate::systems::{FreeFall, Oscillator, Pendulum};

#[test]
fn zeros_of_cos_are_found_to_1e_9() {
    let osc = Oscillator { omega: 1.0 };
    let sol = Dopri5::new()
        .with_rtol(1e-10)
        .with_atol(1e-12)
        .with_event(Event::new(|_t, x: &[f64]| x[0]))
        .solve(&osc, &ZeroInput, 0.0, 10.0, &[1.0, 0.0])
        .unwrap();
    assert_eq!(sol.stop_reason(), StopReason::Finished);
    assert_eq!(sol.final_time(), 10.0);
    let times: Vec<f64> = sol.events().iter().map(|e| e.t).collect();
    assert_eq!(times.len(), 3, "{times:?}");
    for (k, hit) in sol.events().iter().enumerate() {
        let exact = FRAC_PI_2 + k as f64 * PI;
        assert!((hit.t - exact).abs() < 1e-9, "{} vs {exact}", hit.t);
        assert!(hit.state[0].abs() < 1e-9);
        assert_eq!(hit.event, 0);
    }
}

#[test]
fn direction_filters_crossings() {
    let osc = Oscillator { omega: 1.0 };
    let g = |_t: f64, x: &[f64]| x[0];
    let sol = Dopri5::new()
        .with_rtol(1e-10)
        .with_event(Event::new(g).with_direction(Direction::Falling))
        .with_event(Event::new(g).with_direction(Direction::Rising))
        .solve(&osc, &ZeroInput, 0.0, 10.0, &[1.0, 0.0])
        .unwrap();
    let of = |i: usize| -> Vec<f64> {
        sol.events().iter().filter(|e| e.event == i).map(|e| e.t).collect()
    };
    let falling = of(0);
    let rising = of(1);
    assert_eq!(falling.len(), 2);
    assert_eq!(rising.len(), 1);
    assert!((falling[1] - 5.0 * FRAC_PI_2).abs() < 1e-8);
    assert!((rising[0] - 3.0 * FRAC_PI_2).abs() < 1e-8);
    // In time order across events.
    assert!(sol.events().windows(2).all(|w| w[0].t < w[1].t));
}

#[test]
fn free_fall_stops_at_the_ground() {
    let g = 9.81;
    let height = 10.0;
    let ground = Event::new(|_t, x: &[f64]| x[0]).with_direction(Direction::Falling).terminal();
    let sol = Dopri5::new()
        .with_rtol(1e-10)
        .with_sample_times((0..=100).map(|k| k as f64 * 0.1).collect())
        .with_event(ground)
        .solve(&FreeFall { g }, &ZeroInput, 0.0, 10.0, &[height, 0.0])
        .unwrap();
    let exact = (2.0 * height / g).sqrt();
    assert_eq!(sol.stop_reason(), StopReason::Event { event: 0 });
    assert!((sol.final_time() - exact).abs() < 1e-9, "{}", sol.final_time());
    assert!(sol.final_state()[0].abs() < 1e-9);
    assert!((sol.final_state()[1] + g * exact).abs() < 1e-8);
    // Samples before the event, then the event.
    let times = sol.times();
    assert_eq!(times.len(), 16);
    assert!((times[14] - 1.4).abs() < 1e-12);
    assert_eq!(sol.events().len(), 1);
}

#[test]
fn the_rod_has_fallen() {
    // Upside down: a pendulum released near the top falls through |φ| = π/2.
    let p = Pendulum { g: 9.81, l: 0.5, m: 0.3 };
    let fallen = Event::new(|_t, x: &[f64]| (x[0] - PI).abs() - FRAC_PI_2)
        .with_direction(Direction::Rising)
        .terminal();
    let sol = Dopri5::new()
        .with_rtol(1e-10)
        .with_atol(1e-12)
        .with_event(fallen)
        .solve(&p, &ZeroInput, 0.0, 20.0, &[PI - 0.01, 0.0])
        .unwrap();
    assert_eq!(sol.stop_reason(), StopReason::Event { event: 0 });
    let phi = sol.final_state()[0];
    assert!(((phi - PI).abs() - FRAC_PI_2).abs() < 1e-9, "{phi}");
    // The time against a second, tighter solve that just runs to it.
    let t_fall = sol.final_time();
    let reference = Dopri5::new()
        .with_rtol(1e-13)
        .with_atol(1e-14)
        .solve(&p, &ZeroInput, 0.0, t_fall, &[PI - 0.01, 0.0])
        .unwrap();
    let g_at = (reference.final_state()[0] - PI).abs() - FRAC_PI_2;
    let rate = reference.final_state()[1].abs();
    assert!((g_at / rate).abs() < 1e-9, "time error {:e}", g_at / rate);
}

#[test]
fn a_start_on_a_zero_does_not_fire() {
    let osc = Oscillator { omega: 1.0 };
    let sol = Dopri5::new()
        .with_event(Event::new(|_t, x: &[f64]| x[0]).terminal())
        .solve(&osc, &ZeroInput, 0.0, 1.0, &[0.0, 1.0])
        .unwrap();
    assert_eq!(sol.stop_reason(), StopReason::Finished);
    assert!(sol.events().is_empty());
}
