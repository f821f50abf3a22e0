//! The state of a set of equations of motion: what is integrated, in which order, and how
//! the coordinates move with the speeds.
//!
//! Every consumer (code generation, the tape, simulation, linearization, reports) reads the
//! layout from here; none of them assumes that the speeds are the coordinates' rates or
//! that the state has `2n` entries.

use eom_sym::{Exprs, Id, Symbol, SymbolKind};

/// The state `x = [q, u]` of `M(q) u̇ = F(q, u, t)` and `q̇ = W(q) u + w(q, t)`.
///
/// - `q`, the generalized coordinates, in model order;
/// - `u`, the generalized speeds; by default `uᵢ = q̇ᵢ` (then the kinematic differential
///   equations are `q̇ᵢ = uᵢ`, `W = 1`, `w = 0`);
/// - `u̇`, the speeds' rates, the unknowns of `M u̇ = F`.
///
/// Further blocks of the state extend this layout, after `u`: first-order states that are
/// not mechanical (a motor's current `i` with `L di/dt = …`), and speeds that constraints
/// make dependent (solved from `A(q) u = b` rather than integrated). Consumers build `ẋ` block
/// by block from [`State::blocks`], so a new block is a new arm there.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct State {
    /// The coordinates `q`.
    pub coordinates: Vec<Symbol>,
    /// The generalized speeds `u`, the unknowns of the kinematic equations' right-hand side.
    pub speeds: Vec<Symbol>,
    /// `u̇`, in the order of the speeds: `M` and `F` are over these.
    pub speed_rates: Vec<Symbol>,
    /// The kinematic differential equations: `q̇ᵢ = kinematic[i]`, expressions of `q`,
    /// `u` (and time), one per coordinate.
    pub kinematic: Vec<Id>,
}

/// One block of the state vector, in order.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Block {
    /// The coordinates, with rates `q̇ = kinematic`.
    Coordinates,
    /// The generalized speeds, with rates `u̇ = M⁻¹ F`.
    Speeds,
}

impl State {
    /// The layout with the coordinates' rates as speeds: `uᵢ = q̇ᵢ`, `u̇ᵢ = q̈ᵢ`.
    pub fn velocities(ex: &mut Exprs, coordinates: &[Symbol]) -> State {
        let speeds: Vec<Symbol> = coordinates
            .iter()
            .map(|&q| ex.derivative(q, 1).expect("a coordinate has a rate"))
            .collect();
        let speed_rates: Vec<Symbol> = coordinates
            .iter()
            .map(|&q| ex.derivative(q, 2).expect("a coordinate has an acceleration"))
            .collect();
        let kinematic = speeds.iter().map(|&u| ex.sym(u)).collect();
        State { coordinates: coordinates.to_vec(), speeds, speed_rates, kinematic }
    }

    /// The blocks of `x`, in order.
    pub fn blocks(&self) -> [Block; 2] {
        [Block::Coordinates, Block::Speeds]
    }

    /// Number of coordinates.
    pub fn n_coordinates(&self) -> usize {
        self.coordinates.len()
    }

    /// Number of generalized speeds (the size of `M`).
    pub fn n_speeds(&self) -> usize {
        self.speeds.len()
    }

    /// Number of states, the length of `x`.
    pub fn len(&self) -> usize {
        self.coordinates.len() + self.speeds.len()
    }

    /// Whether the state is empty (never, for derived equations).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Where each block starts in `x`, and its length.
    pub fn range(&self, block: Block) -> std::ops::Range<usize> {
        let nq = self.coordinates.len();
        match block {
            Block::Coordinates => 0..nq,
            Block::Speeds => nq..nq + self.speeds.len(),
        }
    }

    /// The symbols of `x`, in order.
    pub fn symbols(&self) -> Vec<Symbol> {
        self.coordinates.iter().chain(&self.speeds).copied().collect()
    }

    /// Whether coordinate `i`'s kinematic equation is `q̇ᵢ = uᵢ` (its rate is a speed of the
    /// state as it is).
    fn is_identity(&self, ex: &Exprs, i: usize) -> bool {
        ex.as_sym(self.kinematic[i]) == self.speeds.get(i).copied()
    }

    /// Whether every kinematic equation is `q̇ᵢ = uᵢ`.
    pub fn identity_kinematics(&self, ex: &Exprs) -> bool {
        self.coordinates.len() == self.speeds.len()
            && (0..self.coordinates.len()).all(|i| self.is_identity(ex, i))
    }

    /// The name of speed `i`: `<coordinate>_dot` for a coordinate's rate, else the speed's
    /// own name (the names of state columns and of `Dynamics::state_names`).
    fn speed_name(&self, ex: &Exprs, i: usize) -> String {
        let s = self.speeds[i];
        match ex.symbol_kind(s) {
            SymbolKind::Derivative { of, order: 1 } => format!("{}_dot", ex.symbol_name(of)),
            _ => ex.symbol_name(s).to_string(),
        }
    }

    /// The names of `ẋ`, in order: `<coordinate>_dot`, then each speed's rate
    /// (`<coordinate>_ddot` for a coordinate's rate, else `<speed>_dot`).
    pub fn rate_names(&self, ex: &Exprs) -> Vec<String> {
        let mut names: Vec<String> =
            self.coordinates.iter().map(|&q| format!("{}_dot", ex.symbol_name(q))).collect();
        names.extend(self.speeds.iter().map(|&s| match ex.symbol_kind(s) {
            SymbolKind::Derivative { of, order: 1 } => format!("{}_ddot", ex.symbol_name(of)),
            _ => format!("{}_dot", ex.symbol_name(s)),
        }));
        names
    }

    /// The names of `x`, in order: the coordinates, then the speeds.
    pub fn names(&self, ex: &Exprs) -> Vec<String> {
        let mut names: Vec<String> =
            self.coordinates.iter().map(|&q| ex.symbol_name(q).to_string()).collect();
        names.extend((0..self.speeds.len()).map(|i| self.speed_name(ex, i)));
        names
    }
}
