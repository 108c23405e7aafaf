//! `on failure` blocks: their actions aligned in order, so one added action
//! is one addition; values compare in base units (`20 mm/s` = `0.02 m/s`).

use super::normalise::*;
use super::{align, Change, Part};
use crate::printer;
use crate::syntax::ast::*;

fn text(item: &RecoveryItem) -> String {
    match item {
        RecoveryItem::Retract(r) => printer::retract(r),
        RecoveryItem::Grip(g) => match g.action {
            GripAction::Open => "grip open".into(),
            GripAction::Close => "grip close".into(),
        },
        RecoveryItem::Wait(q) => format!("wait {}", printer::quantity(q)),
        RecoveryItem::Stop => "stop".into(),
        RecoveryItem::Error => "/* unparsed */".into(),
    }
}

fn target_eq(a: &RetractTarget, b: &RetractTarget) -> bool {
    match (a, b) {
        (
            RetractTarget::Along {
                distance: da,
                reversed: ra,
                direction: ya,
            },
            RetractTarget::Along {
                distance: db,
                reversed: rb,
                direction: yb,
            },
        ) => quantity_eq(da, db) && ra == rb && direction_eq(ya, yb),
        (RetractTarget::To(pa), RetractTarget::To(pb)) => vector_quantity_eq(pa, pb),
        (RetractTarget::Named(na), RetractTarget::Named(nb)) => na.name == nb.name,
        _ => false,
    }
}

fn action_eq(a: &RecoveryItem, b: &RecoveryItem) -> bool {
    match (a, b) {
        (RecoveryItem::Retract(ra), RecoveryItem::Retract(rb)) => {
            target_eq(&ra.target, &rb.target) && quantity_eq(&ra.speed, &rb.speed)
        }
        (RecoveryItem::Grip(ga), RecoveryItem::Grip(gb)) => ga.action == gb.action,
        (RecoveryItem::Wait(qa), RecoveryItem::Wait(qb)) => quantity_eq(qa, qb),
        (RecoveryItem::Stop, RecoveryItem::Stop) => true,
        _ => false,
    }
}

fn change(before: Option<String>, after: Option<String>) -> Change {
    Change {
        part: Part::Recovery,
        what: "on failure".into(),
        before,
        after,
    }
}

/// Every change from `a`'s recovery to `b`'s.
pub(super) fn compare(out: &mut Vec<Change>, a: Option<&Recovery>, b: Option<&Recovery>) {
    let items = |r: Option<&Recovery>| -> Vec<RecoveryItem> {
        r.map(|r| r.body.items.iter().map(|i| i.kind.clone()).collect())
            .unwrap_or_default()
    };
    let (ia, ib) = (items(a), items(b));
    match (a, b) {
        (None, None) => return,
        (Some(_), None) if ia.is_empty() => return out.push(change(Some("{}".into()), None)),
        (None, Some(_)) if ib.is_empty() => return out.push(change(None, Some("{}".into()))),
        _ => {}
    }
    for edit in align::align(ia.len(), ib.len(), |i, j| action_eq(&ia[i], &ib[j])) {
        match edit {
            align::Edit::Same(..) => {}
            align::Edit::Changed(i, j) => out.push(change(Some(text(&ia[i])), Some(text(&ib[j])))),
            align::Edit::Removed(i) => out.push(change(Some(text(&ia[i])), None)),
            align::Edit::Added(j) => out.push(change(None, Some(text(&ib[j])))),
        }
    }
}
