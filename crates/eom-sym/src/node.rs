//! The nodes of the expression DAG.

use crate::{Rational, Symbol};

/// A node of the expression DAG: an index into an [`Exprs`](crate::Exprs) store. Children
/// always have smaller ids than their parents, and equal expressions are one node, so
/// comparing two `Id`s compares the expressions structurally.
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Debug)]
pub struct Id(pub(crate) u32);

impl Id {
    /// The position of the node in the store.
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// A function of one argument.
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Debug)]
pub enum Func {
    /// Sine.
    Sin,
    /// Cosine.
    Cos,
    /// Tangent.
    Tan,
    /// Exponential.
    Exp,
    /// Natural logarithm.
    Ln,
}

impl Func {
    /// The function's name in the expression syntax.
    pub fn name(self) -> &'static str {
        match self {
            Func::Sin => "sin",
            Func::Cos => "cos",
            Func::Tan => "tan",
            Func::Exp => "exp",
            Func::Ln => "ln",
        }
    }
    /// The function's place among the functions in the order of their names (`cos`, `exp`,
    /// `ln`, `sin`, `tan`), the order in which [`crate::Exprs::cmp`] puts calls of two.
    pub(crate) fn name_rank(self) -> u64 {
        match self {
            Func::Cos => 0,
            Func::Exp => 1,
            Func::Ln => 2,
            Func::Sin => 3,
            Func::Tan => 4,
        }
    }

    /// The function with that name, if any (`sqrt` is a power, not a `Func`).
    pub fn from_name(name: &str) -> Option<Func> {
        Some(match name {
            "sin" => Func::Sin,
            "cos" => Func::Cos,
            "tan" => Func::Tan,
            "exp" => Func::Exp,
            "ln" => Func::Ln,
            _ => return None,
        })
    }
}

/// One node. Sums and products are flat, with their operands in canonical order, and hold a
/// number only as their first operand.
#[derive(Clone, PartialEq, Eq, Hash, Debug)]
pub enum Node {
    /// An exact rational number.
    Num(Rational),
    /// A symbol.
    Sym(Symbol),
    /// A sum of at least two terms.
    Add(Box<[Id]>),
    /// A product of at least two factors.
    Mul(Box<[Id]>),
    /// `base ^ exponent`.
    Pow(Id, Id),
    /// A function applied to an argument.
    Call(Func, Id),
}

#[cfg(test)]
mod tests {
    use super::Func;

    #[test]
    fn functions_rank_in_the_order_of_their_names() {
        let all = [Func::Sin, Func::Cos, Func::Tan, Func::Exp, Func::Ln];
        for f in all {
            for g in all {
                assert_eq!(
                    f.name_rank().cmp(&g.name_rank()),
                    f.name().cmp(g.name()),
                    "{f:?} {g:?}"
                );
            }
        }
    }
}
