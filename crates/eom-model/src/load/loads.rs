//! Loads: forces, torques, couples, springs, dampers and generalized forces.

use std::collections::HashMap;
use std::ops::Range;

use eom_mech::{Load, LoadKind};
use toml::Spanned;

use super::bodies::sorted_names;
use super::{Loader, text};
use crate::diag::Diagnostic;
use crate::names::nearest;
use crate::raw::{RawLoad, Text};
use crate::units::Dim;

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

/// The `type`s a load may have.
pub(super) const LOAD_TYPES: [&str; 6] =
    ["force", "torque", "couple", "spring", "damper", "generalized"];

impl Loader<'_> {
    pub(super) fn load(
        &mut self,
        l: &Spanned<RawLoad>,
        index: usize,
        bodies: &HashMap<String, Range<usize>>,
    ) {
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
}
