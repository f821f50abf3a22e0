//! A scene: the shapes of a system's bodies, given explicitly or drawn by default from the
//! kinematics, and the ground, pivots, pins and centres of mass that go with them.

use eom_mech::{Body, ContactKind, Part, Shape, System};
use eom_sym::{Exprs, Id, Symbol, SymbolKind};

use crate::AnimError;

/// What is drawn of one system, as expressions in the scene's own store (a copy of the
/// system's, with the default shapes' expressions added).
#[derive(Clone, Debug)]
pub struct Scene {
    /// The expression store of every [`Id`] below.
    pub exprs: Exprs,
    /// The system's name.
    pub name: String,
    /// The system's title.
    pub title: String,
    /// The shapes, in the order of the bodies (explicit parts without a body last).
    pub parts: Vec<Part>,
    /// The height of the flat ground, where a contact or a rolling body shows one.
    pub ground: Option<Id>,
    /// Joints with the ground (fixed pivots).
    pub pivots: Vec<[Id; 2]>,
    /// Joints between two bodies (pins).
    pub pins: Vec<[Id; 2]>,
    /// The bodies' centres of mass.
    pub centres: Vec<[Id; 2]>,
    /// The unit of lengths: that of the first coordinate, or else parameter, whose unit is
    /// a length; empty when there is none.
    pub unit: String,
    /// The symbols a frame is evaluated at: coordinates, parameters, inputs.
    pub(crate) symbols: Symbols,
}

#[derive(Clone, Debug)]
pub(crate) struct Symbols {
    pub coordinates: Vec<Symbol>,
    pub parameters: Vec<Symbol>,
    pub inputs: Vec<Symbol>,
}

impl Scene {
    /// The scene of `system`: `explicit` parts replace the default shapes of the bodies they
    /// name (a part without a body is added), and every other body gets its default shape
    /// ([`Scene::defaults`]). The parts' [`Id`]s live in `system.exprs`. The system's own
    /// [`shapes`](System::shapes) are not used unless they are `explicit` ([`Scene::of`]).
    ///
    /// Fails when an explicit part names no body of the system.
    pub fn new(system: &System, explicit: &[Part]) -> Result<Scene, AnimError> {
        if system.is_spatial() {
            return Err(AnimError::Spatial(system.name.clone()));
        }
        for p in explicit {
            if let Some(b) = &p.body
                && !system.bodies.iter().any(|x| &x.name == b)
            {
                return Err(AnimError::UnknownBody(b.clone()));
            }
        }
        let mut ex = system.exprs.clone();
        let symbols = Symbols {
            coordinates: system.coordinates.iter().map(|c| c.symbol).collect(),
            parameters: system.parameters.iter().map(|p| p.quantity.symbol).collect(),
            inputs: system.inputs.iter().map(|u| u.symbol).collect(),
        };
        let mut k = Kinematics { system, ex: &mut ex, symbols: &symbols };
        let length = k.characteristic_length();
        let mut parts = Vec::new();
        let mut ground = None;
        for body in &system.bodies {
            let own: Vec<&Part> =
                explicit.iter().filter(|p| p.body.as_deref() == Some(&body.name)).collect();
            if own.is_empty() {
                let (shapes, g) = k.default_shapes(body, length);
                parts.extend(shapes.into_iter().map(|s| Part::of(&body.name, s)));
                ground = ground.or(g);
            } else {
                parts.extend(own.into_iter().cloned());
            }
        }
        parts.extend(explicit.iter().filter(|p| p.body.is_none()).cloned());
        let ground = ground.or_else(|| k.contact_ground());
        let pivots = system
            .joints
            .iter()
            .filter(|j| j.bodies.iter().any(Option::is_none))
            .map(|j| plane(j.point))
            .collect();
        let pins = system
            .joints
            .iter()
            .filter(|j| j.bodies.iter().all(Option::is_some))
            .map(|j| plane(j.point))
            .collect();
        let centres = system.bodies.iter().map(|b| plane(b.position)).collect();
        Ok(Scene {
            exprs: ex,
            name: system.name.clone(),
            title: system.title.clone(),
            parts,
            ground,
            pivots,
            pins,
            centres,
            unit: system
                .coordinates
                .iter()
                .chain(system.parameters.iter().map(|p| &p.quantity))
                .map(|c| c.unit.trim())
                .find(|u| matches!(*u, "m" | "mm" | "cm" | "km" | "ft" | "in"))
                .unwrap_or("")
                .to_string(),
            symbols,
        })
    }

