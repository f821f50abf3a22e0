//! Velocity constraints: `[[wheels]]` that roll without slip on the ground plane,
//! `[[constraints]]` the model writes (`velocity = 0`, linear in the speeds, or
//! `configuration = 0`, of the coordinates), and the `dependent` speeds the model may
//! choose.

use eom_mech::{Axis3, VelocityConstraint, Wheel};
use eom_sym::{Symbol, SymbolKind};
use toml::Spanned;

use super::{Loader, text};
use crate::diag::Diagnostic;
use crate::raw::{RawConstraint, RawModel, RawWheel, Text};
use crate::units::Dim;

impl Loader<'_> {
    /// The model's wheels, velocity constraints and dependent speeds.
    pub(super) fn velocity_constraints(&mut self, raw: &RawModel) {
        for w in &raw.wheels {
            self.wheel(w);
        }
        for c in &raw.constraints {
            self.velocity_constraint(c);
        }
        if let Some(d) = &raw.dependent {
            self.dependent(d, raw);
        }
    }

    fn wheel(&mut self, w: &Spanned<RawWheel>) {
        let (span, w) = (w.span(), w.get_ref());
        if !self.spatial {
            self.diags.push(
                Diagnostic::new("a wheel rolls on the ground plane of a spatial model", span).help(
                    "this model is planar: a wheel rolling along a line is the holonomic \
                         constraint psi = -x/r, a [[definitions]] entry (models/wheel_rod.toml); \
                         or make the model spatial (gravity with three components)",
                ),
            );
            return;
        }
        let name = self.constraint_name(&w.name, "wheel");
        let body = w.body.get_ref();
        let frame = match self.sys.bodies.iter().find(|b| &b.name == body) {
            None => {
                let help = if self.body_names.contains(body) {
                    "that body has errors, reported above".to_string()
                } else {
                    format!("the bodies are {}", self.body_names.join(", "))
                };
                self.diags.push(
                    Diagnostic::new(format!("no body named `{body}`"), w.body.span()).help(help),
                );
                None
            }
            Some(b) if b.frame.is_none() => {
                self.diags.push(
                    Diagnostic::new(
                        format!("the wheel's body `{body}` is a point mass, which cannot roll"),
                        w.body.span(),
                    )
                    .help("give the body a `frame` fixed in it, with the axle as one of its axes"),
                );
                None
            }
            Some(b) => b.frame.clone(),
        };
        let axle = Axis3::parse(w.axle.get_ref());
        if axle.is_none() {
            self.diags.push(
                Diagnostic::new(
                    format!("`{}` is not an axis of the wheel's frame", w.axle.get_ref()),
                    w.axle.span(),
                )
                .help(format!(
                    "the axle is `x`, `y` or `z` of the body's frame{}",
                    frame.map_or(String::new(), |f| format!(" `{f}`"))
                )),
            );
        }
        let radius = self.wheel_radius(&w.radius);
        let (Some(name), Some(axle), Some(radius)) = (name, axle, radius) else { return };
        self.sys.wheels.push(Wheel {
            name,
            body: body.clone(),
            axle,
            radius,
            description: text(&w.description),
        });
    }

    /// A wheel's radius: an expression of the parameters, a length, positive at their
    /// values.
    fn wheel_radius(&mut self, t: &Text) -> Option<eom_sym::Id> {
        let e = self.expr(t)?;
        self.expect_dim(e, Dim::LENGTH, t, "the radius of a wheel");
        let ex = &self.sys.exprs;
        let free = ex.free_symbols(e);
        if let Some(s) = free.iter().find(|&&s| ex.symbol_kind(s) != SymbolKind::Parameter) {
            let n = ex.symbol_name(*s).to_string();
            self.diags.push(
                Diagnostic::new(format!("the radius of a wheel depends on `{n}`"), t.span())
                    .help("a wheel's radius is constant: an expression of the parameters"),
            );
            return None;
        }
        let value = self.sys.exprs.eval(e, &|s| self.sys.parameter_value(s));
        match value {
            Ok(v) if v > 0.0 && v.is_finite() => Some(e),
            Ok(v) => {
                self.diags.push(
                    Diagnostic::new(
                        format!("the radius of a wheel is {v} at the parameter values"),
                        t.span(),
                    )
                    .help("a wheel's radius is positive"),
                );
                None
            }
            Err(_) => Some(e),
        }
    }

    fn velocity_constraint(&mut self, c: &Spanned<RawConstraint>) {
        let (span, c) = (c.span(), c.get_ref());
        let velocity = match (&c.velocity, &c.configuration) {
            (Some(v), None) => v,
            (None, Some(f)) => return self.configuration_constraint(c, f),
            (Some(_), Some(f)) => {
                self.diags.push(
                    Diagnostic::new("a constraint is either `velocity` or `configuration`", f.span())
                        .help("write a velocity constraint and a configuration constraint as two [[constraints]] entries"),
                );
                return;
            }
            (None, None) => {
                if !self.misspelt_in("velocity", &span) && !self.misspelt_in("configuration", &span)
                {
                    self.diags.push(
                        Diagnostic::new(format!("constraint `{}` has no `velocity` or `configuration`", c.name.get_ref()), span)
                            .help("add `velocity = \"...\"` (linear in the speeds) or `configuration = \"...\"` (of the coordinates), the expression that is zero"),
                    );
                }
                return;
            }
        };
        let name = self.constraint_name(&c.name, "constraint");
        let Some(e) = self.expr(velocity) else { return };
        let speeds = self.speed_symbols();
        let ex = &self.sys.exprs;
        let mut problem = None;
        for s in ex.free_symbols(e) {
            match ex.symbol_kind(s) {
                SymbolKind::Input => {
                    problem = Some(format!("the input `{}`", ex.symbol_name(s)));
                }
                SymbolKind::Derivative { order, of } if order > 1 => {
                    problem = Some(format!("the acceleration `ddot({})`", ex.symbol_name(of)));
                }
                _ => {}
            }
        }
        if let Some(p) = problem {
            self.diags.push(
                Diagnostic::new(format!("a velocity constraint depends on {p}"), velocity.span())
                    .help("a velocity constraint is A(q) u = b(q): the speeds, each times an expression of the coordinates"),
            );
            return;
        }
        let all_speeds: Vec<Symbol> = self.all_rates().into_iter().chain(speeds.clone()).collect();
        if !all_speeds.iter().any(|&u| self.sys.exprs.contains(e, u)) {
            self.diags.push(
                Diagnostic::new("this velocity constraint holds no speed", velocity.span()).help(
                    "write it in the speeds (or the coordinates' rates, `dot(x)`); a \
                         constraint on the coordinates alone is a definition that removes one",
                ),
            );
            return;
        }
        let nonlinear = all_speeds.iter().find(|&&u| {
            let ex = &mut self.sys.exprs;
            let d = ex.diff(e, u);
            all_speeds.iter().any(|&w| {
                let dd = ex.diff(d, w);
                let dd = ex.canonical(dd);
                !ex.is_zero(dd)
            })
        });
        if let Some(&u) = nonlinear {
            let n = self.sys.exprs.symbol_name(u).to_string();
            self.diags.push(
                Diagnostic::new(
                    format!("this velocity constraint is not linear in `{}`", shown_speed(&self.sys.exprs, u, &n)),
                    velocity.span(),
                )
                .help("a velocity constraint is A(q) u = b(q): each speed times an expression of the coordinates"),
            );
            return;
        }
        let Some(name) = name else { return };
        self.sys.velocity_constraints.push(VelocityConstraint {
            name,
            description: text(&c.description),
            velocity: e,
        });
    }

    /// The check of the wheels and constraints as a derivation uses them (each wheel's
    /// contact, the rank, the dependent speeds), once the rest of the model is sound: a
    /// problem is a diagnostic at the wheel or constraint it concerns, else at `dependent`
    /// or the first of them.
    pub(super) fn check_velocity_constraints(&mut self, raw: &RawModel) {
        if !self.diags.is_empty() || !self.sys.has_constraints() {
            return;
        }
        let Err(e) = eom_mech::check_velocity_constraints(&self.sys) else { return };
        let first = raw
            .wheels
            .first()
            .map(|w| w.get_ref().name.span())
            .or_else(|| raw.constraints.first().map(|c| c.get_ref().name.span()))
            .unwrap_or(0..0);
        let (message, help, span) = match e {
            eom_mech::MechError::Constraint { what, hint, of } => {
                let span = match of {
                    Some(name) => self.constraint_names.get(&name).cloned().unwrap_or(first),
                    None => raw.dependent.as_ref().map_or(first, |d| d.span()),
                };
                (what, hint, span)
            }
            e => (e.to_string(), String::new(), first),
        };
        let mut d = Diagnostic::new(message, span);
        if !help.is_empty() {
            d = d.help(help);
        }
        self.diags.push(d);
    }

    /// A configuration constraint `f(q) = 0`: an expression of the coordinates and
    /// parameters that depends on some coordinate, its units consistent.
    fn configuration_constraint(&mut self, c: &RawConstraint, t: &Text) {
        let name = self.constraint_name(&c.name, "constraint");
        let Some(e) = self.expr(t) else { return };
        let ex = &self.sys.exprs;
        let found = ex.free_symbols(e).into_iter().find_map(|s| match ex.symbol_kind(s) {
            SymbolKind::Derivative { of, order } => Some(format!(
                "the {} `{}({})`",
                if order == 1 { "velocity" } else { "acceleration" },
                if order == 1 { "dot" } else { "ddot" },
                ex.symbol_name(of)
            )),
            SymbolKind::Speed => Some(format!("the speed `{}`", ex.symbol_name(s))),
            SymbolKind::Input => Some(format!("the input `{}`", ex.symbol_name(s))),
            _ => None,
        });
        if let Some(found) = found {
            self.diags.push(
                Diagnostic::new(format!("a configuration constraint depends on {found}"), t.span())
                    .help("a configuration constraint f(q) = 0 is of the coordinates and parameters; a constraint on the speeds is `velocity = \"...\"`"),
            );
            return;
        }
        let ex = &self.sys.exprs;
        let moves = self.sys.coordinates.iter().any(|q| ex.contains(e, q.symbol));
        if !moves {
            self.diags.push(
                Diagnostic::new("this configuration constraint holds no coordinate", t.span())
                    .help("a configuration constraint f(q) = 0 relates the coordinates, e.g. a loop that closes"),
            );
            return;
        }
        self.check_consistent(e, t, "a configuration constraint");
        let Some(name) = name else { return };
        self.sys.configuration_constraints.push(eom_mech::ConfigurationConstraint {
            name,
            description: text(&c.description),
            value: e,
        });
    }

    /// The declared speeds' symbols.
    fn speed_symbols(&self) -> Vec<Symbol> {
        self.sys.speeds.iter().map(|s| s.symbol).collect()
    }

    /// The coordinates' rates `q̇`.
    fn all_rates(&mut self) -> Vec<Symbol> {
        let coords: Vec<Symbol> = self.sys.coordinates.iter().map(|c| c.symbol).collect();
        coords.iter().filter_map(|&q| self.sys.exprs.derivative(q, 1)).collect()
    }

    /// `dependent = [...]`: the speeds the constraints are solved for, by name (a declared
    /// speed, or a coordinate for its rate).
    fn dependent(&mut self, d: &Spanned<Vec<Text>>, raw: &RawModel) {
        if raw.wheels.is_empty() && raw.constraints.is_empty() {
            self.diags.push(
                Diagnostic::new("`dependent` speeds without constraints", d.span())
                    .help("dependent speeds are solved from [[constraints]] or [[wheels]]"),
            );
            return;
        }
        let declared = !self.sys.speeds.is_empty();
        for t in d.get_ref() {
            let n = t.get_ref().trim();
            let symbol = if declared {
                self.sys.speeds.iter().find(|s| s.name == n).map(|s| s.symbol)
            } else {
                let q = self.sys.coordinates.iter().find(|c| c.name == n).map(|c| c.symbol);
                q.and_then(|q| self.sys.exprs.derivative(q, 1))
            };
            match symbol {
                Some(s) if self.sys.dependent_speeds.contains(&s) => {
                    self.error(format!("`{n}` is named twice"), t.span());
                }
                Some(s) => self.sys.dependent_speeds.push(s),
                None => {
                    let (what, names): (&str, Vec<String>) = if declared {
                        (
                            "the declared speeds",
                            self.sys.speeds.iter().map(|s| s.name.clone()).collect(),
                        )
                    } else {
                        (
                            "the coordinates (for their rates)",
                            self.sys.coordinates.iter().map(|c| c.name.clone()).collect(),
                        )
                    };
                    self.diags.push(
                        Diagnostic::new(format!("`{n}` is not a speed of the model"), t.span())
                            .help(format!(
                                "the dependent speeds are among {what}: {}",
                                names.join(", ")
                            )),
                    );
                }
            }
        }
    }
}

/// A speed as the file writes it: `dot(x)` for a coordinate's rate.
fn shown_speed(ex: &eom_sym::Exprs, u: Symbol, name: &str) -> String {
    match ex.symbol_kind(u) {
        SymbolKind::Derivative { of, order: 1 } => format!("dot({})", ex.symbol_name(of)),
        _ => name.to_string(),
    }
}
