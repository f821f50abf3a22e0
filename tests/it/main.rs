//! End-to-end tests: model files → equations → reports.

mod generated;
mod hardening;
mod kane;
mod layout;
mod malformed;
mod models;
mod newton;
mod paper;
mod rolling;
mod spatial;
mod spatial_newton;
mod speeds;
mod step_response;

/// Whether the slow tests run: `EOM_SLOW_TESTS=1`, which `.ci/run` sets for a step of
/// its own. `cargo test --workspace` skips them (and says so on the test's output).
pub fn slow_tests() -> bool {
    let on = std::env::var_os("EOM_SLOW_TESTS").is_some_and(|v| v == "1");
    if !on {
        eprintln!("skipped: a slow test (EOM_SLOW_TESTS=1 runs it, as .ci/run does)");
    }
    on
}
