//! Exact rational numbers: arbitrary precision, so arithmetic never wraps.

use std::fmt;

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{Signed, ToPrimitive};

/// Largest number of bits a folded power may have; beyond it `x^n` stays unevaluated
/// rather than building a gigantic integer.
const MAX_FOLD_BITS: u64 = 4096;

/// An exact rational number, always in lowest terms with a positive denominator.
///
/// Nearly every coefficient of mechanics fits machine integers (`1/2`, `-3`, `981/100`), so
/// those are kept inline, `Small(p, q)`, and add, multiply, compare and hash without
/// allocating; only a value whose numerator or denominator does not fit an `i64` is a boxed
/// big rational. The representation is unique (`Big` only for what `Small` cannot hold), so
/// equal values are equal representations and the derived `PartialEq` and the `Hash` below
/// agree with the value.
#[derive(Clone, PartialEq, Eq)]
pub struct Rational(Repr);

#[derive(Clone, PartialEq, Eq)]
enum Repr {
    /// `p/q` reduced, `q > 0`.
    Small(i64, i64),
    /// A reduced value with a part beyond `i64`.
    Big(Box<BigRational>),
}

/// Hashes the numerator and the denominator (as machine integers where they fit).
/// `Ratio`'s own `Hash` walks the continued fraction (one big division per step, so that
/// unreduced ratios hash alike): for the 4096-bit numbers folding allows, that made
/// interning one number take milliseconds (the parse fuzzer's timeout). Every `Rational`
/// is reduced, so equal values have equal parts.
impl std::hash::Hash for Rational {
    fn hash<H: std::hash::Hasher>(&self, state: &mut H) {
        match &self.0 {
            Repr::Small(p, q) => {
                p.hash(state);
                q.hash(state);
            }
            Repr::Big(r) => {
                r.numer().hash(state);
                r.denom().hash(state);
            }
        }
    }
}

/// By value.
impl Ord for Rational {
    fn cmp(&self, other: &Rational) -> std::cmp::Ordering {
        match (&self.0, &other.0) {
            // q, s > 0: p/q against r/s is p·s against r·q, exact in 128 bits.
            (Repr::Small(p, q), Repr::Small(r, s)) => {
                if q == s {
                    p.cmp(r)
                } else {
                    (i128::from(*p) * i128::from(*s)).cmp(&(i128::from(*r) * i128::from(*q)))
                }
            }
            _ => self.big().cmp(&other.big()),
        }
    }
}

impl PartialOrd for Rational {
    fn partial_cmp(&self, other: &Rational) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

/// As the boxed big rational printed it (`Rational(Ratio { numer: 1, denom: 2 })`), whatever
/// the representation.
impl fmt::Debug for Rational {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_tuple("Rational").field(&self.big()).finish()
    }
}

