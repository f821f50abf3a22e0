//! From the file as written to a checked [`System`], collecting every problem on the way.

use std::collections::{HashMap, HashSet};
use std::ops::Range;

use eom_mech::{
    Body, Constraint, Contact, ContactKind, Joint, JointKind, Load, LoadKind, MechError,
    ReactionComponent, System,
};
use eom_sym::{Exprs, Id, SymError, Symbol, SymbolKind};
use toml::Spanned;

use crate::diag::{Diagnostic, ModelError, line_col};
use crate::names::{RESERVED, is_identifier, is_snake_case, nearest};
use crate::raw::{RawContact, RawJoint, RawLoad, RawModel, Text};
use crate::units::{Dim, dimension, parse_unit};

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
        Ok(loader.sys)
    } else {
        loader.diags.sort_by_key(|d| (d.span.start, d.span.end));
        Err(fail(loader.diags))
    }
}

/// An unknown key of the file.
struct UnknownKey {
    diagnostic: Diagnostic,
    /// The known key it probably misspells.
    near: Option<String>,
    /// The span of the table it is in.
    table: Range<usize>,
}

/// Reads the TOML into the raw model. An unknown key is reported, dropped and the reading
/// tried again, so that a misspelt key does not hide the model's other problems.
fn parse_raw(source: &str) -> Result<(RawModel, Vec<UnknownKey>), Vec<Diagnostic>> {
    use serde::Deserialize;
    let mut table =
        toml::de::DeTable::parse(source).map_err(|e| vec![toml_diagnostic(source, &e)])?;
    let mut unknown: Vec<UnknownKey> = Vec::new();
    loop {
        let e = match RawModel::deserialize(toml::de::Deserializer::from(table.clone())) {
            Ok(raw) => return Ok((raw, unknown)),
            Err(e) => e,
        };
        let span = e.span().unwrap_or(0..0);
        let root = table.span();
        let removed = if e.message().starts_with("unknown field") {
            remove_key(table.get_mut(), &span, None, root)
        } else {
            None
        };
        if let Some((name, table_span)) = removed {
            let before = source.get(..span.start).unwrap_or("").trim_end();
            let header = if before.ends_with("[[") {
                Some(("[[", "]]"))
            } else if before.ends_with('[') {
                Some(("[", "]"))
            } else {
                None
            };
            unknown.push(unknown_key(e.message(), span, name, table_span, header));
            continue;
        }
        let d = toml_diagnostic(source, &e);
        // A missing `torque` after an unknown `torqe` in the same table says it again.
        let missing = e.message().strip_prefix("missing field ").map(|k| k.trim_matches('`'));
        let repeated = unknown
            .iter()
            .any(|u| u.near.is_some() && u.near.as_deref() == missing && u.table == span);
        let mut diags: Vec<Diagnostic> = unknown.into_iter().map(|u| u.diagnostic).collect();
        if !repeated {
            diags.push(d);
        }
        diags.sort_by_key(|d| (d.span.start, d.span.end));
        return Err(diags);
    }
}

/// Removes the key whose name is at `span` from `table` (itself at `at`) or a table inside
/// it. Returns the name of the array of tables or table it was in (`None`: the top level)
/// and that table's span, or `None` if there is no such key.
fn remove_key(
    table: &mut toml::de::DeTable<'_>,
    span: &Range<usize>,
    name: Option<&str>,
    at: Range<usize>,
) -> Option<(Option<String>, Range<usize>)> {
    let found = table.iter().find(|(k, _)| k.span() == *span).map(|(k, _)| k.get_ref().to_string());
    if let Some(key) = found {
        table.remove(key.as_str());
        return Some((name.map(str::to_string), at));
    }
    for (k, v) in table.iter_mut() {
        let v_span = v.span();
        let inner = match v.get_mut() {
            toml::de::DeValue::Table(t) => remove_key(t, span, Some(k.get_ref()), v_span),
            toml::de::DeValue::Array(items) => items.iter_mut().find_map(|item| {
                let item_span = item.span();
                match item.get_mut() {
                    toml::de::DeValue::Table(t) => {
                        remove_key(t, span, Some(k.get_ref()), item_span)
                    }
                    _ => None,
                }
            }),
            _ => None,
        };
        if inner.is_some() {
            return inner;
        }
    }
    None
}

/// `unknown field `x`, expected one of `a`, `b`` from serde, as a diagnostic that names the
/// table and suggests the nearest key (`header`: the brackets when the key names a table).
fn unknown_key(
    message: &str,
    span: Range<usize>,
    table: Option<String>,
    table_span: Range<usize>,
    header: Option<(&str, &str)>,
) -> UnknownKey {
    let mut quoted = message.split('`').skip(1).step_by(2);
    let key = quoted.next().unwrap_or("");
    let known: Vec<&str> = quoted.collect();
    let (place, keys) = match &table {
        None => (" at the top level".to_string(), "the top-level keys".to_string()),
        Some(t) => (format!(" in [[{t}]]"), format!("the keys of [[{t}]]")),
    };
    let near = nearest(key, known.iter().copied()).or_else(|| {
        // `body` for `bodies`
        let stem = key.trim_end_matches('y');
        known.iter().copied().find(|k| stem.len() >= 3 && k.starts_with(stem) && k.ends_with('s'))
    });
    let list = known.iter().map(|k| format!("`{k}`")).collect::<Vec<_>>().join(", ");
    let help = match near {
        Some(n) => {
            let (open, close) = header.unwrap_or(("", ""));
            format!("did you mean `{open}{n}{close}`? {keys} are {list}")
        }
        None if known.is_empty() => "this table takes no keys".to_string(),
        None => format!("{keys} are {list}"),
    };
    let message = match header {
        Some((open, close)) => format!("unknown table `{open}{key}{close}`"),
        None => format!("unknown key `{key}`{place}"),
    };
    UnknownKey {
        diagnostic: Diagnostic::new(message, span).help(help),
        near: near.map(str::to_string),
        table: table_span,
    }
}

