//! Symbols and what they stand for.

/// A symbol: an index into the symbol table of an [`Exprs`](crate::Exprs) store.
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Debug)]
pub struct Symbol(pub(crate) u32);

impl Symbol {
    /// The index of the symbol in creation order.
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// What a symbol stands for; the time derivative depends on it.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
pub enum SymbolKind {
    /// A constant of the model (a mass, a length): `d/dt = 0`.
    Parameter,
    /// A generalized coordinate `q`: `d/dt q = dot(q)`.
    Coordinate,
    /// A generalized speed `u` a model declares (a body's angular velocity component),
    /// with kinematic equations `q̇ = W(q) u`: `d/dt u = dot(u)`.
    Speed,
    /// The `order`-th time derivative of the coordinate or speed `of` (1: `dot(q)`, 2:
    /// `ddot(q)`).
    Derivative {
        /// The coordinate or speed.
        of: Symbol,
        /// How many times it is differentiated (at least 1).
        order: u8,
    },
    /// An input (a driving torque): constant for differentiation, `d/dt = 0`.
    Input,
    /// Anything else; constant in time.
    Plain,
}

#[derive(Clone, Debug)]
pub(crate) struct SymbolInfo {
    pub(crate) name: String,
    pub(crate) kind: SymbolKind,
}