impl Rational {
    /// A reduced big rational in the unique representation.
    fn from_big(r: BigRational) -> Rational {
        match (r.numer().to_i64(), r.denom().to_i64()) {
            (Some(p), Some(q)) => Rational(Repr::Small(p, q)),
            _ => Rational(Repr::Big(Box::new(r))),
        }
    }
    /// The value as a big rational.
    fn big(&self) -> std::borrow::Cow<'_, BigRational> {
        match &self.0 {
            Repr::Small(p, q) => {
                std::borrow::Cow::Owned(BigRational::new_raw(BigInt::from(*p), BigInt::from(*q)))
            }
            Repr::Big(r) => std::borrow::Cow::Borrowed(r),
        }
    }
    /// The integer `n`.
    pub fn int(n: i64) -> Rational {
        Rational(Repr::Small(n, 1))
    }
    /// The fraction `p/q`; `None` when `q` is zero.
    pub fn frac(p: i64, q: i64) -> Option<Rational> {
        if q == 0 {
            return None;
        }
        // −i64::MIN does not fit: such a sign is moved in 128 bits.
        Some(Rational::from_parts(i128::from(p), i128::from(q)).unwrap_or_else(|| {
            Rational::from_big(BigRational::new(BigInt::from(p), BigInt::from(q)))
        }))
    }
    /// Zero.
    pub fn zero() -> Rational {
        Rational::int(0)
    }
    /// One.
    pub fn one() -> Rational {
        Rational::int(1)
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
        Some(Rational::from_big(if scale >= 0 {
            BigRational::from_integer(numer * p)
        } else {
            BigRational::new(numer, p)
        }))
    }
    /// Whether this is zero.
    pub fn is_zero(&self) -> bool {
        matches!(self.0, Repr::Small(0, _))
    }
    /// Whether this is one.
    pub fn is_one(&self) -> bool {
        matches!(self.0, Repr::Small(1, 1))
    }
    /// Whether this is below zero.
    pub fn is_negative(&self) -> bool {
        match &self.0 {
            Repr::Small(p, _) => *p < 0,
            Repr::Big(r) => r.is_negative(),
        }
    }
    /// Its size: the bits of the numerator and the denominator together.
    pub fn bits(&self) -> u64 {
        match &self.0 {
            Repr::Small(p, q) => {
                u64::from(64 - p.unsigned_abs().leading_zeros())
                    + u64::from(64 - q.unsigned_abs().leading_zeros())
            }
            Repr::Big(r) => r.numer().bits() + r.denom().bits(),
        }
    }

    /// Whether the denominator is one.
    pub fn is_integer(&self) -> bool {
        match &self.0 {
            Repr::Small(_, q) => *q == 1,
            Repr::Big(r) => r.is_integer(),
        }
    }
    /// The value as an `i64` when it is an integer that fits.
    pub fn to_i64(&self) -> Option<i64> {
        match self.0 {
            Repr::Small(p, 1) => Some(p),
            _ => None,
        }
    }
    /// The nearest `f64` (the only place where the engine leaves exact arithmetic).
    pub fn to_f64(&self) -> f64 {
        match &self.0 {
            // Exact when both parts are below 2^53 (one rounding, in the division).
            Repr::Small(p, q) if p.unsigned_abs() < 1 << 53 && *q < 1 << 53 => {
                *p as f64 / *q as f64
            }
            _ => self.big().to_f64().unwrap_or(f64::NAN),
        }
    }
    /// Numerator.
    pub fn numer(&self) -> BigInt {
        match &self.0 {
            Repr::Small(p, _) => BigInt::from(*p),
            Repr::Big(r) => r.numer().clone(),
        }
    }
    /// Denominator (always positive).
    pub fn denom(&self) -> BigInt {
        match &self.0 {
            Repr::Small(_, q) => BigInt::from(*q),
            Repr::Big(r) => r.denom().clone(),
        }
    }
    /// Numerator and denominator as machine integers, when both fit (nearly always).
    pub(crate) fn small(&self) -> Option<(i64, i64)> {
        match self.0 {
            Repr::Small(p, q) => Some((p, q)),
            Repr::Big(_) => None,
        }
    }
    /// Absolute value.
    pub fn abs(&self) -> Rational {
        if self.is_negative() { -self } else { self.clone() }
    }
    /// `1/self`, `None` for zero.
    pub fn recip(&self) -> Option<Rational> {
        if self.is_zero() {
            return None;
        }
        Some(match self.0 {
            Repr::Small(p, q) => Rational::from_parts(i128::from(q), i128::from(p))
                .unwrap_or_else(|| Rational::from_big(self.big().recip())),
            Repr::Big(ref r) => Rational::from_big(r.recip()),
        })
    }
    /// The floor of `self` as an integer rational.
    pub fn floor(&self) -> Rational {
        match self.0 {
            Repr::Small(p, q) => Rational::int(p.div_euclid(q)),
            Repr::Big(ref r) => Rational::from_big(r.floor()),
        }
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
        let big = self.big();
        let bits = big.numer().bits().max(big.denom().bits());
        // A reciprocal is no larger than the number itself: always folded, so that no
        // `(p/q)^(-1)` is left for the printer to write as a division by `p/q`.
        if n.unsigned_abs() > 1 && bits > 1 && bits.saturating_mul(n.unsigned_abs()) > MAX_FOLD_BITS
        {
            return None;
        }
        let e = usize::try_from(n.unsigned_abs()).ok()?;
        let p = BigRational::new(
            num_traits::pow(big.numer().clone(), e),
            num_traits::pow(big.denom().clone(), e),
        );
        Some(Rational::from_big(if n > 0 { p } else { p.recip() }))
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
        let big = self.big();
        Some(Rational::from_big(BigRational::new(root(big.numer())?, root(big.denom())?)))
    }
}

impl Rational {
    /// `p/q` from 128-bit parts (`q ≠ 0`), reduced, the sign on the numerator; `None`
    /// when it does not fit in i64.
    fn from_parts(p: i128, q: i128) -> Option<Rational> {
        let g = gcd_u128(p.unsigned_abs(), q.unsigned_abs()).max(1) as i128;
        let (p, q) = if q < 0 { (-(p / g), -(q / g)) } else { (p / g, q / g) };
        Some(Rational(Repr::Small(i64::try_from(p).ok()?, i64::try_from(q).ok()?)))
    }
}

