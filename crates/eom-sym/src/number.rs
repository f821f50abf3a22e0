//! Exact rational numbers: arbitrary precision, so arithmetic never wraps.

use std::fmt;

use num_bigint::BigInt;
use num_integer::Integer;
use num_rational::BigRational;
use num_traits::{One, Signed, ToPrimitive, Zero};

/// Largest number of bits a folded power may have; beyond it `x^n` stays unevaluated
/// rather than building a gigantic integer.
const MAX_FOLD_BITS: u64 = 4096;

/// An exact rational number.
#[derive(Clone, PartialEq, Eq, Hash, PartialOrd, Ord, Debug)]
pub struct Rational(BigRational);

impl Rational {
    /// The integer `n`.
    pub fn int(n: i64) -> Rational {
        Rational(BigRational::from_integer(BigInt::from(n)))
    }
    /// The fraction `p/q`; `None` when `q` is zero.
    pub fn frac(p: i64, q: i64) -> Option<Rational> {
        (q != 0).then(|| Rational(BigRational::new(BigInt::from(p), BigInt::from(q))))
    }
    /// Zero.
    pub fn zero() -> Rational {
        Rational(BigRational::zero())
    }
    /// One.
    pub fn one() -> Rational {
        Rational(BigRational::one())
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
        Some(Rational(if scale >= 0 {
            BigRational::from_integer(numer * p)
        } else {
            BigRational::new(numer, p)
        }))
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
        Rational(self.0.abs())
    }
    /// `1/self`, `None` for zero.
    pub fn recip(&self) -> Option<Rational> {
        (!self.is_zero()).then(|| Rational(self.0.recip()))
    }
    /// The floor of `self` as an integer rational.
    pub fn floor(&self) -> Rational {
        Rational(self.0.floor())
    }
    /// `self^n` for an integer `n`, or `None` when it is undefined (0^-n) or would exceed
    /// the size bound (so huge exponents stay symbolic instead of exhausting memory).
    pub fn pow_int(&self, n: i64) -> Option<Rational> {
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
        Some(Rational(if n > 0 { p } else { p.recip() }))
    }
    /// The exact `q`-th root when it exists (`q ≥ 1`), e.g. `(4/9)^(1/2) = 2/3`.
    pub fn exact_root(&self, q: u32) -> Option<Rational> {
        if self.is_negative() && q.is_multiple_of(2) {
            return None;
        }
        let root = |n: &BigInt| -> Option<BigInt> {
            let r = n.abs().nth_root(q);
            (num_traits::pow(r.clone(), q as usize) == n.abs())
                .then(|| if n.is_negative() { -r } else { r })
        };
        Some(Rational(BigRational::new(root(self.0.numer())?, root(self.0.denom())?)))
    }
    /// Greatest common divisor of two integers' absolute values (as rationals).
    pub fn gcd_int(&self, other: &Rational) -> Rational {
        Rational(BigRational::from_integer(self.0.numer().gcd(other.0.numer())))
    }
}

macro_rules! binop {
    ($trait:ident, $method:ident) => {
        impl std::ops::$trait<&Rational> for &Rational {
            type Output = Rational;
            fn $method(self, rhs: &Rational) -> Rational {
                Rational(std::ops::$trait::$method(&self.0, &rhs.0))
            }
        }
    };
}
binop!(Add, add);
binop!(Sub, sub);
binop!(Mul, mul);

impl std::ops::Neg for &Rational {
    type Output = Rational;
    fn neg(self) -> Rational {
        Rational(-&self.0)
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
