//! The number policy of scripts built in code: every number the analysis
//! writes is rounded here, once, by what it measures, to a resolution a
//! person reads and edits and that keeps what the number guarantees
//! (grammar/LANGUAGE.md, "Numbers the analysis writes").
//!
//! The rounded value is an integer divided (or multiplied) by a power of
//! ten, which is the f64 nearest the decimal, so the printer writes the
//! short decimal and the parser reads back exactly this value. Zero is
//! always +0, so no script says `-0`. A non-finite number is refused.

use std::fmt;

/// What a number measures: fixes the unit it is written in and the
/// resolution it is rounded to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Measure {
    /// A component of a unit direction (no unit): 0.001, about 0.06° of
    /// direction, far inside the checker's 0.02 of unit length.
    Direction,
    /// A number without a unit (a count, μ, a detectability): 0.001.
    Number,
    /// A length or a position, mm: 0.001 mm. The free-motion buffer keeps
    /// a 1 µm margin for exactly this rounding of its path points.
    Length,
    /// A force, N: 0.01 N, a twentieth of the force sensor's noise.
    Force,
    /// A stiffness, N/mm: four significant digits. Stiffnesses span
    /// decades (0.01–10 N/mm) and the evidence check is relative (5 %).
    Stiffness,
    /// A speed or a velocity component, mm/s: 0.01 mm/s.
    Speed,
    /// An angle, deg: 0.01°.
    Angle,
    /// A time, s: 0.001 s (one cycle of the 1 kHz loop).
    Time,
}

/// How a number is rounded to its measure's resolution.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Rounding {
    /// To the nearest representable value.
    Nearest,
    /// Never below the value: a lower bound, a maximum that must be covered.
    Up,
    /// Never above the value: an upper bound, a threshold that must be reached.
    Down,
}

/// Why a number cannot enter the tree.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BuildError {
    /// NaN or infinite: it would print as text no parser reads back.
    NotFinite { measure: Measure, value: f64 },
    /// A direction of zero length (or with non-finite components) points
    /// nowhere.
    NoDirection,
}

impl fmt::Display for BuildError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            BuildError::NotFinite { measure, value } => {
                write!(
                    f,
                    "a {} of {value} cannot be written in a script",
                    measure.noun()
                )
            }
            BuildError::NoDirection => {
                write!(
                    f,
                    "a direction of zero length cannot be written in a script"
                )
            }
        }
    }
}

impl std::error::Error for BuildError {}

/// The resolution of a measure: a fixed number of decimals, or of
/// significant digits.
enum Resolution {
    Decimals(i32),
    Significant(i32),
}

impl Measure {
    /// The unit the builder writes the measure in (`None`: unitless).
    pub fn unit(self) -> Option<&'static str> {
        match self {
            Measure::Direction | Measure::Number => None,
            Measure::Length => Some("mm"),
            Measure::Force => Some("N"),
            Measure::Stiffness => Some("N/mm"),
            Measure::Speed => Some("mm/s"),
            Measure::Angle => Some("deg"),
            Measure::Time => Some("s"),
        }
    }

    fn resolution(self) -> Resolution {
        match self {
            Measure::Direction | Measure::Number | Measure::Length | Measure::Time => {
                Resolution::Decimals(3)
            }
            Measure::Force | Measure::Speed | Measure::Angle => Resolution::Decimals(2),
            Measure::Stiffness => Resolution::Significant(4),
        }
    }

    fn noun(self) -> &'static str {
        match self {
            Measure::Direction => "direction component",
            Measure::Number => "number",
            Measure::Length => "length",
            Measure::Force => "force",
            Measure::Stiffness => "stiffness",
            Measure::Speed => "speed",
            Measure::Angle => "angle",
            Measure::Time => "time",
        }
    }
}

/// `value` as a script prints it: rounded to `measure`'s resolution in the
/// direction `rounding` asks, with zero as +0.
pub fn rounded(value: f64, measure: Measure, rounding: Rounding) -> Result<f64, BuildError> {
    if !value.is_finite() {
        return Err(BuildError::NotFinite { measure, value });
    }
    if value == 0.0 {
        return Ok(0.0);
    }
    let decimals = match measure.resolution() {
        Resolution::Decimals(d) => d,
        Resolution::Significant(n) => n - 1 - value.abs().log10().floor() as i32,
    };
    Ok(at_decimals(value, decimals, rounding) + 0.0)
}

