//! What an expression may be: units that add up to the expected dimension, and a function
//! of the configuration only where a velocity or an input has no place.

use eom_sym::{Id, SymbolKind};

use super::Loader;
use crate::diag::Diagnostic;
use crate::raw::Text;
use crate::units::{Dim, DimError, dimension_of};

impl Loader<'_> {
    fn dim_of(&self, e: Id) -> Result<Option<Dim>, DimError> {
        dimension_of(&self.sys.exprs, e, &|s| self.dims.get(&s).copied())
    }

    /// The dimension of `e` (`None`: not all units known), reporting terms of a sum or a
    /// function's argument whose units do not add up; `what` names `e` in the hint.
    pub(super) fn check_consistent(&mut self, e: Id, t: &Text, what: &str) -> Option<Dim> {
        match self.dim_of(e) {
            Ok(d) => d,
            Err(m) => {
                let help = match m {
                    DimError::Sum { .. } => {
                        format!("in {what}: every term of a sum must have the same unit")
                    }
                    DimError::Argument { .. } => format!(
                        "in {what}: a function's argument must be dimensionless, e.g. an angle \
                         in rad"
                    ),
                };
                self.diags.push(Diagnostic::new(m.to_string(), t.span()).help(help));
                None
            }
        }
    }

    /// Checks that `e` has dimension `want` (where all its units are known).
    pub(super) fn expect_dim(&mut self, e: Id, want: Dim, t: &Text, what: &str) {
        // A bare number (`mass = "2"`) carries no unit, like a parameter without one: it
        // is not checked. Numbers inside products are dimensionless factors as usual.
        if self.sys.exprs.as_num(e).is_some() {
            return;
        }
        if let Some(d) = self.check_consistent(e, t, what)
            && d != want
        {
            let written = t.get_ref().trim();
            let help = format!("`{written}` is {d}: check the units of the names it uses");
            self.diags.push(
                Diagnostic::new(
                    format!("units do not add up: {what} is {d}, expected {want}"),
                    t.span(),
                )
                .help(help),
            );
        }
    }

    /// Reports a velocity or an input in `e`, which must depend on the coordinates (and
    /// parameters) only; whether it does.
    pub(super) fn expect_configuration(&mut self, e: Id, t: &Text, what: &str) -> bool {
        let ex = &self.sys.exprs;
        let found = ex.free_symbols(e).into_iter().find_map(|s| match ex.symbol_kind(s) {
            SymbolKind::Derivative { order, .. } => Some(match order {
                1 => format!("the velocity `dot({})`", ex.symbol_name(s)),
                2 => format!("the acceleration `ddot({})`", ex.symbol_name(s)),
                n => format!("a time derivative (of order {n}) of `{}`", ex.symbol_name(s)),
            }),
            SymbolKind::Input => Some(format!("the input `{}`", ex.symbol_name(s))),
            SymbolKind::Speed => Some(format!("the speed `{}`", ex.symbol_name(s))),
            _ => None,
        });
        let Some(found) = found else { return true };
        self.diags.push(Diagnostic::new(format!("{what} depends on {found}"), t.span()).help(
            "masses, inertias, positions and angles are functions of the coordinates and \
                 parameters; velocities come in through the kinetic energy and inputs through \
                 [[loads]]",
        ));
        false
    }
}