/// Binary GCD of two unsigned integers of one width (`gcd(0, b) = b`).
macro_rules! binary_gcd {
    ($name:ident, $t:ty) => {
        pub(crate) fn $name(mut a: $t, mut b: $t) -> $t {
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
    };
}

binary_gcd!(gcd_u64, u64);
binary_gcd!(gcd_u128, u128);

impl Rational {
    /// `p/q` (`q > 0`) from machine integers, reduced.
    fn from_i64_parts(p: i64, q: i64) -> Rational {
        if q == 1 {
            return Rational(Repr::Small(p, 1));
        }
        let g = gcd_u64(p.unsigned_abs(), q.unsigned_abs()).max(1);
        // (g divides both; i64::MIN / 1 is the only quotient that could overflow, and g
        // is then 1 or a power of two that leaves it in range.)
        let (p, q) = if g == 1 { (p, q) } else { (p / g as i64, q / g as i64) };
        Rational(Repr::Small(p, q))
    }
}

// Coefficients are small: add and multiply them as machine integers when they fit, in 128
// bits when their intermediate products do not, and in big integers only when the result
// does not fit (the result is the same normalized fraction).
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
        Rational::from_big(&*self.big() + &*rhs.big())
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
                return Rational::from_i64_parts(p, q);
            }
            let (a, b, c, d) = (i128::from(a), i128::from(b), i128::from(c), i128::from(d));
            if let Some(r) = Rational::from_parts(a * c, b * d) {
                return r;
            }
        }
        Rational::from_big(&*self.big() * &*rhs.big())
    }
}

impl std::ops::Neg for &Rational {
    type Output = Rational;
    fn neg(self) -> Rational {
        match self.0 {
            Repr::Small(p, q) if p != i64::MIN => Rational(Repr::Small(-p, q)),
            _ => Rational::from_big(-&*self.big()),
        }
    }
}

impl fmt::Display for Rational {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.0 {
            Repr::Small(p, 1) => write!(f, "{p}"),
            Repr::Small(p, q) => write!(f, "{p}/{q}"),
            Repr::Big(r) if r.is_integer() => write!(f, "{}", r.numer()),
            Repr::Big(r) => write!(f, "{}/{}", r.numer(), r.denom()),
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
                assert_eq!(a + b, Rational::from_big(&*a.big() + &*b.big()), "{a} + {b}");
                assert_eq!(a - b, Rational::from_big(&*a.big() - &*b.big()), "{a} - {b}");
                assert_eq!(a * b, Rational::from_big(&*a.big() * &*b.big()), "{a} * {b}");
                assert_eq!(a.cmp(b), a.big().cmp(&b.big()), "{a} against {b}");
                if let Some(r) = b.recip() {
                    assert_eq!(r, Rational::from_big(b.big().recip()), "1/{b}");
                }
            }
        }
    }
}

#[cfg(test)]
mod representation {
    use super::*;

    /// A value that fits machine integers is always inline, one that does not always
    /// boxed, whatever arithmetic made it: equal values are equal representations.
    #[test]
    fn the_representation_is_unique() {
        let beyond = Rational::frac(i64::MIN, -1).unwrap();
        assert!(matches!(beyond.0, Repr::Big(_)), "2^63 does not fit i64");
        let back = &beyond + &Rational::int(-1);
        assert!(matches!(back.0, Repr::Small(i64::MAX, 1)), "2^63 - 1 fits");
        assert_eq!(back, Rational::int(i64::MAX));
        let half = Rational::frac(-4, -8).unwrap();
        assert!(matches!(half.0, Repr::Small(1, 2)));
        assert_eq!(Rational::frac(3, -6), Rational::frac(-1, 2));
        assert!(Rational::frac(0, -5).unwrap().is_zero());
        assert_eq!(Rational::parse_decimal("9.81"), Rational::frac(981, 100));
        let huge = Rational::parse_decimal("1e30").unwrap();
        assert!(matches!(huge.0, Repr::Big(_)));
        assert_eq!(&huge * &huge.recip().unwrap(), Rational::one());
        assert_eq!(format!("{:?}", half), "Rational(Ratio { numer: 1, denom: 2 })");
        assert_eq!(Rational::frac(-7, 2).unwrap().floor(), Rational::int(-4));
        assert_eq!(-&Rational::int(i64::MIN), beyond);
    }
}
