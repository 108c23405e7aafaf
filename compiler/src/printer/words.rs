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
    } else {
        let _ = write!(out, "{v}");
    }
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
