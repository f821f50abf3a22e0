//! The mechanical system as data: parameters, coordinates, inputs, bodies and loads.

use eom_sym::{Exprs, Id, Symbol, SymbolKind};

use crate::MechError;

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

/// A rigid planar body, or a point mass when it has neither inertia nor angle.
#[derive(Clone, Debug)]
pub struct Body {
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
    /// A force vector applied at a point.
    Force {
        /// The force `[F_x, F_y]`.
        force: [Id; 2],
        /// Its point of application `[x, y]`.
        point: [Id; 2],
    },
    /// A torque on a body; with `reaction`, the opposite torque acts on that body (a motor
    /// between two bodies: the stator sits on `reaction`).
    Torque {
        /// The body it drives.
        on: String,
        /// The torque, counter-clockwise positive.
        torque: Id,
        /// The body that takes the reaction, if any.
        reaction: Option<String>,
    },
    /// A torque on a body written as the force couple of eq. (13): two opposite forces
    /// `T/(2ρ)` tangent to the body's rim at radius `ρ`, on opposite ends of a diameter.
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

/// A planar mechanical system, built in code or loaded from a model file.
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
    /// Named helper expressions.
    pub definitions: Vec<Definition>,
    /// The gravitational acceleration vector `[g_x, g_y]`.
    pub gravity: [Id; 2],
    /// Bodies.
    pub bodies: Vec<Body>,
    /// Loads.
    pub loads: Vec<Load>,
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
            definitions: Vec::new(),
            gravity: [zero, zero],
            bodies: Vec::new(),
            loads: Vec::new(),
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

    /// Sets the gravitational acceleration vector.
    pub fn set_gravity(&mut self, gravity: [Id; 2]) {
        self.gravity = gravity;
    }

    /// Adds a rigid body.
    pub fn add_body(&mut self, body: Body) -> Result<(), MechError> {
        if self.bodies.iter().any(|b| b.name == body.name) {
            return Err(MechError::Duplicate { name: body.name });
        }
        self.bodies.push(body);
        Ok(())
    }

    /// Adds a load.
    pub fn add_load(&mut self, load: Load) {
        self.loads.push(load);
    }

    /// The body of that name.
    pub fn body(&self, name: &str) -> Result<&Body, MechError> {
        self.bodies
            .iter()
            .find(|b| b.name == name)
            .ok_or_else(|| MechError::UnknownBody { name: name.to_string() })
    }

    /// The values of all parameters, as a lookup for [`Exprs::eval`].
    pub fn parameter_value(&self, s: Symbol) -> Option<f64> {
        self.parameters.iter().find(|p| p.quantity.symbol == s).map(|p| p.value)
    }
}
