//! Hand-written `Deserialize` for the spec types whose derived form gives useless errors:
//! [`Scalar`], [`Axis`] and [`Coordinate`] (untagged enums: "data did not match any variant")
//! and [`Joint`] (a flattened, internally tagged enum, which serde cannot combine with
//! `deny_unknown_fields`). Each says which shapes it accepts; serde_json adds line and column.

use std::fmt;

use serde::Deserialize;
use serde::de::{self, Deserializer, MapAccess, SeqAccess, Visitor};

use crate::types::{Axis, Coordinate, CoordinateSpec, Joint, JointKind, Scalar, zero3};

impl<'de> Deserialize<'de> for Scalar {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        deserializer.deserialize_any(ScalarVisitor)
    }
}

struct ScalarVisitor;

impl<'de> Visitor<'de> for ScalarVisitor {
    type Value = Scalar;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a number or a formula string such as \"0.5 * l\"")
    }

    fn visit_f64<E: de::Error>(self, v: f64) -> Result<Scalar, E> {
        Ok(Scalar::Number(v))
    }

    fn visit_i64<E: de::Error>(self, v: i64) -> Result<Scalar, E> {
        Ok(Scalar::Number(v as f64))
    }

    fn visit_u64<E: de::Error>(self, v: u64) -> Result<Scalar, E> {
        Ok(Scalar::Number(v as f64))
    }

    fn visit_str<E: de::Error>(self, v: &str) -> Result<Scalar, E> {
        Ok(Scalar::Formula(v.to_string()))
    }
}

impl<'de> Deserialize<'de> for Axis {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        deserializer.deserialize_any(AxisVisitor)
    }
}

struct AxisVisitor;

impl<'de> Visitor<'de> for AxisVisitor {
    type Value = Axis;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(
            "an axis: \"x\", \"y\", \"z\", \"-x\", \"-y\", \"-z\" or three numbers such as \
             [0.6, 0, 0.8]",
        )
    }

    fn visit_str<E: de::Error>(self, v: &str) -> Result<Axis, E> {
        Ok(Axis::Named(v.to_string()))
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Axis, A::Error> {
        let mut v = [0.0; 3];
        for (i, slot) in v.iter_mut().enumerate() {
            *slot = seq
                .next_element()?
                .ok_or_else(|| de::Error::invalid_length(i, &self))?;
        }
        if seq.next_element::<de::IgnoredAny>()?.is_some() {
            return Err(de::Error::invalid_length(4, &self));
        }
        Ok(Axis::Vector(v))
    }
}

impl<'de> Deserialize<'de> for Coordinate {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        deserializer.deserialize_any(CoordinateVisitor)
    }
}

struct CoordinateVisitor;

impl<'de> Visitor<'de> for CoordinateVisitor {
    type Value = Coordinate;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(
            "a coordinate: a name such as \"theta\" (free), or an object such as \
             {\"name\": \"theta\", \"initial\": 0.1}, {\"name\": \"psi\", \"prescribed\": \
             {\"position\": ..., \"rate\": ..., \"acceleration\": ...}} or \
             {\"name\": \"el\", \"locked\": \"EL0\"}",
        )
    }

    fn visit_str<E: de::Error>(self, v: &str) -> Result<Coordinate, E> {
        Ok(Coordinate::Free(v.to_string()))
    }

    fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<Coordinate, A::Error> {
        CoordinateSpec::deserialize(de::value::MapAccessDeserializer::new(map))
            .map(Coordinate::Detailed)
    }
}

/// A joint as written: every field of every kind, checked against `type` afterwards.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawJoint {
    #[serde(rename = "type", default)]
    kind: Option<JointType>,
    #[serde(default)]
    axis: Option<Axis>,
    #[serde(default)]
    axes: Option<Vec<Axis>>,
    #[serde(default)]
    coordinate: Option<Coordinate>,
    #[serde(default)]
    coordinates: Option<Vec<Coordinate>>,
    #[serde(default = "zero3")]
    offset: [crate::types::Scalar; 3],
}

#[derive(Deserialize, Clone, Copy)]
#[serde(rename_all = "snake_case")]
enum JointType {
    Revolute,
    Universal,
    Gimbal,
    Fixed,
}

impl<'de> Deserialize<'de> for Joint {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let raw = RawJoint::deserialize(deserializer)?;
        let kind = raw.kind().map_err(de::Error::custom)?;
        Ok(Joint {
            kind,
            offset: raw.offset,
        })
    }
}

impl RawJoint {
    /// The joint kind, when the fields present are the ones its `type` takes.
    fn kind(&self) -> Result<JointKind, String> {
        let Some(kind) = self.kind else {
            return Err(
                "a joint needs `type`: one of `revolute`, `universal`, `gimbal`, `fixed`".into(),
            );
        };
        let (name, count) = match kind {
            JointType::Revolute => ("revolute", 1),
            JointType::Universal => ("universal", 2),
            JointType::Gimbal => ("gimbal", 3),
            JointType::Fixed => ("fixed", 0),
        };
        let takes = match count {
            0 => "a fixed joint takes only `type` and `offset`".to_string(),
            1 => "a revolute joint takes one `axis` and one `coordinate`".to_string(),
            n => format!(
                "a {name} joint takes `axes` and `coordinates`, {n} of each, in rotation order"
            ),
        };
        let singles_present = self.axis.is_some() || self.coordinate.is_some();
        let lists_present = self.axes.is_some() || self.coordinates.is_some();
        let wrong_fields = match count {
            0 => singles_present || lists_present,
            1 => lists_present,
            _ => singles_present,
        };
        if wrong_fields {
            return Err(takes);
        }
        let wrong_count = || {
            format!(
                "{takes}; found {} axes and {} coordinates",
                self.axes.as_ref().map_or(0, Vec::len),
                self.coordinates.as_ref().map_or(0, Vec::len)
            )
        };
        match kind {
            JointType::Fixed => Ok(JointKind::Fixed),
            JointType::Revolute => match (&self.axis, &self.coordinate) {
                (Some(axis), Some(coordinate)) => Ok(JointKind::Revolute {
                    axis: axis.clone(),
                    coordinate: coordinate.clone(),
                }),
                _ => Err(format!("{takes}; `axis` or `coordinate` is missing")),
            },
            JointType::Universal => match (array(&self.axes), array(&self.coordinates)) {
                (Some(axes), Some(coordinates)) => Ok(JointKind::Universal { axes, coordinates }),
                _ => Err(wrong_count()),
            },
            JointType::Gimbal => match (array(&self.axes), array(&self.coordinates)) {
                (Some(axes), Some(coordinates)) => Ok(JointKind::Gimbal { axes, coordinates }),
                _ => Err(wrong_count()),
            },
        }
    }
}

/// The list as an array of exactly `N` entries.
fn array<T: Clone, const N: usize>(list: &Option<Vec<T>>) -> Option<[T; N]> {
    list.clone()?.try_into().ok()
}