/// `value` rounded to a multiple of 10^-decimals.
fn at_decimals(value: f64, decimals: i32, rounding: Rounding) -> f64 {
    let scale = 10f64.powi(decimals.abs());
    let scaled = if decimals >= 0 {
        value * scale
    } else {
        value / scale
    };
    // Beyond 2^52 every f64 is an integer: already coarser than asked.
    if scaled.abs() >= 4_503_599_627_370_496.0 {
        return value;
    }
    let nearest = scaled.round();
    // A value already on the grid (up to the error of the scaling) stays
    // there: rounding up 1.1 must not give 1.11 because 1.1 × 100 is
    // 110.00000000000001.
    let on_grid = (scaled - nearest).abs() <= 1e-9 * nearest.abs().max(1.0);
    let k = match rounding {
        _ if on_grid => nearest,
        Rounding::Nearest => nearest,
        Rounding::Up => scaled.ceil(),
        Rounding::Down => scaled.floor(),
    };
    if decimals >= 0 {
        k / scale
    } else {
        k * scale
    }
}

/// A unit direction as a script prints it: normalised, then each
/// component rounded to [`Measure::Direction`]'s resolution.
pub fn direction_components(components: &[f64]) -> Result<Vec<f64>, BuildError> {
    let norm = components.iter().map(|c| c * c).sum::<f64>().sqrt();
    if !norm.is_finite() || norm < 1e-12 {
        return Err(BuildError::NoDirection);
    }
    components
        .iter()
        .map(|c| rounded(c / norm, Measure::Direction, Rounding::Nearest))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn nearest(v: f64, m: Measure) -> f64 {
        rounded(v, m, Rounding::Nearest).expect("finite")
    }

    #[test]
    fn each_measure_rounds_to_its_resolution() {
        assert_eq!(nearest(12.345_67, Measure::Length), 12.346);
        assert_eq!(nearest(0.300_000_000_000_000_04, Measure::Length), 0.3);
        assert_eq!(nearest(6.863, Measure::Force), 6.86);
        assert_eq!(nearest(3.1875, Measure::Angle), 3.19);
        assert_eq!(nearest(0.452_4, Measure::Number), 0.452);
        assert_eq!(nearest(0.823_456, Measure::Stiffness), 0.8235);
        assert_eq!(nearest(1234.5, Measure::Stiffness), 1235.0);
        assert_eq!(nearest(12_345.0, Measure::Stiffness), 12_350.0);
        assert_eq!(nearest(0.000_456_78, Measure::Stiffness), 0.000_456_8);
    }

    #[test]
    fn directed_rounding_stays_on_its_side() {
        let up = |v| rounded(v, Measure::Stiffness, Rounding::Up).expect("finite");
        let down = |v| rounded(v, Measure::Stiffness, Rounding::Down).expect("finite");
        assert_eq!(up(0.823_41), 0.8235);
        assert_eq!(down(1.213_49), 1.213);
        assert_eq!(down(12_345.0), 12_340.0);
        // A value on the grid is not pushed a step further.
        assert_eq!(rounded(1.1, Measure::Force, Rounding::Up), Ok(1.1));
        assert_eq!(rounded(0.57, Measure::Force, Rounding::Down), Ok(0.57));
    }

    #[test]
    fn zero_is_positive_zero() {
        for v in [-0.0, -0.0004, -1e-300] {
            let r = nearest(v, Measure::Direction);
            assert!(r == 0.0 && r.is_sign_positive(), "{v} -> {r}");
        }
        assert_eq!(
            direction_components(&[1.0, -0.0001, -0.0004]),
            Ok(vec![1.0, 0.0, 0.0])
        );
        assert!(
            direction_components(&[1.0, -0.0001, -0.0004]).expect("unit")[1].is_sign_positive()
        );
    }

    #[test]
    fn non_finite_numbers_and_zero_directions_are_refused() {
        assert!(matches!(
            rounded(f64::NAN, Measure::Force, Rounding::Nearest),
            Err(BuildError::NotFinite {
                measure: Measure::Force,
                ..
            })
        ));
        assert!(rounded(f64::INFINITY, Measure::Length, Rounding::Up).is_err());
        assert_eq!(
            direction_components(&[0.0, 0.0, 0.0]),
            Err(BuildError::NoDirection)
        );
        assert_eq!(
            direction_components(&[f64::NAN, 0.0, 1.0]),
            Err(BuildError::NoDirection)
        );
    }
}
