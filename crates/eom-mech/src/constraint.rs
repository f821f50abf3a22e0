//! Velocity constraints `A(q) u = b(q)`: wheels that roll without slip on the ground plane,
//! and constraints a model writes itself (a knife edge), which no choice of coordinates
//! removes (non-holonomy).
//!
//! Every method derives `M u̇ = F` over all the speeds as if they were free, the same
//! equations it derives without constraints. The constraints then split the speeds into
//! independent ones `u_i`, which are integrated, and dependent ones `u_d`, solved from
//! `A_d u_d = b − A_i u_i`. The constraint forces do no work on motions the constraints
//! allow, `T = [1; C]` with `C = −A_d⁻¹ A_i`, so Kane's equations in the independent speeds
//! are
//!
//! ```text
//! Tᵀ M T u̇_i = Tᵀ (F − M [0; A_d⁻¹ g]),   A u̇ = g = −Σⱼ ∂(A u − b)/∂qⱼ q̇ⱼ,
//! ```
//!
//! (`F̃_r + F̃_r* = 0`), and Lagrange's with multipliers are `M u̇ = F + Aᵀ λ`, `A u̇ = g`:
//! the same motion, the multipliers `λ` the constraint forces along the rows. `A`, `b` and
//! `g` stay symbolic; `A_d` is never inverted symbolically (an entry that vanishes at some
//! state would divide by zero there): the tape and the generated code solve the small dense
//! systems numerically, with pivoting.

use eom_sym::{Exprs, Id, Symbol};

use crate::kinematics::{Frames, same};
use crate::speeds::InSpeeds;
use crate::{Axis3, Form, MechError, State, System, Vec3};

/// A velocity constraint the model writes: `velocity = 0`, linear in the speeds.
#[derive(Clone, Debug)]
pub struct VelocityConstraint {
    /// Its name (reports name the row by it).
    pub name: String,
    /// What it means (may be empty).
    pub description: String,
    /// The expression that is zero, linear in the speeds (or the coordinates' rates).
    pub velocity: Id,
}

/// A configuration constraint `value = 0`, a function of the coordinates (a closed loop):
/// its rate along the motion is a velocity constraint, and the coordinates it determines
/// are solved from it where a state starts.
#[derive(Clone, Debug)]
pub struct ConfigurationConstraint {
    /// Its name.
    pub name: String,
    /// What it means (may be empty).
    pub description: String,
    /// The expression that is zero, of the coordinates and parameters.
    pub value: Id,
}

/// A disc that rolls without slip on the ground plane `z = 0`: the body's centre of mass
/// is the disc's centre, `axle` the axis of the body's frame it turns about, `radius` its
/// radius. eom finds the contact point and writes the rolling constraints.
#[derive(Clone, Debug)]
pub struct Wheel {
    /// Its name (the rows are `<name>_rolling`, `<name>_sideways`).
    pub name: String,
    /// The body that rolls.
    pub body: String,
    /// The axle, an axis of the body's frame.
    pub axle: Axis3,
    /// The radius.
    pub radius: Id,
    /// What it is (may be empty).
    pub description: String,
}

/// Where a constraint row comes from.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum RowOrigin {
    /// A velocity constraint the model writes.
    Declared,
    /// The rate of a configuration constraint the model writes.
    Configuration,
    /// The wheel's contact point does not slide along its rolling direction (`axis` 0,
    /// `a × z`) or sideways (1, the axle's horizontal part).
    Wheel {
        /// The wheel's name.
        wheel: String,
        /// 0 for the rolling direction, 1 for sideways.
        axis: usize,
    },
}

/// One velocity constraint `a·u − b = 0`.
#[derive(Clone, Debug)]
pub struct ConstraintRow {
    /// Its name: the declared constraint's, or `<wheel>_rolling`, `<wheel>_sideways`.
    pub name: String,
    /// Where it comes from.
    pub origin: RowOrigin,
    /// `a·u − b`, an expression of the coordinates and speeds.
    pub expression: Id,
}

