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

/// `Σ_k Π_j products[k][j]` of canonical factors, multiplied out in the polynomial form and
/// put in canonical form, as Kane's method does for a spatial body.
pub fn by_polynomial_form(ex: &mut Exprs, products: &[&[Id]]) -> Id {
    use eom_sym::TrigForm::Polynomial;
    let poly: Vec<Vec<Id>> = products
        .iter()
        .map(|fs| fs.iter().map(|&f| ex.in_trig_form(Polynomial, f)).collect())
        .collect();
    let refs: Vec<&[Id]> = poly.iter().map(Vec::as_slice).collect();
    let sum = ex.sum_of_products_in(Polynomial, &refs);
    ex.canonical_from(Polynomial, sum)
}
