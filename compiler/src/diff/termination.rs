//! What changed in a subtask's `until`: predicates added, removed, or with
//! a new threshold (thesis §5.2: type 1 thresholds, type 2 targets), and
//! their order, which the executor tests them in.

use super::normalise::*;
use super::subtask::change;
use super::{Change, Part};
use crate::printer;
use crate::syntax::ast::*;

fn predicate_eq(a: &Predicate, b: &Predicate) -> bool {
    use PredicateKind::*;
    match (&a.kind, &b.kind) {
        (
            Component {
                signal: sa,
                direction: da,
                comparison: ca,
                threshold: ta,
                after: aa,
            },
            Component {
                signal: sb,
                direction: db,
                comparison: cb,
                threshold: tb,
                after: ab,
            },
        ) => {
            sa == sb
                && same_direction(da, db)
                && ca == cb
                && quantity_eq(ta, tb)
                && match (aa, ab) {
                    (Some(a), Some(b)) => quantity_eq(a, b),
                    (None, None) => true,
                    _ => false,
                }
        }
        (
            Distance {
                comparison: ca,
                threshold: ta,
            },
            Distance {
                comparison: cb,
                threshold: tb,
            },
        )
        | (
            Time {
                comparison: ca,
                threshold: ta,
            },
            Time {
                comparison: cb,
                threshold: tb,
            },
        ) => ca == cb && quantity_eq(ta, tb),
        (
            Within {
                radius: ra,
                center: ca,
            },
            Within {
                radius: rb,
                center: cb,
            },
        ) => quantity_eq(ra, rb) && vector_quantity_eq(ca, cb),
        _ => false,
    }
}

fn same_direction(a: &Option<Direction>, b: &Option<Direction>) -> bool {
    match (a, b) {
        (Some(a), Some(b)) => direction_eq(a, b),
        (None, None) => true,
        _ => false,
    }
}

/// Two predicates watch the same thing (a changed threshold, not a new one).
fn same_shape(a: &Predicate, b: &Predicate) -> bool {
    use PredicateKind::*;
    match (&a.kind, &b.kind) {
        (
            Component {
                signal: sa,
                direction: da,
                ..
            },
            Component {
                signal: sb,
                direction: db,
                ..
            },
        ) => sa == sb && same_direction(da, db),
        (Distance { .. }, Distance { .. })
        | (Time { .. }, Time { .. })
        | (Within { .. }, Within { .. }) => true,
        _ => false,
    }
}

/// The threshold of a predicate, to show base values across units.
fn threshold(p: &Predicate) -> &Quantity {
    match &p.kind {
        PredicateKind::Component { threshold, .. }
        | PredicateKind::Distance { threshold, .. }
        | PredicateKind::Time { threshold, .. } => threshold,
        PredicateKind::Within { radius, .. } => radius,
    }
}

fn show_predicate(p: &Predicate, other: Option<&Predicate>) -> String {
    let note = base_note(threshold(p), other.map(threshold));
    format!("{}{note}", printer::predicate(p))
}

/// `until`: predicates are an `or`, so they pair by content first (the same
/// predicate anywhere), then by what they watch (a changed threshold).
pub(super) fn until(out: &mut Vec<Change>, a: Option<&Until>, b: Option<&Until>) {
    let pa: &[Predicate] = a.map_or(&[], |u| &u.predicates);
    let pb: &[Predicate] = b.map_or(&[], |u| &u.predicates);
    let mut b_of_a: Vec<Option<usize>> = vec![None; pa.len()];
    let mut used = vec![false; pb.len()];
    for pass in [
        predicate_eq as fn(&Predicate, &Predicate) -> bool,
        same_shape,
    ] {
        for (i, p) in pa.iter().enumerate() {
            if b_of_a[i].is_some() {
                continue;
            }
            if let Some(j) = (0..pb.len()).find(|&j| !used[j] && pass(p, &pb[j])) {
                b_of_a[i] = Some(j);
                used[j] = true;
            }
        }
    }
    let before = out.len();
    for (i, p) in pa.iter().enumerate() {
        match b_of_a[i] {
            Some(j) if predicate_eq(p, &pb[j]) => {}
            Some(j) => out.push(change(
                Part::Until,
                "until",
                Some(show_predicate(p, Some(&pb[j]))),
                Some(show_predicate(&pb[j], Some(p))),
            )),
            None => out.push(change(
                Part::Until,
                "until",
                Some(show_predicate(p, None)),
                None,
            )),
        }
    }
    for (j, p) in pb.iter().enumerate() {
        if !used[j] {
            out.push(change(
                Part::Until,
                "until",
                None,
                Some(show_predicate(p, None)),
            ));
        }
    }
    // Same predicates in another order: the executor tests them in order.
    let order: Vec<usize> = b_of_a.iter().flatten().copied().collect();
    if out.len() == before && order.windows(2).any(|w| w[0] > w[1]) {
        let join = |ps: &[Predicate]| {
            ps.iter()
                .map(printer::predicate)
                .collect::<Vec<_>>()
                .join(" or ")
        };
        out.push(change(
            Part::Until,
            "until order",
            Some(join(pa)),
            Some(join(pb)),
        ));
    }
}
