//! Shapes: how the model is drawn in its animation, where it does not leave it to the
//! default shapes of its bodies. A kind of shape is one entry of [`ShapeType`] and the
//! function that builds it.

use eom_mech::{Part, Shape};
use eom_sym::{Id, SymbolKind};
use toml::Spanned;

use super::Loader;
use super::kinds::{Kind, keys, kinds};
use crate::diag::Diagnostic;
use crate::raw::{RawShape, Text};
use crate::units::Dim;

keys![
    ShapeKey,
    RawShape,
    From(from),
    To(to),
    Centre(centre),
    Radius(radius),
    Size(size),
    Angle(angle),
    At(at),
];

/// One kind of shape: its `type`, its keys and what builds it.
struct ShapeEntry {
    kind: ShapeType,
    name: &'static str,
    required: &'static [ShapeKey],
    optional: &'static [ShapeKey],
    /// Builds the shape of a table whose keys are checked: every key its kind requires is
    /// given, and no other but the optional ones. `None` when there are errors (reported).
    build: fn(&mut Loader<'_>, &RawShape) -> Option<Shape>,
}

kinds![
    ShapeType,
    ShapeKey,
    "shape",
    ShapeEntry,
    ShapeEntry {
        kind: ShapeType::Rod,
        name: "rod",
        required: &[ShapeKey::From, ShapeKey::To],
        optional: &[],
        build: rod
    },
    ShapeEntry {
        kind: ShapeType::Disc,
        name: "disc",
        required: &[ShapeKey::Centre, ShapeKey::Radius],
        optional: &[ShapeKey::Angle],
        build: disc
    },
    ShapeEntry {
        kind: ShapeType::Box,
        name: "box",
        required: &[ShapeKey::Centre, ShapeKey::Size],
        optional: &[ShapeKey::Angle],
        build: rectangle
    },
    ShapeEntry {
        kind: ShapeType::Point,
        name: "point",
        required: &[ShapeKey::At],
        optional: &[],
        build: point
    },
];

impl Loader<'_> {
    pub(super) fn shape(&mut self, table: &Spanned<RawShape>) {
        let s = table.get_ref();
        // The body is checked whatever else is wrong with the table.
        let body = s.body.as_ref().map(|t| self.body_named(t));
        let Some(kind) = self.kind::<ShapeType>(&s.kind) else { return };
        if !self.check_keys(Some(kind), table, &format!("the `{}` shape", kind.name())) {
            return;
        }
        let Some(shape) = (kind.entry().build)(self, s) else { return };
        let body = match body {
            Some(Some(b)) => Some(b),
            Some(None) => return, // reported
            None => None,
        };
        if body.as_ref().is_some_and(|b| self.sys.body(b).is_err()) {
            return; // its table has errors, already reported
        }
        if let Err(e) = self.sys.add_shape(Part { body, shape }) {
            let span = s.body.as_ref().map_or_else(|| table.span(), Text::span);
            self.error(e.to_string(), span);
        }
    }

    /// A point of a shape: two expressions, lengths.
    fn shape_point(&mut self, v: &Spanned<Vec<Text>>, what: &str) -> Option<[Id; 2]> {
        let p = self.vector(v, what)?;
        let mut ok = true;
        for (&e, t) in p.iter().zip(v.get_ref()) {
            ok &= self.drawable(e, t, what);
        }
        if !ok {
            return None;
        }
        for (&e, t) in p.iter().zip(v.get_ref()) {
            self.expect_dim(e, Dim::LENGTH, t, what);
        }
        Some(p)
    }

    /// One expression of a shape, of the dimension `want`.
    fn shape_expr(&mut self, t: &Text, want: Dim, what: &str) -> Option<Id> {
        let e = self.expr(t)?;
        if !self.drawable(e, t, what) {
            return None;
        }
        self.expect_dim(e, want, t, what);
        Some(e)
    }

