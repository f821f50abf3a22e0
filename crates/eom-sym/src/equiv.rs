//! Deciding whether two expressions are equal in value.

use crate::{Exprs, Id, SymbolKind};

/// How [`Exprs::equivalent`] reached its verdict.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Method {
    /// The canonical forms were compared: the verdict is a proof.
    Canonical,
    /// The difference was evaluated exactly over a prime field at random points
    /// (Schwartz–Zippel, see [`Exprs::equivalent`]): a verdict "different" is certain, a
    /// verdict "equal" wrong with probability at most `2^error_log2`.
    Randomized {
        /// Independent random points at which the difference was evaluated.
        draws: u32,
        /// For "equal", the base-2 logarithm of the bound on the probability of error (at
        /// most −60); `i32::MIN` for "different", which is certain.
        error_log2: i32,
    },
    /// The canonical forms differ but are not visibly unequal, so both sides were evaluated
    /// at `points` seeded pseudo-random points: strong evidence, not a proof.
    Numeric {
        /// How many points agreed (or the index of the first that did not, plus one).
        points: usize,
    },
}

/// The verdict of [`Exprs::equivalent`].
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub struct Equivalence {
    /// Whether the two expressions are equal in value.
    pub equal: bool,
    /// How that was decided.
    pub method: Method,
}

/// Points at which the numeric fallback evaluates.
const POINTS: usize = 24;

/// Products of terms the canonical form of a difference may form before
/// [`Exprs::equivalent`] turns to the randomized test.
const CANONICAL_BUDGET: u64 = 20_000;

/// Differences of more distinct nodes than this go to the randomized test directly: their
/// canonical forms are rarely small, and the test's cost is linear in the DAG.
const CANONICAL_MAX_NODES: usize = 4_000;

impl Exprs {
    /// Whether `a` and `b` are equal in value, with the proof it rests on:
    ///
    /// 1. by canonical form, where the difference's form is small enough to build and is
    ///    zero or a number;
    /// 2. else by the exact randomized identity test (evaluation over the field of
    ///    integers modulo `2⁶¹ − 1` at random points, sines and cosines on the circle's
    ///    rational parametrization): "different" is then certain, "equal" wrong with
    ///    probability at most `2⁻⁶⁰`;
    /// 3. else, for what the field cannot express (`exp`, `ln`, fractional powers), by
    ///    floating-point evaluation at seeded random points (parameters in [0.5, 2], other
    ///    symbols in [−2, 2]): evidence, not a proof.
    pub fn equivalent(&mut self, a: Id, b: Id) -> Equivalence {
        let diff = self.sub(a, b);
        let (d, bounded) = if self.dag_size(&[diff]) <= CANONICAL_MAX_NODES {
            let outer = self.set_budget(Some(CANONICAL_BUDGET));
            let d = self.canonical(diff);
            let bounded = self.over_budget();
            self.restore_budget(outer);
            (d, bounded)
        } else {
            (diff, true)
        };
        if !bounded && self.is_zero(d) {
            return Equivalence { equal: true, method: Method::Canonical };
        }
        if !bounded && self.as_num(d).is_some() {
            return Equivalence { equal: false, method: Method::Canonical };
        }
        let target = if bounded { diff } else { d };
        if let Ok(t) = self.is_zero_exact(target, 0x005e_ed0f_e0a1) {
            return Equivalence {
                equal: t.zero,
                method: Method::Randomized { draws: t.draws, error_log2: t.error_log2 },
            };
        }
        let syms = self.free_symbols(d);
        let mut rng = SplitMix(0x005e_ed0f_e0a1);
        let mut agreed = 0;
        for point in 0..POINTS {
            let values: Vec<(crate::Symbol, f64)> = syms
                .iter()
                .map(|&s| {
                    let u = rng.unit();
                    let v = match self.symbol_kind(s) {
                        SymbolKind::Parameter => 0.5 + 1.5 * u,
                        _ => -2.0 + 4.0 * u,
                    };
                    (s, v)
                })
                .collect();
            let lookup = |s| values.iter().find(|p| p.0 == s).map(|p| p.1);
            let (Ok(x), Ok(y)) = (self.eval(a, &lookup), self.eval(b, &lookup)) else {
                continue;
            };
            if !x.is_finite() || !y.is_finite() {
                continue;
            }
            let scale = 1.0f64.max(x.abs()).max(y.abs());
            if (x - y).abs() > 1e-9 * scale {
                return Equivalence { equal: false, method: Method::Numeric { points: point + 1 } };
            }
            agreed += 1;
        }
        Equivalence { equal: agreed >= POINTS / 2, method: Method::Numeric { points: agreed } }
    }
}

/// A small deterministic generator (SplitMix64), so verdicts are reproducible.
#[derive(Debug)]
pub(crate) struct SplitMix(pub(crate) u64);

impl SplitMix {
    pub(crate) fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    pub(crate) fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
}
