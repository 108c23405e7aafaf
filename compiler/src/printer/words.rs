//! The printer's pieces written into one growing `String`: a statement is
//! written in place, not assembled from a `String` per number, vector and
//! part (the allocations were most of the printer's time on large files).

use crate::syntax::ast::*;
use std::fmt::Write;

/// The shortest decimal that reads back to `v`; zero as `0` whatever its
/// sign.
pub fn number(out: &mut String, v: f64) {
    if v == 0.0 {
        out.push('0');
    } else if v.fract() == 0.0 && v.abs() < 1e15 {
        integer(out, v as i64);
    } else {
        let _ = write!(out, "{v}");
    }
}

/// A whole number's digits, as `{}` writes the `f64` (most numbers in a
/// script are whole: the shortest-decimal search is not needed for them).
fn integer(out: &mut String, n: i64) {
    if n < 0 {
        out.push('-');
    }
    let mut digits = [0u8; 20];
    let mut rest = n.unsigned_abs();
    let mut i = digits.len();
    loop {
        i -= 1;
        digits[i] = b'0' + (rest % 10) as u8;
        rest /= 10;
        if rest == 0 {
            break;
        }
    }
    digits[i..].iter().for_each(|&d| out.push(char::from(d)));
}

pub fn vector(out: &mut String, v: &Vector) {
    out.push('[');
    for (i, &c) in v.components.iter().enumerate() {
        if i > 0 {
            out.push_str(", ");
        }
        number(out, c);
    }
    out.push(']');
}

pub fn unit(out: &mut String, unit: &Option<UnitName>) {
    if let Some(u) = unit {
        out.push(' ');
        out.push_str(&u.text);
    }
}

pub fn quantity(out: &mut String, q: &Quantity) {
    number(out, q.value);
    unit(out, &q.unit);
}

pub fn vector_quantity(out: &mut String, v: &VectorQuantity) {
    vector(out, &v.vector);
    unit(out, &v.unit);
}

pub fn comparison(c: Comparison) -> &'static str {
    match c {
        Comparison::Lt => "<",
        Comparison::Le => "<=",
        Comparison::Gt => ">",
        Comparison::Ge => ">=",
        Comparison::Eq => "=",
    }
}

pub fn direction(out: &mut String, d: &Direction) {
    match d {
        Direction::Vector(v) => vector(out, v),
        Direction::Named(n) => out.push_str(&n.name),
    }
}

/// `word <comparison> quantity`.
fn compared(out: &mut String, word: &str, c: Comparison, q: &Quantity) {
    out.push_str(word);
    out.push(' ');
    out.push_str(comparison(c));
    out.push(' ');
    quantity(out, q);
}

pub fn predicate(out: &mut String, p: &Predicate) {
    match &p.kind {
        PredicateKind::Component {
            signal,
            direction: dir,
            comparison: c,
            threshold,
            after,
        } => {
            out.push_str(match signal {
                Signal::Force => "force",
                Signal::Velocity => "velocity",
            });
            if let Some(d) = dir {
                out.push_str(" along ");
                direction(out, d);
            }
            compared(out, "", *c, threshold);
            if let Some(a) = after {
                out.push_str(" after ");
                quantity(out, a);
            }
        }
        PredicateKind::Distance {
            comparison: c,
            threshold,
        } => compared(out, "distance", *c, threshold),
        PredicateKind::Time {
            comparison: c,
            threshold,
        } => compared(out, "time", *c, threshold),
        PredicateKind::Within { radius, center } => {
            out.push_str("within ");
            quantity(out, radius);
            out.push_str(" of ");
            vector_quantity(out, center);
        }
    }
}

pub fn frame(out: &mut String, f: &Frame) {
    out.push_str(&f.kind.name);
    if f.args.is_empty() {
        return;
    }
    out.push('(');
    for (i, a) in f.args.iter().enumerate() {
        if i > 0 {
            out.push_str(", ");
        }
        out.push_str(&a.name.name);
        out.push(' ');
        vector(out, &a.vector);
    }
    out.push(')');
}

pub fn grip(out: &mut String, g: &Grip) {
    out.push_str(match g.action {
        GripAction::Open => "grip open",
        GripAction::Close => "grip close",
    });
}

pub fn retract(out: &mut String, r: &Retract) {
    out.push_str("retract ");
    match &r.target {
        RetractTarget::Along {
            distance,
            reversed,
            direction: d,
        } => {
            quantity(out, distance);
            out.push_str(if *reversed { " along -" } else { " along " });
            direction(out, d);
        }
        RetractTarget::To(point) => {
            out.push_str("to ");
            vector_quantity(out, point);
        }
        RetractTarget::Named(name) => {
            out.push_str("to ");
            out.push_str(&name.name);
        }
    }
    out.push_str(" at ");
    quantity(out, &r.speed);
}

pub fn evidence_entry(out: &mut String, e: &EvidenceEntry) {
    out.push_str(&e.key.name);
    out.push(' ');
    match &e.value {
        EvidenceValue::Scalar(q) => quantity(out, q),
        EvidenceValue::Vector(v) => vector_quantity(out, v),
    }
}

pub fn stiffness_bound(out: &mut String, b: &StiffnessBound) {
    compared(out, &b.axis.name, b.comparison, &b.value);
}

pub fn nominal_force(out: &mut String, f: &NominalForce) {
    out.push_str("force ");
    quantity(out, &f.magnitude);
    out.push_str(match f.mode {
        ForceMode::Along => " along ",
        ForceMode::Into => " into ",
    });
    direction(out, &f.direction);
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    fn printed(v: f64) -> String {
        let mut s = String::new();
        super::number(&mut s, v);
        s
    }

    proptest! {
        /// The digit loop against Rust's own shortest-decimal `{}`.
        #[test]
        fn whole_numbers_print_as_rust_prints_them(n in -999_999_999_999_999i64..=999_999_999_999_999) {
            let v = n as f64;
            let want = if v == 0.0 { "0".to_string() } else { format!("{v}") };
            prop_assert_eq!(printed(v), want);
        }
    }

    #[test]
    fn the_edges_of_the_whole_number_path() {
        for v in [
            1.0,
            -1.0,
            9.0,
            10.0,
            -10.0,
            999_999_999_999_999.0,
            1e15,
            -1e15,
            1e16,
            0.5,
            -2.25,
        ] {
            assert_eq!(printed(v), format!("{v}"), "{v}");
        }
        assert_eq!(printed(-0.0), "0");
    }
}
