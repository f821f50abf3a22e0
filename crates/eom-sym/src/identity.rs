//! An exact randomized identity test: whether an expression is zero, decided by evaluating
//! it over the prime field `𝔽ₚ`, `p = 2⁶¹ − 1`, at random points (Schwartz–Zippel).
//!
//! Symbols are random field elements. Sines and cosines are taken on the circle through its
//! rational parametrization: each angle (an atom of the arguments' frequencies, see
//! [`crate::harmonic`]) gets a random `t`, and the point `w = (1 + i t)/(1 − i t)` of
//! `𝔽ₚ[i]/(i² + 1)` (a field, as `p ≡ 3 mod 4`), whose real and imaginary parts
//! `(1 − t²)/(1 + t²)` and `2t/(1 + t²)` satisfy `c² + s² = 1`; `cos f + i sin f` for a
//! frequency `f = Σ kₐ aₐ` is then `Π wₐ^{kₐ}`, so every identity of sines and cosines
//! (angle sums, multiples, Pythagoras) holds at the point exactly. Rational multiples are
//! exact too: an angle whose coefficients have denominators dividing `D` gets the point of
//! `aₐ/D`.
//!
//! A nonzero expression is a rational function whose numerator has some degree `d` in
//! those variables, bounded from the DAG; it vanishes at a random point with probability at
//! most `d/p`. Each independent draw that gives zero divides the chance of a wrong "zero"
//! by `p/d`; the test draws until that chance is at most `2⁻⁶⁰`, and says how small it is.
//! A draw that gives a nonzero value proves the expression nonzero. What the field cannot
//! express (`exp`, `ln`, fractional powers, a denominator divisible by `p`) makes the test
//! decline, and callers fall back to floating point.

use std::collections::HashMap;

use crate::equiv::SplitMix;
use crate::{Exprs, Func, Id, Node, Rational};

/// The field's prime, `2⁶¹ − 1`.
const P: u64 = (1 << 61) - 1;

/// The largest probability of a wrong "zero" the test accepts, as a power of two.
pub(crate) const TARGET_LOG2: i32 = -60;

/// An element of `𝔽ₚ`.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
struct Fp(u64);

impl Fp {
    fn new(v: u64) -> Fp {
        Fp(v % P)
    }
    fn add(self, o: Fp) -> Fp {
        let s = self.0 + o.0;
        Fp(if s >= P { s - P } else { s })
    }
    fn sub(self, o: Fp) -> Fp {
        Fp(if self.0 >= o.0 { self.0 - o.0 } else { self.0 + P - o.0 })
    }
    fn neg(self) -> Fp {
        Fp(if self.0 == 0 { 0 } else { P - self.0 })
    }
    fn mul(self, o: Fp) -> Fp {
        let x = u128::from(self.0) * u128::from(o.0);
        // Mersenne reduction: x = hi·2⁶¹ + lo ≡ hi + lo.
        let lo = (x as u64) & P;
        let hi = (x >> 61) as u64;
        Fp::new(lo + hi)
    }
    fn pow(self, mut e: u64) -> Fp {
        let (mut base, mut acc) = (self, Fp(1));
        while e > 0 {
            if e & 1 == 1 {
                acc = acc.mul(base);
            }
            base = base.mul(base);
            e >>= 1;
        }
        acc
    }
    fn inv(self) -> Option<Fp> {
        (self.0 != 0).then(|| self.pow(P - 2))
    }
}

/// An element `re + i·im` of `𝔽ₚ[i]/(i² + 1)`.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
struct Cp {
    re: Fp,
    im: Fp,
}

impl Cp {
    const ONE: Cp = Cp { re: Fp(1), im: Fp(0) };
    fn mul(self, o: Cp) -> Cp {
        Cp {
            re: self.re.mul(o.re).sub(self.im.mul(o.im)),
            im: self.re.mul(o.im).add(self.im.mul(o.re)),
        }
    }
    /// `self^k` for any integer `k` (points on the circle have inverse the conjugate).
    fn pow(self, k: i64) -> Cp {
        let base = if k < 0 { Cp { re: self.re, im: self.im.neg() } } else { self };
        let (mut b, mut acc, mut e) = (base, Cp::ONE, k.unsigned_abs());
        while e > 0 {
            if e & 1 == 1 {
                acc = acc.mul(b);
            }
            b = b.mul(b);
            e >>= 1;
        }
        acc
    }
}

