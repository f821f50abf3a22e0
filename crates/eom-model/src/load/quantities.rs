//! Parameters, coordinates, inputs, definitions and gravity: names, units and dimensions.

use eom_mech::{MechError, System};
use eom_sym::Id;
use toml::Spanned;

use super::{Loader, text};
use crate::diag::{Diagnostic, line_col};
use crate::names::{RESERVED, is_identifier};
use crate::raw::{RawDefinition, RawModel, RawParameter, Text};
use crate::units::{Dim, UnitError, unit};

/// What a name of the expressions is declared as.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Declared {
    Parameter,
    Coordinate,
    Speed,
    Input,
    Definition,
}

impl Declared {
    fn noun(self) -> &'static str {
        match self {
            Declared::Parameter => "parameter",
            Declared::Coordinate => "coordinate",
            Declared::Speed => "speed",
            Declared::Input => "input",
            Declared::Definition => "definition",
        }
    }
}

/// [`System::add_coordinate`] or [`System::add_input`].
type AddQuantity = fn(&mut System, &str, &str, &str) -> Result<Id, MechError>;

impl Loader<'_> {
    /// The `[[parameters]]`: names, values and units.
    pub(super) fn parameters(&mut self, parameters: &[Spanned<RawParameter>]) {
        for p in parameters {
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
            if let Some(name) = self.declare_name(&p.name, Declared::Parameter) {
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
    }

    /// The `[[coordinates]]` and `[[inputs]]`: names and units.
    pub(super) fn coordinates_and_inputs(&mut self, raw: &RawModel) {
        for c in &raw.coordinates {
            let c = c.get_ref();
            let q = (&c.name, c.unit.as_ref(), &c.description);
            self.quantity(q, Declared::Coordinate, System::add_coordinate);
        }
        for s in &raw.speeds {
            let s = s.get_ref();
            // `phi_dot` names the rate of `phi` on the command line and in the CSV (declared
            // all the same, so that its uses are not reported again).
            if s.name.get_ref().ends_with("_dot") || s.name.get_ref().ends_with("_ddot") {
                self.diags.push(
                    Diagnostic::new(
                        format!("a speed may not be named `{}`", s.name.get_ref()),
                        s.name.span(),
                    )
                    .help("`<coordinate>_dot` names a coordinate's rate (in `--initial`, `--at`, `--column` and the CSV): choose another name, e.g. `w_1`"),
                );
            }
            self.quantity(
                (&s.name, s.unit.as_ref(), &s.description),
                Declared::Speed,
                System::add_speed,
            );
        }
        for i in &raw.inputs {
            let i = i.get_ref();
            self.quantity(
                (&i.name, i.unit.as_ref(), &i.description),
                Declared::Input,
                System::add_input,
            );
        }
    }

    /// A coordinate, speed or input (its name, unit and description), declared as
    /// `declared` and added by `add`.
    fn quantity(
        &mut self,
        (name_t, unit_t, description): (&Text, Option<&Text>, &Option<Text>),
        declared: Declared,
        add: AddQuantity,
    ) {
        let Some(name) = self.declare_name(name_t, declared) else { return };
        let unit = self.unit(unit_t);
        let u = unit.as_ref().map_or("", |u| u.0.as_str());
        match add(&mut self.sys, &name, u, &text(description)) {
            Ok(id) => self.record_dim(id, unit),
            Err(e) => self.error(e.to_string(), name_t.span()),
        }
    }

    /// With declared `[[speeds]]`, each coordinate's `rate`: its kinematic equation
    /// `q̇ = rate`, in terms of the coordinates and speeds, in the coordinate's unit per
    /// second; without, no `rate`.
    pub(super) fn kinematics(&mut self, raw: &RawModel) {
        let declared = !raw.speeds.is_empty();
        let mut rates = Vec::new();
        let mut ok = true;
        for c in &raw.coordinates {
            let c = c.get_ref();
            match (&c.rate, declared) {
                (Some(t), false) => {
                    self.diags.push(
                        Diagnostic::new("a coordinate's `rate` needs declared [[speeds]]", t.span())
                            .help("without [[speeds]] the speeds are the coordinates' rates: remove `rate`, or declare the speeds it is written in"),
                    );
                    ok = false;
                }
                (None, true) => {
                    self.diags.push(
                        Diagnostic::new(format!("coordinate `{}` has no `rate`", c.name.get_ref()), c.name.span())
                            .help("the model declares [[speeds]]: give each coordinate's rate in terms of them, e.g. `rate = \"w_1*cos(phi)\"`"),
                    );
                    ok = false;
                }
                (Some(t), true) => {
                    let Some(e) = self.expr(t) else {
                        ok = false;
                        continue;
                    };
                    let what = format!("the rate of coordinate `{}`", c.name.get_ref());
                    let q = self.sys.exprs.lookup(c.name.get_ref());
                    match q.and_then(|q| self.dims.get(&q).copied()) {
                        Some(d) => {
                            if let Some(want) = d.div(Dim([0, 0, 1])) {
                                self.expect_dim(e, want, t, &what);
                            }
                        }
                        None => {
                            self.check_consistent(e, t, &what);
                        }
                    }
                    rates.push((e, t.span()));
                }
                (None, false) => {}
            }
        }
        if !declared || !ok || rates.len() != self.sys.coordinates.len() {
            return;
        }
        let spans: Vec<_> = rates.iter().map(|r| r.1.clone()).collect();
        if let Err(e) = self.sys.set_kinematics(rates.into_iter().map(|r| r.0).collect()) {
            let span = match &e {
                MechError::Kinematics { coordinate: Some(i), .. } => spans[*i].clone(),
                _ => raw.speeds[0].get_ref().name.span(),
            };
            self.error(e.to_string(), span);
        }
    }

    /// The `[[definitions]]`, each in terms of the names above it.
    pub(super) fn definitions(&mut self, definitions: &[Spanned<RawDefinition>]) {
        for d in definitions {
            let d = d.get_ref();
            self.current = Some(d.name.get_ref().clone());
            let value = self.expr(&d.value);
            self.current = None;
            let declared = self.declare_name(&d.name, Declared::Definition);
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
    }

    /// The gravitational acceleration, zero if not given.
    pub(super) fn gravity(&mut self, gravity: Option<&Spanned<Vec<Text>>>) {
        let zero = self.sys.exprs.zero();
        let gravity = match gravity {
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
    }

    /// Validates and records a new name; `None` if it is unusable.
    fn declare_name(&mut self, t: &Text, declared: Declared) -> Option<String> {
        let what = declared.noun();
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

    /// A unit as written and its dimension; `None` if not given or not a unit (reported).
    fn unit(&mut self, t: Option<&Text>) -> Option<(String, Dim)> {
        let t = t?;
        match unit(t.get_ref()) {
            Ok(d) => Some((t.get_ref().clone(), d)),
            Err(e) => {
                let written = t.get_ref().trim();
                let (message, hint) = match e {
                    UnitError::Unknown { name, hint } if name == written => {
                        (format!("unknown unit `{name}`"), hint)
                    }
                    UnitError::Unknown { name, hint } => {
                        (format!("invalid unit `{written}`: unknown unit `{name}`"), hint)
                    }
                    other => (format!("invalid unit `{written}`: {other}"), None),
                };
                let help = hint.map_or_else(
                    || {
                        "a unit multiplies kg, m, s, N, J, W, Hz, Pa, rad or 1, with integer \
                         powers, and divides with `/`: e.g. `kg m^2`, `m/s^2`, `N m`"
                            .to_string()
                    },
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
}
