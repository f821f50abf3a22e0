//! The generated code of small chains, compiled into this crate by its build script (the
//! module `eom codegen` writes, without Jacobians), and the time of one `rhs` call.

use eom_mech::chain::Base;

/// The chain sizes whose generated code is compiled in, for both bases.
pub const LINKS: [usize; 4] = [1, 2, 4, 8];

include!(concat!(env!("OUT_DIR"), "/chains.rs"));

/// Nanoseconds per call of a compiled `rhs`, at [`crate::sample_state`].
fn time_generated<const NX: usize, const NU: usize>(
    links: usize,
    rhs: impl Fn(&[f64; NX], &[f64; NU]) -> [f64; NX],
) -> f64 {
    let mut x = [0.0; NX];
    x.copy_from_slice(&crate::sample_state(links));
    let u = [0.1; NU];
    crate::time_calls(|| {
        std::hint::black_box(rhs(std::hint::black_box(&x), &u));
    })
}
