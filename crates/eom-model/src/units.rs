//! Dimensional analysis: unit strings in coherent SI units, and the dimension of an
//! expression, so that a model whose units do not add up is caught before deriving.

use std::fmt;

use eom_sym::{Exprs, Id, Node, Symbol, SymbolKind};

/// A dimension as exponents of mass, length and time.
#[derive(Clone, Copy, PartialEq, Eq, Debug, Default)]
pub struct Dim(pub [i32; 3]);

impl Dim {
    /// Dimensionless.
    pub const ONE: Dim = Dim([0, 0, 0]);
    /// kg.
    pub const MASS: Dim = Dim([1, 0, 0]);
    /// m.
    pub const LENGTH: Dim = Dim([0, 1, 0]);
    /// kg m².
    pub const INERTIA: Dim = Dim([1, 2, 0]);
    /// m/s².
    pub const ACCELERATION: Dim = Dim([0, 1, -2]);
    /// N.
    pub const FORCE: Dim = Dim([1, 1, -2]);
    /// J = N m.
    pub const ENERGY: Dim = Dim([1, 2, -2]);
    /// W.
    pub const POWER: Dim = Dim([1, 2, -3]);

    // `None` when an exponent overflows (only absurd units such as `m^2147483647 m` do).
    pub(crate) fn mul(self, o: Dim) -> Option<Dim> {
        Some(Dim([
            self.0[0].checked_add(o.0[0])?,
            self.0[1].checked_add(o.0[1])?,
            self.0[2].checked_add(o.0[2])?,
        ]))
    }
    pub(crate) fn pow(self, n: i32) -> Option<Dim> {
        Some(Dim([self.0[0].checked_mul(n)?, self.0[1].checked_mul(n)?, self.0[2].checked_mul(n)?]))
    }
    pub(crate) fn div(self, o: Dim) -> Option<Dim> {
        Some(Dim([
            self.0[0].checked_sub(o.0[0])?,
            self.0[1].checked_sub(o.0[1])?,
            self.0[2].checked_sub(o.0[2])?,
        ]))
    }
}

impl fmt::Display for Dim {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if *self == Dim::ONE {
            return write!(f, "1 (dimensionless)");
        }
        let mut parts = Vec::new();
        for (sym, e) in ["kg", "m", "s"].iter().zip(self.0) {
            match e {
                0 => {}
                1 => parts.push(sym.to_string()),
                e => parts.push(format!("{sym}^{e}")),
            }
        }
        write!(f, "{}", parts.join(" "))
    }
}

/// Parses a unit string such as `kg m^2`, `m/s^2`, `N m`, `N*m/rad`, `1`, `rad`.
/// Only coherent SI units are accepted, since values are in SI units.
pub fn parse_unit(text: &str) -> Result<Dim, String> {
    unit(text).map_err(|e| e.to_string())
}

/// Why a unit string is not a unit.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) enum UnitError {
    /// A name that is not a unit; `hint` when it is a unit of another system.
    Unknown { name: String, hint: Option<&'static str> },
    /// An exponent that is not an integer, as written.
    Exponent(String),
    /// An exponent that overflows.
    TooLarge,
}

impl fmt::Display for UnitError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            UnitError::Unknown { name, hint: None } => write!(f, "unknown unit `{name}`"),
            UnitError::Unknown { name, hint: Some(h) } => write!(f, "unknown unit `{name}`; {h}"),
            UnitError::Exponent(e) => write!(f, "`{e}` is not an integer exponent"),
            UnitError::TooLarge => write!(f, "exponent too large"),
        }
    }
}

/// [`parse_unit`], with the reason as a value.
pub(crate) fn unit(text: &str) -> Result<Dim, UnitError> {
    let mut dim = Dim::ONE;
    for (k, part) in text.split('/').enumerate() {
        let mut part_dim = Dim::ONE;
        for token in part
            .split(|c: char| c.is_whitespace() || c == '*' || c == '·')
            .filter(|t| !t.is_empty())
        {
            let (name, exp) = match token.split_once('^') {
                Some((n, e)) => (
                    n,
                    e.trim_start_matches('(')
                        .trim_end_matches(')')
                        .parse::<i32>()
                        .map_err(|_| UnitError::Exponent(e.to_string()))?,
                ),
                None => (token, 1),
            };
            let base = match name {
                "kg" => Dim::MASS,
                "m" => Dim::LENGTH,
                "s" => Dim([0, 0, 1]),
                "N" => Dim::FORCE,
                "J" => Dim::ENERGY,
                "W" => Dim::POWER,
                "Hz" => Dim([0, 0, -1]),
                "Pa" => Dim([1, -1, -2]),
                "rad" | "1" => Dim::ONE,
                other => {
                    let hint = match other {
                        "mm" | "cm" | "km" => Some("values are in SI units: use m"),
                        "g" => Some("values are in SI units: use kg"),
                        "deg" | "°" => Some("angles are in rad"),
                        "ms" | "min" | "h" => Some("use s"),
                        _ => None,
                    };
                    return Err(UnitError::Unknown { name: other.to_string(), hint });
                }
            };
            part_dim = base.pow(exp).and_then(|b| part_dim.mul(b)).ok_or(UnitError::TooLarge)?;
        }
        dim = if k == 0 { part_dim } else { dim.div(part_dim).ok_or(UnitError::TooLarge)? };
    }
    Ok(dim)
}

