//! Units and dimensions. The thesis computes in millimetres, newtons,
//! seconds and radians (N/mm for stiffness); every quantity in a script is
//! converted to those base units by [`Unit::to_base`].

use std::fmt;

/// What a quantity measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dimension {
    Length,
    Force,
    Stiffness,
    Angle,
    Time,
    Velocity,
}

impl fmt::Display for Dimension {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Dimension::Length => "a length",
            Dimension::Force => "a force",
            Dimension::Stiffness => "a stiffness",
            Dimension::Angle => "an angle",
            Dimension::Time => "a time",
            Dimension::Velocity => "a velocity",
        })
    }
}

/// A unit the language knows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Unit {
    Millimetre,
    Metre,
    Newton,
    NewtonPerMillimetre,
    NewtonPerMetre,
    Degree,
    Radian,
    Second,
    MillimetrePerSecond,
    MetrePerSecond,
}

/// Every unit with its spelling, dimension and factor to the base unit.
const UNITS: &[(Unit, &str, Dimension, f64)] = &[
    (Unit::Millimetre, "mm", Dimension::Length, 1.0),
    (Unit::Metre, "m", Dimension::Length, 1000.0),
    (Unit::Newton, "N", Dimension::Force, 1.0),
    (Unit::NewtonPerMillimetre, "N/mm", Dimension::Stiffness, 1.0),
    (Unit::NewtonPerMetre, "N/m", Dimension::Stiffness, 0.001),
    (
        Unit::Degree,
        "deg",
        Dimension::Angle,
        std::f64::consts::PI / 180.0,
    ),
    (Unit::Radian, "rad", Dimension::Angle, 1.0),
    (Unit::Second, "s", Dimension::Time, 1.0),
    (Unit::MillimetrePerSecond, "mm/s", Dimension::Velocity, 1.0),
    (Unit::MetrePerSecond, "m/s", Dimension::Velocity, 1000.0),
];

impl Unit {
    pub fn parse(text: &str) -> Option<Unit> {
        UNITS.iter().find(|u| u.1 == text).map(|u| u.0)
    }

    /// The unit written `num` or `num/den`, without joining the two.
    fn parse_parts(num: &str, den: Option<&str>) -> Option<Unit> {
        let Some(den) = den else {
            return Unit::parse(num);
        };
        let spelled = |s: &str| {
            s.strip_prefix(num)
                .and_then(|rest| rest.strip_prefix('/'))
                .is_some_and(|rest| rest == den)
        };
        UNITS.iter().find(|u| spelled(u.1)).map(|u| u.0)
    }

    /// A unit's text as the AST keeps it: a known unit's static symbol.
    pub fn text(num: &str, den: Option<&str>) -> std::borrow::Cow<'static, str> {
        match (Unit::parse_parts(num, den), den) {
            (Some(unit), _) => unit.symbol().into(),
            (None, Some(den)) => [num, "/", den].concat().into(),
            (None, None) => num.to_string().into(),
        }
    }

    fn row(self) -> &'static (Unit, &'static str, Dimension, f64) {
        &UNITS[self as usize]
    }

    pub fn symbol(self) -> &'static str {
        self.row().1
    }

    pub fn dimension(self) -> Dimension {
        self.row().2
    }

    /// Converts a value in this unit to the base unit of its dimension
    /// (mm, N, N/mm, rad, s, mm/s).
    pub fn to_base(self, value: f64) -> f64 {
        value * self.row().3
    }

    /// The base unit of a dimension.
    pub fn base(dimension: Dimension) -> Unit {
        match dimension {
            Dimension::Length => Unit::Millimetre,
            Dimension::Force => Unit::Newton,
            Dimension::Stiffness => Unit::NewtonPerMillimetre,
            Dimension::Angle => Unit::Radian,
            Dimension::Time => Unit::Second,
            Dimension::Velocity => Unit::MillimetrePerSecond,
        }
    }

    /// Units of one dimension, for help lines.
    pub fn of(dimension: Dimension) -> Vec<&'static str> {
        UNITS
            .iter()
            .filter(|u| u.2 == dimension)
            .map(|u| u.1)
            .collect()
    }

    /// All spellings, for help lines.
    pub fn all() -> Vec<&'static str> {
        UNITS.iter().map(|u| u.1).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_is_in_enum_order_and_spellings_parse_back() {
        for (i, row) in UNITS.iter().enumerate() {
            assert_eq!(row.0 as usize, i);
            assert_eq!(Unit::parse(row.1), Some(row.0));
        }
    }

    #[test]
    fn conversions_to_base_units() {
        assert_eq!(Unit::Metre.to_base(0.25), 250.0);
        assert_eq!(Unit::NewtonPerMetre.to_base(800.0), 0.8);
        assert!((Unit::Degree.to_base(180.0) - std::f64::consts::PI).abs() < 1e-15);
        assert_eq!(Unit::MetrePerSecond.to_base(0.06), 60.0);
    }
}
