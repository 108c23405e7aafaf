//! Comparing values as the robot sees them: every quantity in its base unit
//! (mm, N, N/mm, rad, s, mm/s, `units.rs`), so `20 mm/s` and `0.02 m/s` are
//! the same speed. Values are shown as written, with the base-unit value
//! beside them when the two sides use different units.

use crate::printer;
use crate::syntax::ast::*;
use crate::units::{Dimension, Unit};

/// Two numbers agree when they differ by rounding only: converting
/// `0.07 m/s` to mm/s gives 70.00000000000001, not 70.
pub(super) fn close(a: f64, b: f64) -> bool {
    a == b || (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1.0)
}

/// What a unit as written scales by.
#[derive(PartialEq)]
enum Scale<'a> {
    Unitless,
    Known(Dimension, f64),
    /// A unit the language does not know (E0202): only equal to itself.
    Unknown(&'a str),
}

fn scale(unit: &Option<UnitName>) -> Scale<'_> {
    match unit {
        None => Scale::Unitless,
        Some(u) => match Unit::parse(&u.text) {
            Some(known) => Scale::Known(known.dimension(), known.to_base(1.0)),
            None => Scale::Unknown(&u.text),
        },
    }
}

/// Whether two lists of numbers, each with its unit, are the same values.
pub(super) fn values_eq(
    a: &[f64],
    a_unit: &Option<UnitName>,
    b: &[f64],
    b_unit: &Option<UnitName>,
) -> bool {
    if a.len() != b.len() {
        return false;
    }
    let (fa, fb) = match (scale(a_unit), scale(b_unit)) {
        (Scale::Unitless, Scale::Unitless) => (1.0, 1.0),
        (Scale::Known(da, fa), Scale::Known(db, fb)) if da == db => (fa, fb),
        (Scale::Unknown(ta), Scale::Unknown(tb)) if ta == tb => (1.0, 1.0),
        _ => return false,
    };
    a.iter().zip(b).all(|(x, y)| close(x * fa, y * fb))
}

pub(super) fn quantity_eq(a: &Quantity, b: &Quantity) -> bool {
    values_eq(&[a.value], &a.unit, &[b.value], &b.unit)
}

pub(super) fn vector_quantity_eq(a: &VectorQuantity, b: &VectorQuantity) -> bool {
    values_eq(&a.vector.components, &a.unit, &b.vector.components, &b.unit)
}

/// Unitless vectors (directions, frame arguments).
pub(super) fn vector_eq(a: &Vector, b: &Vector) -> bool {
    values_eq(&a.components, &None, &b.components, &None)
}

/// Directions as written: a named axis and a literal vector differ here;
/// the lowered plan decides whether they resolve to the same world vector.
pub(super) fn direction_eq(a: &Direction, b: &Direction) -> bool {
    match (a, b) {
        (Direction::Vector(a), Direction::Vector(b)) => vector_eq(a, b),
        (Direction::Named(a), Direction::Named(b)) => a.name == b.name,
        _ => false,
    }
}

/// ` (= 30 mm/s)` after a value whose unit is not the base unit, when the
/// other side of the change wrote another unit; empty otherwise.
fn in_base(values: &[f64], unit: &Option<UnitName>, other: &Option<UnitName>) -> String {
    let same_text = unit.as_ref().map(|u| &u.text) == other.as_ref().map(|u| &u.text);
    let Some(known) = unit.as_ref().and_then(|u| Unit::parse(&u.text)) else {
        return String::new();
    };
    let base = Unit::base(known.dimension());
    if same_text || known == base {
        return String::new();
    }
    let shown: Vec<String> = values
        .iter()
        .map(|&v| printer::number(known.to_base(v)))
        .collect();
    match shown.as_slice() {
        [one] => format!(" (= {one} {})", base.symbol()),
        _ => format!(" (= [{}] {})", shown.join(", "), base.symbol()),
    }
}

/// The base value of `q` when `other` wrote another unit: ` (= 30 mm/s)`.
pub(super) fn base_note(q: &Quantity, other: Option<&Quantity>) -> String {
    other.map_or(String::new(), |o| in_base(&[q.value], &q.unit, &o.unit))
}

/// A quantity as written, with its base value when `other` wrote another unit.
pub(super) fn show_quantity(q: &Quantity, other: Option<&Quantity>) -> String {
    format!("{}{}", printer::quantity(q), base_note(q, other))
}

/// A point list entry or a vector quantity as written, as [`show_quantity`].
pub(super) fn show_point(
    point: &Vector,
    unit: &Option<UnitName>,
    other_unit: Option<&Option<UnitName>>,
) -> String {
    let written = match unit {
        Some(u) => format!("{} {}", printer::vector(point), u.text),
        None => printer::vector(point),
    };
    let extra = other_unit.map_or(String::new(), |o| in_base(&point.components, unit, o));
    format!("{written}{extra}")
}

pub(super) fn show_vector_quantity(v: &VectorQuantity, other: Option<&VectorQuantity>) -> String {
    show_point(&v.vector, &v.unit, other.map(|o| &o.unit))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::syntax::Span;

    fn q(value: f64, unit: &str) -> Quantity {
        Quantity {
            value,
            unit: Some(UnitName {
                text: unit.to_string().into(),
                span: Span::DETACHED,
            }),
            span: Span::DETACHED,
        }
    }

    #[test]
    fn units_normalise_before_comparing() {
        assert!(quantity_eq(&q(20.0, "mm/s"), &q(0.02, "m/s")));
        assert!(quantity_eq(&q(70.0, "mm/s"), &q(0.07, "m/s")));
        assert!(quantity_eq(&q(1200.0, "N/m"), &q(1.2, "N/mm")));
        assert!(!quantity_eq(&q(20.0, "mm/s"), &q(0.03, "m/s")));
        // Same number, another dimension: not the same value.
        assert!(!quantity_eq(&q(20.0, "mm"), &q(20.0, "mm/s")));
        assert!(!quantity_eq(&q(2.0, "inch"), &q(2.0, "mm")));
        assert!(quantity_eq(&q(2.0, "inch"), &q(2.0, "inch")));
    }

    #[test]
    fn shows_the_base_value_only_across_units() {
        let (a, b) = (q(20.0, "mm/s"), q(0.03, "m/s"));
        assert_eq!(show_quantity(&a, Some(&b)), "20 mm/s");
        assert_eq!(show_quantity(&b, Some(&a)), "0.03 m/s (= 30 mm/s)");
        assert_eq!(show_quantity(&b, Some(&q(0.04, "m/s"))), "0.03 m/s");
    }
}
