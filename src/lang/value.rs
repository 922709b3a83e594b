//! Values of the expression language and their units. Lengths are metres and times seconds
//! internally; a number without a unit is a plain scalar and does not mix with lengths in sums.

use super::ast::Quantity;
use glam::Vec3;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Dim {
    Scalar,
    Length,
    Time,
    Angle,
}

impl Dim {
    pub fn noun(self) -> &'static str {
        match self {
            Dim::Scalar => "a plain number",
            Dim::Length => "a length",
            Dim::Time => "a duration",
            Dim::Angle => "an angle",
        }
    }

    pub fn units(self) -> &'static str {
        match self {
            Dim::Scalar => "no unit",
            Dim::Length => "m, cm or mm",
            Dim::Time => "s or ms",
            Dim::Angle => "deg",
        }
    }
}

#[derive(Clone, Debug)]
pub enum Value {
    Num(f64, Dim),
    /// A world-space point or direction (metres, Y up).
    Vec(Vec3),
    /// A scene object, by index.
    Obj(usize),
    Str(String),
    Bool(bool),
    /// The `body` namespace of measurements.
    Body,
}

impl Value {
    pub fn kind(&self) -> &'static str {
        match self {
            Value::Num(_, d) => d.noun(),
            Value::Vec(_) => "a point",
            Value::Obj(_) => "an object",
            Value::Str(_) => "a string",
            Value::Bool(_) => "a condition",
            Value::Body => "the body",
        }
    }
}

/// A quantity literal in SI units. `Err` carries the unknown unit.
pub fn quantity_value(q: &Quantity) -> Result<(f64, Dim), String> {
    let (scale, dim) = match q.unit.as_deref() {
        None => (1.0, Dim::Scalar),
        Some("m") => (1.0, Dim::Length),
        Some("cm") => (0.01, Dim::Length),
        Some("mm") => (0.001, Dim::Length),
        Some("s") => (1.0, Dim::Time),
        Some("ms") => (0.001, Dim::Time),
        Some("deg") => (1.0, Dim::Angle),
        Some(other) => return Err(other.to_string()),
    };
    Ok((q.value * scale, dim))
}
