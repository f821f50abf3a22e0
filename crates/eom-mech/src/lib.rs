//! # eom-mech: the mechanics of eom
//!
//! A [`System`] of planar rigid bodies and loads, built in code or loaded from a model
//! file, becomes [`Equations`] `M(q) q̈ = F(q, q̇, u)` by [`lagrange`]: kinetic energy from
//! each body's velocity and angular velocity (eq. 12), potential energy from gravity and
//! springs (eq. 11), generalized forces by virtual work (eq. 10, 14), and Lagrange's
//! equation (9) per coordinate. The [`Derivation`] keeps every intermediate step.
//!
//! [`newton`] derives the same `M` and `F` the other way, the paper's section II.A: each
//! body cut free with the reaction forces of its [`Joint`]s and [`Contact`]s as unknowns,
//! `m r̈ = ΣF` and `Θ θ̈ = ΣM` (eq. 5, 6), and the reactions eliminated (eq. 7, 8); it also
//! gives each reaction as an expression of `q`, `q̇` and `u`, and [`compare`] says whether
//! two derivations agree.
//!
//! The paper's point, as code: a torque on the wheel alone and a motor whose stator sits on
//! the rod are different loads, and they give different equations.
//!
//! ```
//! use eom_mech::{Load, PlanarBody, System, lagrange};
//!
//! // A pendulum: a point mass on a massless rod of length l, angle phi from the vertical.
//! let mut sys = System::new("pendulum", "Simple pendulum");
//! let m = sys.add_parameter("m", 1.0, "kg", "Mass").unwrap();
//! let l = sys.add_parameter("l", 0.5, "m", "Length").unwrap();
//! let g = sys.add_parameter("g", 9.81, "m/s^2", "Gravity").unwrap();
//! let phi = sys.add_coordinate("phi", "rad", "Angle").unwrap();
//! let ex = &mut sys.exprs;
//! let (s, c) = (ex.sin(phi), ex.cos(phi));
//! let x = ex.mul2(l, s);
//! let y = ex.mul2(l, c);
//! let y = ex.neg(y);
//! let down = ex.neg(g);
//! let zero = ex.zero();
//! sys.set_gravity([zero, down]);
//! sys.add_planar_body(PlanarBody {
//!     name: "bob".into(),
//!     mass: m,
//!     inertia: None,
//!     position: [x, y],
//!     angle: None,
//!     description: String::new(),
//! })
//! .unwrap();
//! let eq = lagrange(&sys).unwrap();
//! let ex = &eq.system.exprs;
//! assert_eq!(ex.to_text(eq.mass_matrix[0][0]), "l^2*m");
//! assert_eq!(ex.to_text(eq.forcing[0]), "-g*l*m*sin(phi)");
//! ```
#![warn(missing_docs)]

pub mod chain;
mod check;
mod compare;
mod composite;
mod constraint;
mod energy;
mod equations;
mod error;
mod inertial;
mod joint;
mod kane;
mod kinematic_equations;
mod kinematics;
mod lagrange;
mod newton;
mod partials;
mod shape;
mod skeleton;
mod source;
mod space;
mod speeds;
mod state;
mod system;
mod terms;
mod virtual_work;

pub use compare::{Agreement, compare};
pub use constraint::{
    ConfigurationConstraint, ConstraintRow, Constraints, RowOrigin, VelocityConstraint, Wheel,
    WheelContact, check_velocity_constraints,
};
pub use equations::{
    BodyTerms, BodyTorque, Derivation, Equations, Form, LagrangeTerms, LoadClass, LoadTerms,
    Method, PointForce,
};
pub use error::MechError;
pub use joint::{Contact, ContactKind, Joint, JointKind, ReactionComponent, ReactionPart};
pub use kane::kane;
pub use kinematics::{CheckKind, Constraint, PointCheck, check_constraints};
pub use lagrange::{lagrange, lagrange_in};
pub use newton::{
    Axis, BodyForce, CRAMER_MAX, ForceOrigin, FreeBody, FreeBodyEquation, FreeTorque,
    FrictionCheck, NewtonTerms, Reaction, ReactionAxis, ReducedEquation, Substitution, newton,
};
pub use shape::{Part, Shape};
pub use source::{LOCATE_BUDGET, Largest, Source, largest_canonical};
pub use space::{Axis3, Frame, FrameTerms, Mat3, Orientation, Vec3, frame_terms, mat_vec};
pub use state::{Block, State};
pub use system::{Body, Definition, Load, LoadKind, Parameter, PlanarBody, Quantity, System};
pub use terms::kane::{KaneBody, KaneTerms};