/// A TOML syntax error or a serde error, with the wording of the model format.
fn toml_diagnostic(source: &str, e: &toml::de::Error) -> Diagnostic {
    let span = e.span().unwrap_or(0..0);
    let message = e.message().trim();
    let written = source.get(span.clone()).unwrap_or("").trim();
    if let Some(key) = message.strip_prefix("missing field ") {
        let key = key.trim_matches('`');
        let help = match key {
            "name" if span.start == 0 => {
                "add `name = \"...\"` at the top: an identifier in snake_case, e.g. `wheel_rod`"
                    .to_string()
            }
            "type" => {
                let types: &[&str] = match written {
                    "[[joints]]" => &JOINT_TYPES,
                    "[[contacts]]" => &CONTACT_TYPES,
                    _ => &LOAD_TYPES,
                };
                format!("add `type = \"...\"`: one of {}", types.join(", "))
            }
            "value" => "add `value = ...`: a parameter's value is a finite number, a definition's an expression string".to_string(),
            _ => format!("add `{key} = ...`; see models/README.md for the keys each table takes"),
        };
        let what = if span.start == 0 { "the model has no" } else { "missing key" };
        return Diagnostic::new(format!("{what} `{key}`"), span).help(help);
    }
    if message == "duplicate key" {
        return Diagnostic::new(format!("duplicate key `{written}`"), span)
            .help("a key may be given only once in a table");
    }
    if let Some(rest) = message.strip_prefix("invalid type: ") {
        let (found, expected) = rest.rsplit_once(", expected ").unwrap_or((rest, ""));
        let found = match found {
            "map" => "a table",
            "sequence" => "an array",
            other => other,
        };
        let scalar = !written.starts_with(['[', '{', '"', '\'']);
        let (expected, help) = match expected {
            "a string" if scalar && written == "0" => {
                ("an expression string", Some("expressions are strings: write `\"0\"`".to_string()))
            }
            "a string" if scalar => (
                "an expression string",
                Some(format!(
                    "expressions are strings: write `\"{written}\"`, or better the name of a parameter that has this value and a unit"
                )),
            ),
            "a string" => ("an expression string", None),
            "f64" => {
                let unquoted = written.trim_matches(['"', '\'']);
                let help = if unquoted.parse::<f64>().is_ok() {
                    format!("write the number without quotes: `{unquoted}`")
                } else {
                    "a parameter's value is a number in SI units; an expression of other names goes in a [[definitions]] table".to_string()
                };
                ("a number", Some(help))
            }
            "a sequence" if found == "a table" => (
                "an array of tables",
                Some(format!("write `[{written}]`, with double brackets: a model has a list of these")),
            ),
            "a sequence" => (
                "an array",
                Some("write the vector as an array of two expression strings, e.g. `[\"0\", \"-g\"]`".to_string()),
            ),
            other => (other, None),
        };
        let d = Diagnostic::new(format!("invalid type: {found}, expected {expected}"), span);
        return match help {
            Some(h) => d.help(h),
            None => d,
        };
    }
    Diagnostic::new(message.to_string(), span)
}

/// The keys a load of type `kind` takes (those of [`optional_key`] are optional, the
/// others required).
fn load_keys(kind: &str) -> Option<&'static [&'static str]> {
    Some(match kind {
        "force" => &["force", "point", "on"],
        "torque" => &["on", "torque", "reaction"],
        "couple" => &["on", "torque", "radius"],
        "spring" => &["stiffness", "extension"],
        "damper" => &["coefficient", "rate"],
        "generalized" => &["coordinate", "value"],
        _ => return None,
    })
}

/// The optional key of a load of type `kind`: a torque's `reaction`, a force's `on`
/// (the body it acts on, which Newton–Euler needs).
fn optional_key(kind: &str) -> Option<&'static str> {
    match kind {
        "torque" => Some("reaction"),
        "force" => Some("on"),
        _ => None,
    }
}

/// The `type`s a joint may have.
const JOINT_TYPES: [&str; 1] = ["revolute"];

/// The `type`s a contact may have.
const CONTACT_TYPES: [&str; 2] = ["rolling", "sliding"];