/// A wheel's contact, as the report shows it.
#[derive(Clone, Debug)]
pub struct WheelContact {
    /// The wheel's name.
    pub name: String,
    /// The axle in ground components.
    pub axle: Vec3,
    /// `s = |a × z|`, the length the contact direction is scaled by.
    pub scale: Id,
    /// From the centre to the contact point, ground components (`r (a (a·z) − z) / s`).
    pub to_contact: Vec3,
    /// Where the model does not place the centre from the contact: the contact's height
    /// `c_z + r n_z`, which eom holds by a configuration constraint `<name>_height`.
    pub height: Option<Id>,
}

/// The velocity constraints of a set of equations, split into independent and dependent
/// speeds.
#[derive(Clone, Debug)]
pub struct Constraints {
    /// The rows kept, `A u = b`.
    pub rows: Vec<ConstraintRow>,
    /// Rows dropped because the others imply them (the rank of `A` is less than its rows).
    pub redundant: Vec<ConstraintRow>,
    /// The dependent speeds, as indices into the state's speeds, in order.
    pub dependent: Vec<usize>,
    /// Whether eom chose the dependent speeds (else the model declared them).
    pub chosen: bool,
    /// `A`, a row per constraint kept, a column per speed.
    pub matrix: Vec<Vec<Id>>,
    /// `b`.
    pub rhs: Vec<Id>,
    /// `g` with `A u̇ = g` (the rows differentiated along the motion).
    pub acceleration: Vec<Id>,
    /// The wheels' contacts.
    pub wheels: Vec<WheelContact>,
    /// The configuration constraints `f(q) = 0` whose rates are rows kept, (name, `f`).
    pub configuration: Vec<(String, Id)>,
    /// The coordinates the configuration constraints are solved for where a state starts,
    /// as indices into the coordinates, one per configuration constraint.
    pub dependent_coordinates: Vec<usize>,
}

impl ConstraintRow {
    /// The name of the wheel or declared constraint the row comes from.
    pub fn origin_name(&self) -> String {
        match &self.origin {
            RowOrigin::Declared | RowOrigin::Configuration => self.name.clone(),
            RowOrigin::Wheel { wheel, .. } => wheel.clone(),
        }
    }
}

impl Constraints {
    /// The independent speeds, as indices into the state's speeds, in order.
    pub fn independent(&self, n_speeds: usize) -> Vec<usize> {
        (0..n_speeds).filter(|k| !self.dependent.contains(k)).collect()
    }
}

/// Checks the wheels and velocity constraints of `system` as a derivation would use them
/// (the contact of each wheel, the rank of the constraints, the dependent speeds), in the
/// state the model declares.
pub fn check_velocity_constraints(system: &System) -> Result<(), MechError> {
    let mut ex = system.exprs.clone();
    let q: Vec<Symbol> = system.coordinates.iter().map(|c| c.symbol).collect();
    let rates = State::velocities(&mut ex, &q);
    if system.speeds.is_empty() {
        constraints(&mut ex, system, &rates, None, Form::Canonical)?;
    } else {
        if system.kinematics.len() != q.len() {
            return Ok(());
        }
        let declared =
            (system.speeds.iter().map(|s| s.symbol).collect(), system.kinematics.clone());
        let change = InSpeeds::new(&mut ex, declared, &rates, Form::Canonical);
        constraints(&mut ex, system, &change.state, Some(&change), Form::Canonical)?;
    }
    Ok(())
}

