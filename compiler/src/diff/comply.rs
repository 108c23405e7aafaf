//! What changed in a `comply` block: its frame (kind and arguments), its
//! stiffness bounds per axis (thesis eq. 3.26, 3.29, 3.33 give them), its
//! nominal force.

use super::normalise::*;
use super::{Change, Part};
use crate::printer;
use crate::syntax::ast::*;

fn change(what: &str, before: Option<String>, after: Option<String>) -> Change {
    Change {
        part: Part::Comply,
        what: what.into(),
        before,
        after,
    }
}

/// A whole `comply` block on one line, for an added or removed one.
fn comply_text(c: &Comply) -> String {
    let mut parts: Vec<String> = bounds(c).iter().map(|b| bound_text(b)).collect();
    if let Some(f) = force(c) {
        parts.push(format!("force {}", force_text(f)));
    }
    format!("in {} {{ {} }}", printer::frame(&c.frame), parts.join(", "))
}

fn bounds(c: &Comply) -> Vec<&StiffnessBound> {
    c.body
        .items
        .iter()
        .filter_map(|i| match &i.kind {
            ComplyItem::Stiffness(b) => Some(b),
            _ => None,
        })
        .flatten()
        .collect()
}

fn force(c: &Comply) -> Option<&NominalForce> {
    c.body.items.iter().find_map(|i| match &i.kind {
        ComplyItem::Force(f) => Some(f),
        _ => None,
    })
}

fn bound_text(b: &StiffnessBound) -> String {
    format!(
        "stiffness {} {} {}",
        b.axis.name,
        printer::comparison(b.comparison),
        printer::quantity(&b.value)
    )
}

fn force_text(f: &NominalForce) -> String {
    let mode = match f.mode {
        ForceMode::Along => "along",
        ForceMode::Into => "into",
    };
    format!(
        "{} {mode} {}",
        printer::quantity(&f.magnitude),
        printer::direction(&f.direction)
    )
}

/// Which axis and which side of it a bound constrains: `normal` is `y` and
/// an edge's `along` is `x` (LANGUAGE.md, stiffness); `>` and `>=` are both
/// lower bounds, so `x > 0.8` to `x >= 0.8` is a changed bound, not two.
fn key(b: &StiffnessBound) -> (&str, u8) {
    let axis = match b.axis.name.as_str() {
        "normal" => "y",
        "along" => "x",
        other => other,
    };
    let side = match b.comparison {
        Comparison::Gt | Comparison::Ge => 0,
        Comparison::Lt | Comparison::Le => 1,
        Comparison::Eq => 2,
    };
    (axis, side)
}

fn frame_eq(a: &Frame, b: &Frame) -> bool {
    let arg = |f: &'_ Frame, name: &str| {
        f.args
            .iter()
            .find(|x| x.name.name == name)
            .map(|x| x.vector.clone())
    };
    let same_args = a.args.len() == b.args.len()
        && a.args
            .iter()
            .all(|x| arg(b, &x.name.name).is_some_and(|v| vector_eq(&x.vector, &v)));
    a.kind.name == b.kind.name && same_args
}

pub(super) fn compare(out: &mut Vec<Change>, a: Option<&Comply>, b: Option<&Comply>) {
    let (a, b) = match (a, b) {
        (None, None) => return,
        (Some(a), Some(b)) => (a, b),
        (a, b) => {
            out.push(change("comply", a.map(comply_text), b.map(comply_text)));
            return;
        }
    };
    if !frame_eq(&a.frame, &b.frame) {
        out.push(change(
            "comply frame",
            Some(printer::frame(&a.frame)),
            Some(printer::frame(&b.frame)),
        ));
    }
    stiffness(out, &bounds(a), &bounds(b));
    match (force(a), force(b)) {
        (None, None) => {}
        (Some(fa), Some(fb))
            if quantity_eq(&fa.magnitude, &fb.magnitude)
                && fa.mode == fb.mode
                && direction_eq(&fa.direction, &fb.direction) => {}
        (fa, fb) => {
            let show = |f: &NominalForce, o: Option<&NominalForce>| {
                let note = base_note(&f.magnitude, o.map(|o| &o.magnitude));
                format!("{}{note}", force_text(f))
            };
            out.push(change(
                "comply force",
                fa.map(|f| show(f, fb)),
                fb.map(|f| show(f, fa)),
            ));
        }
    }
}

fn stiffness(out: &mut Vec<Change>, a: &[&StiffnessBound], b: &[&StiffnessBound]) {
    let show = |x: &StiffnessBound, o: Option<&StiffnessBound>| {
        format!(
            "{} {} {}",
            x.axis.name,
            printer::comparison(x.comparison),
            show_quantity(&x.value, o.map(|o| &o.value))
        )
    };
    let what = |x: &StiffnessBound| format!("stiffness {}", key(x).0);
    let mut used = vec![false; b.len()];
    for x in a {
        let partner = (0..b.len()).find(|&j| !used[j] && key(b[j]) == key(x));
        match partner {
            Some(j) => {
                used[j] = true;
                let y = b[j];
                if x.comparison != y.comparison || !quantity_eq(&x.value, &y.value) {
                    out.push(change(
                        &what(y),
                        Some(show(x, Some(y))),
                        Some(show(y, Some(x))),
                    ));
                }
            }
            None => out.push(change(&what(x), Some(show(x, None)), None)),
        }
    }
    for (j, y) in b.iter().enumerate() {
        if !used[j] {
            out.push(change(&what(y), None, Some(show(y, None))));
        }
    }
}
