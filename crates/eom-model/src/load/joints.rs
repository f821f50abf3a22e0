//! Joints between two bodies, or a body and the ground.

use std::collections::HashMap;
use std::ops::Range;

use eom_mech::{Joint, JointKind};
use toml::Spanned;

use super::bodies::sorted_names;
use super::{Loader, text};
use crate::diag::Diagnostic;
use crate::names::nearest;
use crate::raw::{RawJoint, Text};

/// The `type`s a joint may have.
pub(super) const JOINT_TYPES: [&str; 1] = ["revolute"];

impl Loader<'_> {
    pub(super) fn joint(&mut self, j: &Spanned<RawJoint>, bodies: &HashMap<String, Range<usize>>) {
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
}