/// A rational number in the field, if its denominator is not divisible by `p`.
fn rational(r: &Rational) -> Option<Fp> {
    let reduce = |b: &num_bigint::BigInt| -> Fp {
        let (sign, digits) = b.to_u64_digits();
        let mut v = Fp(0);
        for &d in digits.iter().rev() {
            // v·2⁶⁴ + d, with 2⁶⁴ ≡ 8 (mod 2⁶¹ − 1).
            v = v.mul(Fp(8)).add(Fp::new(d));
        }
        if sign == num_bigint::Sign::Minus { v.neg() } else { v }
    };
    let d = reduce(&r.denom()).inv()?;
    Some(reduce(&r.numer()).mul(d))
}

/// Why the exact test cannot decide.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub(crate) enum Declined {
    /// The expression holds what the field cannot express.
    Inexpressible,
    /// Its degree is too high for the bound to be useful.
    Degree,
}

/// The verdict of [`Exprs::is_zero_exact`].
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub(crate) struct ZeroTest {
    /// Whether the expression is zero.
    pub(crate) zero: bool,
    /// Independent draws made.
    pub(crate) draws: u32,
    /// For `zero`, the probability that the expression is nonzero nonetheless is at most
    /// `2^error_log2`; for a nonzero verdict 0 (certain), written `i32::MIN`.
    pub(crate) error_log2: i32,
}

/// Per node: the degrees of numerator and denominator, bounded.
type Degrees = (u64, u64);

impl Exprs {
    /// Whether every one of `roots` is identically zero, by the exact randomized test at
    /// shared points: one evaluation of their DAG per draw, however many roots. A `true`
    /// is wrong with probability below 2⁻⁶⁰ (a nonzero root alone would be caught with that
    /// chance); `None` where the test declines.
    pub fn all_zero_by_identity(&mut self, roots: &[Id]) -> Option<bool> {
        if roots.is_empty() {
            return Some(true);
        }
        let order = self.reachable(roots);
        let angles = self.angle_denominators(&order).ok()?;
        let degrees = self.degrees(&order, &angles).ok()?;
        let degree = roots.iter().map(|r| degrees[r].0).max().unwrap_or(0);
        let per_draw = (64 - degree.max(1).leading_zeros() as i32) - 61;
        if per_draw >= -1 {
            return None;
        }
        let draws = (-TARGET_LOG2 + (-per_draw) - 1) / (-per_draw);
        let mut rng = SplitMix(0x0c0f_fee5_7a7e_d00d ^ 0x1d3a_5c7e_9b2f_4860);
        let (mut made, mut tries) = (0, 0);
        while made < draws {
            tries += 1;
            if tries > 8 * draws + 16 {
                return None;
            }
            let Some(val) = self.eval_field_all(&order, &angles, &mut rng).ok()? else {
                continue;
            };
            if roots.iter().any(|r| val[r] != Fp(0)) {
                return Some(false);
            }
            made += 1;
        }
        Some(true)
    }

    /// Whether `e` is zero, by the randomized test of this module; `Err` when it declines.
    pub(crate) fn is_zero_exact(&mut self, e: Id, seed: u64) -> Result<ZeroTest, Declined> {
        let order = self.reachable(&[e]);
        let angles = self.angle_denominators(&order)?;
        let degree = self.degrees(&order, &angles)?[&e].0;
        let log2_degree = 64 - degree.max(1).leading_zeros() as i32;
        // Each draw: wrong "zero" with probability ≤ d/p < 2^(log2 d − 61).
        let per_draw = log2_degree - 61;
        if per_draw >= -1 {
            return Err(Declined::Degree);
        }
        let draws = (-TARGET_LOG2 + (-per_draw) - 1) / (-per_draw);
        let mut rng = SplitMix(seed ^ 0x1d3a_5c7e_9b2f_4860);
        let mut made = 0u32;
        let mut tries = 0;
        while made < draws as u32 {
            tries += 1;
            if tries > 8 * draws + 16 {
                // Every point hits a pole: something divides by zero identically.
                return Err(Declined::Inexpressible);
            }
            match self.eval_field(&order, e, &angles, &mut rng)? {
                None => continue, // a denominator vanished at this point: draw again
                Some(v) if v != Fp(0) => {
                    return Ok(ZeroTest { zero: false, draws: made + 1, error_log2: i32::MIN });
                }
                Some(_) => made += 1,
            }
        }
        Ok(ZeroTest { zero: true, draws: made, error_log2: per_draw * draws })
    }