    /// Reports an acceleration in `e`, which is evaluated at each frame of an animation from
    /// the coordinates, their velocities, the parameters and the inputs; whether it has none.
    fn drawable(&mut self, e: Id, t: &Text, what: &str) -> bool {
        let ex = &self.sys.exprs;
        let found = ex.free_symbols(e).into_iter().find_map(|s| match ex.symbol_kind(s) {
            SymbolKind::Derivative { order: 2, .. } => {
                Some(format!("the acceleration `ddot({})`", ex.symbol_name(s)))
            }
            SymbolKind::Derivative { order, .. } if order > 2 => {
                Some(format!("a time derivative (of order {order}) of `{}`", ex.symbol_name(s)))
            }
            _ => None,
        });
        let Some(found) = found else { return true };
        self.diags.push(Diagnostic::new(format!("{what} depends on {found}"), t.span()).help(
            "a shape is drawn at each instant from the coordinates, their velocities, the \
             parameters and the inputs; accelerations are not known there",
        ));
        false
    }
}

/// A required key's value: the keys are checked before a shape is built.
fn given<T>(value: &Option<T>) -> &T {
    value.as_ref().expect("a required key, checked before the shape is built")
}

/// The optional angle of a disc or a box: `Some(None)` when it has errors (reported).
fn angle(me: &mut Loader<'_>, s: &RawShape, what: &str) -> Option<Option<Id>> {
    match &s.angle {
        Some(t) => me.shape_expr(t, Dim::ONE, what).map(Some),
        None => Some(None),
    }
}

/// A straight rod between two points.
fn rod(me: &mut Loader<'_>, s: &RawShape) -> Option<Shape> {
    let from = me.shape_point(given(&s.from), "one end (`from`) of the `rod` shape");
    let to = me.shape_point(given(&s.to), "the other end (`to`) of the `rod` shape");
    Some(Shape::Rod { from: from?, to: to? })
}

/// A disc of a radius about its centre; with an angle, a spoke that turns with it.
fn disc(me: &mut Loader<'_>, s: &RawShape) -> Option<Shape> {
    let centre = me.shape_point(given(&s.centre), "the centre of the `disc` shape");
    let radius = me.shape_expr(given(&s.radius), Dim::LENGTH, "the radius of the `disc` shape");
    let angle = angle(me, s, "the angle of the `disc` shape");
    Some(Shape::Disc { centre: centre?, radius: radius?, angle: angle? })
}

/// A rectangle of a width and a height about its centre, turned by its angle.
fn rectangle(me: &mut Loader<'_>, s: &RawShape) -> Option<Shape> {
    let centre = me.shape_point(given(&s.centre), "the centre of the `box` shape");
    let size_t = given(&s.size);
    let size = if size_t.get_ref().len() == 2 {
        let what = "the size of the `box` shape";
        let [w, h] = [0, 1].map(|k| me.shape_expr(&size_t.get_ref()[k], Dim::LENGTH, what));
        w.zip(h).map(|(w, h)| [w, h])
    } else {
        let found = size_t.get_ref().len();
        me.diags.push(
            Diagnostic::new(
                format!(
                    "the size of the `box` shape must be 2 expressions [width, height], found \
                     {found}"
                ),
                size_t.span(),
            )
            .help("give the width (along the box's angle) and the height"),
        );
        None
    };
    let angle = angle(me, s, "the angle of the `box` shape");
    Some(Shape::Box { centre: centre?, size: size?, angle: angle? })
}

/// A dot at a point.
fn point(me: &mut Loader<'_>, s: &RawShape) -> Option<Shape> {
    let at = me.shape_point(given(&s.at), "the point (`at`) of the `point` shape")?;
    Some(Shape::Point { at })
}

#[cfg(test)]
mod tests {
    use eom_mech::Shape;

    use crate::load::load_str;

    const MODEL: &str = r#"
name = "cart"
[[parameters]]
name = "m"
value = 1.0
unit = "kg"
[[parameters]]
name = "w"
value = 0.4
unit = "m"
[[parameters]]
name = "tau"
value = 0.1
unit = "s"
[[coordinates]]
name = "x"
unit = "m"
[[inputs]]
name = "F"
unit = "N"
[[definitions]]
name = "psi"
value = "-x/w"
[[bodies]]
name = "cart"
mass = "m"
position = ["x", "0"]
"#;

