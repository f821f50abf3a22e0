//! Exact rational numbers: arbitrary precision, so arithmetic never wraps.

use std::fmt;

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed, ToPrimitive, Zero};

/// Largest number of bits a folded power may have; beyond it `x^n` stays unevaluated
/// rather than building a gigantic integer.
const MAX_FOLD_BITS: u64 = 4096;

/// An exact rational number, always in lowest terms with a positive denominator.
#[derive(Clone, PartialEq, Eq, PartialOrd, Ord, Debug)]
pub struct Rational(Box<BigRational>);

/// Hashes the numerator and the denominator. `Ratio`'s own `Hash` walks the continued
/// fraction (one big division per step, so that unreduced ratios hash alike): for the
/// 4096-bit numbers folding allows, that made interning one number take milliseconds (the
/// parse fuzzer's timeout). Every `Rational` is reduced, so equal values have equal parts.
impl std::hash::Hash for Rational {
    fn hash<H: std::hash::Hasher>(&self, state: &mut H) {
        self.0.numer().hash(state);
        self.0.denom().hash(state);
    }
}

impl Rational {
    /// The integer `n`.
    pub fn int(n: i64) -> Rational {
        Rational(Box::new(BigRational::from_integer(BigInt::from(n))))
    }
    /// The fraction `p/q`; `None` when `q` is zero.
    pub fn frac(p: i64, q: i64) -> Option<Rational> {
        (q != 0).then(|| Rational(Box::new(BigRational::new(BigInt::from(p), BigInt::from(q)))))
    }
    /// Zero.
    pub fn zero() -> Rational {
        Rational(Box::default())
    }
    /// One.
    pub fn one() -> Rational {
        Rational(Box::new(BigRational::one()))
    }
    /// Parses a decimal or scientific literal (`12`, `0.15`, `1e-3`, `2.5E+2`) exactly.
    pub fn parse_decimal(text: &str) -> Option<Rational> {
        let (mantissa, exponent) = match text.find(['e', 'E']) {
            Some(i) => (&text[..i], text[i + 1..].parse::<i64>().ok()?),
            None => (text, 0),
        };
        let (int_part, frac_part) = match mantissa.find('.') {
            Some(i) => (&mantissa[..i], &mantissa[i + 1..]),
            None => (mantissa, ""),
        };
        if int_part.is_empty() && frac_part.is_empty() {
            return None;
        }
        if !int_part.chars().chain(frac_part.chars()).all(|c| c.is_ascii_digit()) {
            return None;
        }
        let digits = format!("{int_part}{frac_part}");
        let numer: BigInt = digits.parse().ok()?;
        let scale = exponent.checked_sub(frac_part.len() as i64)?;
        // Beyond f64's range a literal could not be evaluated anyway; the bound also keeps
        // exact products of literals small.
        if scale.unsigned_abs() > 400 {
            return None;
        }
        let ten = BigInt::from(10);
        let p = num_traits::pow(ten, scale.unsigned_abs() as usize);
        Some(Rational(Box::new(if scale >= 0 {
            BigRational::from_integer(numer * p)
        } else {
            BigRational::new(numer, p)
        })))
    }
    /// Whether this is zero.
    pub fn is_zero(&self) -> bool {
        self.0.is_zero()
    }
    /// Whether this is one.
    pub fn is_one(&self) -> bool {
        self.0.is_one()
    }
    /// Whether this is below zero.
    pub fn is_negative(&self) -> bool {
        self.0.is_negative()
    }
    /// Its size: the bits of the numerator and the denominator together.
    pub fn bits(&self) -> u64 {
        self.0.numer().bits() + self.0.denom().bits()
    }