/// The `type`s a load may have.
const LOAD_TYPES: [&str; 6] = ["force", "torque", "couple", "spring", "damper", "generalized"];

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
            load_points: Vec::new(),
            joint_points: Vec::new(),
            contact_points: Vec::new(),
            reactions: HashMap::new(),
            constraint_names: HashMap::new(),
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
                Diagnostic::new(format!("model name `{}` is not snake_case", raw.name.get_ref()), raw.name.span())
                    .help("use lowercase letters, digits and underscores, starting with a letter, e.g. `wheel_rod`"),
            );
        }
        for p in &raw.parameters {
            let p = p.get_ref();
            let value = *p.value.get_ref();
            if !value.is_finite() {
                self.diags.push(
                    Diagnostic::new(
                        format!("the value of `{}` is not a finite number", p.name.get_ref()),
                        p.value.span(),
                    )
                    .help("a parameter's value is a finite number in SI units"),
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
        // (not when a misspelt `[[coordinate]]` is reported)
        if raw.coordinates.is_empty() && !self.misspelt.iter().any(|(_, k)| k == "coordinates") {
            self.diags.push(
                Diagnostic::new("the model has no coordinates", raw.name.span())
                    .help("add a [[coordinates]] table with a name, unit and description"),
            );
        }
        for d in &raw.definitions {
            let d = d.get_ref();
            self.current = Some(d.name.get_ref().clone());
            let value = self.expr(&d.value);
            self.current = None;
            let declared = self.declare_name(&d.name, "definition");
            if let (Some(name), None) = (&declared, value) {
                self.broken.insert(name.clone());
            }
            if let Some(name) = declared
                && let Some(value) = value
            {
                if let Some(unit) = self.unit(d.unit.as_ref()) {
                    self.expect_dim(
                        value,
                        unit.1,
                        &d.value,
                        &format!("the value of definition `{name}`"),
                    );
                } else {
                    self.check_consistent(value, &d.value, &format!("definition `{name}`"));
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
        // (not when a misspelt `[[bodie]]` is reported)
        if raw.bodies.is_empty() && !self.misspelt.iter().any(|(_, k)| k == "bodies") {
            self.diags.push(
                Diagnostic::new("the model has no bodies", raw.name.span())
                    .help("add a [[bodies]] table with a name, mass and position"),
            );
        }
        for (k, l) in raw.loads.iter().enumerate() {
            self.load(l, k + 1, &body_spans);
        }
        for j in &raw.joints {
            self.joint(j, &body_spans);
        }
        for c in &raw.contacts {
            self.contact(c, &body_spans);
        }
        self.check_coordinates_move(raw);
        self.check_constraints();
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
                let written = t.get_ref().trim();
                let (what, hint) =
                    e.split_once("; ").map_or((e.as_str(), None), |(w, h)| (w, Some(h)));
                let message = if what == format!("unknown unit `{written}`") {
                    what.to_string()
                } else {
                    format!("invalid unit `{written}`: {what}")
                };
                let help = hint.map_or_else(
                    || "a unit multiplies kg, m, s, N, J, W, Hz, Pa, rad or 1, with integer powers, and divides with `/`: e.g. `kg m^2`, `m/s^2`, `N m`".to_string(),
                    str::to_string,
                );
                self.diags.push(Diagnostic::new(message, t.span()).help(help));
                None
            }
        }
    }

    fn record_dim(&mut self, id: Id, unit: Option<(String, Dim)>) {
        if let (Some(s), Some((_, d))) = (self.sys.exprs.as_sym(id), unit) {
            self.dims.insert(s, d);
        }
    }

    /// The byte offset in the file of byte `offset` of a string value's text, following
    /// escapes and line-ending backslashes.
    fn source_offset(&self, t: &Text, offset: usize) -> usize {
        let map = string_map(self.src, t.span(), t.get_ref(), false)
            .or_else(|| string_map(self.src, t.span(), t.get_ref(), true));
        match map {
            Some(map) => match map.binary_search_by_key(&offset, |p| p.0) {
                Ok(k) => map[k].1,
                Err(k) => map[k.saturating_sub(1)].1,
            },
            // Not a string as expected: take the text as written after one quote.
            None => (t.span().start + 1 + offset).min(t.span().end),
        }
    }

    /// Parses an expression string; problems become diagnostics pointing inside it.
    fn expr(&mut self, t: &Text) -> Option<Id> {
        let defs = &self.defs;
        let result = self.sys.exprs.parse_with(t.get_ref(), &mut |ex: &mut Exprs, name: &str| {
            defs.get(name).copied().or_else(|| ex.lookup(name).map(|s| ex.sym(s)))
        });
        let e = match result {
            Ok(id) => return Some(id),
            Err(e) => e,
        };
        let (message, span, help) = match e {
            SymError::UnknownSymbol { name, .. } if self.broken.contains(&name) => {
                return None; // its definition's error is reported
            }
            SymError::UnknownSymbol { name, span } => {
                let later = self.all_definitions.iter().find(|(n, _)| *n == name);
                let help = if self.current.as_deref() == Some(name.as_str()) {
                    format!("a definition cannot use itself: `{name}` is not known yet here")
                } else if let Some((_, at)) = later.filter(|_| !self.declared.contains_key(&name)) {
                    let (line, _) = line_col(self.src, at.start);
                    format!(
                        "`{name}` is defined below, at line {line}; a definition may only use names declared above it"
                    )
                } else if let Some(n) = nearest(&name, self.known.iter().map(String::as_str)) {
                    format!("did you mean `{n}`?")
                } else if self.body_names.contains(&name) {
                    format!(
                        "`{name}` is a body; expressions use parameters, coordinates, inputs and definitions"
                    )
                } else {
                    "declare it as a parameter, coordinate, input or definition".to_string()
                };
                (format!("unknown symbol `{name}`"), span, Some(help))
            }
            SymError::Parse { message, span } => {
                let help = message
                    .starts_with("unknown function")
                    .then(|| t.get_ref().get(span.clone()))
                    .flatten()
                    .and_then(|f| nearest(f, RESERVED.iter().copied()))
                    .map(|n| format!("did you mean `{n}`?"))
                    .or_else(|| {
                        t.get_ref().trim().is_empty().then(|| {
                            "the string is empty: write an expression of the parameters, coordinates, inputs and definitions".to_string()
                        })
                    });
                (self.locate_bytes(t, &message), span, help)
            }
            other => (other.to_string(), 0..t.get_ref().len(), None),
        };
        let start = self.source_offset(t, span.start);
        let end = self.source_offset(t, span.end).max(start + 1).min(t.span().end.max(start + 1));
        let mut d = Diagnostic::new(message, start..end);
        if let Some(h) = help {
            d = d.help(h);
        }
        self.diags.push(d);
        None
    }

    /// The parser names places as "at byte N" of the expression; in the file they are a
    /// line and a column.
    fn locate_bytes(&self, t: &Text, message: &str) -> String {
        const AT: &str = " at byte ";
        let Some(k) = message.find(AT) else { return message.to_string() };
        let rest = &message[k + AT.len()..];
        let digits = rest.len() - rest.trim_start_matches(|c: char| c.is_ascii_digit()).len();
        let Ok(offset) = rest[..digits].parse::<usize>() else { return message.to_string() };
        let (line, col) = line_col(self.src, self.source_offset(t, offset));
        format!("{} at line {line}, column {col}{}", &message[..k], &rest[digits..])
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

    /// The dimension of `e` (`None`: not all units known), reporting terms of a sum or a
    /// function's argument whose units do not add up; `what` names `e` in the hint.
    fn check_consistent(&mut self, e: Id, t: &Text, what: &str) -> Option<Dim> {
        match self.dim_of(e) {
            Ok(d) => d,
            Err(m) => {
                let help = if m.message.starts_with("units do not add up") {
                    format!("in {what}: every term of a sum must have the same unit")
                } else {
                    format!(
                        "in {what}: a function's argument must be dimensionless, e.g. an angle in rad"
                    )
                };
                self.diags.push(Diagnostic::new(m.message, t.span()).help(help));
                None
            }
        }
    }

    /// Checks that `e` has dimension `want` (where all its units are known).
    fn expect_dim(&mut self, e: Id, want: Dim, t: &Text, what: &str) {
        // A bare number (`mass = "2"`) carries no unit, like a parameter without one: it
        // is not checked. Numbers inside products are dimensionless factors as usual.
        if self.sys.exprs.as_num(e).is_some() {
            return;
        }
        if let Some(d) = self.check_consistent(e, t, what)
            && d != want
        {
            let written = t.get_ref().trim();
            let help = format!("`{written}` is {d}: check the units of the names it uses");
            self.diags.push(
                Diagnostic::new(
                    format!("units do not add up: {what} is {d}, expected {want}"),
                    t.span(),
                )
                .help(help),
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
        // Every missing key is reported, then every expression read.
        let mut complete = true;
        if b.mass.is_none() && !self.misspelt_in("mass", &span) {
            self.diags
                .push(Diagnostic::new(format!("body `{name}` has no mass"), span.clone()).help(
                "add `mass = \"...\"`: every body needs a mass (an expression of the parameters)",
            ));
        }
        if b.position.is_none() && !self.misspelt_in("position", &span) {
            self.diags.push(
                Diagnostic::new(format!("body `{name}` has no position"), span.clone())
                    .help("add `position = [\"x\", \"y\"]`: the centre of mass as expressions of the coordinates"),
            );
        }
        if b.inertia.is_some() && b.angle.is_none() && !self.misspelt_in("angle", &span) {
            self.diags.push(
                Diagnostic::new(format!("body `{name}` has an inertia but no angle"), span.clone())
                    .help("add `angle = \"...\"`, or remove the inertia for a point mass"),
            );
            complete = false;
        }
        let mass = b.mass.as_ref().map(|t| (self.expr(t), t));
        let inertia = b.inertia.as_ref().map(|t| (self.expr(t), t));
        let angle = b.angle.as_ref().map(|t| (self.expr(t), t));
        let position = b
            .position
            .as_ref()
            .map(|p| (self.vector(p, &format!("the position of body `{name}`")), p));
        let (Some((Some(mass), mass_text)), Some((Some(position), position_text))) =
            (mass, position)
        else {
            return;
        };
        let (Some(inertia), Some(angle)) = (lift(inertia), lift(angle)) else { return };
        if !complete {
            return;
        }
        // Positions, angles, masses and inertias are functions of the configuration.
        let mut parts = vec![(mass, mass_text, "mass")];
        parts.extend(inertia.map(|(i, t)| (i, t, "inertia")));
        parts.extend(angle.map(|(a, t)| (a, t, "angle")));
        parts
            .extend(position.iter().zip(position_text.get_ref()).map(|(&p, t)| (p, t, "position")));
        let mut configuration = true;
        for (e, t, what) in parts {
            configuration &=
                self.expect_configuration(e, t, &format!("the {what} of body `{name}`"));
        }
        if !configuration {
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

    /// Reports a velocity or an input in `e`, which must depend on the coordinates (and
    /// parameters) only; whether it does.
    fn expect_configuration(&mut self, e: Id, t: &Text, what: &str) -> bool {
        let ex = &self.sys.exprs;
        let found = ex.free_symbols(e).into_iter().find_map(|s| match ex.symbol_kind(s) {
            SymbolKind::Derivative { order, .. } => Some(match order {
                1 => format!("the velocity `dot({})`", ex.symbol_name(s)),
                2 => format!("the acceleration `ddot({})`", ex.symbol_name(s)),
                n => format!("a time derivative (of order {n}) of `{}`", ex.symbol_name(s)),
            }),
            SymbolKind::Input => Some(format!("the input `{}`", ex.symbol_name(s))),
            _ => None,
        });
        let Some(found) = found else { return true };
        self.diags.push(
            Diagnostic::new(format!("{what} depends on {found}"), t.span()).help(
                "masses, inertias, positions and angles are functions of the coordinates and parameters; velocities come in through the kinetic energy and inputs through [[loads]]",
            ),
        );
        false
    }

    fn load(&mut self, l: &Spanned<RawLoad>, index: usize, bodies: &HashMap<String, Range<usize>>) {
        let (span, l) = (l.span(), l.get_ref());
        let kind = l.kind.get_ref().as_str();
        let Some(keys) = load_keys(kind) else {
            let mut d = Diagnostic::new(format!("unknown load type `{kind}`"), l.kind.span());
            d = d.help(match nearest(kind, LOAD_TYPES) {
                Some(n) => format!("did you mean `{n}`? load types are {}", LOAD_TYPES.join(", ")),
                None => format!("load types are {}", LOAD_TYPES.join(", ")),
            });
            self.diags.push(d);
            return;
        };
        let optional = optional_key(kind);
        let takes = {
            let required: Vec<String> =
                keys.iter().filter(|&&k| Some(k) != optional).map(|k| format!("`{k}`")).collect();
            let optional = optional.map_or_else(String::new, |k| format!(" and optionally `{k}`"));
            format!("a `{kind}` load takes {}{optional}", required.join(", "))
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
                let owners: Vec<String> = LOAD_TYPES
                    .iter()
                    .filter(|t| load_keys(t).is_some_and(|k| k.contains(key)))
                    .map(|t| format!("`{t}`"))
                    .collect();
                self.diags.push(
                    Diagnostic::new(format!("a `{kind}` load takes no key `{key}`"), s.clone())
                        .help(format!(
                            "{takes}; `{key}` is a key of a {} load",
                            owners.join(" or ")
                        )),
                );
                ok = false;
            }
        }
        for key in keys.iter().filter(|&&k| Some(k) != optional) {
            if !present.iter().any(|(k, s)| k == key && s.is_some()) {
                if !self.misspelt_in(key, &span) {
                    self.diags.push(
                        Diagnostic::new(format!("the `{kind}` load has no `{key}`"), span.clone())
                            .help(takes.clone()),
                    );
                }
                ok = false;
            }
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
                    .help("give the body an `angle` (and an `inertia`), or push it with a `force` load"),
                );
                return None;
            }
            Some(name.clone())
        };
        let load_kind = match kind {
            "force" => {
                let (f, p) =
                    (l.force.as_ref().expect("checked"), l.point.as_ref().expect("checked"));
                let on = l.on.as_ref().map(|t| body_ref(self, t, false));
                let (Some(force), Some(point)) =
                    (self.vector(f, "a force"), self.vector(p, "a point"))
                else {
                    return;
                };
                let on = match on {
                    Some(Some(b)) => Some(b),
                    Some(None) => return,
                    None => None,
                };
                for (e, t) in force.iter().zip(f.get_ref()) {
                    self.expect_dim(*e, Dim::FORCE, t, "the force");
                }
                for (e, t) in point.iter().zip(p.get_ref()) {
                    self.expect_dim(*e, Dim::LENGTH, t, "the point of application");
                }
                self.load_points.push((self.sys.loads.len(), p.span()));
                LoadKind::Force { force, point, on }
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
                let what = format!("the `{kind}` load");
                let (dc, de) =
                    (self.check_consistent(c, a, &what), self.check_consistent(e, b, &what));
                if let (Some(dc), Some(de)) = (dc, de)
                    && let Some(total) = de.pow(2).and_then(|e2| dc.mul(e2))
                    && total != want
                {
                    let what = if kind == "spring" {
                        "½ k e² is not an energy"
                    } else {
                        "½ c v² is not a power"
                    };
                    self.diags.push(
                        Diagnostic::new(
                            format!("units do not add up: {what} (it is {total}, expected {want})"),
                            span.clone(),
                        )
                        .help(format!(
                            "`{}` is {dc} and `{}` is {de}",
                            a.get_ref(),
                            b.get_ref()
                        )),
                    );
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
                    let names = self.sys.coordinates.iter().map(|c| c.name.as_str());
                    let list =
                        names.clone().map(|n| format!("`{n}`")).collect::<Vec<_>>().join(", ");
                    let hint = match nearest(&coordinate, names) {
                        Some(n) => format!("did you mean `{n}`? the coordinates are {list}"),
                        None => format!("the coordinates are {list}"),
                    };
                    self.diags.push(
                        Diagnostic::new(format!("no coordinate named `{coordinate}`"), ct.span())
                            .help(hint),
                    );
                    return;
                };
                let Some(value) = self.expr(vt) else { return };
                if let Some(want) = self.dims.get(&q).and_then(|&dq| Dim::ENERGY.div(dq)) {
                    self.expect_dim(
                        value,
                        want,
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

    /// A joint or contact name: an identifier (its reactions are named after it), new.
    fn constraint_name(&mut self, t: &Text, what: &str) -> Option<String> {
        let name = t.get_ref().clone();
        if !is_identifier(&name) {
            self.diags.push(
                Diagnostic::new(format!("`{name}` is not a valid {what} name"), t.span())
                    .help("names are letters, digits and underscores, starting with a letter; the default reaction names are made of it"),
            );
            return None;
        }
        if let Some(first) = self.constraint_names.get(&name) {
            let (line, col) = line_col(self.src, first.start);
            self.diags.push(
                Diagnostic::new(format!("duplicate joint or contact name `{name}`"), t.span())
                    .help(format!("`{name}` is first used at line {line}, column {col}")),
            );
            return None;
        }
        self.constraint_names.insert(name.clone(), t.span());
        Some(name)
    }

    /// The contact point or joint point: two expressions of the coordinates, in m.
    fn constraint_point(&mut self, p: &Spanned<Vec<Text>>, what: &str) -> Option<[Id; 2]> {
        let point = self.vector(p, &format!("the point of {what}"))?;
        let mut ok = true;
        for (e, t) in point.iter().zip(p.get_ref()) {
            ok &= self.expect_configuration(*e, t, &format!("the point of {what}"));
        }
        if !ok {
            return None;
        }
        for (e, t) in point.iter().zip(p.get_ref()) {
            self.expect_dim(*e, Dim::LENGTH, t, &format!("the point of {what}"));
        }
        Some(point)
    }

    /// The reaction components of a joint or contact: given (`reactions = [...]`, each a
    /// new name, optionally with a leading `-`) or the defaults `F_<name>_<axis>`.
    fn reaction_list(
        &mut self,
        given: Option<&Spanned<Vec<Text>>>,
        name_t: &Text,
        what: &str,
        axes: &[&str],
        meaning: &str,
    ) -> Option<Vec<ReactionComponent>> {
        let name = name_t.get_ref();
        let items: Vec<(ReactionComponent, Range<usize>, bool)> = match given {
            Some(r) => {
                if r.get_ref().len() != axes.len() {
                    self.diags.push(
                        Diagnostic::new(
                            format!(
                                "the reactions of {what} must be {} name{}, found {}",
                                axes.len(),
                                if axes.len() == 1 { "" } else { "s" },
                                r.get_ref().len()
                            ),
                            r.span(),
                        )
                        .help(format!("name {meaning}")),
                    );
                    return None;
                }
                r.get_ref()
                    .iter()
                    .map(|t| (ReactionComponent::parse(t.get_ref()), t.span(), true))
                    .collect()
            }
            None => axes
                .iter()
                .map(|a| {
                    let c = ReactionComponent { name: format!("F_{name}_{a}"), negated: false };
                    (c, name_t.span(), false)
                })
                .collect(),
        };
        let mut ok = true;
        for (c, span, written) in &items {
            let n = &c.name;
            let problem = if !is_identifier(n) {
                Some((
                    format!("`{n}` is not a valid reaction name"),
                    "a reaction is a name (letters, digits and underscores, starting with a letter), optionally with a leading `-` when the force component is minus it".to_string(),
                ))
            } else if RESERVED.contains(&n.as_str()) {
                Some((
                    format!("reaction `{n}` shadows the function `{n}`"),
                    format!("rename it; {} are reserved for functions", RESERVED.join(", ")),
                ))
            } else if let Some(first) = self.declared.get(n).or_else(|| self.reactions.get(n)) {
                let (line, col) = line_col(self.src, first.start);
                let help = format!("`{n}` is first declared at line {line}, column {col}");
                Some((format!("duplicate name `{n}`"), help))
            } else {
                None
            };
            if let Some((message, mut help)) = problem {
                if !written {
                    help = format!(
                        "{help}; the default reaction names of {what} are taken: give them with `reactions = [...]`"
                    );
                }
                self.diags.push(Diagnostic::new(message, span.clone()).help(help));
                ok = false;
                continue;
            }
            self.reactions.insert(n.clone(), span.clone());
        }
        ok.then(|| items.into_iter().map(|p| p.0).collect())
    }

    fn joint(&mut self, j: &Spanned<RawJoint>, bodies: &HashMap<String, Range<usize>>) {
        let (span, j) = (j.span(), j.get_ref());
        let kind = match j.kind.get_ref().as_str() {
            "revolute" => Some(JointKind::Revolute),
            other => {
                let help = match nearest(other, JOINT_TYPES) {
                    Some(n) => {
                        format!("did you mean `{n}`? joint types are {}", JOINT_TYPES.join(", "))
                    }
                    None => format!("joint types are {}", JOINT_TYPES.join(", ")),
                };
                self.diags.push(
                    Diagnostic::new(format!("unknown joint type `{other}`"), j.kind.span())
                        .help(help),
                );
                None
            }
        };
        let name = self.constraint_name(&j.name, "joint");
        let what = format!("joint `{}`", j.name.get_ref());
        if j.bodies.is_none() && !self.misspelt_in("bodies", &span) {
            self.diags.push(
                Diagnostic::new(format!("{what} has no `bodies`"), span.clone()).help(
                    "add `bodies = [\"first\", \"second\"]`: the two bodies it joins, or `\"ground\"` and a body for a pivot fixed in the world",
                ),
            );
        }
        if j.point.is_none() && !self.misspelt_in("point", &span) {
            self.diags.push(
                Diagnostic::new(format!("{what} has no `point`"), span.clone())
                    .help("add `point = [\"x\", \"y\"]`: where the joint is, as expressions of the coordinates"),
            );
        }
        let pair = j.bodies.as_ref().and_then(|b| self.joint_bodies(b, bodies, &what));
        let point = j.point.as_ref().and_then(|p| self.constraint_point(p, &what));
        let reactions = self.reaction_list(
            j.reactions.as_ref(),
            &j.name,
            &what,
            &["x", "y"],
            "the x and y components of the force the first body exerts on the second, e.g. `[\"F_x\", \"F_y\"]`",
        );
        let (Some(kind), Some(name), Some(pair), Some(point), Some(reactions)) =
            (kind, name, pair, point, reactions)
        else {
            return;
        };
        // A body whose own table has errors is not in the system: already reported.
        if pair.iter().flatten().any(|b| self.sys.body(b).is_err()) {
            return;
        }
        let joint = Joint {
            name,
            description: text(&j.description),
            kind,
            bodies: pair,
            point,
            reactions: [reactions[0].clone(), reactions[1].clone()],
        };
        match self.sys.add_joint(joint) {
            Ok(()) => self.joint_points.push(j.point.as_ref().expect("given").span()),
            Err(e) => self.error(e.to_string(), j.name.span()),
        }
    }

    /// The two bodies of a joint; `None` in the pair is the ground.
    fn joint_bodies(
        &mut self,
        b: &Spanned<Vec<Text>>,
        bodies: &HashMap<String, Range<usize>>,
        what: &str,
    ) -> Option<[Option<String>; 2]> {
        let items = b.get_ref();
        if items.len() != 2 {
            self.diags.push(
                Diagnostic::new(
                    format!("the bodies of {what} must be 2 names, found {}", items.len()),
                    b.span(),
                )
                .help("a joint joins two bodies, or `\"ground\"` and a body"),
            );
            return None;
        }
        let mut out: [Option<String>; 2] = [None, None];
        let mut ok = true;
        for (slot, t) in out.iter_mut().zip(items) {
            let name = t.get_ref();
            if name == "ground" {
                if bodies.contains_key(name) {
                    self.diags.push(
                        Diagnostic::new("`ground` is ambiguous here", t.span())
                            .help("in a joint `ground` is the fixed world, but the model also has a body named `ground`: rename the body"),
                    );
                    ok = false;
                }
                continue;
            }
            if !bodies.contains_key(name) {
                let names = bodies.keys().map(String::as_str).chain(["ground"]);
                let hint = nearest(name, names).map_or_else(
                    || {
                        format!(
                            "bodies are {}, and `ground` is the fixed world",
                            sorted_names(bodies)
                        )
                    },
                    |n| format!("did you mean `{n}`?"),
                );
                self.diags
                    .push(Diagnostic::new(format!("no body named `{name}`"), t.span()).help(hint));
                ok = false;
                continue;
            }
            *slot = Some(name.clone());
        }
        if ok && items[0].get_ref() == items[1].get_ref() {
            let name = items[0].get_ref();
            self.diags.push(
                Diagnostic::new(format!("{what} joins `{name}` to itself"), items[1].span())
                    .help("a joint is between two different bodies, or `\"ground\"` and a body"),
            );
            ok = false;
        }
        ok.then_some(out)
    }

    fn contact(&mut self, c: &Spanned<RawContact>, bodies: &HashMap<String, Range<usize>>) {
        let (span, c) = (c.span(), c.get_ref());
        let kind = match c.kind.get_ref().as_str() {
            "rolling" => Some(ContactKind::Rolling),
            "sliding" => Some(ContactKind::Sliding),
            other => {
                let help = match nearest(other, CONTACT_TYPES) {
                    Some(n) => format!(
                        "did you mean `{n}`? contact types are {}",
                        CONTACT_TYPES.join(", ")
                    ),
                    None => format!("contact types are {}", CONTACT_TYPES.join(", ")),
                };
                self.diags.push(
                    Diagnostic::new(format!("unknown contact type `{other}`"), c.kind.span())
                        .help(help),
                );
                None
            }
        };
        let name = self.constraint_name(&c.name, "contact");
        let what = format!("contact `{}`", c.name.get_ref());
        if c.body.is_none() && !self.misspelt_in("body", &span) {
            self.diags.push(
                Diagnostic::new(format!("{what} has no `body`"), span.clone())
                    .help("add `body = \"...\"`: the body that touches the ground"),
            );
        }
        if c.point.is_none() && !self.misspelt_in("point", &span) {
            self.diags.push(
                Diagnostic::new(format!("{what} has no `point`"), span.clone())
                    .help("add `point = [\"x\", \"y\"]`: where the body touches the ground, e.g. `[\"x\", \"-r\"]` under a wheel"),
            );
        }
        let body = c.body.as_ref().and_then(|t| {
            let name = t.get_ref();
            if bodies.contains_key(name) {
                return Some(name.clone());
            }
            let hint = nearest(name, bodies.keys().map(String::as_str)).map_or_else(
                || format!("bodies are {}", sorted_names(bodies)),
                |n| format!("did you mean `{n}`?"),
            );
            self.diags
                .push(Diagnostic::new(format!("no body named `{name}`"), t.span()).help(hint));
            None
        });
        let point = c.point.as_ref().and_then(|p| self.constraint_point(p, &what));
        let (axes, meaning): (&[&str], &str) = match kind {
            Some(ContactKind::Sliding) => {
                (&["n"], "the normal force of the ground on the body, e.g. `[\"F_N\"]`")
            }
            _ => (
                &["t", "n"],
                "the tangential (along x) and normal (along y) forces of the ground on the body, e.g. `[\"F_T\", \"F_N\"]`",
            ),
        };
        let reactions = match kind {
            Some(_) => self.reaction_list(c.reactions.as_ref(), &c.name, &what, axes, meaning),
            None => None,
        };
        let (Some(kind), Some(name), Some(body), Some(point), Some(reactions)) =
            (kind, name, body, point, reactions)
        else {
            return;
        };
        if self.sys.body(&body).is_err() {
            return; // its table has errors, already reported
        }
        let contact =
            Contact { name, description: text(&c.description), kind, body, point, reactions };
        match self.sys.add_contact(contact) {
            Ok(()) => self.contact_points.push(c.point.as_ref().expect("given").span()),
            Err(e) => self.error(e.to_string(), c.name.span()),
        }
    }

    /// The kinematic checks of joints, contacts and forces on bodies, as diagnostics at
    /// their points.
    fn check_constraints(&mut self) {
        if self.sys.joints.is_empty() && self.sys.contacts.is_empty() && self.load_points.is_empty()
        {
            return;
        }
        for (at, e) in eom_mech::check_constraints(&self.sys) {
            let span = match at {
                Constraint::Joint(i) => self.joint_points[i].clone(),
                Constraint::Contact(i) => self.contact_points[i].clone(),
                Constraint::Load(i) => match self.load_points.iter().find(|p| p.0 == i) {
                    Some(p) => p.1.clone(),
                    None => continue,
                },
            };
            let (message, help) = match e {
                MechError::JointInconsistent { joint, point_velocity, bodies, .. } => {
                    let names: Vec<&str> = bodies.iter().map(|b| b.0.as_str()).collect();
                    let speeds: Vec<String> =
                        bodies.iter().map(|(b, v)| format!("{b}'s material point there with [{v}]")).collect();
                    (
                        format!(
                            "joint `{joint}` contradicts the kinematics: its point does not move with {}",
                            names.join(" nor with ")
                        ),
                        format!(
                            "the point moves with velocity [{point_velocity}], {}; a joint's point is where both its bodies are, e.g. the rod's pivoted end on the wheel's axle",
                            speeds.join(", ")
                        ),
                    )
                }
                MechError::ContactSlips { contact, body, what, velocity } => (
                    format!("contact `{contact}` contradicts the kinematics: the material point of body `{body}` there moves with velocity [{velocity}]"),
                    format!(
                        "{what}; check the point (below a wheel's centre) and the rolling constraint, e.g. a definition `psi = -x/r` as the wheel's angle"
                    ),
                ),
                MechError::ContactLeavesGround { contact, height } => (
                    format!("contact `{contact}`: the contact point's height `{height}` changes with the motion"),
                    "the ground is flat: the contact point's y must be constant, e.g. `-r` under a wheel whose centre is at height 0".to_string(),
                ),
                MechError::ForceOffBody { load, body, point_velocity, body_velocity } => (
                    format!("force `{load}` acts on body `{body}` at a point that does not move with it"),
                    format!(
                        "the point moves with velocity [{point_velocity}], the body's material point there with [{body_velocity}]; give the point as a point of the body, e.g. its centre of mass"
                    ),
                ),
                other => (other.to_string(), String::new()),
            };
            let mut d = Diagnostic::new(message, span);
            if !help.is_empty() {
                d = d.help(help);
            }
            self.diags.push(d);
        }
    }

    /// A coordinate that no body's position or angle depends on.
    fn check_coordinates_move(&mut self, raw: &RawModel) {
        if raw.bodies.is_empty() || raw.bodies.len() != self.sys.bodies.len() {
            return; // no bodies, or a body had errors: the check would only add noise.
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

/// Where each character of a string value is in the file: pairs (byte offset in `value`,
/// byte offset in `src`) in order, ending with the end of `value` at the closing quote.
/// `None` unless reading the TOML string at `span` this way gives exactly `value`
/// (`crlf`: whether a line break `\r\n` in a multi-line string reads as `\n`).
fn string_map(
    src: &str,
    span: Range<usize>,
    value: &str,
    crlf: bool,
) -> Option<Vec<(usize, usize)>> {
    let raw = src.get(span.clone())?;
    let open = ["\"\"\"", "'''", "\"", "'"].into_iter().find(|q| raw.starts_with(q))?;
    let (basic, multiline) = (open.starts_with('"'), open.len() == 3);
    let end = span.end.checked_sub(open.len())?;
    let mut i = span.start + open.len();
    if multiline {
        if src.get(i..)?.starts_with("\r\n") {
            i += 2;
        } else if src.get(i..)?.starts_with('\n') {
            i += 1;
        }
    }
    let mut map = Vec::new();
    let mut out = String::new();
    while i < end {
        let rest = src.get(i..end)?;
        let c = rest.chars().next()?;
        let (ch, len) = if basic && c == '\\' {
            let after = &rest[1..];
            let spaces = after.trim_start_matches([' ', '\t']);
            if multiline && (spaces.starts_with('\n') || spaces.starts_with("\r\n")) {
                // A line-ending backslash: it and the whitespace after it are not in the value.
                i += rest.len() - after.trim_start_matches([' ', '\t', '\r', '\n']).len();
                continue;
            }
            let hex = |n: usize| -> Option<(char, usize)> {
                let code = u32::from_str_radix(after.get(1..1 + n)?, 16).ok()?;
                Some((char::from_u32(code)?, 2 + n))
            };
            match after.chars().next()? {
                'b' => ('\u{8}', 2),
                't' => ('\t', 2),
                'n' => ('\n', 2),
                'f' => ('\u{c}', 2),
                'r' => ('\r', 2),
                'e' => ('\u{1b}', 2),
                '"' => ('"', 2),
                '\\' => ('\\', 2),
                'x' => hex(2)?,
                'u' => hex(4)?,
                'U' => hex(8)?,
                _ => return None,
            }
        } else if multiline && crlf && rest.starts_with("\r\n") {
            ('\n', 2)
        } else {
            (c, c.len_utf8())
        };
        map.push((out.len(), i));
        out.push(ch);
        i += len;
    }
    map.push((out.len(), end));
    (out == value).then_some(map)
}

/// `Some(None)` for a key not given, `Some(Some(..))` for one read, `None` for one whose
/// expression has an error.
#[allow(clippy::option_option)]
fn lift(x: Option<(Option<Id>, &Text)>) -> Option<Option<(Id, &Text)>> {
    match x {
        None => Some(None),
        Some((Some(e), t)) => Some(Some((e, t))),
        Some((None, _)) => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A model whose first position is `x`, with line breaks `eol`.
    fn model(x: &str, eol: &str) -> String {
        let text = format!(
            "name = \"p\"\n[[parameters]]\nname = \"l\"\nvalue = 1\n[[coordinates]]\nname = \"phi\"\n\
             [[bodies]]\nname = \"bob\"\nmass = \"l\"\nposition = [{x}, \"l\"]\n"
        );
        text.replace('\n', eol)
    }

    /// The caret of the one diagnostic lands on the `$` in the file.
    #[track_caller]
    fn caret_on_dollar(x: &str) {
        for eol in ["\n", "\r\n"] {
            let source = model(x, eol);
            let err = load_str(&source, "f.toml").expect_err("`$` is not an expression");
            assert_eq!(err.diagnostics.len(), 1, "{err}");
            let d = &err.diagnostics[0];
            assert_eq!(d.message, "unexpected character `$`", "{err}");
            assert_eq!(
                d.span.start,
                source.find('$').expect("a `$`"),
                "{x:?} with {eol:?}:\n{err}"
            );
        }
    }

    #[test]
    fn carets_inside_strings() {
        caret_on_dollar(r#""l*sin(phi) $""#);
        caret_on_dollar(r#"'l*sin(phi) $'"#);
        caret_on_dollar(r#""l*\u0073in(phi) $""#);
        caret_on_dollar(r#""l*\U00000073in(\t phi) $""#);
        caret_on_dollar(r#""l*sin(phi)\t\u0020 $""#);
        caret_on_dollar("\"\"\"\nl*sin(phi)\n  + $\"\"\"");
        caret_on_dollar("'''\nl*sin(phi)\n  + $'''");
        caret_on_dollar("\"\"\"l*\\\n     sin(phi) \\  \n\n  + $\"\"\"");
        caret_on_dollar("\"\"\"l*\\u0073in(phi)\n\\t+ $\"\"\"");
    }

    #[test]
    fn places_named_by_line_and_column() {
        let source = model("\"\"\"\nl*sin(\nphi + 1\"\"\"", "\n");
        let err = load_str(&source, "f.toml").expect_err("unclosed");
        assert!(
            err.diagnostics[0].message.contains("opened at line 11, column 6"),
            "{}",
            err.diagnostics[0].message
        );
    }
}