    /// The shapes of `MODEL` followed by `shapes`, as text.
    fn shapes(shapes: &str) -> Vec<String> {
        let sys = load_str(&format!("{MODEL}{shapes}"), "f.toml").unwrap_or_else(|e| panic!("{e}"));
        let ex = &sys.exprs;
        let p = |p: [eom_sym::Id; 2]| format!("[{}, {}]", ex.to_text(p[0]), ex.to_text(p[1]));
        let a = |a: Option<eom_sym::Id>| a.map_or("-".to_string(), |a| ex.to_text(a));
        sys.shapes
            .iter()
            .map(|part| {
                let body = part.body.as_deref().unwrap_or("-");
                match part.shape {
                    Shape::Rod { from, to } => format!("{body}: rod {} {}", p(from), p(to)),
                    Shape::Disc { centre, radius, angle } => {
                        format!("{body}: disc {} {} {}", p(centre), ex.to_text(radius), a(angle))
                    }
                    Shape::Box { centre, size, angle } => {
                        format!("{body}: box {} {} {}", p(centre), p(size), a(angle))
                    }
                    Shape::Point { at } => format!("{body}: point {}", p(at)),
                }
            })
            .collect()
    }

    /// Every kind, with the definitions, inputs and velocities of the model; a shape without
    /// a body is drawn besides the bodies.
    #[test]
    fn every_kind_in_the_models_symbols() {
        let got = shapes(
            r#"
[[shapes]]
type = "box"
body = "cart"
centre = ["x", "0"]
size = ["w", "w/2"]

[[shapes]]
type = "disc"
body = "cart"
centre = ["x", "-w/2"]
radius = "w/4"
angle = "psi"

[[shapes]]
type = "rod"
from = ["x", "0"]
to = ["x + tau^2*F/m", "w"]

[[shapes]]
type = "point"
at = ["x + tau*dot(x)", "0"]
"#,
        );
        assert_eq!(
            got,
            [
                "cart: box [x, 0] [w, w/2] -",
                "cart: disc [x, -w/2] w/4 -x/w",
                "-: rod [x, 0] [F*tau^2/m + x, w]",
                "-: point [tau*dot(x) + x, 0]",
            ]
        );
    }

    /// A shape of a body whose own table has an error adds no diagnostic of its own; a
    /// shape naming no body of the file does.
    #[test]
    fn a_broken_body_is_reported_once() {
        let source = format!(
            "{}{}",
            MODEL.replace(r#"mass = "m""#, r#"mass = "M""#),
            "[[shapes]]\ntype = \"point\"\nbody = \"cart\"\nat = [\"x\", \"0\"]\n\n\
             [[shapes]]\ntype = \"point\"\nbody = \"carts\"\nat = [\"x\", \"0\"]\n"
        );
        let err = load_str(&source, "f.toml").expect_err("two errors");
        let messages: Vec<&str> = err.diagnostics.iter().map(|d| d.message.as_str()).collect();
        assert_eq!(messages, ["unknown symbol `M`", "no body named `carts`"], "{err}");
    }

    /// Written back as a model file, the shapes load again as they were.
    #[test]
    fn shapes_are_written_back() {
        let source = format!(
            "{MODEL}{}",
            r#"
[[shapes]]
type = "box"
body = "cart"
centre = ["x", "0"]
size = ["w", "w/2"]
angle = "psi"

[[shapes]]
type = "disc"
centre = ["x", "-w/2"]
radius = "w/4"

[[shapes]]
type = "rod"
body = "cart"
from = ["x", "0"]
to = ["x", "w"]

[[shapes]]
type = "point"
at = ["x", "w"]
"#
        );
        let sys = load_str(&source, "f.toml").unwrap();
        let text = crate::to_toml(&sys, "");
        assert!(text.contains("\n[[shapes]]\ntype = \"box\"\nbody = \"cart\"\ncentre = [\"x\", \"0\"]\nsize = [\"w\", \"w/2\"]\nangle = \"psi\"\n"), "{text}");
        let again = load_str(&text, "again.toml").unwrap_or_else(|e| panic!("{e}\n{text}"));
        assert_eq!(crate::to_toml(&again, ""), text);
        assert_eq!(again.shapes.len(), 4);
    }
}
