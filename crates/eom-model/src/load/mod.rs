//! From the file as written to a checked [`System`], collecting every problem on the way.

mod bodies;
mod constraints;
mod contacts;
mod dims;
mod expr;
mod joints;
mod kinds;
mod loads;
mod quantities;
mod read;
mod shapes;
mod space;
mod space_joints;
mod wheels;

use std::collections::{HashMap, HashSet};
use std::ops::Range;

use eom_mech::System;
use eom_sym::{Id, Symbol};

use crate::diag::{Diagnostic, ModelError};
use crate::names::is_snake_case;
use crate::raw::{RawModel, Text};
use crate::units::Dim;
use read::parse_raw;

/// Loads a model from its text; `path` names it in diagnostics.
pub fn load_str(source: &str, path: &str) -> Result<System, ModelError> {
    let fail =
        |diagnostics| ModelError { path: path.to_string(), text: source.to_string(), diagnostics };
    let (raw, unknown_keys) = parse_raw(source).map_err(fail)?;
    let mut loader = Loader::new(source, &raw);
    for u in unknown_keys {
        if let Some(near) = u.near {
            loader.misspelt.push((u.table, near));
        }
        loader.diags.push(u.diagnostic);
    }
    loader.run(&raw);
    if loader.diags.is_empty() {
        let spans = std::mem::take(&mut loader.spans);
        loader.sys.source =
            Some(eom_mech::Source { path: path.to_string(), text: source.into(), spans });
        Ok(loader.sys)
    } else {
        loader.diags.sort_by_key(|d| (d.span.start, d.span.end));
        Err(fail(loader.diags))
    }
}

/// Loads a model file.
pub fn load_file(path: &std::path::Path) -> Result<System, ModelError> {
    let shown = path.display().to_string();
    match std::fs::read_to_string(path) {
        Ok(source) => load_str(&source, &shown),
        Err(e) => Err(ModelError {
            path: shown,
            text: String::new(),
            diagnostics: vec![Diagnostic::new(format!("cannot read the model file: {e}"), 0..0)],
        }),
    }
}

/// The validation of one file: the system built so far, and every problem found.
struct Loader<'a> {
    src: &'a str,
    diags: Vec<Diagnostic>,
    sys: System,
    /// Named definitions: name → value.
    defs: HashMap<String, Id>,
    /// Where each name was declared, for duplicate diagnostics.
    declared: HashMap<String, Range<usize>>,
    /// Dimensions of symbols whose unit is given.
    dims: HashMap<Symbol, Dim>,
    /// Names in declaration order, for hints.
    known: Vec<String>,
    /// Unknown keys, as the span of their table and the known key each probably misspells.
    misspelt: Vec<(Range<usize>, String)>,
    /// Definitions whose value has an error: a use of one is not reported again.
    broken: HashSet<String>,
    /// The definition whose value is being read.
    current: Option<String>,
    /// Every definition of the file and where its name is, for "defined below" hints.
    all_definitions: Vec<(String, Range<usize>)>,
    /// Every body name of the file, for the hint when an expression names a body.
    body_names: Vec<String>,
    /// The bodies declared so far (the first of each name), and where their names are.
    bodies: HashMap<String, Range<usize>>,
    /// The span of the point of each force load in `sys.loads`, by its index there.
    load_points: Vec<(usize, Range<usize>)>,
    /// The span of the point of each joint in `sys.joints`, in order.
    joint_points: Vec<Range<usize>>,
    /// The span of the point of each contact in `sys.contacts`, in order.
    contact_points: Vec<Range<usize>>,
    /// Reaction names given so far, and where.
    reactions: HashMap<String, Range<usize>>,
    /// Joint and contact names given so far, and where.
    constraint_names: HashMap<String, Range<usize>>,
    /// Every expression parsed and where its string is, for the system's source.
    spans: Vec<(Id, Range<usize>)>,
    /// Whether the model is spatial: its gravity has three components or it has frames.
    spatial: bool,
    /// The named points of a spatial model, ground components.
    points: HashMap<String, eom_mech::Vec3>,
    /// Every frame the file declares, with errors or not: a use of one whose table has
    /// errors is not reported again.
    frame_names: HashSet<String>,
}

