//! How a model is drawn: shapes whose geometry is given by expressions of the coordinates.
//! A model file's `[[shapes]]` tables are [`Part`]s of its [`System`](crate::System);
//! eom-anim draws them, and draws every body without one by default from the kinematics.

use eom_sym::Id;

/// A shape in the plane, every field an expression (an [`Id`] in the system's store) of the
/// coordinates, their velocities, the parameters and the inputs, evaluated at each frame.
///
/// Angles are in radians, counter-clockwise positive, as in the model file; `None` means
/// the shape does not turn.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Shape {
    /// A straight rod (a link) between two points.
    Rod {
        /// One end.
        from: [Id; 2],
        /// The other end.
        to: [Id; 2],
    },
    /// A disc or wheel: a circle with a spoke that shows its angle of rotation.
    Disc {
        /// The centre.
        centre: [Id; 2],
        /// The radius.
        radius: Id,
        /// The angle of the spoke, if the disc turns.
        angle: Option<Id>,
    },
    /// A rectangle (a cart, a block), centred and turned by its angle.
    Box {
        /// The centre.
        centre: [Id; 2],
        /// Width and height (along the body's own axes).
        size: [Id; 2],
        /// The angle of the width's axis from the horizontal, if the box turns.
        angle: Option<Id>,
    },
    /// A point mass: a dot.
    Point {
        /// Where it is.
        at: [Id; 2],
    },
}

/// A shape with what it belongs to.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Part {
    /// The body it draws, if any: a model's explicit shapes for a body replace that
    /// body's default ones; a part without a body is drawn in addition.
    pub body: Option<String>,
    /// The geometry.
    pub shape: Shape,
}

impl Part {
    /// A part of `body`.
    pub fn of(body: &str, shape: Shape) -> Part {
        Part { body: Some(body.to_string()), shape }
    }
}