/// The constraints of `system` over `state` (`None` without any); `change` writes the
/// wheels' rows, built from the coordinates' rates, in the declared speeds.
pub(crate) fn constraints(
    ex: &mut Exprs,
    system: &System,
    state: &State,
    change: Option<&InSpeeds>,
    form: Form,
) -> Result<Option<Constraints>, MechError> {
    if !system.has_constraints() {
        return Ok(None);
    }
    let (mut rows, wheels, configuration) = gather_rows(ex, system)?;
    for r in &mut rows {
        r.expression = match change {
            Some(change) => change.of(ex, r.expression),
            None => form.of(ex, r.expression),
        };
    }
    let speeds = state.speeds.clone();
    let matrix = linear_in_speeds(ex, &rows, &speeds, form)?;
    let numeric = Numeric::new(system, &state.coordinates);
    let values = numeric.matrix(ex, &matrix)?;
    let (kept, dropped) = independent_rows(&values);
    let redundant: Vec<ConstraintRow> = dropped.iter().map(|&i| rows[i].clone()).collect();
    let rows: Vec<ConstraintRow> = kept.iter().map(|&i| rows[i].clone()).collect();
    let matrix: Vec<Vec<Id>> = kept.iter().map(|&i| matrix[i].clone()).collect();
    let values: Vec<Vec<f64>> = kept.iter().map(|&i| values[i].clone()).collect();
    if rows.len() >= speeds.len() {
        return Err(MechError::Constraint {
            of: None,
            what: format!(
                "{} independent velocity constraints leave none of the {} speeds free",
                rows.len(),
                speeds.len()
            ),
            hint: "a system needs at least one speed more than independent constraints".into(),
        });
    }
    let implied: Vec<&str> = redundant.iter().map(|r| r.name.as_str()).collect();
    let (dependent, chosen) = dependent_speeds(ex, system, &speeds, &values, &implied)?;
    let (rhs, acceleration) = rhs_and_rates(ex, &rows, state, form);
    let configuration: Vec<(String, Id)> = configuration
        .into_iter()
        .filter(|c| rows.iter().any(|r| r.origin == RowOrigin::Configuration && r.name == c.0))
        .map(|(name, f)| (name, form.of(ex, f)))
        .collect();
    let dependent_coordinates =
        dependent_coordinates(ex, state, &dependent, &configuration, &numeric)?;
    Ok(Some(Constraints {
        rows,
        redundant,
        dependent,
        chosen,
        matrix,
        rhs,
        acceleration,
        wheels,
        configuration,
        dependent_coordinates,
    }))
}

/// Every row in the coordinates' rates: each wheel's two, the model's velocity
/// constraints, and the rates of the configuration constraints (the wheels' heights where a
/// model does not place a centre from its contact, then the model's), with the wheels'
/// contacts and the configuration constraints `(name, f)`.
type Gathered = (Vec<ConstraintRow>, Vec<WheelContact>, Vec<(String, Id)>);

fn gather_rows(ex: &mut Exprs, system: &System) -> Result<Gathered, MechError> {
    let mut rows = Vec::new();
    let mut wheels = Vec::new();
    let frames = Frames::of(ex, system);
    let mut configuration: Vec<(String, Id)> = Vec::new();
    for w in &system.wheels {
        let (contact, pair) = wheel_rows(ex, system, &frames, w)?;
        for (axis, e) in pair.into_iter().enumerate() {
            rows.push(ConstraintRow {
                name: format!("{}_{}", w.name, ["rolling", "sideways"][axis]),
                origin: RowOrigin::Wheel { wheel: w.name.clone(), axis },
                expression: e,
            });
        }
        if let Some(h) = contact.height {
            configuration.push((format!("{}_height", w.name), h));
        }
        wheels.push(contact);
    }
    for c in &system.velocity_constraints {
        rows.push(ConstraintRow {
            name: c.name.clone(),
            origin: RowOrigin::Declared,
            expression: c.velocity,
        });
    }
    configuration
        .extend(system.configuration_constraints.iter().map(|c| (c.name.clone(), c.value)));
    for (name, f) in &configuration {
        let rate = ex.dt(*f);
        rows.push(ConstraintRow {
            name: name.clone(),
            origin: RowOrigin::Configuration,
            expression: rate,
        });
    }
    Ok((rows, wheels, configuration))
}

