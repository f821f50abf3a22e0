//! The hinge of the pipeline: the equations of motion `M(q) u̇ = F(q, u, t)` over a
//! [`State`], with the record of how they were derived. Every consumer reads this; nothing
//! downstream derives.

use eom_sym::{Id, Symbol};

use crate::terms::kane::KaneTerms;
use crate::terms::newton::{NewtonTerms, Reaction};
use crate::{State, System};

/// Which method produced a set of equations.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Method {
    /// Lagrange's equations, eq. (9).
    Lagrange,
    /// Newton–Euler: a free body per body with the reaction forces of joints and
    /// contacts as unknowns, eq. (5)–(8).
    Newton,
    /// Kane's method: partial velocities, generalized active and inertia forces,
    /// `F_r + F_r* = 0`.
    Kane,
}

impl Method {
    /// The method's name as on the command line and in JSON: `lagrange`, `newton`,
    /// `kane`.
    pub fn name(self) -> &'static str {
        match self {
            Method::Lagrange => "lagrange",
            Method::Newton => "newton",
            Method::Kane => "kane",
        }
    }
}

/// In which form a derivation keeps its expressions.
///
/// The canonical form multiplies everything out, which proves equalities by comparing
/// nodes and reads as a teacher writes, but grows with the choice of coordinates: the mass
/// matrix of a chain in relative angles has `O(n⁵)` terms. The working form keeps the
/// expressions as they are built (velocities as time derivatives of positions, products of
/// sums as products), shared in the DAG, so the equations stay polynomial in size and code
/// generation computes each shared node once; equalities are then proved by the randomized
/// identity test ([`eom_sym::Exprs::equivalent`]).
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Form {
    /// Every expression canonical.
    Canonical,
    /// Expressions as built, not multiplied out.
    Working,
}

impl Form {
    /// `e` in this form: its canonical form, or `e` as it is.
    pub(crate) fn of(self, ex: &mut eom_sym::Exprs, e: Id) -> Id {
        match self {
            Form::Canonical => ex.canonical(e),
            Form::Working => e,
        }
    }

    /// The product of expressions in this form.
    pub(crate) fn product(self, ex: &mut eom_sym::Exprs, factors: &[Id]) -> Id {
        match self {
            Form::Canonical => ex.canonical_product(factors),
            Form::Working => ex.mul(factors),
        }
    }
}

/// The equations of motion `M(q) u̇ = F(q, u, t)` of a system, over its [`State`].
#[derive(Clone, Debug)]
pub struct Equations {
    /// The system, whose store holds every expression below.
    pub system: System,
    /// The state: coordinates, speeds, their rates, the kinematic equations.
    pub state: State,
    /// The form of every expression below.
    pub form: Form,
    /// The mass matrix `M(q)`, symmetric, rows and columns in the order of the speeds.
    pub mass_matrix: Vec<Vec<Id>>,
    /// The forcing `F(q, u, t)`.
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
    /// Each body's kinematics and energies (every method computes them).
    pub bodies: Vec<BodyTerms>,
    /// Each frame's rotation and angular velocity.
    pub frames: Vec<crate::FrameTerms>,
    /// Each load's virtual work (every method computes it).
    pub loads: Vec<LoadTerms>,
    /// The velocity constraints `A(q) u = b(q)` and the dependent speeds they determine
    /// (`None` without constraints). `M` and `F` above are over all the speeds, free; the
    /// motion is theirs with the constraint forces that keep `A u = b`.
    pub constraints: Option<crate::Constraints>,
    /// The steps particular to the method that derived the equations.
    pub derivation: Derivation,
}

/// The steps of a derivation that are particular to its method, every expression in
/// canonical form.
#[derive(Clone, Debug)]
pub enum Derivation {
    /// Lagrange's equation (9), its terms per coordinate.
    Lagrange(Vec<LagrangeTerms>),
    /// Newton–Euler: the free bodies, the reactions and their elimination.
    Newton(Box<NewtonTerms>),
    /// Kane's method: partial velocities, `F_r` and `F_r*` (empty in the working form).
    Kane(Box<KaneTerms>),
}

