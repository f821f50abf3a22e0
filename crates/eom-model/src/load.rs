//! From the file as written to a checked [`System`], collecting every problem on the way.

use std::collections::HashMap;
use std::ops::Range;

use eom_mech::{Body, Load, LoadKind, System};
use eom_sym::{Exprs, Id, SymError, Symbol};
use toml::Spanned;

use crate::diag::{Diagnostic, ModelError, line_col};
use crate::names::{RESERVED, is_identifier, is_snake_case, nearest};
use crate::raw::{RawLoad, RawModel, Text};
use crate::units::{Dim, dimension, parse_unit};

/// Loads a model from its text; `path` names it in diagnostics.
pub fn load_str(source: &str, path: &str) -> Result<System, ModelError> {
    let fail =
        |diagnostics| ModelError { path: path.to_string(), text: source.to_string(), diagnostics };
    let raw: RawModel = match toml::from_str(source) {
        Ok(raw) => raw,
        Err(e) => {
            let span = e.span().unwrap_or(0..0);
            let message = e.message().trim().to_string();
            let mut d = Diagnostic::new(message.clone(), span);
            if message.starts_with("unknown field") {
                d = d.help("see models/README.md for the keys each table takes");
            }
            return Err(fail(vec![d]));
        }
    };
    let mut loader = Loader::new(source, &raw);
    loader.run(&raw);
    if loader.diags.is_empty() {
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

struct Loader<'a> {
    src: &'a str,
    diags: Vec<Diagnostic>,
    sys: System,
    /// Named definitions: name → (value, span of the name).
    defs: HashMap<String, Id>,
    /// Where each name was declared, for duplicate diagnostics.
    declared: HashMap<String, Range<usize>>,
    /// Dimensions of symbols whose unit is given.
    dims: HashMap<Symbol, Dim>,
    /// Names in declaration order, for hints.
    known: Vec<String>,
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
        }
    }

    fn error(&mut self, message: impl Into<String>, span: Range<usize>) {
        self.diags.push(Diagnostic::new(message, span));
    }

    fn run(&mut self, raw: &RawModel) {
        if !is_snake_case(raw.name.get_ref()) {
            self.diags.push(
                Diagnostic::new(format!("model name `{}` is not snake_case", raw.name.get_ref()), raw.name.span())
                    .help("use lowercase letters, digits and underscores, starting with a letter, e.g. `wheel_rod`"),
            );
        }
        for p in &raw.parameters {
            let p = p.get_ref();
            let value = *p.value.get_ref();
            if !value.is_finite() {
                self.error(
                    format!("the value of `{}` is not a finite number", p.name.get_ref()),
                    p.value.span(),
                );
            }
            if let Some(name) = self.declare_name(&p.name, "parameter") {
                let unit = self.unit(p.unit.as_ref());
                let description = text(&p.description);
                match self.sys.add_parameter(
                    &name,
                    value,
                    unit.as_ref().map_or("", |u| u.0.as_str()),
                    &description,
                ) {
                    Ok(id) => self.record_dim(id, unit),
                    Err(e) => self.error(e.to_string(), p.name.span()),
                }
            }
        }
        for (list, what) in [(&raw.coordinates, "coordinate"), (&raw.inputs, "input")] {
            for c in list {
                let c = c.get_ref();
                if let Some(name) = self.declare_name(&c.name, what) {
                    let unit = self.unit(c.unit.as_ref());
                    let u = unit.as_ref().map_or("", |u| u.0.as_str());
                    let description = text(&c.description);
                    let r = if what == "coordinate" {
                        self.sys.add_coordinate(&name, u, &description)
                    } else {
                        self.sys.add_input(&name, u, &description)
                    };
                    match r {
                        Ok(id) => self.record_dim(id, unit),
                        Err(e) => self.error(e.to_string(), c.name.span()),
                    }
                }
            }
        }
        if raw.coordinates.is_empty() {
            self.diags.push(
                Diagnostic::new("the model has no coordinates", raw.name.span())
                    .help("add a [[coordinates]] table with a name, unit and description"),
            );
        }
        for d in &raw.definitions {
            let d = d.get_ref();
            let value = self.expr(&d.value);
            if let Some(name) = self.declare_name(&d.name, "definition")
                && let Some(value) = value
            {
                if let Some(unit) = self.unit(d.unit.as_ref()) {
                    self.expect_dim(value, unit.1, &d.value, &format!("definition `{name}`"));
                } else {
                    self.check_consistent(value, &d.value);
                }
                self.defs.insert(name.clone(), value);
                let _ = self.sys.add_definition(&name, value, &text(&d.description));
            }
        }
        let zero = self.sys.exprs.zero();
        let gravity = match &raw.gravity {
            Some(g) => self.vector(g, "gravity").map(|[gx, gy]| {
                self.expect_dim(gx, Dim::ACCELERATION, &g.get_ref()[0], "gravity");
                self.expect_dim(gy, Dim::ACCELERATION, &g.get_ref()[1], "gravity");
                [gx, gy]
            }),
            None => Some([zero, zero]),
        };
        if let Some(g) = gravity {
            self.sys.set_gravity(g);
        }
        let mut body_spans: HashMap<String, Range<usize>> = HashMap::new();
        for b in &raw.bodies {
            self.body(b, &mut body_spans);
        }
        if raw.bodies.is_empty() {
            self.error("the model has no bodies", raw.name.span());
        }
        for (k, l) in raw.loads.iter().enumerate() {
            self.load(l, k + 1, &body_spans);
        }
        self.check_coordinates_move(raw);
    }

    /// Validates and records a new name; `None` if it is unusable.
    fn declare_name(&mut self, t: &Text, what: &str) -> Option<String> {
        let name = t.get_ref().clone();
        if !is_identifier(&name) {
            self.diags.push(
                Diagnostic::new(format!("`{name}` is not a valid {what} name"), t.span())
                    .help("names are letters, digits and underscores, starting with a letter"),
            );
            return None;
        }
        if RESERVED.contains(&name.as_str()) {
            self.diags.push(
                Diagnostic::new(format!("{what} `{name}` shadows the function `{name}`"), t.span())
                    .help(format!("rename it; {} are reserved for functions", RESERVED.join(", "))),
            );
            return None;
        }
        if let Some(first) = self.declared.get(&name) {
            let (line, col) = line_col(self.src, first.start);
            self.diags.push(
                Diagnostic::new(format!("duplicate name `{name}`"), t.span())
                    .help(format!("`{name}` is first declared at line {line}, column {col}")),
            );
            return None;
        }
        self.declared.insert(name.clone(), t.span());
        self.known.push(name.clone());
        Some(name)
    }

    fn unit(&mut self, t: Option<&Text>) -> Option<(String, Dim)> {
        let t = t?;
        match parse_unit(t.get_ref()) {
            Ok(d) => Some((t.get_ref().clone(), d)),
            Err(e) => {
                self.error(format!("invalid unit `{}`: {e}", t.get_ref()), t.span());
                None
            }
        }
    }

    fn record_dim(&mut self, id: Id, unit: Option<(String, Dim)>) {
        if let (Some(s), Some((_, d))) = (self.sys.exprs.as_sym(id), unit) {
            self.dims.insert(s, d);
        }
    }

    /// Byte offset in the file of the first character inside a string value.
    fn inner_start(&self, t: &Text) -> usize {
        let span = t.span();
        let raw = &self.src[span.clone()];
        if raw.starts_with("\"\"\"") || raw.starts_with("'''") {
            let after = span.start + 3;
            if self.src[after..].starts_with('\n') { after + 1 } else { after }
        } else {
            span.start + 1
        }
    }

    /// Parses an expression string; problems become diagnostics pointing inside it.
    fn expr(&mut self, t: &Text) -> Option<Id> {
        let defs = &self.defs;
        let result = self.sys.exprs.parse_with(t.get_ref(), &mut |ex: &mut Exprs, name: &str| {
            defs.get(name).copied().or_else(|| ex.lookup(name).map(|s| ex.sym(s)))
        });
        match result {
            Ok(id) => Some(id),
            Err(e) => {
                let base = self.inner_start(t);
                let (message, span, help) = match e {
                    SymError::UnknownSymbol { name, span } => {
                        let help = nearest(&name, self.known.iter().map(String::as_str))
                            .map(|n| format!("did you mean `{n}`?"))
                            .or_else(|| {
                                self.sys.bodies.iter().any(|b| b.name == name).then(|| {
                                    format!("`{name}` is a body; expressions use parameters, coordinates, inputs and definitions")
                                })
                            })
                            .unwrap_or_else(|| "declare it as a parameter, coordinate, input or definition".to_string());
                        (format!("unknown symbol `{name}`"), span, Some(help))
                    }
                    SymError::Parse { message, span } => (message, span, None),
                    other => (other.to_string(), 0..t.get_ref().len(), None),
                };
                let span = (base + span.start)
                    ..(base + span.end.max(span.start + 1)).min(t.span().end.max(base + 1));
                let mut d = Diagnostic::new(message, span);
                if let Some(h) = help {
                    d = d.help(h);
                }
                self.diags.push(d);
                None
            }
        }
    }

    /// A vector of exactly two expressions.
    fn vector(&mut self, v: &Spanned<Vec<Text>>, what: &str) -> Option<[Id; 2]> {
        let items = v.get_ref();
        if items.len() != 2 {
            self.diags.push(
                Diagnostic::new(
                    format!(
                        "{what} must be a vector of 2 expressions [x, y], found {}",
                        items.len()
                    ),
                    v.span(),
                )
                .help("the model is planar: give the x and y components"),
            );
            return None;
        }
        let x = self.expr(&items[0]);
        let y = self.expr(&items[1]);
        Some([x?, y?])
    }

    fn dim_of(&self, e: Id) -> Result<Option<Dim>, crate::units::Mismatch> {
        dimension(&self.sys.exprs, e, &|s| self.dims.get(&s).copied())
    }

    fn check_consistent(&mut self, e: Id, t: &Text) -> Option<Dim> {
        match self.dim_of(e) {
            Ok(d) => d,
            Err(m) => {
                self.error(m.message, t.span());
                None
            }
        }
    }

    /// Checks that `e` has dimension `want` (where all its units are known).
    fn expect_dim(&mut self, e: Id, want: Dim, t: &Text, what: &str) {
        if self.sys.exprs.is_zero(e) {
            return;
        }
        if let Some(d) = self.check_consistent(e, t)
            && d != want
        {
            self.diags.push(
                Diagnostic::new(
                    format!(
                        "units do not add up: {what} `{}` is {d}, expected {want}",
                        t.get_ref()
                    ),
                    t.span(),
                )
                .help("check the units of the parameters and coordinates it uses"),
            );
        }
    }

    fn body(
        &mut self,
        b: &Spanned<crate::raw::RawBody>,
        spans: &mut HashMap<String, Range<usize>>,
    ) {
        let (span, b) = (b.span(), b.get_ref());
        let name = b.name.get_ref().clone();
        if let Some(first) = spans.get(&name) {
            let (line, _) = line_col(self.src, first.start);
            self.diags.push(
                Diagnostic::new(format!("duplicate body `{name}`"), b.name.span())
                    .help(format!("a body `{name}` is already declared at line {line}")),
            );
            return;
        }
        spans.insert(name.clone(), b.name.span());
        let Some(mass_text) = &b.mass else {
            self.diags.push(Diagnostic::new(format!("body `{name}` has no mass"), span).help(
                "add `mass = \"...\"`: every body needs a mass (an expression of the parameters)",
            ));
            return;
        };
        let mass = self.expr(mass_text);
        let inertia = b.inertia.as_ref().and_then(|t| self.expr(t).map(|id| (id, t)));
        let angle = b.angle.as_ref().and_then(|t| self.expr(t).map(|id| (id, t)));
        let Some(position_text) = &b.position else {
            self.diags.push(
                Diagnostic::new(format!("body `{name}` has no position"), span)
                    .help("add `position = [\"x\", \"y\"]`: the centre of mass as expressions of the coordinates"),
            );
            return;
        };
        let position = self.vector(position_text, &format!("the position of body `{name}`"));
        if b.inertia.is_some() && b.angle.is_none() {
            self.diags.push(
                Diagnostic::new(format!("body `{name}` has an inertia but no angle"), span)
                    .help("add `angle = \"...\"`, or remove the inertia for a point mass"),
            );
            return;
        }
        let (Some(mass), Some(position)) = (mass, position) else { return };
        if b.inertia.is_some() && inertia.is_none() || b.angle.is_some() && angle.is_none() {
            return;
        }
        self.expect_dim(mass, Dim::MASS, mass_text, &format!("the mass of body `{name}`"));
        if let Some((i, t)) = inertia {
            self.expect_dim(i, Dim::INERTIA, t, &format!("the inertia of body `{name}`"));
        }
        if let Some((a, t)) = angle {
            self.expect_dim(a, Dim::ONE, t, &format!("the angle of body `{name}`"));
        }
        for (axis, t) in position.iter().zip(position_text.get_ref()) {
            self.expect_dim(*axis, Dim::LENGTH, t, &format!("the position of body `{name}`"));
        }
        let _ = self.sys.add_body(Body {
            name,
            mass,
            inertia: inertia.map(|p| p.0),
            position,
            angle: angle.map(|p| p.0),
            description: text(&b.description),
        });
    }

    fn load(&mut self, l: &Spanned<RawLoad>, index: usize, bodies: &HashMap<String, Range<usize>>) {
        let (span, l) = (l.span(), l.get_ref());
        let kind = l.kind.get_ref().as_str();
        let keys: &[&str] = match kind {
            "force" => &["force", "point"],
            "torque" => &["on", "torque", "reaction"],
            "couple" => &["on", "torque", "radius"],
            "spring" => &["stiffness", "extension"],
            "damper" => &["coefficient", "rate"],
            "generalized" => &["coordinate", "value"],
            other => {
                let known = ["force", "torque", "couple", "spring", "damper", "generalized"];
                let mut d = Diagnostic::new(format!("unknown load type `{other}`"), l.kind.span());
                d = d.help(match nearest(other, known) {
                    Some(n) => format!("did you mean `{n}`? load types are {}", known.join(", ")),
                    None => format!("load types are {}", known.join(", ")),
                });
                self.diags.push(d);
                return;
            }
        };
        // Keys given that this type does not take.
        let present: [(&str, Option<Range<usize>>); 12] = [
            ("on", l.on.as_ref().map(|t| t.span())),
            ("reaction", l.reaction.as_ref().map(|t| t.span())),
            ("torque", l.torque.as_ref().map(|t| t.span())),
            ("radius", l.radius.as_ref().map(|t| t.span())),
            ("force", l.force.as_ref().map(|t| t.span())),
            ("point", l.point.as_ref().map(|t| t.span())),
            ("stiffness", l.stiffness.as_ref().map(|t| t.span())),
            ("extension", l.extension.as_ref().map(|t| t.span())),
            ("coefficient", l.coefficient.as_ref().map(|t| t.span())),
            ("rate", l.rate.as_ref().map(|t| t.span())),
            ("coordinate", l.coordinate.as_ref().map(|t| t.span())),
            ("value", l.value.as_ref().map(|t| t.span())),
        ];
        let mut ok = true;
        for (key, s) in &present {
            if let Some(s) = s
                && !keys.contains(key)
            {
                self.diags.push(
                    Diagnostic::new(format!("a `{kind}` load takes no key `{key}`"), s.clone())
                        .help(format!(
                            "a `{kind}` load takes {}",
                            keys.iter().map(|k| format!("`{k}`")).collect::<Vec<_>>().join(", ")
                        )),
                );
                ok = false;
            }
        }
        let need = |key: &str, given: bool, diags: &mut Vec<Diagnostic>| {
            let optional = key == "reaction";
            if !given && !optional {
                diags.push(
                    Diagnostic::new(format!("the `{kind}` load has no `{key}`"), span.clone())
                        .help(format!(
                            "a `{kind}` load takes {}",
                            keys.iter().map(|k| format!("`{k}`")).collect::<Vec<_>>().join(", ")
                        )),
                );
                false
            } else {
                true
            }
        };
        for key in keys {
            let given = present.iter().any(|(k, s)| k == key && s.is_some());
            ok &= need(key, given, &mut self.diags);
        }
        if !ok {
            return;
        }
        let body_ref = |me: &mut Self, t: &Text, needs_angle: bool| -> Option<String> {
            let name = t.get_ref();
            if !bodies.contains_key(name) {
                let hint = nearest(name, bodies.keys().map(String::as_str)).map_or_else(
                    || format!("bodies are {}", sorted_names(bodies)),
                    |n| format!("did you mean `{n}`?"),
                );
                me.diags
                    .push(Diagnostic::new(format!("no body named `{name}`"), t.span()).help(hint));
                return None;
            }
            let body = me.sys.bodies.iter().find(|b| &b.name == name)?;
            if needs_angle && body.angle.is_none() {
                me.diags.push(
                    Diagnostic::new(
                        format!("body `{name}` has no angle, so a `{kind}` cannot turn it"),
                        t.span(),
                    )
                    .help("give the body an `angle`"),
                );
                return None;
            }
            Some(name.clone())
        };
        let load_kind = match kind {
            "force" => {
                let (f, p) =
                    (l.force.as_ref().expect("checked"), l.point.as_ref().expect("checked"));
                let (Some(force), Some(point)) =
                    (self.vector(f, "a force"), self.vector(p, "a point"))
                else {
                    return;
                };
                for (e, t) in force.iter().zip(f.get_ref()) {
                    self.expect_dim(*e, Dim::FORCE, t, "the force");
                }
                for (e, t) in point.iter().zip(p.get_ref()) {
                    self.expect_dim(*e, Dim::LENGTH, t, "the point of application");
                }
                LoadKind::Force { force, point }
            }
            "torque" | "couple" => {
                let on_t = l.on.as_ref().expect("checked");
                let on = body_ref(self, on_t, true);
                let reaction = l.reaction.as_ref().map(|t| body_ref(self, t, true));
                let torque_t = l.torque.as_ref().expect("checked");
                let torque = self.expr(torque_t);
                let radius = l.radius.as_ref().map(|t| (self.expr(t), t));
                let (Some(on), Some(torque)) = (on, torque) else { return };
                self.expect_dim(torque, Dim::ENERGY, torque_t, "the torque");
                if kind == "torque" {
                    let reaction = match reaction {
                        Some(Some(r)) => Some(r),
                        Some(None) => return,
                        None => None,
                    };
                    if reaction.as_deref() == Some(on.as_str()) {
                        self.diags.push(
                            Diagnostic::new(format!("the reaction of this torque acts on `{on}` itself"), l.reaction.as_ref().expect("given").span())
                                .help("a motor acts between two bodies: `on` is the rotor's body, `reaction` the stator's"),
                        );
                        return;
                    }
                    LoadKind::Torque { on, torque, reaction }
                } else {
                    let Some((Some(radius), rt)) = radius else { return };
                    self.expect_dim(radius, Dim::LENGTH, rt, "the radius");
                    LoadKind::Couple { on, torque, radius }
                }
            }
            "spring" | "damper" => {
                let (a, b) = if kind == "spring" {
                    (l.stiffness.as_ref().expect("checked"), l.extension.as_ref().expect("checked"))
                } else {
                    (l.coefficient.as_ref().expect("checked"), l.rate.as_ref().expect("checked"))
                };
                let (Some(c), Some(e)) = (self.expr(a), self.expr(b)) else { return };
                // ½ k e² is an energy; ½ c v² is a power.
                let want = if kind == "spring" { Dim::ENERGY } else { Dim::POWER };
                if let (Ok(Some(dc)), Some(de)) = (self.dim_of(c), self.check_consistent(e, b)) {
                    let total =
                        Dim([dc.0[0] + 2 * de.0[0], dc.0[1] + 2 * de.0[1], dc.0[2] + 2 * de.0[2]]);
                    if total != want {
                        let what = if kind == "spring" {
                            "½ k e² is not an energy"
                        } else {
                            "½ c v² is not a power"
                        };
                        self.diags.push(
                            Diagnostic::new(
                                format!(
                                    "units do not add up: {what} (it is {total}, expected {want})"
                                ),
                                span.clone(),
                            )
                            .help(format!(
                                "`{}` is {dc} and `{}` is {de}",
                                a.get_ref(),
                                b.get_ref()
                            )),
                        );
                    }
                }
                if kind == "spring" {
                    LoadKind::Spring { stiffness: c, extension: e }
                } else {
                    LoadKind::Damper { coefficient: c, rate: e }
                }
            }
            _ => {
                let ct = l.coordinate.as_ref().expect("checked");
                let vt = l.value.as_ref().expect("checked");
                let coordinate = ct.get_ref().clone();
                let Some(q) =
                    self.sys.coordinates.iter().find(|c| c.name == coordinate).map(|c| c.symbol)
                else {
                    let hint =
                        nearest(&coordinate, self.sys.coordinates.iter().map(|c| c.name.as_str()))
                            .map_or_else(
                                || "name one of the model's coordinates".to_string(),
                                |n| format!("did you mean `{n}`?"),
                            );
                    self.diags.push(
                        Diagnostic::new(format!("no coordinate named `{coordinate}`"), ct.span())
                            .help(hint),
                    );
                    return;
                };
                let Some(value) = self.expr(vt) else { return };
                if let Some(dq) = self.dims.get(&q).copied() {
                    self.expect_dim(
                        value,
                        Dim::ENERGY.div(dq),
                        vt,
                        &format!("the generalized force on `{coordinate}`"),
                    );
                }
                LoadKind::Generalized { coordinate, value }
            }
        };
        let on = match &load_kind {
            LoadKind::Torque { on, .. } | LoadKind::Couple { on, .. } => format!(" on {on}"),
            LoadKind::Generalized { coordinate, .. } => format!(" on {coordinate}"),
            _ => String::new(),
        };
        let name = l.name.as_ref().map_or_else(|| format!("{kind}{on}"), |n| n.get_ref().clone());
        let name = if self.sys.loads.iter().any(|x| x.name == name) {
            format!("{name} ({index})")
        } else {
            name
        };
        self.sys.add_load(Load { name, description: text(&l.description), kind: load_kind });
    }

    /// A coordinate that no body's position or angle depends on.
    fn check_coordinates_move(&mut self, raw: &RawModel) {
        if raw.bodies.len() != self.sys.bodies.len() {
            return; // a body had errors; the check would only add noise.
        }
        let mut roots = Vec::new();
        for b in &self.sys.bodies {
            roots.extend(b.position);
            roots.extend(b.angle);
        }
        let ex = &self.sys.exprs;
        let used: Vec<Symbol> =
            ex.reachable(&roots).into_iter().filter_map(|id| ex.as_sym(id)).collect();
        for (c, rc) in self.sys.coordinates.iter().zip(&raw.coordinates) {
            if !used.contains(&c.symbol) {
                let d = Diagnostic::new(format!("no body depends on coordinate `{}`", c.name), rc.get_ref().name.span())
                    .help("use it in a body's position or angle, or remove it: its row of the mass matrix would be zero");
                self.diags.push(d);
            }
        }
    }
}

fn text(t: &Option<Text>) -> String {
    t.as_ref().map_or_else(String::new, |t| t.get_ref().clone())
}

fn sorted_names(bodies: &HashMap<String, Range<usize>>) -> String {
    let mut names: Vec<&String> = bodies.keys().collect();
    names.sort();
    names.iter().map(|n| format!("`{n}`")).collect::<Vec<_>>().join(", ")
}
