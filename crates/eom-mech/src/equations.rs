//! The hinge of the pipeline: the equations of motion `M(q) q̈ = F(q, q̇, u)`, with the
//! record of how they were derived. Every consumer reads this; nothing downstream derives.

use eom_sym::{Id, Symbol};

use crate::System;

/// Which method produced a set of equations.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Method {
    /// Lagrange's equations, eq. (9).
    Lagrange,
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
}
