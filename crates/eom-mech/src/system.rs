//! The mechanical system as data: parameters, coordinates, inputs, bodies, loads, joints,
//! contacts, and the shapes it is drawn with.

use eom_sym::{Exprs, Id, Symbol, SymbolKind};

use crate::shape::Part;
use crate::{Contact, Joint, MechError};

/// A named quantity of the model: a parameter, coordinate or input.
#[derive(Clone, Debug)]
pub struct Quantity {
    /// The name, as in expressions.
    pub name: String,
    /// The symbol in the system's store.
    pub symbol: Symbol,
    /// Unit, e.g. `kg m^2` (may be empty).
    pub unit: String,
    /// What it is.
    pub description: String,
}

/// A parameter: a quantity with a numeric value.
#[derive(Clone, Debug)]
pub struct Parameter {
    /// Name, symbol, unit, description.
    pub quantity: Quantity,
    /// Its value in SI units.
    pub value: f64,
}

/// A named helper expression, e.g. the wheel angle `psi = -x/r` from the rolling
/// constraint (eq. 2–3). Definitions are substituted where they are used.
#[derive(Clone, Debug)]
pub struct Definition {
    /// The name.
    pub name: String,
    /// Its value, in terms of coordinates and parameters.
    pub value: Id,
    /// What it means (optional).
    pub description: String,
}

/// A rigid body, or a point mass: the frame fixed in it, the position of its centre of
/// mass and its inertia tensor about it.
///
/// A planar model is a spatial one in the x–y plane: its bodies turn about `z` by their
/// angle, each in a frame of its own ([`System::add_planar_body`]), so `ω = [0, 0, θ̇]`,
/// their positions have `z = 0` and their inertia tensors are `diag(0, 0, Θ)`. Every
/// method reads bodies this one way; only the loader, the reports and the animation ask
/// whether a model is planar ([`System::planar`]).
#[derive(Clone, Debug)]
pub struct Body {
    /// The name.
    pub name: String,
    /// Mass.
    pub mass: Id,
    /// The frame fixed in the body; `None` for a point mass.
    pub frame: Option<String>,
    /// Centre-of-mass position, ground components.
    pub position: crate::Vec3,
    /// Inertia tensor about the centre of mass, in the body frame's components
    /// (symmetric; zero for a point mass).
    pub inertia: crate::Mat3,
    /// What it is (may be empty).
    pub description: String,
}

/// A body of a planar model, as [`System::add_planar_body`] takes it.
#[derive(Clone, Debug)]
pub struct PlanarBody {
    /// The name.
    pub name: String,
    /// Mass.
    pub mass: Id,
    /// Moment of inertia about the centre of mass (`None` for a point mass).
    pub inertia: Option<Id>,
    /// Centre-of-mass position `[x, y]`.
    pub position: [Id; 2],
    /// Rotation angle, counter-clockwise (`None` for a point mass).
    pub angle: Option<Id>,
    /// What it is (may be empty).
    pub description: String,
}

/// A load applied to the system. Generalized forces follow from virtual work, eq. (10).
#[derive(Clone, Debug)]
pub struct Load {
    /// Name for the report.
    pub name: String,
    /// What it is physically (may be empty).
    pub description: String,
    /// What kind of load, with its quantities.
    pub kind: LoadKind,
}