    /// Degree bounds of numerator and denominator per node, in the symbols and the angles'
    /// parameters `t`.
    fn degrees(
        &mut self,
        order: &[Id],
        angles: &[(Id, u64)],
    ) -> Result<HashMap<Id, Degrees>, Declined> {
        let mut deg: HashMap<Id, Degrees> = HashMap::with_capacity(order.len());
        let cap = 1u64 << 62;
        let sat = |v: u64| v.min(cap);
        for &id in order {
            let d = match self.node(id).clone() {
                Node::Num(_) => (0, 0),
                Node::Sym(_) => (1, 0),
                Node::Add(ts) => ts.iter().fold((0, 0), |(n, d), t| {
                    let (tn, td) = deg[t];
                    (sat((n + td).max(tn + d)), sat(d + td))
                }),
                Node::Mul(fs) => fs.iter().fold((0, 0), |(n, d), f| {
                    let (fn_, fd) = deg[f];
                    (sat(n + fn_), sat(d + fd))
                }),
                Node::Pow(b, x) => {
                    let k =
                        self.as_num(x).and_then(|k| k.to_i64()).ok_or(Declined::Inexpressible)?;
                    let (bn, bd) = deg[&b];
                    let m = k.unsigned_abs();
                    let (n, d) = (sat(bn.saturating_mul(m)), sat(bd.saturating_mul(m)));
                    if k < 0 { (d, n) } else { (n, d) }
                }
                Node::Call(f @ (Func::Sin | Func::Cos | Func::Tan), a) => {
                    // w^k has numerator and denominator degree 2|k| in t.
                    let arg = self.canonical(a);
                    let mut k = 0u64;
                    let fr = self.freq_of(arg).ok_or(Declined::Degree)?;
                    for (atom, r) in fr.terms() {
                        let d = angles.iter().find(|p| p.0 == atom).map_or(1, |p| p.1);
                        k = k.saturating_add(scaled(&r, d).ok_or(Declined::Degree)?.unsigned_abs());
                    }
                    let w = sat(k.saturating_mul(2));
                    if f == Func::Tan { (sat(2 * w), sat(2 * w)) } else { (w, w) }
                }
                Node::Call(..) => return Err(Declined::Inexpressible),
            };
            deg.insert(id, d);
        }
        Ok(deg)
    }

    /// Per angle atom, the least common denominator of its coefficients in every
    /// trigonometric argument below the roots (so that every multiple is an integer power).
    fn angle_denominators(&mut self, order: &[Id]) -> Result<Vec<(Id, u64)>, Declined> {
        let mut dens: Vec<(Id, u64)> = Vec::new();
        for &id in order {
            if let Node::Call(Func::Sin | Func::Cos | Func::Tan, a) = *self.node(id) {
                let arg = self.canonical(a);
                let f = self.freq_of(arg).ok_or(Declined::Degree)?;
                for (atom, r) in f.terms() {
                    let q = u64::try_from(r.denom()).map_err(|_| Declined::Degree)?;
                    match dens.iter_mut().find(|(x, _)| *x == atom) {
                        Some((_, d)) => *d = lcm(*d, q).ok_or(Declined::Degree)?,
                        None => dens.push((atom, q)),
                    }
                }
            }
        }
        Ok(dens)
    }

    /// The value of `e` at one random point; `None` when a denominator vanishes there.
    fn eval_field(
        &mut self,
        order: &[Id],
        e: Id,
        angles: &[(Id, u64)],
        rng: &mut SplitMix,
    ) -> Result<Option<Fp>, Declined> {
        Ok(self.eval_field_all(order, angles, rng)?.map(|val| val[&e]))
    }