/// `A = ∂row/∂u`, each entry free of the speeds (else the row is not linear in them).
fn linear_in_speeds(
    ex: &mut Exprs,
    rows: &[ConstraintRow],
    speeds: &[Symbol],
    form: Form,
) -> Result<Vec<Vec<Id>>, MechError> {
    let matrix: Vec<Vec<Id>> = rows
        .iter()
        .map(|r| {
            speeds
                .iter()
                .map(|&u| {
                    let d = ex.diff(r.expression, u);
                    form.of(ex, d)
                })
                .collect()
        })
        .collect();
    for (r, row) in rows.iter().zip(&matrix) {
        for (k, &a) in row.iter().enumerate() {
            if speeds.iter().any(|&u| ex.contains(a, u)) {
                return Err(MechError::Constraint {
                    of: Some(r.origin_name()),
                    what: format!(
                        "the constraint `{}` is not linear in the speed `{}`",
                        r.name,
                        ex.symbol_name(speeds[k])
                    ),
                    hint: "a velocity constraint is A(q) u = b(q): each speed times an \
                           expression of the coordinates"
                        .into(),
                });
            }
        }
    }
    Ok(matrix)
}

/// `b` (the rows at rest, negated) and `g` of `A u̇ = g`: each row `A u − b` differentiated
/// along the motion by the coordinates, `g = −Σⱼ ∂(A u − b)/∂qⱼ q̇ⱼ`.
fn rhs_and_rates(
    ex: &mut Exprs,
    rows: &[ConstraintRow],
    state: &State,
    form: Form,
) -> (Vec<Id>, Vec<Id>) {
    let zero = ex.zero();
    let at_rest: std::collections::HashMap<Id, Id> =
        state.speeds.iter().map(|&u| (ex.sym(u), zero)).collect();
    let rhs: Vec<Id> = rows
        .iter()
        .map(|r| {
            let b = ex.subs(r.expression, &at_rest);
            let b = ex.neg(b);
            form.of(ex, b)
        })
        .collect();
    let acceleration: Vec<Id> = rows
        .iter()
        .map(|r| {
            let parts: Vec<Id> = state
                .coordinates
                .iter()
                .zip(&state.kinematic)
                .map(|(&q, &qd)| {
                    let d = ex.diff(r.expression, q);
                    ex.mul2(d, qd)
                })
                .collect();
            let s = ex.add(&parts);
            let g = ex.neg(s);
            form.of(ex, g)
        })
        .collect();
    (rhs, acceleration)
}

/// The coordinates a state's configuration constraints are solved for: with the
/// coordinates' rates as speeds, first those whose rates are dependent, then the others in
/// model order, each taken where its column of `∂f/∂q` is independent of those before.
fn dependent_coordinates(
    ex: &mut Exprs,
    state: &State,
    dependent: &[usize],
    configuration: &[(String, Id)],
    numeric: &Numeric,
) -> Result<Vec<usize>, MechError> {
    if configuration.is_empty() {
        return Ok(Vec::new());
    }
    let n = state.coordinates.len();
    let jacobian: Vec<Vec<Id>> = configuration
        .iter()
        .map(|(_, f)| state.coordinates.iter().map(|&q| ex.diff(*f, q)).collect())
        .collect();
    let values = numeric.matrix(ex, &jacobian)?;
    let mut order: Vec<usize> = Vec::new();
    if state.identity_kinematics(ex) {
        order.extend(dependent.iter().copied().filter(|&k| k < n));
    }
    let rest: Vec<usize> = (0..n).filter(|k| !order.contains(k)).collect();
    order.extend(rest);
    let mut chosen = Vec::new();
    let mut columns: Vec<Vec<f64>> = Vec::new();
    for k in order {
        if chosen.len() == configuration.len() {
            break;
        }
        columns.push(values.iter().map(|r| r[k]).collect());
        if independent_rows(&columns).0.len() == columns.len() {
            chosen.push(k);
        } else {
            columns.pop();
        }
    }
    if chosen.len() < configuration.len() {
        let names: Vec<&str> = configuration.iter().map(|c| c.0.as_str()).collect();
        return Err(MechError::Constraint {
            of: None,
            what: format!(
                "the configuration constraints {} do not determine {} of the coordinates",
                names.join(", "),
                configuration.len()
            ),
            hint: "each configuration constraint must depend on a coordinate the others do not \
                   determine"
                .into(),
        });
    }
    chosen.sort_unstable();
    Ok(chosen)
}

