//! Kinematics that the loader and Newton–Euler share: the velocity of a body's material
//! point, and the checks that joints, contacts and forces agree with the model's positions.

use eom_sym::{Exprs, Id};

use crate::ContactKind;
use crate::{Body, Form, FrameTerms, JointKind, LoadKind, MechError, System, Vec3};

/// What a kinematic problem is about, so that a caller (the model loader) can point at it.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Constraint {
    /// `system.joints[i]`.
    Joint(usize),
    /// `system.contacts[i]`.
    Contact(usize),
    /// `system.loads[i]` (a force whose point does not move with its body).
    Load(usize),
}

/// What a [`PointCheck`] checks.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum CheckKind {
    /// A joint's point moves with both its bodies.
    Joint,
    /// A rolling contact's material point is at rest.
    RollingContact,
    /// A sliding contact's material point does not move along the normal.
    SlidingContact,
    /// A force's point moves with its body.
    Force,
}

impl CheckKind {
    /// In words: `joint`, `rolling contact`, `sliding contact`, `force`.
    pub fn name(self) -> &'static str {
        match self {
            CheckKind::Joint => "joint",
            CheckKind::RollingContact => "rolling contact",
            CheckKind::SlidingContact => "sliding contact",
            CheckKind::Force => "force",
        }
    }

    /// Whether it is a contact's check.
    pub fn is_contact(self) -> bool {
        matches!(self, CheckKind::RollingContact | CheckKind::SlidingContact)
    }
}

/// A kinematic check of a joint, contact or force: the velocity of its point.
#[derive(Clone, Debug)]
pub struct PointCheck {
    /// The joint, contact or load.
    pub of: String,
    /// What is checked.
    pub kind: CheckKind,
    /// The point, ground components.
    pub point: Vec3,
    /// `d/dt` of the point.
    pub point_velocity: Vec3,
    /// The velocity of the material point there, per body (`ground`: zero).
    pub body_velocities: Vec<(String, Vec3)>,
}

/// The bodies' kinematics that the checks need: each frame's rotation to the ground and
/// angular velocity.
pub(crate) struct Frames(Vec<FrameTerms>);

impl Frames {
    /// The frames of `system`, derived in `ex` (none where they are malformed: the loader
    /// reports that).
    pub(crate) fn of(ex: &mut Exprs, system: &System) -> Frames {
        Frames(crate::space::frame_terms(ex, &system.frames).unwrap_or_default())
    }

    /// Every frame's terms.
    pub(crate) fn all(&self) -> &[FrameTerms] {
        &self.0
    }

    /// The rotation to the ground of the frame `name` (`None`: the ground).
    pub(crate) fn rotation(&self, name: Option<&str>) -> Option<&crate::Mat3> {
        crate::space::to_ground(&self.0, name)
    }

    /// The angular velocity of a body in ground components (`None`: a point mass).
    pub(crate) fn angular_velocity(&self, ex: &mut Exprs, body: &Body) -> Option<Vec3> {
        let f = self.0.iter().find(|f| Some(&f.name) == body.frame.as_ref())?;
        Some(crate::space::mat_vec(ex, &f.to_ground, &f.angular_velocity))
    }
}

/// The velocity of the material point of `body` at `p`: `v + ω × (p − r)`, in `form`.
pub(crate) fn material_velocity(
    ex: &mut Exprs,
    frames: &Frames,
    body: &Body,
    p: Vec3,
    form: Form,
) -> Vec3 {
    let v = body.position.map(|x| ex.dt(x));
    let v = match frames.angular_velocity(ex, body) {
        None => v,
        Some(w) => {
            let arm = [0, 1, 2].map(|k| ex.sub(p[k], body.position[k]));
            let swept = crate::space::cross(ex, &w, &arm);
            [0, 1, 2].map(|k| ex.add2(v[k], swept[k]))
        }
    };
    v.map(|x| form.of(ex, x))
}

/// `d/dt` of a point, in `form`.
pub(crate) fn point_velocity(ex: &mut Exprs, p: Vec3, form: Form) -> Vec3 {
    p.map(|x| {
        let v = ex.dt(x);
        form.of(ex, v)
    })
}

/// Whether two vectors are equal in value, component by component.
fn same_vector(ex: &mut Exprs, a: &Vec3, b: &Vec3) -> bool {
    (0..3).all(|k| same(ex, a[k], b[k]))
}

/// Whether `a = b` in value: by canonical form, or else numerically.
pub(crate) fn same(ex: &mut Exprs, a: Id, b: Id) -> bool {
    a == b || ex.equivalent(a, b).equal
}