    /// The scene of `system` as its model draws it: its own [`shapes`](System::shapes) (a
    /// model file's `[[shapes]]`) for the bodies they name, and the default shapes
    /// ([`Scene::defaults`]) for every other body. For a system without shapes it is
    /// [`Scene::defaults`].
    pub fn of(system: &System) -> Result<Scene, AnimError> {
        Scene::new(system, &system.shapes)
    }

    /// The scene with every body's default shape (the system's own shapes are not used):
    ///
    /// - a body with a rolling contact, or whose angle turns with its centre's horizontal
    ///   motion as rolling demands (`ω ρ = −ẋ` for a constant `ρ`, the centre's height
    ///   constant), is a **wheel** of that radius on the ground;
    /// - a body with a sliding contact and no angle (a cart) is a **box**, standing on the
    ///   ground;
    /// - a body with joints is a **link**: between its two joints, or from its one joint
    ///   through its centre of mass and on to twice that distance (a uniform rod); a point
    ///   mass on a joint is a massless rod to a dot;
    /// - any other body is a dot (a point mass) or, if it turns, a small box.
    ///
    /// Box sizes are fractions of the scene's characteristic length (the longest link, or
    /// four wheel radii), at the parameters' values.
    pub fn defaults(system: &System) -> Result<Scene, AnimError> {
        Scene::new(system, &[])
    }
}

struct Kinematics<'a> {
    system: &'a System,
    ex: &'a mut Exprs,
    symbols: &'a Symbols,
}