/// A wheel's contact and its two rows. With the axle `a` in ground components, the
/// contact point is `P = c + r n`, `n = d / s` the unit downward direction in the wheel's
/// plane, `d = a (a·z) − z` and `s = |d| = |a × z|`; the material point there moves with
/// `v_P = v_c + r ω × n`. The rows are its components along the rolling direction
/// `n × a` and sideways, `z × (n × a)`, both horizontal unit vectors, so that the rows'
/// multipliers are the friction forces along them. In these directions, which turn with
/// the wheel, two wheels on one axle state the same sideways row whatever the heading (in
/// the ground's `x` and `y` the rows that repeat would depend on it).
///
/// `n` is a frame's axis where one is (the lean frame's `−z` of a disc, the heading
/// frame's `−z` of a wheel on a level axle): perpendicular to the axle, its vertical
/// component squared `s²`, pointing down at `q = 0`. Where none is, `n = d / s` with
/// `s = sqrt(a_x² + a_y²)`, and each row is multiplied by `s²` so that none divides.
fn wheel_rows(
    ex: &mut Exprs,
    system: &System,
    frames: &Frames,
    w: &Wheel,
) -> Result<(WheelContact, [Id; 2]), MechError> {
    let body = system.body(&w.body)?;
    let Some(frame) = body.frame.as_deref() else {
        return Err(MechError::Constraint {
            of: Some(w.name.clone()),
            what: format!("the wheel `{}` is on `{}`, a point mass", w.name, w.body),
            hint: "a wheel turns: give its body a frame".into(),
        });
    };
    let r_ground = frames
        .rotation(Some(frame))
        .cloned()
        .ok_or_else(|| MechError::UnknownFrame { name: frame.to_string(), of: w.body.clone() })?;
    let k = w.axle.index();
    let a: Vec3 = [0, 1, 2].map(|i| {
        let c = r_ground[i][k];
        ex.canonical(c)
    });
    let sq = {
        let xx = ex.mul2(a[0], a[0]);
        let yy = ex.mul2(a[1], a[1]);
        let s = ex.add2(xx, yy);
        ex.canonical(s)
    };
    let zero = ex.zero();
    let one = ex.one();
    let Direction { n, scale, d, k } = contact_direction(ex, system, frames, &a, sq);
    // The contact's height `c_z + r n_z` must vanish: the centre placed from the contact.
    // Without a frame's axis, `n_z = −s` with `s = sqrt(…) ≥ 0`, so the condition is
    // `c_z² = r² s²` with the centre above the ground at `q = 0` (a polynomial identity,
    // where `c_z = r s` would not be one beyond the configurations with `c_z ≥ 0`).
    let height = if k == one {
        let rn = ex.mul2(w.radius, n[2]);
        ex.add2(body.position[2], rn)
    } else {
        let cc = ex.mul2(body.position[2], body.position[2]);
        let rr = ex.mul2(w.radius, w.radius);
        let rrs = ex.mul2(rr, sq);
        ex.sub(cc, rrs)
    };
    let above = {
        let value =
            |s| system.parameter_value(s).or_else(|| is_coordinate(system, s).then_some(0.0));
        ex.eval(body.position[2], &value).is_ok_and(|z| z > 0.0)
    };
    // Where the centre is not placed from the contact, the lowest point's height
    // `c_z + r n_z` (with `n_z = −s`) is held by a configuration constraint of its own.
    let free_height = if above && same(ex, height, zero) {
        None
    } else {
        let rn = ex.mul2(w.radius, n[2]);
        let h = ex.add2(body.position[2], rn);
        Some(ex.canonical(h))
    };
    let omega = frames.angular_velocity(ex, body).expect("a body with a frame turns");
    let arm: Vec3 = d.map(|x| ex.mul2(w.radius, x));
    let swept = crate::space::cross(ex, &omega, &arm);
    let v = body.position.map(|x| ex.dt(x));
    // k v_P = k v_c + r ω × d
    let kv: Vec3 = [0, 1, 2].map(|i| {
        let kv = ex.mul2(k, v[i]);
        ex.add2(kv, swept[i])
    });
    // The rolling direction `n × a` and sideways `z × (n × a)`, times `k` where `n`
    // divides by it.
    let (rolling, sideways) = if k == one {
        let f = crate::space::cross(ex, &n, &a);
        let f = f.map(|x| ex.canonical(x));
        let side = [ex.neg(f[1]), f[0], zero];
        (f, side)
    } else {
        ([a[1], ex.neg(a[0]), zero], [a[0], a[1], zero])
    };
    let rows = [rolling, sideways].map(|e| crate::space::dot(ex, &kv, &e));
    let to_contact = n.map(|x| {
        let rn = ex.mul2(w.radius, x);
        ex.canonical(rn)
    });
    Ok((
        WheelContact { name: w.name.clone(), axle: a, scale, to_contact, height: free_height },
        rows,
    ))
}