/// The kinds of load.
#[derive(Clone, Debug)]
pub enum LoadKind {
    /// A force vector applied at a point (a planar model's `[F_x, F_y, 0]`).
    Force {
        /// The force's components, in `frame` (the ground's when `None`).
        force: crate::Vec3,
        /// The frame the components are in.
        frame: Option<String>,
        /// Its point of application, ground components.
        point: crate::Vec3,
        /// The body it acts on. Lagrange's equations need only the point; Newton–Euler
        /// needs the body, whose free body the force belongs to.
        on: Option<String>,
    },
    /// A torque vector on a body; with `reaction`, the opposite torque acts on that body
    /// (a motor between two bodies: the stator sits on `reaction`). A planar model's is
    /// `[0, 0, T]`, counter-clockwise positive.
    Torque {
        /// The body it drives.
        on: String,
        /// The torque's components, in `frame` (the ground's when `None`).
        torque: crate::Vec3,
        /// The frame the components are in.
        frame: Option<String>,
        /// The body that takes the reaction, if any.
        reaction: Option<String>,
    },
    /// A torque on a body of a planar model written as the force couple of eq. (13): two
    /// opposite forces `T/(2ρ)` tangent to the body's rim at radius `ρ`, on opposite ends
    /// of a diameter.
    Couple {
        /// The body.
        on: String,
        /// The torque the couple exerts.
        torque: Id,
        /// The radius at which the forces act.
        radius: Id,
    },
    /// A spring: potential energy `½ k e²` for the extension `e`.
    Spring {
        /// Stiffness `k`.
        stiffness: Id,
        /// Extension `e` (length minus rest length, or an angle difference).
        extension: Id,
    },
    /// A viscous damper: Rayleigh dissipation `½ c v²` for the rate `v`, a linear
    /// expression of the velocities; it adds `−∂R/∂q̇ᵢ` to each generalized force.
    Damper {
        /// Damping coefficient `c`.
        coefficient: Id,
        /// The rate `v` (e.g. `dot(phi) - dot(psi)` for a bearing).
        rate: Id,
    },
    /// A generalized force given directly for one coordinate.
    Generalized {
        /// The coordinate.
        coordinate: String,
        /// The generalized force.
        value: Id,
    },
}

/// A mechanical system, built in code or loaded from a model file.
#[derive(Clone, Debug)]
pub struct System {
    /// The expression store every `Id` of the system lives in.
    pub exprs: Exprs,
    /// Identifier (snake_case).
    pub name: String,
    /// One-line title.
    pub title: String,
    /// Free text about the model (may be empty).
    pub description: String,
    /// Parameters, in model order.
    pub parameters: Vec<Parameter>,
    /// Generalized coordinates, in model order.
    pub coordinates: Vec<Quantity>,
    /// Inputs, in model order.
    pub inputs: Vec<Quantity>,
    /// Generalized speeds the model declares (empty: the coordinates' rates).
    pub speeds: Vec<Quantity>,
    /// With declared speeds, the kinematic equations: `q̇ᵢ = kinematics[i]`, linear in the
    /// speeds, one per coordinate (empty otherwise).
    pub kinematics: Vec<Id>,
    /// Named helper expressions.
    pub definitions: Vec<Definition>,
    /// Whether the model is planar: everything in the x–y plane, bodies turning about `z`
    /// (the loader, the reports and the animation read this; no method does).
    pub planar: bool,
    /// The gravitational acceleration vector `[g_x, g_y, g_z]` (`g_z` is zero in a planar
    /// model).
    pub gravity: [Id; 3],
    /// The bodies, in model order.
    pub bodies: Vec<Body>,
    /// Reference frames, each oriented from its parent (in a planar model, one per body
    /// with an angle, named as the body).
    pub frames: Vec<crate::Frame>,
    /// Loads.
    pub loads: Vec<Load>,
    /// Joints between bodies (Newton–Euler: their reaction forces and moments).
    pub joints: Vec<Joint>,
    /// Contacts of bodies with the ground (Newton–Euler: their reaction forces).
    pub contacts: Vec<Contact>,
    /// Wheels that roll without slip on the ground plane (velocity constraints).
    pub wheels: Vec<crate::Wheel>,
    /// Velocity constraints the model writes, linear in the speeds.
    pub velocity_constraints: Vec<crate::VelocityConstraint>,
    /// Configuration constraints `f(q) = 0` (closed loops).
    pub configuration_constraints: Vec<crate::ConfigurationConstraint>,
    /// The dependent speeds the model declares (empty: eom chooses them).
    pub dependent_speeds: Vec<Symbol>,
    /// How the model is drawn, where it says so (a model file's `[[shapes]]`): no method
    /// derives anything from them; an animation draws them instead of the default shapes
    /// of their bodies.
    pub shapes: Vec<Part>,
    /// The text the system was loaded from and where its expressions are in it, when it
    /// was loaded from a model file: errors about one expression point there.
    pub source: Option<crate::Source>,
}

