//! The hinge of the pipeline: the equations of motion `M(q) q̈ = F(q, q̇, u)`, with the
//! record of how they were derived. Every consumer reads this; nothing downstream derives.

use eom_sym::{Id, Symbol};

use crate::System;

/// Which method produced a set of equations.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Method {
    /// Lagrange's equations, eq. (9).
    Lagrange,
    /// Newton–Euler: a free body per body with the reaction forces of joints and
    /// contacts as unknowns, eq. (5)–(8).
    Newton,
}

impl Method {
    /// The method's name as on the command line and in JSON: `lagrange`, `newton`.
    pub fn name(self) -> &'static str {
        match self {
            Method::Lagrange => "lagrange",
            Method::Newton => "newton",
        }
    }
}

/// The equations of motion `M(q) q̈ = F(q, q̇, u)` of a system.
#[derive(Clone, Debug)]
pub struct Equations {
    /// The system, whose store holds every expression below.
    pub system: System,
    /// How the equations were derived.
    pub method: Method,
    /// `q̇`, in coordinate order.
    pub velocities: Vec<Symbol>,
    /// `q̈`, in coordinate order.
    pub accelerations: Vec<Symbol>,
    /// The mass matrix `M(q)`, symmetric, rows and columns in coordinate order.
    pub mass_matrix: Vec<Vec<Id>>,
    /// The forcing `F(q, q̇, u)`.
    pub forcing: Vec<Id>,
    /// `B = ∂F/∂u` where `F` is affine in the inputs (`None` otherwise).
    pub input_matrix: Option<Vec<Vec<Id>>>,
    /// Kinetic energy `K`.
    pub kinetic_energy: Id,
    /// Potential energy `Π`.
    pub potential_energy: Id,
    /// Rayleigh dissipation function `R` (zero without dampers).
    pub dissipation: Id,
    /// Generalized forces `Q`, one per coordinate (dampers included).
    pub generalized_forces: Vec<Id>,
    /// The reaction forces of the joints and contacts, solved (Newton–Euler; empty for
    /// Lagrange, whose equations never contain them).
    pub reactions: Vec<Reaction>,
    /// Every step of the derivation, for reports.
    pub derivation: Derivation,
}

impl Equations {
    /// The coordinates' symbols, in order.
    pub fn coordinates(&self) -> Vec<Symbol> {
        self.system.coordinates.iter().map(|c| c.symbol).collect()
    }

    /// The inputs' symbols, in order.
    pub fn inputs(&self) -> Vec<Symbol> {
        self.system.inputs.iter().map(|c| c.symbol).collect()
    }

    /// Number of coordinates.
    pub fn dof(&self) -> usize {
        self.system.coordinates.len()
    }

    /// The reaction of that name.
    pub fn reaction(&self, name: &str) -> Option<&Reaction> {
        self.reactions.iter().find(|r| r.name == name)
    }
}

/// A reaction force component of a joint or contact, an unknown of Newton–Euler, solved.
#[derive(Clone, Debug)]
pub struct Reaction {
    /// Its name, e.g. `F_x`.
    pub name: String,
    /// Its symbol in the store (a plain symbol).
    pub symbol: Symbol,
    /// The joint or contact it belongs to.
    pub of: String,
    /// Which component: `x`, `y` (joints), `tangential`, `normal` (contacts).
    pub component: &'static str,
    /// Whether the force component is minus the unknown (`"-F_x"` in the model).
    pub negated: bool,
    /// The reaction in terms of `q̈`, `q̇`, `q` and `u`, from the free-body equations.
    pub in_accelerations: Id,
    /// The reaction in terms of `q`, `q̇` and `u` alone, `q̈ = M⁻¹F` substituted by
    /// Cramer's rule; `None` for more than [`CRAMER_MAX`] coordinates.
    pub value: Option<Id>,
    /// `det M` times the reaction: `value` is `numerator / det M` (Cramer's rule).
    pub numerator: Option<Id>,
}