/// The contact direction of a wheel: `n`, the unit downward direction in its plane; `s`
/// with `s² = a_x² + a_y²`; and `d = k n` with the factor `k` every row is multiplied by
/// (one where `n` is a frame's axis, else `s`, `d = a (a·z) − z`).
struct Direction {
    n: Vec3,
    scale: Id,
    d: Vec3,
    k: Id,
}

fn contact_direction(
    ex: &mut Exprs,
    system: &System,
    frames: &Frames,
    a: &Vec3,
    sq: Id,
) -> Direction {
    let one = ex.one();
    match frame_axis_down(ex, system, frames, a, sq) {
        Some(n) => {
            let s = ex.neg(n[2]);
            let scale = ex.canonical(s);
            Direction { n, scale, d: n, k: one }
        }
        None => {
            let s = ex.sqrt(sq);
            let d: Vec3 = [ex.mul2(a[0], a[2]), ex.mul2(a[1], a[2]), {
                let zz = ex.mul2(a[2], a[2]);
                ex.sub(zz, one)
            }];
            let n = d.map(|x| {
                let q = ex.div(x, s);
                ex.canonical(q)
            });
            Direction { n, scale: s, d, k: s }
        }
    }
}

/// The axis of a frame (or its opposite) that is the unit downward direction in the plane
/// of a wheel with axle `a`: perpendicular to `a`, its vertical component squared
/// `sq = a_x² + a_y²`, negative at `q = 0`.
fn frame_axis_down(
    ex: &mut Exprs,
    system: &System,
    frames: &Frames,
    a: &Vec3,
    sq: Id,
) -> Option<Vec3> {
    let zero = ex.zero();
    let at_zero = |ex: &Exprs, e: Id| {
        let value =
            |s| system.parameter_value(s).or_else(|| is_coordinate(system, s).then_some(0.0));
        ex.eval(e, &value).unwrap_or(f64::NAN)
    };
    for f in frames.all() {
        for k in 0..3 {
            let e: Vec3 = [0, 1, 2].map(|i| f.to_ground[i][k]);
            let v = at_zero(ex, e[2]);
            if !v.is_finite() || v.abs() < 1e-9 {
                continue;
            }
            let ea = crate::space::dot(ex, &e, a);
            if !same(ex, ea, zero) {
                continue;
            }
            let zz = ex.mul2(e[2], e[2]);
            if !same(ex, zz, sq) {
                continue;
            }
            let e = e.map(|x| ex.canonical(x));
            return Some(if v < 0.0 { e } else { e.map(|x| ex.neg(x)) });
        }
    }
    None
}

fn is_coordinate(system: &System, s: Symbol) -> bool {
    system.coordinates.iter().any(|c| c.symbol == s)
}

/// Evaluates expressions of the coordinates at a seeded generic configuration, with the
/// parameters at their values.
struct Numeric<'a> {
    system: &'a System,
    coordinates: Vec<Symbol>,
    point: Vec<f64>,
}