impl System {
    /// An empty system without gravity.
    pub fn new(name: &str, title: &str) -> System {
        let exprs = Exprs::new();
        let zero = exprs.zero();
        System {
            exprs,
            name: name.to_string(),
            title: title.to_string(),
            description: String::new(),
            parameters: Vec::new(),
            coordinates: Vec::new(),
            inputs: Vec::new(),
            speeds: Vec::new(),
            kinematics: Vec::new(),
            definitions: Vec::new(),
            planar: true,
            gravity: [zero, zero, zero],
            bodies: Vec::new(),
            frames: Vec::new(),
            loads: Vec::new(),
            joints: Vec::new(),
            contacts: Vec::new(),
            wheels: Vec::new(),
            velocity_constraints: Vec::new(),
            configuration_constraints: Vec::new(),
            dependent_speeds: Vec::new(),
            shapes: Vec::new(),
            source: None,
        }
    }

    fn quantity(
        &mut self,
        name: &str,
        kind: SymbolKind,
        unit: &str,
        description: &str,
    ) -> Result<Quantity, MechError> {
        let symbol = self
            .exprs
            .declare(name, kind)
            .map_err(|_| MechError::Duplicate { name: name.to_string() })?;
        let taken = self
            .parameters
            .iter()
            .map(|p| &p.quantity)
            .chain(&self.coordinates)
            .chain(&self.inputs)
            .chain(&self.speeds)
            .any(|q| q.symbol == symbol)
            || self.definitions.iter().any(|d| d.name == name);
        if taken {
            return Err(MechError::Duplicate { name: name.to_string() });
        }
        Ok(Quantity {
            name: name.to_string(),
            symbol,
            unit: unit.to_string(),
            description: description.to_string(),
        })
    }

    /// Adds a parameter and returns it as an expression.
    pub fn add_parameter(
        &mut self,
        name: &str,
        value: f64,
        unit: &str,
        description: &str,
    ) -> Result<Id, MechError> {
        let quantity = self.quantity(name, SymbolKind::Parameter, unit, description)?;
        let id = self.exprs.sym(quantity.symbol);
        self.parameters.push(Parameter { quantity, value });
        Ok(id)
    }

    /// Adds a generalized coordinate and returns it as an expression.
    pub fn add_coordinate(
        &mut self,
        name: &str,
        unit: &str,
        description: &str,
    ) -> Result<Id, MechError> {
        let quantity = self.quantity(name, SymbolKind::Coordinate, unit, description)?;
        let id = self.exprs.sym(quantity.symbol);
        self.coordinates.push(quantity);
        Ok(id)
    }

    /// Adds a generalized speed and returns it as an expression.
    pub fn add_speed(
        &mut self,
        name: &str,
        unit: &str,
        description: &str,
    ) -> Result<Id, MechError> {
        let quantity = self.quantity(name, SymbolKind::Speed, unit, description)?;
        let id = self.exprs.sym(quantity.symbol);
        self.speeds.push(quantity);
        Ok(id)
    }

    /// Sets the kinematic equations of declared speeds, `q̇ᵢ = rates[i]`: one per
    /// coordinate, as many speeds as coordinates, each rate linear in the speeds and free of
    /// velocities and inputs.
    pub fn set_kinematics(&mut self, rates: Vec<Id>) -> Result<(), MechError> {
        crate::kinematic_equations::check(self, &rates)?;
        self.kinematics = rates;
        Ok(())
    }

    /// Adds an input and returns it as an expression.
    pub fn add_input(
        &mut self,
        name: &str,
        unit: &str,
        description: &str,
    ) -> Result<Id, MechError> {
        let quantity = self.quantity(name, SymbolKind::Input, unit, description)?;
        let id = self.exprs.sym(quantity.symbol);
        self.inputs.push(quantity);
        Ok(id)
    }

    /// Adds a named definition (its value already in terms of declared symbols).
    pub fn add_definition(
        &mut self,
        name: &str,
        value: Id,
        description: &str,
    ) -> Result<Id, MechError> {
        if self.exprs.lookup(name).is_some() || self.definitions.iter().any(|d| d.name == name) {
            return Err(MechError::Duplicate { name: name.to_string() });
        }
        self.definitions.push(Definition {
            name: name.to_string(),
            value,
            description: description.to_string(),
        });
        Ok(value)
    }

    /// Sets the gravitational acceleration vector of a planar model.
    pub fn set_gravity(&mut self, gravity: [Id; 2]) {
        self.gravity = [gravity[0], gravity[1], self.exprs.zero()];
    }