/// A vector for a message: in canonical form where that is small to build, else as it is;
/// a planar model's in the plane.
fn vector_text(ex: &mut Exprs, system: &System, v: Vec3) -> String {
    text(ex, if system.planar { &v[..2] } else { &v })
}

/// Expressions for a message, each in canonical form where that is small to build, else
/// as it is.
fn text(ex: &mut Exprs, v: &[Id]) -> String {
    let mut one = |e: Id| {
        let outer = ex.set_budget(Some(MESSAGE_BUDGET));
        let c = ex.canonical(e);
        let over = ex.over_budget();
        ex.restore_budget(outer);
        ex.to_text(if over { e } else { c })
    };
    v.iter().map(|&e| one(e)).collect::<Vec<_>>().join(", ")
}

/// Products of terms a message's canonical form may take (see [`eom_sym::Budget`]).
const MESSAGE_BUDGET: u64 = 20_000;

/// The kinematic checks of joints, contacts and forces, with every problem found (empty:
/// the joints and contacts agree with the kinematics). Works on a copy of the store.
///
/// - a joint's point must move with both its bodies (`d/dt p = v + ω × (p − r)` for each,
///   zero for the ground), so that the two bodies meet there;
/// - a rolling contact's material point must be at rest, a sliding one's must not move
///   along the normal, and the contact point must stay at the ground's height;
/// - a force's point must move with the body it acts on.
pub fn check_constraints(system: &System) -> Vec<(Constraint, MechError)> {
    let mut ex = system.exprs.clone();
    point_checks(&mut ex, system, Form::Working).1
}

/// The checks of [`check_constraints`] with their kinematics, in `ex`, the velocities in
/// `form` (the verdicts do not depend on it: equality is proved whichever form).
pub(crate) fn point_checks(
    ex: &mut Exprs,
    system: &System,
    form: Form,
) -> (Vec<PointCheck>, Vec<(Constraint, MechError)>) {
    let frames = Frames::of(ex, system);
    let mut checks = Vec::new();
    let mut problems = Vec::new();
    for (k, joint) in system.joints.iter().enumerate() {
        let (check, errors) = joint_check(ex, (system, &frames), joint, form);
        checks.push(check);
        problems.extend(errors.into_iter().map(|e| (Constraint::Joint(k), e)));
    }
    for (k, contact) in system.contacts.iter().enumerate() {
        let body = match system.body(&contact.body) {
            Ok(b) => b,
            Err(e) => {
                problems.push((Constraint::Contact(k), e));
                continue;
            }
        };
        let (check, problem) = contact_check(ex, (system, &frames), contact, body, form);
        checks.push(check);
        problems.extend(problem.map(|e| (Constraint::Contact(k), e)));
    }
    for (k, load) in system.loads.iter().enumerate() {
        let LoadKind::Force { point, on: Some(on), .. } = &load.kind else { continue };
        let body = match system.body(on) {
            Ok(b) => b,
            Err(e) => {
                problems.push((Constraint::Load(k), e));
                continue;
            }
        };
        let vp = point_velocity(ex, *point, form);
        let vb = material_velocity(ex, &frames, body, *point, form);
        checks.push(PointCheck {
            of: load.name.clone(),
            kind: CheckKind::Force,
            point: *point,
            point_velocity: vp,
            body_velocities: vec![(on.clone(), vb)],
        });
        if !same_vector(ex, &vp, &vb) {
            problems.push((
                Constraint::Load(k),
                MechError::ForceOffBody {
                    load: load.name.clone(),
                    body: on.clone(),
                    point_velocity: vector_text(ex, system, vp),
                    body_velocity: vector_text(ex, system, vb),
                },
            ));
        }
    }
    (checks, problems)
}

