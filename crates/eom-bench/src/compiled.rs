//! The generated code of chains, compiled into this crate by its build script (the module
//! `eom codegen` writes, without Jacobians): one `rhs` call timed, and `rhs` and the energy
//! at parameter values given at run time, for the tests.

use eom_mech::chain::{Angles, Base};

/// The chain sizes whose generated code is compiled into every build, for both bases in
/// absolute angles (optimized builds add 16, 32 and 64) and in relative angles.
pub const LINKS: [usize; 4] = [1, 2, 4, 8];

/// `ẋ` at `(x, u)` for parameter values `p`; `None` when a length does not fit.
pub type RhsFn = fn(p: &[f64], x: &[f64], u: &[f64]) -> Option<Vec<f64>>;

/// A chain compiled in.
#[derive(Debug)]
pub struct Compiled {
    /// Number of links.
    pub links: usize,
    /// The base.
    pub base: Base,
    /// How the links' angles are measured.
    pub angles: Angles,
    /// Whether the links have inertias of their own (`Theta_i`), not the uniform rod's.
    pub own_inertias: bool,
    /// The parameters, in the order `rhs` and `energy` take their values.
    pub parameters: &'static [&'static str],
    /// `ẋ` at `(x, u)` for parameter values `p` (see [`RhsFn`]).
    pub rhs: RhsFn,
    /// `K + Π` at `x` for parameter values `p`.
    pub energy: fn(p: &[f64], x: &[f64]) -> Option<f64>,
    /// One `rhs` call at [`crate::sample_state`] with the default values, to time.
    pub call: fn() -> Box<dyn FnMut()>,
}

include!(concat!(env!("OUT_DIR"), "/chains.rs"));

/// The compiled chain of `links` uniform rods on `base` in `angles`, if it is compiled in.
pub fn find(links: usize, base: Base, angles: Angles) -> Option<&'static Compiled> {
    COMPILED
        .iter()
        .find(|c| c.links == links && c.base == base && c.angles == angles && !c.own_inertias)
}

/// Nanoseconds per `rhs` call of the compiled chain, if it is compiled in.
pub fn rhs_ns(links: usize, base: Base, angles: Angles) -> Option<f64> {
    let mut call = (find(links, base, angles)?.call)();
    Some(crate::time_calls(&mut *call))
}

/// One `rhs` call of the compiled chain at [`crate::sample_state`], as a closure to time.
pub fn rhs_call(links: usize, base: Base, angles: Angles) -> Option<Box<dyn FnMut()>> {
    Some((find(links, base, angles)?.call)())
}

/// `rhs` of the compiled chain at `(x, u)` with the default values, if it is compiled in
/// (and the lengths fit).
pub fn rhs(links: usize, base: Base, angles: Angles, x: &[f64], u: &[f64]) -> Option<Vec<f64>> {
    let c = find(links, base, angles)?;
    let sys =
        eom_mech::chain::chain_in(base, angles, &vec![eom_mech::chain::Link::default(); links])
            .ok()?;
    let p: Vec<f64> = sys.parameters.iter().map(|p| p.value).collect();
    (c.rhs)(&p, x, u)
}
