//! Integration tests of eom-sym: canonical form, derivatives, and the paper's Lagrange terms.

mod canon;
mod diff;
mod identity;
mod paper;
mod props;

use eom_sym::{Exprs, Id};

/// A store with the paper's symbols: coordinates `x`, `phi`; parameters; input `T`.
pub fn paper_store() -> Exprs {
    let mut ex = Exprs::new();
    for c in ["x", "phi", "y"] {
        ex.coordinate(c);
    }
    for p in ["m_r", "m_w", "Theta_r", "Theta_w", "l", "r", "g", "a", "b"] {
        ex.parameter(p);
    }
    ex.input("T");
    ex
}

/// Looks a declared symbol up as an expression.
pub fn s(ex: &mut Exprs, name: &str) -> Id {
    let sym = ex.lookup(name).unwrap_or_else(|| panic!("no symbol {name}"));
    ex.sym(sym)
}