impl Kinematics<'_> {
    /// Whether `e` is free of coordinates and velocities (a constant of the motion's
    /// geometry).
    fn constant(&self, e: Id) -> bool {
        self.ex.free_symbols(e).iter().all(|&s| {
            !matches!(
                self.ex.symbol_kind(s),
                SymbolKind::Coordinate | SymbolKind::Derivative { .. }
            )
        })
    }

    /// Value at the parameters' values and all coordinates, velocities and inputs zero.
    fn value(&self, e: Id) -> Option<f64> {
        let sys = self.system;
        self.ex
            .eval(e, &|s| {
                sys.parameter_value(s).or_else(|| {
                    let kind = self.ex.symbol_kind(s);
                    matches!(
                        kind,
                        SymbolKind::Coordinate | SymbolKind::Derivative { .. } | SymbolKind::Input
                    )
                    .then_some(0.0)
                })
            })
            .ok()
            .filter(|v| v.is_finite())
    }

    fn is_zero(&mut self, e: Id) -> bool {
        let c = self.ex.canonical(e);
        self.ex.is_zero(c)
    }

    fn same_point(&mut self, a: [Id; 2], b: [Id; 2]) -> bool {
        let dx = self.ex.sub(a[0], b[0]);
        let dy = self.ex.sub(a[1], b[1]);
        self.is_zero(dx) && self.is_zero(dy)
    }

    fn distance(&mut self, a: [Id; 2], b: [Id; 2]) -> Id {
        let dx = self.ex.sub(a[0], b[0]);
        let dy = self.ex.sub(a[1], b[1]);
        let dx2 = self.ex.powi(dx, 2);
        let dy2 = self.ex.powi(dy, 2);
        let s = self.ex.add2(dx2, dy2);
        let s = self.ex.canonical(s);
        self.ex.sqrt(s)
    }

    /// The joint points of a body, in the order of the joints, without repeats.
    fn joint_points(&mut self, body: &str) -> Vec<[Id; 2]> {
        let mut points: Vec<[Id; 2]> = Vec::new();
        for j in &self.system.joints {
            if j.bodies.iter().any(|b| b.as_deref() == Some(body)) {
                let p = plane(j.point);
                if !points.clone().into_iter().any(|q| self.same_point(p, q)) {
                    points.push(p);
                }
            }
        }
        points
    }

    /// The radius of a wheel: from a rolling contact below its centre, or from rolling
    /// kinematics. With it, the height of the ground it rolls on.
    fn wheel(&mut self, body: &Body) -> Option<(Id, Id)> {
        let c = plane(body.position);
        let contact = self
            .system
            .contacts
            .iter()
            .find(|k| k.body == body.name && k.kind == ContactKind::Rolling)
            .map(|k| plane(k.point));
        if let Some(p) = contact {
            let dy = self.ex.sub(c[1], p[1]);
            let dy = self.ex.canonical(dy);
            let radius = if self.constant(dy) { dy } else { self.distance(c, p) };
            return self.value(radius).filter(|&r| r > 0.0).map(|_| (radius, p[1]));
        }
        // ω ρ = −ẋ_c for every coordinate, ρ constant, y_c constant.
        let angle = self.system.angle(body)?;
        if !self.constant(c[1]) {
            return None;
        }
        let mut rho = None;
        for &q in &self.symbols.coordinates.clone() {
            let dtheta = self.ex.diff(angle, q);
            let dx = self.ex.diff(c[0], q);
            match rho {
                None => {
                    if self.is_zero(dtheta) {
                        if !self.is_zero(dx) {
                            return None;
                        }
                        continue;
                    }
                    let r = self.ex.div(dx, dtheta);
                    let r = self.ex.neg(r);
                    let r = self.ex.canonical(r);
                    if !self.constant(r) {
                        return None;
                    }
                    rho = Some(r);
                }
                Some(r) => {
                    let t = self.ex.mul2(r, dtheta);
                    let res = self.ex.add2(dx, t);
                    if !self.is_zero(res) {
                        return None;
                    }
                }
            }
        }
        let rho = rho?;
        self.value(rho).filter(|&v| v > 0.0)?;
        let ground = self.ex.sub(c[1], rho);
        Some((rho, ground))
    }

    /// The longest link (twice the distance from a joint to a centre of mass, or the
    /// distance between two joints) or four wheel radii, at the parameters' values and
    /// the coordinates zero; 1 when there is none.
    fn characteristic_length(&mut self) -> f64 {
        let mut length: f64 = 0.0;
        for body in &self.system.bodies {
            let points = self.joint_points(&body.name);
            for (i, &p) in points.iter().enumerate() {
                let d = self.distance(plane(body.position), p);
                length = length.max(2.0 * self.value(d).unwrap_or(0.0));
                for &q in &points[i + 1..] {
                    let d = self.distance(p, q);
                    length = length.max(self.value(d).unwrap_or(0.0));
                }
            }
            if let Some((r, _)) = self.wheel(body) {
                length = length.max(4.0 * self.value(r).unwrap_or(0.0));
            }
        }
        if length > 1e-9 { length } else { 1.0 }
    }

    fn number(&mut self, v: f64) -> Id {
        // Lengths of default boxes: three significant digits are plenty, and exact.
        let scaled = (v * 1000.0).round() as i64;
        let n = self.ex.int(scaled.max(1));
        let k = self.ex.int(1000);
        self.ex.div(n, k)
    }

    /// The default shapes of a body (see [`Scene::defaults`]), and the ground it shows.
    fn default_shapes(&mut self, body: &Body, length: f64) -> (Vec<Shape>, Option<Id>) {
        let c = plane(body.position);
        let angle = self.system.angle(body);
        if let Some((radius, ground)) = self.wheel(body) {
            return (vec![Shape::Disc { centre: c, radius, angle }], Some(ground));
        }
        let sliding = self
            .system
            .contacts
            .iter()
            .any(|k| k.body == body.name && k.kind == ContactKind::Sliding);
        let points = self.joint_points(&body.name);
        let links: Vec<[Id; 2]> =
            points.iter().copied().filter(|&p| !self.same_point(p, c)).collect();
        if sliding && angle.is_none() {
            let (w, h) = (self.number(0.5 * length), self.number(0.25 * length));
            let half = self.number(0.125 * length);
            let ground = self.ex.sub(c[1], half);
            return (vec![Shape::Box { centre: c, size: [w, h], angle: None }], Some(ground));
        }
        match (points.len(), links.len()) {
            (2.., _) => {
                let first = points[0];
                let rods = points[1..].iter().map(|&to| Shape::Rod { from: first, to }).collect();
                (rods, None)
            }
            (1, 1) => {
                let j = points[0];
                if self.system.planar_inertia(body).is_some() {
                    // A uniform rod pivoted at one end: the far end is as far beyond the
                    // centre of mass as the joint is before it.
                    let two = self.ex.int(2);
                    let far = [0, 1].map(|i| {
                        let t = self.ex.mul2(two, c[i]);
                        self.ex.sub(t, j[i])
                    });
                    (vec![Shape::Rod { from: j, to: far }], None)
                } else {
                    (vec![Shape::Rod { from: j, to: c }, Shape::Point { at: c }], None)
                }
            }
            _ if angle.is_some() => {
                let (w, h) = (self.number(0.25 * length), self.number(0.125 * length));
                (vec![Shape::Box { centre: c, size: [w, h], angle }], None)
            }
            _ => (vec![Shape::Point { at: c }], None),
        }
    }

    /// The ground of a contact whose body's shape gave none: the contact point's height.
    fn contact_ground(&mut self) -> Option<Id> {
        let p = self.system.contacts.first()?.point;
        self.constant(p[1]).then_some(p[1])
    }
}

/// A point of a planar model, in its plane.
fn plane(p: [Id; 3]) -> [Id; 2] {
    [p[0], p[1]]
}