impl<'a> Numeric<'a> {
    fn new(system: &'a System, coordinates: &[Symbol]) -> Numeric<'a> {
        let mut seed = 0x0a11_0c0d_u64;
        let point =
            coordinates.iter().map(|_| -1.2 + 2.4 * crate::check::next_unit(&mut seed)).collect();
        Numeric { system, coordinates: coordinates.to_vec(), point }
    }

    /// `A` at the configuration.
    fn matrix(&self, ex: &Exprs, a: &[Vec<Id>]) -> Result<Vec<Vec<f64>>, MechError> {
        let all: Vec<Id> = a.iter().flatten().copied().collect();
        let entries = ex.evaluator(&all);
        let p = &self.point;
        let lookup = |s: Symbol| {
            self.coordinates
                .iter()
                .position(|&c| c == s)
                .map(|i| p[i])
                .or_else(|| self.system.parameter_value(s))
        };
        let values = entries.eval(&lookup)?;
        let n = a.first().map_or(0, Vec::len).max(1);
        Ok(values.chunks(n).map(<[f64]>::to_vec).collect())
    }
}

/// The rows of `a` that are independent, in order, and those the ones before imply.
fn independent_rows(a: &[Vec<f64>]) -> (Vec<usize>, Vec<usize>) {
    let mut basis: Vec<Vec<f64>> = Vec::new();
    let (mut kept, mut dropped) = (Vec::new(), Vec::new());
    for (i, row) in a.iter().enumerate() {
        let scale = row.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
        let mut r = row.clone();
        for b in &basis {
            let p = b.iter().position(|x| x.abs() > 0.0).expect("a basis row is not zero");
            let f = r[p] / b[p];
            for (x, y) in r.iter_mut().zip(b) {
                *x -= f * y;
            }
        }
        let left = r.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
        if scale == 0.0 || left <= 1e-9 * scale {
            dropped.push(i);
        } else {
            // Clear the tiny entries, so that the pivot is the first large one.
            for x in &mut r {
                if x.abs() <= 1e-12 * scale {
                    *x = 0.0;
                }
            }
            basis.push(r);
            kept.push(i);
        }
    }
    (kept, dropped)
}

/// The dependent speeds: those the model declares, checked to be solvable, or the first
/// speeds in model order whose columns of `A` are independent at a generic configuration.
fn dependent_speeds(
    ex: &Exprs,
    system: &System,
    speeds: &[Symbol],
    a: &[Vec<f64>],
    implied: &[&str],
) -> Result<(Vec<usize>, bool), MechError> {
    let m = a.len();
    let column = |k: usize| a.iter().map(|r| r[k]).collect::<Vec<f64>>();
    if !system.dependent_speeds.is_empty() {
        let mut chosen = Vec::new();
        for s in &system.dependent_speeds {
            let Some(k) = speeds.iter().position(|u| u == s) else {
                return Err(MechError::Constraint {
                    of: None,
                    what: format!("`{}` is not a speed of the model", ex.symbol_name(*s)),
                    hint: "name the dependent speeds among the model's speeds".into(),
                });
            };
            chosen.push(k);
        }
        if chosen.len() != m {
            return Err(MechError::Constraint {
                of: None,
                what: format!(
                    "{} dependent speeds are declared for {m} independent constraint{}{}",
                    chosen.len(),
                    if m == 1 { "" } else { "s" },
                    if implied.is_empty() {
                        String::new()
                    } else {
                        format!(" ({} implied by the others)", implied.join(", "))
                    }
                ),
                hint: "declare one dependent speed per independent constraint".into(),
            });
        }
        let columns: Vec<Vec<f64>> = chosen.iter().map(|&k| column(k)).collect();
        if independent_rows(&columns).0.len() < m {
            let names: Vec<&str> = chosen.iter().map(|&k| ex.symbol_name(speeds[k])).collect();
            return Err(MechError::Constraint {
                of: None,
                what: format!(
                    "the constraints cannot be solved for the dependent speeds {} (their \
                     columns of A are dependent at a generic configuration)",
                    names.join(", ")
                ),
                hint: "choose other dependent speeds, or leave the choice to eom".into(),
            });
        }
        chosen.sort_unstable();
        return Ok((chosen, false));
    }
    let mut chosen: Vec<usize> = Vec::new();
    let mut columns: Vec<Vec<f64>> = Vec::new();
    for k in 0..speeds.len() {
        if chosen.len() == m {
            break;
        }
        columns.push(column(k));
        if independent_rows(&columns).0.len() == columns.len() {
            chosen.push(k);
        } else {
            columns.pop();
        }
    }
    Ok((chosen, true))
}