impl<'a> Loader<'a> {
    fn new(src: &'a str, raw: &RawModel) -> Loader<'a> {
        let title = raw.title.as_ref().map_or("", |t| t.get_ref().as_str());
        Loader {
            src,
            diags: Vec::new(),
            sys: {
                let mut sys = System::new(raw.name.get_ref(), title);
                sys.description = text(&raw.description);
                sys
            },
            defs: HashMap::new(),
            declared: HashMap::new(),
            dims: HashMap::new(),
            known: Vec::new(),
            misspelt: Vec::new(),
            broken: HashSet::new(),
            current: None,
            all_definitions: raw
                .definitions
                .iter()
                .map(|d| (d.get_ref().name.get_ref().clone(), d.get_ref().name.span()))
                .collect(),
            body_names: raw.bodies.iter().map(|b| b.get_ref().name.get_ref().clone()).collect(),
            bodies: HashMap::new(),
            load_points: Vec::new(),
            joint_points: Vec::new(),
            contact_points: Vec::new(),
            reactions: HashMap::new(),
            constraint_names: HashMap::new(),
            spans: Vec::new(),
            spatial: !raw.frames.is_empty()
                || raw.gravity.as_ref().is_some_and(|g| g.get_ref().len() == 3),
            points: HashMap::new(),
            frame_names: raw.frames.iter().map(|f| f.get_ref().name.get_ref().clone()).collect(),
        }
    }

    /// Whether the key `key` is missing from the table at `span` only because it is
    /// misspelt there (already reported as an unknown key).
    fn misspelt_in(&self, key: &str, span: &Range<usize>) -> bool {
        self.misspelt.iter().any(|(s, k)| k == key && s == span)
    }

    fn error(&mut self, message: impl Into<String>, span: Range<usize>) {
        self.diags.push(Diagnostic::new(message, span));
    }

    fn run(&mut self, raw: &RawModel) {
        if !is_snake_case(raw.name.get_ref()) {
            self.diags.push(
                Diagnostic::new(
                    format!("model name `{}` is not snake_case", raw.name.get_ref()),
                    raw.name.span(),
                )
                .help(
                    "use lowercase letters, digits and underscores, starting with a letter, \
                     e.g. `wheel_rod`",
                ),
            );
        }
        self.parameters(&raw.parameters);
        self.coordinates_and_inputs(raw);
        // (not when a misspelt `[[coordinate]]` is reported)
        if raw.coordinates.is_empty() && !self.misspelt.iter().any(|(_, k)| k == "coordinates") {
            self.diags.push(
                Diagnostic::new("the model has no coordinates", raw.name.span())
                    .help("add a [[coordinates]] table with a name, unit and description"),
            );
        }
        self.definitions(&raw.definitions);
        self.kinematics(raw);
        if self.spatial {
            self.gravity3(raw.gravity.as_ref());
            self.frames(&raw.frames);
            self.points(&raw.points);
            for b in &raw.bodies {
                self.solid(b);
            }
        } else {
            self.gravity(raw.gravity.as_ref());
            for p in &raw.points {
                self.diags.push(
                    Diagnostic::new("points are for spatial models", p.get_ref().name.span()).help(
                        "the model is planar: give gravity three components, or declare \
                             frames, to make it spatial",
                    ),
                );
            }
            for b in &raw.bodies {
                self.body(b);
            }
        }
        // (not when a misspelt `[[bodie]]` is reported)
        if raw.bodies.is_empty() && !self.misspelt.iter().any(|(_, k)| k == "bodies") {
            self.diags.push(
                Diagnostic::new("the model has no bodies", raw.name.span())
                    .help("add a [[bodies]] table with a name, mass and position"),
            );
        }
        for (k, l) in raw.loads.iter().enumerate() {
            self.load(l, k + 1);
        }
        for j in &raw.joints {
            if self.spatial { self.spatial_joint(j) } else { self.joint(j) }
        }
        for c in &raw.contacts {
            self.contact(c);
        }
        self.velocity_constraints(raw);
        if self.spatial {
            for s in &raw.shapes {
                self.diags.push(
                    Diagnostic::new("[[shapes]] are planar, and this model is spatial", s.span())
                        .help("animations draw planar models; remove the shape"),
                );
            }
            self.check_coordinates_move_in_space(raw);
        } else {
            for s in &raw.shapes {
                self.shape(s);
            }
            self.check_coordinates_move(raw);
        }
        self.check_constraints();
        self.check_velocity_constraints(raw);
    }
}

fn text(t: &Option<Text>) -> String {
    t.as_ref().map_or_else(String::new, |t| t.get_ref().clone())
}