impl Equations {
    /// How the equations were derived.
    pub fn method(&self) -> Method {
        match self.derivation {
            Derivation::Lagrange(_) => Method::Lagrange,
            Derivation::Newton(_) => Method::Newton,
            Derivation::Kane(_) => Method::Kane,
        }
    }

    /// The terms of Lagrange's equation per coordinate, if Lagrange derived these.
    pub fn lagrange_terms(&self) -> Option<&[LagrangeTerms]> {
        match &self.derivation {
            Derivation::Lagrange(terms) => Some(terms),
            _ => None,
        }
    }

    /// Kane's steps, if Kane's method derived these (empty in the working form).
    pub fn kane_terms(&self) -> Option<&KaneTerms> {
        match &self.derivation {
            Derivation::Kane(terms) => Some(terms),
            _ => None,
        }
    }

    /// The Newton–Euler record, if Newton–Euler derived these.
    pub fn newton_terms(&self) -> Option<&NewtonTerms> {
        match &self.derivation {
            Derivation::Newton(terms) => Some(terms),
            _ => None,
        }
    }

    /// The reactions of the joints and contacts, solved (Newton–Euler; none for Lagrange,
    /// whose equations never contain them).
    pub fn reactions(&self) -> &[Reaction] {
        self.newton_terms().map_or(&[], |n| &n.reactions)
    }

    /// The reaction of that name.
    pub fn reaction(&self, name: &str) -> Option<&Reaction> {
        self.reactions().iter().find(|r| r.name == name)
    }

    /// The coordinates' symbols, in order.
    pub fn coordinates(&self) -> Vec<Symbol> {
        self.state.coordinates.clone()
    }

    /// The inputs' symbols, in order.
    pub fn inputs(&self) -> Vec<Symbol> {
        self.system.inputs.iter().map(|c| c.symbol).collect()
    }

    /// Number of coordinates.
    pub fn dof(&self) -> usize {
        self.state.n_coordinates()
    }
}

/// A body's kinematics and energies.
#[derive(Clone, Debug)]
pub struct BodyTerms {
    /// The body's name.
    pub name: String,
    /// Centre-of-mass position, ground components.
    pub position: crate::Vec3,
    /// Centre-of-mass velocity, ground components.
    pub velocity: crate::Vec3,
    /// Angular velocity in the body frame's components (`None` for a point mass).
    pub angular_velocity: Option<crate::Vec3>,
    /// `½ m v·v + ½ ω·I ω`.
    pub kinetic_energy: Id,
    /// Gravitational potential energy `−m g·r`.
    pub potential_energy: Id,
}

/// A force at a point, as it enters eq. (10).
#[derive(Clone, Debug)]
pub struct PointForce {
    /// `F_k`, ground components.
    pub force: crate::Vec3,
    /// `r_k`, ground components.
    pub point: crate::Vec3,
}

/// A torque on a body, in the body frame's components.
#[derive(Clone, Debug)]
pub struct BodyTorque {
    /// The body.
    pub body: String,
    /// The torque, body-frame components.
    pub torque: crate::Vec3,
}

/// What a load is, as a report names it.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum LoadClass {
    /// A force at a point.
    Force,
    /// A torque on one body.
    Torque,
    /// A torque on one body and its reaction on another.
    Motor,
    /// A torque as the force couple of eq. (13).
    Couple,
    /// A spring.
    Spring,
    /// A damper.
    Damper,
    /// A generalized force given per coordinate.
    Generalized,
}

impl LoadClass {
    /// In words: `force`, `torque`, `motor`, `couple`, `spring`, `damper`,
    /// `generalized force`.
    pub fn name(self) -> &'static str {
        match self {
            LoadClass::Force => "force",
            LoadClass::Torque => "torque",
            LoadClass::Motor => "motor",
            LoadClass::Couple => "couple",
            LoadClass::Spring => "spring",
            LoadClass::Damper => "damper",
            LoadClass::Generalized => "generalized force",
        }
    }
}

/// A load's contribution, with the intermediate quantities a report shows.
#[derive(Clone, Debug)]
pub struct LoadTerms {
    /// The load's name.
    pub name: String,
    /// Its description from the model (may be empty).
    pub description: String,
    /// What kind of load it is.
    pub class: LoadClass,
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