    /// Sets the gravitational acceleration 3-vector, and makes the model spatial.
    pub fn set_gravity_3(&mut self, gravity: crate::Vec3) {
        self.gravity = gravity;
        self.planar = false;
    }

    /// Whether the model has wheels, velocity or configuration constraints.
    pub fn has_constraints(&self) -> bool {
        !self.wheels.is_empty()
            || !self.velocity_constraints.is_empty()
            || !self.configuration_constraints.is_empty()
    }

    /// Whether the model is spatial (not [`System::planar`]).
    pub fn is_spatial(&self) -> bool {
        !self.planar
    }

    /// Adds a reference frame.
    pub fn add_frame(&mut self, frame: crate::Frame) -> Result<(), MechError> {
        if self.frames.iter().any(|f| f.name == frame.name) {
            return Err(MechError::Duplicate { name: frame.name });
        }
        self.frames.push(frame);
        Ok(())
    }

    /// Adds a body. Its name must be new and its frame, if it has one, must exist.
    pub fn add_body(&mut self, body: Body) -> Result<(), MechError> {
        if self.bodies.iter().any(|b| b.name == body.name) {
            return Err(MechError::Duplicate { name: body.name });
        }
        if let Some(f) = &body.frame
            && !self.frames.iter().any(|x| &x.name == f)
        {
            return Err(MechError::UnknownFrame { name: f.clone(), of: body.name.clone() });
        }
        self.bodies.push(body);
        Ok(())
    }

    /// Adds a body of a planar model: its centre of mass at `[x, y]` in the plane, turned
    /// by `angle` about `z` (counter-clockwise) with the moment of inertia `inertia` about
    /// its centre, or a point mass (neither). The body's frame, named as the body, is the
    /// rotation by its angle about the ground's `z`.
    pub fn add_planar_body(&mut self, planar: PlanarBody) -> Result<(), MechError> {
        let PlanarBody { name, mass, inertia, position, angle, description } = planar;
        if self.bodies.iter().any(|b| b.name == name) {
            return Err(MechError::Duplicate { name });
        }
        let zero = self.exprs.zero();
        let frame = match angle {
            Some(a) => {
                self.add_frame(crate::Frame {
                    name: name.clone(),
                    parent: None,
                    orientation: crate::Orientation::Rotations(vec![(crate::Axis3::Z, a)]),
                    description: String::new(),
                })?;
                Some(name.clone())
            }
            None => None,
        };
        let theta = inertia.unwrap_or(zero);
        let inertia = [[zero; 3], [zero; 3], [zero, zero, theta]];
        let position = [position[0], position[1], zero];
        self.add_body(Body { name, mass, frame, position, inertia, description })
    }

    /// The body of that name.
    pub fn body(&self, name: &str) -> Result<&Body, MechError> {
        self.bodies
            .iter()
            .find(|b| b.name == name)
            .ok_or_else(|| MechError::UnknownBody { name: name.to_string() })
    }

    /// A planar body's angle: the rotation about `z` of its frame (`None` for a point
    /// mass, or a frame that is not one rotation about `z`).
    pub fn angle(&self, body: &Body) -> Option<Id> {
        let frame = self.frames.iter().find(|f| Some(&f.name) == body.frame.as_ref())?;
        match &frame.orientation {
            crate::Orientation::Rotations(steps) if frame.parent.is_none() => match steps[..] {
                [(crate::Axis3::Z, a)] => Some(a),
                _ => None,
            },
            _ => None,
        }
    }

    /// A planar body's moment of inertia about its centre (`None` where it is zero).
    pub fn planar_inertia(&self, body: &Body) -> Option<Id> {
        let theta = body.inertia[2][2];
        (!self.exprs.is_zero(theta)).then_some(theta)
    }

    /// Adds a load.
    pub fn add_load(&mut self, load: Load) {
        self.loads.push(load);
    }

    /// Adds a shape to draw. The body it belongs to, if any, must exist.
    pub fn add_shape(&mut self, part: Part) -> Result<(), MechError> {
        if let Some(b) = &part.body {
            self.body(b)?;
        }
        self.shapes.push(part);
        Ok(())
    }

    /// The values of all parameters, as a lookup for [`Exprs::eval`].
    pub fn parameter_value(&self, s: Symbol) -> Option<f64> {
        self.parameters.iter().find(|p| p.quantity.symbol == s).map(|p| p.value)
    }
}
