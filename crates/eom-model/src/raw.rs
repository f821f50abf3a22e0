//! The file as written: serde structures with the span of every value, before validation.

use serde::Deserialize;
use toml::Spanned;

pub(crate) type Text = Spanned<String>;

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawModel {
    pub name: Text,
    pub title: Option<Text>,
    pub description: Option<Text>,
    pub gravity: Option<Spanned<Vec<Text>>>,
    #[serde(default)]
    pub parameters: Vec<Spanned<RawParameter>>,
    #[serde(default)]
    pub coordinates: Vec<Spanned<RawCoordinate>>,
    #[serde(default)]
    pub speeds: Vec<Spanned<RawQuantity>>,
    #[serde(default)]
    pub inputs: Vec<Spanned<RawQuantity>>,
    #[serde(default)]
    pub definitions: Vec<Spanned<RawDefinition>>,
    #[serde(default)]
    pub frames: Vec<Spanned<RawFrame>>,
    #[serde(default)]
    pub points: Vec<Spanned<RawPoint>>,
    #[serde(default)]
    pub bodies: Vec<Spanned<RawBody>>,
    #[serde(default)]
    pub loads: Vec<Spanned<RawLoad>>,
    #[serde(default)]
    pub joints: Vec<Spanned<RawJoint>>,
    #[serde(default)]
    pub contacts: Vec<Spanned<RawContact>>,
    #[serde(default)]
    pub wheels: Vec<Spanned<RawWheel>>,
    #[serde(default)]
    pub constraints: Vec<Spanned<RawConstraint>>,
    pub dependent: Option<Spanned<Vec<Text>>>,
    #[serde(default)]
    pub shapes: Vec<Spanned<RawShape>>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawParameter {
    pub name: Text,
    pub value: Spanned<f64>,
    pub unit: Option<Text>,
    pub description: Option<Text>,
}

/// A generalized coordinate; `rate` is its kinematic equation when the model declares its
/// speeds.
#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawCoordinate {
    pub name: Text,
    pub unit: Option<Text>,
    pub description: Option<Text>,
    pub rate: Option<Text>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawQuantity {
    pub name: Text,
    pub unit: Option<Text>,
    pub description: Option<Text>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawDefinition {
    pub name: Text,
    pub value: Text,
    pub unit: Option<Text>,
    pub description: Option<Text>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawBody {
    pub name: Text,
    pub mass: Option<Text>,
    pub inertia: Option<Text>,
    pub position: Option<Spanned<Vec<Text>>>,
    pub angle: Option<Text>,
    pub frame: Option<Text>,
    pub at: Option<Text>,
    pub moments: Option<Spanned<Vec<Text>>>,
    pub products: Option<Spanned<Vec<Text>>>,
    pub tensor: Option<Spanned<Vec<Spanned<Vec<Text>>>>>,
    pub description: Option<Text>,
}

/// A reference frame of a spatial model, oriented from its parent.
#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawFrame {
    pub name: Text,
    pub parent: Option<Text>,
    pub rotations: Option<Spanned<Vec<Spanned<Vec<Text>>>>>,
    pub matrix: Option<Spanned<Vec<Spanned<Vec<Text>>>>>,
    pub description: Option<Text>,
}

/// A named point of a spatial model: another point plus an offset in a frame.
#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawPoint {
    pub name: Text,
    pub from: Option<Text>,
    pub offset: Spanned<Vec<Text>>,
    pub frame: Option<Text>,
    /// For the reader of the file: points are lowered to positions, not kept.
    #[allow(dead_code)]
    pub description: Option<Text>,
}

/// Every key any load may have; which ones a load needs depends on its `type`.
#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawLoad {
    #[serde(rename = "type")]
    pub kind: Text,
    pub name: Option<Text>,
    pub description: Option<Text>,
    pub on: Option<Text>,
    pub reaction: Option<Text>,
    pub torque: Option<Spanned<Scalar3>>,
    pub radius: Option<Text>,
    pub force: Option<Spanned<Vec<Text>>>,
    pub point: Option<Spanned<Vec<Text>>>,
    pub stiffness: Option<Text>,
    pub extension: Option<Text>,
    pub coefficient: Option<Text>,
    pub rate: Option<Text>,
    pub coordinate: Option<Text>,
    pub value: Option<Text>,
    pub frame: Option<Text>,
    pub axis: Option<Text>,
    pub at: Option<Text>,
}

/// A joint between two bodies (or a body and the ground).
#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawJoint {
    #[serde(rename = "type")]
    pub kind: Text,
    pub name: Text,
    pub description: Option<Text>,
    pub bodies: Option<Spanned<Vec<Text>>>,
    pub point: Option<Spanned<Vec<Text>>>,
    pub reactions: Option<Spanned<Vec<Text>>>,
    /// Spatial joints: the point by name, the frame of the components, the axis.
    pub at: Option<Text>,
    pub frame: Option<Text>,
    pub axis: Option<Text>,
}

/// A wheel that rolls without slip on the ground plane.
#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawWheel {
    pub name: Text,
    pub body: Text,
    pub axle: Text,
    pub radius: Text,
    pub description: Option<Text>,
}

/// A velocity constraint, `velocity = 0`, or a configuration constraint,
/// `configuration = 0`.
#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawConstraint {
    pub name: Text,
    pub velocity: Option<Text>,
    pub configuration: Option<Text>,
    pub description: Option<Text>,
}

/// A body's contact with the ground.
#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawContact {
    #[serde(rename = "type")]
    pub kind: Text,
    pub name: Text,
    pub description: Option<Text>,
    pub body: Option<Text>,
    pub point: Option<Spanned<Vec<Text>>>,
    pub reactions: Option<Spanned<Vec<Text>>>,
}

/// A shape the animation draws: every key any kind of shape may have; which ones a shape
/// needs depends on its `type`.
#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawShape {
    #[serde(rename = "type")]
    pub kind: Text,
    pub body: Option<Text>,
    pub from: Option<Spanned<Vec<Text>>>,
    pub to: Option<Spanned<Vec<Text>>>,
    pub centre: Option<Spanned<Vec<Text>>>,
    pub radius: Option<Text>,
    pub size: Option<Spanned<Vec<Text>>>,
    pub angle: Option<Text>,
    pub at: Option<Spanned<Vec<Text>>>,
}

/// A value that is one expression or a vector of them (a torque: about an axis, or a
/// 3-vector in space), each element with its span.
#[derive(Debug)]
pub(crate) enum Scalar3 {
    /// One expression (its span is the value's).
    One(String),
    /// A vector of expressions.
    Many(Vec<Text>),
}

impl<'de> Deserialize<'de> for Scalar3 {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Scalar3, D::Error> {
        struct Visitor;
        impl<'de> serde::de::Visitor<'de> for Visitor {
            type Value = Scalar3;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("an expression string, or an array of them")
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<Scalar3, E> {
                Ok(Scalar3::One(v.to_string()))
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(
                self,
                mut a: A,
            ) -> Result<Scalar3, A::Error> {
                let mut items = Vec::new();
                while let Some(t) = a.next_element::<Text>()? {
                    items.push(t);
                }
                Ok(Scalar3::Many(items))
            }
        }
        d.deserialize_any(Visitor)
    }
}