/// A joint's check: its point moves with both bodies; with every problem found.
fn joint_check(
    ex: &mut Exprs,
    (system, frames): (&System, &Frames),
    joint: &crate::Joint,
    form: Form,
) -> (PointCheck, Vec<MechError>) {
    let zero = ex.zero();
    let vp = point_velocity(ex, joint.point, form);
    let mut check = PointCheck {
        of: joint.name.clone(),
        kind: CheckKind::Joint,
        point: joint.point,
        point_velocity: vp,
        body_velocities: Vec::new(),
    };
    let mut errors = Vec::new();
    let mut off = Vec::new();
    let mut velocities = Vec::new();
    for slot in &joint.bodies {
        let (label, vb) = match slot {
            None => ("the ground".to_string(), [zero; 3]),
            Some(name) => match system.body(name) {
                Ok(b) => {
                    (format!("body `{name}`"), material_velocity(ex, frames, b, joint.point, form))
                }
                Err(e) => {
                    errors.push(e);
                    continue;
                }
            },
        };
        check.body_velocities.push((slot.clone().unwrap_or_else(|| "ground".into()), vb));
        velocities.push(vb);
        if joint.kind != JointKind::Rod && !same_vector(ex, &vp, &vb) {
            off.push((label, vector_text(ex, system, vb)));
        }
    }
    if let [va, vb] = velocities[..] {
        errors.extend(relative_check(ex, (system, frames), joint, (va, vb)));
    }
    if !off.is_empty() {
        errors.push(MechError::JointInconsistent {
            joint: joint.name.clone(),
            point: vector_text(ex, system, joint.point),
            point_velocity: vector_text(ex, system, vp),
            bodies: off,
        });
    }
    (check, errors)
}

/// A joint's own conditions on its bodies' relative motion: a rod's ends keep their
/// distance (no relative velocity along it at its point), a hinge turns about its axis
/// alone (no relative angular velocity about the others).
fn relative_check(
    ex: &mut Exprs,
    (system, frames): (&System, &Frames),
    joint: &crate::Joint,
    (va, vb): (Vec3, Vec3),
) -> Option<MechError> {
    let axis = joint.axis?;
    let zero = ex.zero();
    let r = frames.rotation(joint.frame.as_deref());
    let named = match &joint.frame {
        Some(f) => format!("{} of frame `{f}`", axis.name()),
        None => format!("{} of the ground", axis.name()),
    };
    match joint.kind {
        JointKind::Rod => {
            let d = [0, 1, 2].map(|k| ex.sub(vb[k], va[k]));
            let along = crate::space::in_axis(ex, r, &d, axis.index());
            (!same(ex, along, zero)).then(|| MechError::RodStretches {
                joint: joint.name.clone(),
                axis: named,
                point: vector_text(ex, system, joint.point),
                velocity: text(ex, &[along]),
            })
        }
        JointKind::Revolute => {
            let w = joint.bodies.each_ref().map(|b| {
                let body = b.as_deref().and_then(|b| system.body(b).ok());
                body.and_then(|b| frames.angular_velocity(ex, b)).unwrap_or([zero; 3])
            });
            let d = [0, 1, 2].map(|k| ex.sub(w[1][k], w[0][k]));
            let d = crate::space::in_axes(ex, r, d);
            let off = (0..3).filter(|&k| k != axis.index()).any(|k| !same(ex, d[k], zero));
            off.then(|| MechError::HingeTurnsOffAxis {
                joint: joint.name.clone(),
                axis: named,
                angular_velocity: text(ex, &d),
            })
        }
        JointKind::Spherical => None,
    }
}

/// A contact's check: on the ground, and its material point at rest (rolling) or not
/// moving along the normal (sliding).
fn contact_check(
    ex: &mut Exprs,
    (system, frames): (&System, &Frames),
    contact: &crate::Contact,
    body: &Body,
    form: Form,
) -> (PointCheck, Option<MechError>) {
    let zero = ex.zero();
    let vp = point_velocity(ex, contact.point, form);
    let vb = material_velocity(ex, frames, body, contact.point, form);
    let kind = match contact.kind {
        ContactKind::Rolling => CheckKind::RollingContact,
        ContactKind::Sliding => CheckKind::SlidingContact,
    };
    let check = PointCheck {
        of: contact.name.clone(),
        kind,
        point: contact.point,
        point_velocity: vp,
        body_velocities: vec![(contact.body.clone(), vb)],
    };
    let n = contact.normal.index();
    if !same(ex, vp[n], zero) {
        let e = MechError::ContactLeavesGround {
            contact: contact.name.clone(),
            height: ex.to_text(contact.point[n]),
        };
        return (check, Some(e));
    }
    let (ok, what) = match contact.kind {
        ContactKind::Rolling => (
            (0..3).all(|k| same(ex, vb[k], zero)),
            "rolling without slip needs the contact point at rest",
        ),
        ContactKind::Sliding => {
            (same(ex, vb[n], zero), "sliding on the ground needs no velocity along its normal")
        }
    };
    let problem = (!ok).then(|| MechError::ContactSlips {
        contact: contact.name.clone(),
        body: contact.body.clone(),
        what: what.to_string(),
        velocity: vector_text(ex, system, vb),
    });
    (check, problem)
}
