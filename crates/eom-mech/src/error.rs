//! Errors of the mechanics layer.

/// An error found while checking or deriving a system.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MechError {
    /// A name is declared twice.
    #[error("`{name}` is declared twice")]
    Duplicate {
        /// The name.
        name: String,
    },
    /// A frame or body names a frame that does not exist.
    #[error("`{of}` names the frame `{name}`, which is not declared")]
    UnknownFrame {
        /// The frame named.
        name: String,
        /// Who names it.
        of: String,
    },
    /// Frames whose parents form a cycle.
    #[error("the frames {} are each other's parents: a cycle, where every frame must descend from the ground", frames.join(" → "))]
    FrameCycle {
        /// The frames of the cycle, the first repeated at the end.
        frames: Vec<String>,
    },
    /// A planar load or body in a spatial model, or a spatial one in a planar model.
    #[error("{0}")]
    Dimension(String),
    /// A load names a body that does not exist.
    #[error("no body named `{name}`")]
    UnknownBody {
        /// The name.
        name: String,
    },
    /// A generalized force names a coordinate that does not exist.
    #[error("no coordinate named `{name}`")]
    UnknownCoordinate {
        /// The name.
        name: String,
    },
    /// A torque or couple acts on a body that has no angle.
    #[error("body `{body}` has no angle, so load `{load}` cannot turn it")]
    BodyWithoutAngle {
        /// The body.
        body: String,
        /// The load.
        load: String,
    },
    /// The system has no coordinate.
    #[error("the system has no coordinates")]
    NoCoordinates,
    /// No body moves with this coordinate, so its row of the mass matrix is zero.
    #[error("no body depends on coordinate `{name}`: its row of the mass matrix is zero")]
    UnusedCoordinate {
        /// The coordinate.
        name: String,
    },
    /// The mass matrix is not symmetric (a bug in the derivation if it ever happens).
    #[error("the mass matrix is not symmetric: M[{i}][{j}] ≠ M[{j}][{i}]")]
    Asymmetric {
        /// Row.
        i: usize,
        /// Column.
        j: usize,
    },
    /// The mass matrix is not positive definite at the parameter values.
    #[error(
        "the mass matrix is not positive definite at the model's parameter values (at {at}); check masses and inertias"
    )]
    NotPositiveDefinite {
        /// The configuration, as `name = value` pairs.
        at: String,
    },
    /// A joint joins a body to itself (or the ground to the ground).
    #[error(
        "joint `{joint}` joins `{body}` to itself: a joint is between two different bodies, or a body and the ground"
    )]
    JointSameBody {
        /// The joint.
        joint: String,
        /// The body.
        body: String,
    },
    /// Declared speeds whose kinematic equations are not `q̇ = W(q) u` with `W` square
    /// and invertible.
    #[error("{message}")]
    Kinematics {
        /// What is wrong.
        message: String,
        /// The coordinate whose equation it is, if one.
        coordinate: Option<usize>,
    },
    /// A spatial joint that transmits moments on a point mass, which takes none.
    #[error(
        "the {kind} joint `{joint}` transmits moments, but `{body}` is a point mass (no frame) and takes none: join it by a `spherical` joint or a `rod`, or give it a frame"
    )]
    JointMoment {
        /// The joint.
        joint: String,
        /// Its kind.
        kind: String,
        /// The point mass.
        body: String,
    },
    /// A spatial joint whose kind needs an axis has none.
    #[error("the {kind} joint `{joint}` needs an `axis`: the axis of its frame it {}", if kind == "rod" { "lies along" } else { "turns about" })]
    JointAxis {
        /// The joint.
        joint: String,
        /// Its kind.
        kind: String,
    },
    /// A joint or contact has the wrong number of reaction components.
    #[error("`{of}` has {found} reaction components, expected {expected}")]
    ReactionArity {
        /// The joint or contact.
        of: String,
        /// How many its kind has.
        expected: usize,
        /// How many were given.
        found: usize,
    },
    /// A joint's point does not move with one of its bodies (or either): the joint
    /// contradicts the model's kinematics.
    #[error(
        "joint `{joint}` contradicts the kinematics: its point [{point}] moves with velocity [{point_velocity}], but {}",
        bodies.iter().map(|(b, v)| format!("{b} gives the material point there the velocity [{v}]")).collect::<Vec<_>>().join(" and ")
    )]
    JointInconsistent {
        /// The joint.
        joint: String,
        /// The joint's point, as text.
        point: String,
        /// `d/dt` of the point, as text.
        point_velocity: String,
        /// Each body the point does not move with (`body `rod`` or `the ground`), and the
        /// velocity `v + ω × (p − r)` of its material point there, as text.
        bodies: Vec<(String, String)>,
    },
    /// A rod joint's bodies move apart or together along the rod.
    #[error(
        "joint `{joint}` contradicts the kinematics: a rod along {axis} keeps its ends' distance, but the material points of its bodies at [{point}] move apart along it at [{velocity}]"
    )]
    RodStretches {
        /// The joint.
        joint: String,
        /// The rod's axis, in words (`z of frame `B``).
        axis: String,
        /// The point, as text.
        point: String,
        /// The relative velocity along the rod, as text.
        velocity: String,
    },
    /// A revolute joint's bodies turn relative to each other about another axis than its
    /// hinge.
    #[error(
        "joint `{joint}` contradicts the kinematics: a hinge about {axis} lets its bodies turn about that axis alone, but their relative angular velocity is [{angular_velocity}] in its frame's components"
    )]
    HingeTurnsOffAxis {
        /// The joint.
        joint: String,
        /// The hinge's axis, in words (`z of frame `B``).
        axis: String,
        /// The relative angular velocity, joint-frame components, as text.
        angular_velocity: String,
    },
    /// A rolling contact's point moves, or a sliding one's moves along the normal.
    #[error(
        "contact `{contact}` contradicts the kinematics: {what}, but the material point of body `{body}` there moves with velocity [{velocity}]"
    )]
    ContactSlips {
        /// The contact.
        contact: String,
        /// The body.
        body: String,
        /// What the contact requires, in words.
        what: String,
        /// The material point's velocity, as text.
        velocity: String,
    },
    /// A contact point whose height changes: the ground is flat.
    #[error(
        "contact `{contact}`: the contact point's height `{height}` changes with the motion, but the ground is flat (y constant along it)"
    )]
    ContactLeavesGround {
        /// The contact.
        contact: String,
        /// The point's y, as text.
        height: String,
    },
    /// A force load's point does not move with the body it acts on.
    #[error(
        "force `{load}` acts on body `{body}` at a point that does not move with it: the point moves with velocity [{point_velocity}], the body's material point there with [{body_velocity}]"
    )]
    ForceOffBody {
        /// The load.
        load: String,
        /// The body.
        body: String,
        /// `d/dt` of the point, as text.
        point_velocity: String,
        /// The body's material point's velocity there, as text.
        body_velocity: String,
    },
    /// Newton–Euler needs to know which body a force acts on.
    #[error(
        "force `{load}` does not say which body it acts on; Newton–Euler needs it for the free-body equations: add `on = \"BODY\"` to the load"
    )]
    ForceWithoutBody {
        /// The load.
        load: String,
    },
    /// A load with no free-body form (a generalized force, or a spring or damper that is
    /// not a torque between two bodies' angles).
    #[error(
        "{kind} `{load}` has no free-body form, so Newton–Euler cannot use it: {why}; derive with Lagrange's equations instead"
    )]
    NoFreeBodyForm {
        /// The load.
        load: String,
        /// Its kind, in words.
        kind: String,
        /// Why, in words.
        why: String,
    },
    /// A mass or inertia that changes with the coordinates: `m r̈ = ΣF` does not hold.
    #[error(
        "the {what} of body `{body}` depends on the coordinates; Newton–Euler's m r̈ = ΣF and Θ θ̈ = ΣM need constant masses and inertias"
    )]
    VariableMass {
        /// The body.
        body: String,
        /// `mass` or `inertia`.
        what: String,
    },
    /// The free-body equations and the unknowns do not match in number.
    #[error("{0}")]
    ReactionCount(String),
    /// A reaction that the free-body equations do not determine.
    #[error(
        "the reaction `{reaction}` is not determined by the free-body equations: no equation left in which it appears; check the joints and contacts"
    )]
    ReactionUndetermined {
        /// The reaction.
        reaction: String,
    },
    /// A reaction that does virtual work on a coordinate: the joint or contact is not
    /// ideal under the model's kinematics.
    #[error(
        "the reaction `{reaction}` of `{of}` does virtual work on coordinate `{coordinate}`: the joint or contact contradicts the kinematics"
    )]
    ReactionDoesWork {
        /// The reaction.
        reaction: String,
        /// Its joint or contact.
        of: String,
        /// The coordinate.
        coordinate: String,
    },
    /// A derivation would need canonical forms beyond the bound on their work.
    #[error(
        "{method} needs canonical forms beyond the bound of {budget} products of terms for this model ({what}); {hint}"
    )]
    TooLarge {
        /// The method, in words.
        method: String,
        /// What grew too large.
        what: String,
        /// The bound.
        budget: u64,
        /// What to do instead.
        hint: String,
        /// The expression of the model whose canonical form is the largest, when the
        /// system has a [`Source`](crate::Source).
        at: Option<crate::Largest>,
    },
    /// Kane's method as eom writes it does not apply to the system.
    #[error("Kane's method needs {0}")]
    NotForKane(String),
    /// A velocity constraint or wheel that cannot be used as it is.
    #[error("{what}")]
    Constraint {
        /// What is wrong.
        what: String,
        /// What to do.
        hint: String,
        /// The wheel or constraint it concerns, by name; `None` for the dependent speeds or
        /// the constraints as a whole.
        of: Option<String>,
    },
    /// An expression could not be evaluated (a missing value or a division by zero).
    #[error("{0}")]
    Eval(#[from] eom_sym::SymError),
}