/// The largest number of coordinates for which reactions are given in terms of `q`, `q̇`
/// and `u` (Cramer's rule on `M q̈ = F`); above it they stay in terms of `q̈`.
pub const CRAMER_MAX: usize = 3;

/// Which component of a body's balance a free-body equation is.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Axis {
    /// `m ẍ = ΣF_x`.
    X,
    /// `m ÿ = ΣF_y`.
    Y,
    /// `Θ θ̈ = ΣM` about the centre of mass.
    Rotation,
}

/// A force on a free body, with its moment about the body's centre of mass.
#[derive(Clone, Debug)]
pub struct BodyForce {
    /// Where it comes from: `gravity`, a load's name, a joint's or contact's name.
    pub source: String,
    /// Whether it is a reaction (of a joint or contact).
    pub reaction: bool,
    /// The force `[F_x, F_y]`.
    pub force: [Id; 2],
    /// Its point of application (`None`: the centre of mass).
    pub point: Option<[Id; 2]>,
    /// `(p − r) × F` about the centre of mass (zero for a point mass).
    pub moment: Id,
}

/// One body cut free: its accelerations and every force and torque on it.
#[derive(Clone, Debug)]
pub struct FreeBody {
    /// The body's name.
    pub body: String,
    /// Mass.
    pub mass: Id,
    /// Moment of inertia (`None` for a point mass or a body without inertia).
    pub inertia: Option<Id>,
    /// `r̈`, the second time derivative of the centre-of-mass position.
    pub acceleration: [Id; 2],
    /// `θ̈`, if the body has an angle.
    pub angular_acceleration: Option<Id>,
    /// Forces, gravity first, then loads, then reactions.
    pub forces: Vec<BodyForce>,
    /// Torques: `(source, torque)`.
    pub torques: Vec<(String, Id)>,
}

/// One free-body equation `lhs = rhs` (the paper's eq. 5 and 6).
#[derive(Clone, Debug)]
pub struct FreeBodyEquation {
    /// Index into [`NewtonTerms::free_bodies`].
    pub body: usize,
    /// Which balance.
    pub axis: Axis,
    /// `m r̈` or `Θ θ̈`, in terms of `q̈`.
    pub lhs: Id,
    /// The sum of forces or moments, reactions as unknowns.
    pub rhs: Id,
}

/// A reaction solved from one free-body equation and substituted into the others.
#[derive(Clone, Debug)]
pub struct Substitution {
    /// Index into [`Equations::reactions`].
    pub reaction: usize,
    /// Index into [`NewtonTerms::equations`]: the equation it was solved from.
    pub equation: usize,
    /// The coefficient divided by (a number where possible).
    pub pivot: Id,
    /// The reaction from that equation as written, other reactions kept.
    pub as_written: Id,
}

/// A free-body equation left after the reactions are eliminated (the paper's 7 and 8).
#[derive(Clone, Debug)]
pub struct ReducedEquation {
    /// Index into [`NewtonTerms::equations`].
    pub equation: usize,
    /// Its right-hand side with every reaction substituted.
    pub rhs: Id,
}

/// A kinematic check of a joint, contact or force: the velocity of its point.
#[derive(Clone, Debug)]
pub struct PointCheck {
    /// The joint, contact or load.
    pub of: String,
    /// `joint`, `rolling contact`, `sliding contact` or `force`.
    pub kind: &'static str,
    /// The point.
    pub point: [Id; 2],
    /// `d/dt` of the point.
    pub point_velocity: [Id; 2],
    /// The velocity of the material point there, per body (`ground`: zero).
    pub body_velocities: Vec<(String, [Id; 2])>,
}

/// What rolling without slip needs of a contact's friction.
#[derive(Clone, Debug)]
pub struct FrictionCheck {
    /// The contact.
    pub contact: String,
    /// The tangential force on the body.
    pub tangential: Id,
    /// The normal force on the body (rolling needs it positive).
    pub normal: Id,
    /// `|F_T| / F_N`: the static friction coefficient rolling needs at least.
    pub ratio: Id,
    /// Whether the expressions are in terms of `q̈` (more than [`CRAMER_MAX`] coordinates)
    /// rather than `q`, `q̇` and `u` alone.
    pub in_accelerations: bool,
}