    /// Whether the denominator is one.
    pub fn is_integer(&self) -> bool {
        self.0.is_integer()
    }
    /// The value as an `i64` when it is an integer that fits.
    pub fn to_i64(&self) -> Option<i64> {
        if self.is_integer() { self.0.numer().to_i64() } else { None }
    }
    /// The nearest `f64` (the only place where the engine leaves exact arithmetic).
    pub fn to_f64(&self) -> f64 {
        self.0.to_f64().unwrap_or(f64::NAN)
    }
    /// Numerator.
    pub fn numer(&self) -> &BigInt {
        self.0.numer()
    }
    /// Denominator (always positive).
    pub fn denom(&self) -> &BigInt {
        self.0.denom()
    }
    /// Absolute value.
    pub fn abs(&self) -> Rational {
        Rational(Box::new(self.0.abs()))
    }
    /// `1/self`, `None` for zero.
    pub fn recip(&self) -> Option<Rational> {
        (!self.is_zero()).then(|| Rational(Box::new(self.0.recip())))
    }
    /// The floor of `self` as an integer rational.
    pub fn floor(&self) -> Rational {
        Rational(Box::new(self.0.floor()))
    }
    /// `self^n` for an integer `n`, or `None` when it is undefined (0^-n) or would exceed
    /// the size bound (so huge exponents stay symbolic instead of exhausting memory).
    pub(crate) fn pow_int(&self, n: i64) -> Option<Rational> {
        if n == 0 {
            return Some(Rational::one());
        }
        if self.is_zero() {
            return (n > 0).then(Rational::zero);
        }
        let bits = self.0.numer().bits().max(self.0.denom().bits());
        // A reciprocal is no larger than the number itself: always folded, so that no
        // `(p/q)^(-1)` is left for the printer to write as a division by `p/q`.
        if n.unsigned_abs() > 1 && bits > 1 && bits.saturating_mul(n.unsigned_abs()) > MAX_FOLD_BITS
        {
            return None;
        }
        let e = usize::try_from(n.unsigned_abs()).ok()?;
        let p = BigRational::new(
            num_traits::pow(self.0.numer().clone(), e),
            num_traits::pow(self.0.denom().clone(), e),
        );
        Some(Rational(Box::new(if n > 0 { p } else { p.recip() })))
    }
    /// The exact `q`-th root when it exists (`q ≥ 1`), e.g. `(4/9)^(1/2) = 2/3`.
    pub(crate) fn exact_root(&self, q: u32) -> Option<Rational> {
        if self.is_negative() && q.is_multiple_of(2) {
            return None;
        }
        let root = |n: &BigInt| -> Option<BigInt> {
            let r = n.abs().nth_root(q);
            (num_traits::pow(r.clone(), q as usize) == n.abs())
                .then(|| if n.is_negative() { -r } else { r })
        };
        Some(Rational(Box::new(BigRational::new(root(self.0.numer())?, root(self.0.denom())?))))
    }
}

impl Rational {
    /// Numerator and denominator as machine integers, when both fit (nearly always).
    fn small(&self) -> Option<(i64, i64)> {
        Some((self.0.numer().to_i64()?, self.0.denom().to_i64()?))
    }

    /// `p/q` from 128-bit parts (`q > 0`), reduced; `None` when it does not fit in i64.
    fn from_parts(p: i128, q: i128) -> Option<Rational> {
        let g = gcd_u128(p.unsigned_abs(), q.unsigned_abs()).max(1) as i128;
        let (p, q) = (i64::try_from(p / g).ok()?, i64::try_from(q / g).ok()?);
        Some(Rational(Box::new(BigRational::new_raw(BigInt::from(p), BigInt::from(q)))))
    }
}

/// Binary GCD.
fn gcd_u128(mut a: u128, mut b: u128) -> u128 {
    if a == 0 || b == 0 {
        return a | b;
    }
    let shift = (a | b).trailing_zeros();
    a >>= a.trailing_zeros();
    loop {
        b >>= b.trailing_zeros();
        if a > b {
            std::mem::swap(&mut a, &mut b);
        }
        b -= a;
        if b == 0 {
            return a << shift;
        }
    }
}

/// Greatest common divisor of two machine integers' magnitudes.
fn gcd_u64(a: u64, b: u64) -> u64 {
    // The gcd divides `a`, so it fits.
    gcd_u128(u128::from(a), u128::from(b)) as u64
}

impl Rational {
    /// `p/q` (`q > 0`) from machine integers, reduced.
    fn from_i64_parts(p: i64, q: i64) -> Rational {
        let g = gcd_u64(p.unsigned_abs(), q.unsigned_abs()).max(1);
        // (g divides both; i64::MIN / 1 is the only quotient that could overflow, and g
        // is then 1 or a power of two that leaves it in range.)
        let (p, q) = if g == 1 { (p, q) } else { (p / g as i64, q / g as i64) };
        Rational(Box::new(BigRational::new_raw(BigInt::from(p), BigInt::from(q))))
    }
}