    /// Every node of `order` at one random point: `None` where a denominator vanishes.
    fn eval_field_all(
        &mut self,
        order: &[Id],
        angles: &[(Id, u64)],
        rng: &mut SplitMix,
    ) -> Result<Option<HashMap<Id, Fp>>, Declined> {
        let points: Vec<(Id, u64, Cp)> = angles
            .iter()
            .map(|&(a, d)| {
                let t = Fp::new(rng.next_u64());
                // w = (1 + i t)/(1 − i t) = ((1 − t²) + 2 i t)/(1 + t²); 1 + t² ≠ 0 in 𝔽ₚ.
                let t2 = t.mul(t);
                let inv = Fp(1).add(t2).inv().expect("-1 is not a square mod p");
                (a, d, Cp { re: Fp(1).sub(t2).mul(inv), im: t.add(t).mul(inv) })
            })
            .collect();
        let mut symbols: HashMap<Id, Fp> = HashMap::new();
        let mut val: HashMap<Id, Fp> = HashMap::with_capacity(order.len());
        for &id in order {
            let v = match self.node(id).clone() {
                Node::Num(r) => rational(&r).ok_or(Declined::Inexpressible)?,
                Node::Sym(_) => *symbols.entry(id).or_insert_with(|| Fp::new(rng.next_u64())),
                Node::Add(ts) => ts.iter().fold(Fp(0), |s, t| s.add(val[t])),
                Node::Mul(fs) => fs.iter().fold(Fp(1), |s, f| s.mul(val[f])),
                Node::Pow(b, x) => {
                    let k =
                        self.as_num(x).and_then(|k| k.to_i64()).ok_or(Declined::Inexpressible)?;
                    let base = if k < 0 {
                        match val[&b].inv() {
                            Some(v) => v,
                            None => return Ok(None),
                        }
                    } else {
                        val[&b]
                    };
                    base.pow(k.unsigned_abs())
                }
                Node::Call(f @ (Func::Sin | Func::Cos | Func::Tan), a) => {
                    let arg = self.canonical(a);
                    let mut z = Cp::ONE;
                    let fr = self.freq_of(arg).ok_or(Declined::Degree)?;
                    for (atom, r) in fr.terms() {
                        let &(_, d, w) =
                            points.iter().find(|p| p.0 == atom).expect("every angle has a point");
                        // r·atom = (r·d)·(atom/d), r·d an integer.
                        z = z.mul(w.pow(scaled(&r, d).ok_or(Declined::Degree)?));
                    }
                    match f {
                        Func::Cos => z.re,
                        Func::Sin => z.im,
                        _ => match z.re.inv() {
                            Some(c) => z.im.mul(c),
                            None => return Ok(None),
                        },
                    }
                }
                Node::Call(..) => return Err(Declined::Inexpressible),
            };
            val.insert(id, v);
        }
        Ok(Some(val))
    }
}

/// `r·d` for an angle's coefficient `r` whose denominator divides `d`: the power of the
/// angle's circle point (`None` when it does not fit).
fn scaled(r: &Rational, d: u64) -> Option<i64> {
    (r * &Rational::int(i64::try_from(d).ok()?)).to_i64()
}

fn lcm(a: u64, b: u64) -> Option<u64> {
    let (mut x, mut y) = (a, b);
    while y != 0 {
        (x, y) = (y, x % y);
    }
    (a / x.max(1)).checked_mul(b)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn field_arithmetic() {
        let a = Fp::new(P - 1);
        assert_eq!(a.add(Fp(1)), Fp(0));
        assert_eq!(a.mul(a), Fp(1));
        let x = Fp::new(123_456_789_123);
        assert_eq!(x.mul(x.inv().unwrap()), Fp(1));
        assert_eq!(rational(&Rational::frac(1, 2).unwrap()).unwrap().mul(Fp(2)), Fp(1));
        assert_eq!(rational(&Rational::int(-3)).unwrap(), Fp(P - 3));
    }

    #[test]
    fn circle_points_satisfy_pythagoras() {
        let mut rng = SplitMix(7);
        for _ in 0..10 {
            let t = Fp::new(rng.next_u64());
            let t2 = t.mul(t);
            let inv = Fp(1).add(t2).inv().unwrap();
            let w = Cp { re: Fp(1).sub(t2).mul(inv), im: t.add(t).mul(inv) };
            assert_eq!(w.re.mul(w.re).add(w.im.mul(w.im)), Fp(1));
            assert_eq!(w.mul(w.pow(-1)), Cp::ONE);
        }
    }
}