/// Dimensions do not add up inside an expression.
#[derive(Debug)]
pub struct Mismatch {
    /// Explanation naming the terms.
    pub message: String,
}

/// The dimension of `e`, given the dimension of each symbol (`None`: unknown). `Ok(None)`
/// when some needed unit is not given; an error when terms of a sum disagree or a function
/// gets a dimensional argument.
pub fn dimension(
    ex: &Exprs,
    e: Id,
    of: &dyn Fn(Symbol) -> Option<Dim>,
) -> Result<Option<Dim>, Mismatch> {
    dimension_of(ex, e, of).map_err(|m| Mismatch { message: m.to_string() })
}

/// Where dimensions do not add up, with the expressions as text.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) enum DimError {
    /// Two terms of a sum.
    Sum { first: String, first_dim: Dim, second: String, second_dim: Dim },
    /// The argument of a function, which must be dimensionless.
    Argument { function: &'static str, argument: String, dim: Dim },
}

impl fmt::Display for DimError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            DimError::Sum { first, first_dim, second, second_dim } => {
                write!(
                    f,
                    "units do not add up: `{first}` is {first_dim} but `{second}` is {second_dim}"
                )
            }
            DimError::Argument { function, argument, dim } => {
                write!(f, "`{function}` takes a dimensionless argument, but `{argument}` is {dim}")
            }
        }
    }
}

/// [`dimension`], with the mismatch as a value.
pub(crate) fn dimension_of(
    ex: &Exprs,
    e: Id,
    of: &dyn Fn(Symbol) -> Option<Dim>,
) -> Result<Option<Dim>, DimError> {
    Ok(match ex.node(e) {
        Node::Num(_) => Some(Dim::ONE),
        Node::Sym(s) => match ex.symbol_kind(*s) {
            SymbolKind::Derivative { of: q, order } => {
                of(q).and_then(|d| d.div(Dim([0, 0, order as i32])))
            }
            _ => of(*s),
        },
        Node::Add(ts) => {
            let mut known: Option<(Id, Dim)> = None;
            for &t in ts.iter() {
                if let Some(d) = dimension_of(ex, t, of)? {
                    match known {
                        None => known = Some((t, d)),
                        Some((t0, d0)) if d0 != d => {
                            return Err(DimError::Sum {
                                first: ex.to_text(t0),
                                first_dim: d0,
                                second: ex.to_text(t),
                                second_dim: d,
                            });
                        }
                        _ => {}
                    }
                }
            }
            // A number in a sum is dimensionless; it only matters if everything else is too.
            known.map(|k| k.1)
        }
        Node::Mul(fs) => {
            let mut d = Dim::ONE;
            for &f in fs.iter() {
                match dimension_of(ex, f, of)? {
                    Some(x) => match d.mul(x) {
                        Some(p) => d = p,
                        None => return Ok(None),
                    },
                    None => return Ok(None),
                }
            }
            Some(d)
        }
        Node::Pow(b, x) => {
            let db = dimension_of(ex, *b, of)?;
            let n = ex.as_num(*x).and_then(|r| r.to_i64()).and_then(|n| i32::try_from(n).ok());
            match (db, n) {
                (Some(d), _) if d == Dim::ONE => Some(Dim::ONE),
                (Some(d), Some(n)) => d.pow(n),
                (Some(d), None) => {
                    // sqrt of an even dimension.
                    match ex.as_num(*x) {
                        Some(r)
                            if *r == eom_sym::Rational::frac(1, 2).expect("nonzero")
                                && d.0.iter().all(|e| e % 2 == 0) =>
                        {
                            Some(Dim([d.0[0] / 2, d.0[1] / 2, d.0[2] / 2]))
                        }
                        _ => None,
                    }
                }
                (None, _) => None,
            }
        }
        Node::Call(f, a) => {
            if let Some(d) = dimension_of(ex, *a, of)?
                && d != Dim::ONE
            {
                return Err(DimError::Argument {
                    function: f.name(),
                    argument: ex.to_text(*a),
                    dim: d,
                });
            }
            Some(Dim::ONE)
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn units_parse() {
        let check = |s: &str, d: [i32; 3]| assert_eq!(parse_unit(s), Ok(Dim(d)), "{s}");
        check("kg", [1, 0, 0]);
        check("kg m^2", [1, 2, 0]);
        check("m/s^2", [0, 1, -2]);
        check("N m", [1, 2, -2]);
        check("N*m*s/rad", [1, 2, -1]);
        check("rad", [0, 0, 0]);
        check("", [0, 0, 0]);
        check("m s^-1", [0, 1, -1]);
        assert!(parse_unit("mm").unwrap_err().contains("use m"));
        assert!(parse_unit("furlong").is_err());
        assert!(parse_unit("m^2147483647 m").is_err());
        assert!(parse_unit("m^-2147483648/m").is_err());
    }
}