/// The steps of a Newton–Euler derivation.
#[derive(Clone, Debug, Default)]
pub struct NewtonTerms {
    /// Every body cut free.
    pub free_bodies: Vec<FreeBody>,
    /// The free-body equations, per body `x`, `y`, rotation (eq. 5, 6).
    pub equations: Vec<FreeBodyEquation>,
    /// The kinematic checks of joints, contacts and forces.
    pub checks: Vec<PointCheck>,
    /// The reactions eliminated, in order.
    pub substitutions: Vec<Substitution>,
    /// The equations left, simplest first (eq. 7, 8).
    pub reduced: Vec<ReducedEquation>,
    /// `det M`, the denominator of Cramer's rule (`None` above [`CRAMER_MAX`] coordinates).
    pub determinant: Option<Id>,
    /// Per rolling contact.
    pub friction: Vec<FrictionCheck>,
}

/// A body's kinematics and energies.
#[derive(Clone, Debug)]
pub struct BodyTerms {
    /// The body's name.
    pub name: String,
    /// Centre-of-mass position.
    pub position: [Id; 2],
    /// Centre-of-mass velocity.
    pub velocity: [Id; 2],
    /// Angle, if the body has one.
    pub angle: Option<Id>,
    /// Angular velocity, if the body has an angle.
    pub angular_velocity: Option<Id>,
    /// `½ m v·v + ½ Θ ω²`.
    pub kinetic_energy: Id,
    /// Gravitational potential energy `−m g·r`.
    pub potential_energy: Id,
}

/// A force at a point, as it enters eq. (10).
#[derive(Clone, Debug)]
pub struct PointForce {
    /// `F_k`.
    pub force: [Id; 2],
    /// `r_k`.
    pub point: [Id; 2],
}

/// A torque on a body's angle.
#[derive(Clone, Debug)]
pub struct BodyTorque {
    /// The body.
    pub body: String,
    /// The torque acting on it.
    pub torque: Id,
    /// The body's angle.
    pub angle: Id,
}

/// A load's contribution, with the intermediate quantities a report shows.
#[derive(Clone, Debug)]
pub struct LoadTerms {
    /// The load's name.
    pub name: String,
    /// Its description from the model (may be empty).
    pub description: String,
    /// What kind of load it is, in words (`"torque"`, `"couple"`, …).
    pub kind: &'static str,
    /// Forces at points (a force, or the two forces of a couple, eq. 13).
    pub forces: Vec<PointForce>,
    /// Torques on bodies (a torque, and its reaction).
    pub torques: Vec<BodyTorque>,
    /// Potential energy it adds (springs).
    pub potential: Option<Id>,
    /// Dissipation function it adds (dampers).
    pub dissipation: Option<Id>,
    /// Its generalized force for each coordinate.
    pub generalized: Vec<Id>,
}

/// The terms of Lagrange's equation (9) for one coordinate.
#[derive(Clone, Debug)]
pub struct LagrangeTerms {
    /// `∂K/∂q̇ᵢ`.
    pub dk_dqd: Id,
    /// `d/dt ∂K/∂q̇ᵢ`.
    pub ddt_dk_dqd: Id,
    /// `∂K/∂qᵢ`.
    pub dk_dq: Id,
    /// `∂Π/∂qᵢ`.
    pub dpi_dq: Id,
    /// `Qᵢ`.
    pub generalized_force: Id,
}

/// The record of a derivation, every expression in canonical form.
#[derive(Clone, Debug, Default)]
pub struct Derivation {
    /// Per body.
    pub bodies: Vec<BodyTerms>,
    /// Per load.
    pub loads: Vec<LoadTerms>,
    /// Per coordinate (Lagrange).
    pub lagrange: Vec<LagrangeTerms>,
    /// The free bodies, reactions and their elimination (Newton–Euler).
    pub newton: Option<NewtonTerms>,
}