// Coefficients are small: add and multiply them as machine integers when they fit, and
// in big integers only when they do not (the result is the same normalized fraction).
impl std::ops::Add<&Rational> for &Rational {
    type Output = Rational;
    fn add(self, rhs: &Rational) -> Rational {
        if let (Some((a, b)), Some((c, d))) = (self.small(), rhs.small()) {
            if b == d {
                if let Some(p) = a.checked_add(c) {
                    return Rational::from_i64_parts(p, b);
                }
            } else if let (Some(ad), Some(cb), Some(q)) =
                (a.checked_mul(d), c.checked_mul(b), b.checked_mul(d))
                && let Some(p) = ad.checked_add(cb)
            {
                return Rational::from_i64_parts(p, q);
            }
            let (a, b, c, d) = (i128::from(a), i128::from(b), i128::from(c), i128::from(d));
            if let Some(r) = Rational::from_parts(a * d + c * b, b * d) {
                return r;
            }
        }
        Rational(Box::new(&*self.0 + &*rhs.0))
    }
}

impl std::ops::Sub<&Rational> for &Rational {
    type Output = Rational;
    fn sub(self, rhs: &Rational) -> Rational {
        self + &-rhs
    }
}

impl std::ops::Mul<&Rational> for &Rational {
    type Output = Rational;
    fn mul(self, rhs: &Rational) -> Rational {
        if let (Some((a, b)), Some((c, d))) = (self.small(), rhs.small()) {
            if let (Some(p), Some(q)) = (a.checked_mul(c), b.checked_mul(d)) {
                if q == 1 {
                    return Rational(Box::new(BigRational::from_integer(BigInt::from(p))));
                }
                return Rational::from_i64_parts(p, q);
            }
            let (a, b, c, d) = (i128::from(a), i128::from(b), i128::from(c), i128::from(d));
            if let Some(r) = Rational::from_parts(a * c, b * d) {
                return r;
            }
        }
        Rational(Box::new(&*self.0 * &*rhs.0))
    }
}

impl std::ops::Neg for &Rational {
    type Output = Rational;
    fn neg(self) -> Rational {
        Rational(Box::new(-&*self.0))
    }
}

impl fmt::Display for Rational {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.is_integer() {
            write!(f, "{}", self.0.numer())
        } else {
            write!(f, "{}/{}", self.0.numer(), self.0.denom())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimals_are_exact() {
        let check = |s: &str, p: i64, q: i64| {
            assert_eq!(Rational::parse_decimal(s), Rational::frac(p, q), "{s}");
        };
        check("0.15", 3, 20);
        check("400", 400, 1);
        check("1e-3", 1, 1000);
        check("2.5E+2", 250, 1);
        check(".5", 1, 2);
        check("9.81", 981, 100);
        assert_eq!(Rational::parse_decimal("1e"), None);
        assert_eq!(Rational::parse_decimal("."), None);
        assert_eq!(Rational::parse_decimal("1e99999"), None);
    }

    #[test]
    fn powers_are_bounded() {
        assert_eq!(Rational::int(2).pow_int(10), Some(Rational::int(1024)));
        assert_eq!(Rational::int(2).pow_int(-2), Rational::frac(1, 4));
        assert_eq!(Rational::int(0).pow_int(-1), None);
        assert_eq!(Rational::int(1).pow_int(1 << 40), Some(Rational::one()));
        assert_eq!(Rational::int(3).pow_int(1 << 40), None);
        assert_eq!(Rational::frac(4, 9).unwrap().exact_root(2), Rational::frac(2, 3));
        assert_eq!(Rational::int(2).exact_root(2), None);
    }
}

#[cfg(test)]
mod small_arithmetic {
    use super::*;

    /// The machine-integer fast path gives the big-integer result, including at the edges
    /// of i64 where it must fall back.
    #[test]
    fn fast_path_matches_big_integers() {
        let values = [
            Rational::int(0),
            Rational::int(1),
            Rational::int(-3),
            Rational::frac(1, 2).unwrap(),
            Rational::frac(-7, 12).unwrap(),
            Rational::frac(i64::MAX, 3).unwrap(),
            Rational::frac(3, i64::MAX).unwrap(),
            Rational::int(i64::MIN),
            Rational::frac(-5, i64::MAX - 1).unwrap(),
        ];
        for a in &values {
            for b in &values {
                assert_eq!(a + b, Rational(Box::new(&*a.0 + &*b.0)), "{a} + {b}");
                assert_eq!(a - b, Rational(Box::new(&*a.0 - &*b.0)), "{a} - {b}");
                assert_eq!(a * b, Rational(Box::new(&*a.0 * &*b.0)), "{a} * {b}");
            }
        }
    }
}
