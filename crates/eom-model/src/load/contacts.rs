//! Contacts of bodies with the flat ground.

use std::collections::HashMap;
use std::ops::Range;

use eom_mech::{Contact, ContactKind};
use toml::Spanned;

use super::bodies::sorted_names;
use super::{Loader, text};
use crate::diag::Diagnostic;
use crate::names::nearest;
use crate::raw::RawContact;

/// The `type`s a contact may have.
pub(super) const CONTACT_TYPES: [&str; 2] = ["rolling", "sliding"];

impl Loader<'_> {
    pub(super) fn contact(
        &mut self,
        c: &Spanned<RawContact>,
        bodies: &HashMap<String, Range<usize>>,
    ) {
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
}
