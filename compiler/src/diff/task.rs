//! Task-level changes: the task's name, `robot`, `tool`, the `supervise`
//! envelope, where the `grip` events sit between subtasks, and the task's
//! `on failure`.

use super::matching::Pairing;
use super::normalise::*;
use super::{align, Change, Part};
use crate::printer;
use crate::syntax::ast::*;
use crate::syntax::Span;

/// A subtask of a script: where it is and what it says.
#[derive(Clone, Copy)]
pub(super) struct Sub<'a> {
    /// Index among the task's statements (grips included).
    pub item: usize,
    pub guarded: &'a Guarded,
    /// The whole `guarded` statement, comments excluded.
    pub span: Span,
}

impl Sub<'_> {
    pub fn name(&self) -> &str {
        &self.guarded.name.name
    }
}

pub(super) fn subtasks(task: &Task) -> Vec<Sub<'_>> {
    task.body
        .items
        .iter()
        .enumerate()
        .filter_map(|(item, i)| match &i.kind {
            TaskItem::Guarded(guarded) => Some(Sub {
                item,
                guarded,
                span: i.span,
            }),
            _ => None,
        })
        .collect()
}

fn change(what: &str, before: Option<String>, after: Option<String>) -> Change {
    Change {
        part: Part::Task,
        what: what.into(),
        before,
        after,
    }
}

fn first<'a, T>(task: &'a Task, pick: impl Fn(&'a TaskItem) -> Option<&'a T>) -> Option<&'a T> {
    task.body.items.iter().find_map(|i| pick(&i.kind))
}

fn tool(t: &Task) -> Option<&Tool> {
    first(t, |k| match k {
        TaskItem::Tool(tool) => Some(tool),
        _ => None,
    })
}

fn supervise(t: &Task) -> Option<&Block<Limit>> {
    first(t, |k| match k {
        TaskItem::Supervise(s) => Some(s),
        _ => None,
    })
}

fn limit(block: Option<&Block<Limit>>, signal: Signal) -> Option<(Comparison, &Quantity)> {
    block?.items.iter().find_map(|i| match &i.kind {
        Limit::Bound {
            signal: s,
            comparison,
            threshold,
        } if *s == signal => Some((*comparison, threshold)),
        _ => None,
    })
}

pub(super) fn changes(
    a: &Task,
    b: &Task,
    subs_a: &[Sub<'_>],
    subs_b: &[Sub<'_>],
    pairing: &Pairing,
) -> Vec<Change> {
    let mut out = Vec::new();
    if a.name.name != b.name.name {
        out.push(change(
            "task name",
            Some(a.name.name.clone()),
            Some(b.name.name.clone()),
        ));
    }
    let robot = |t: &Task| {
        first(t, |k| match k {
            TaskItem::Robot(r) => Some(r),
            _ => None,
        })
        .map(|r| r.name.clone())
    };
    if robot(a) != robot(b) {
        out.push(change("robot", robot(a), robot(b)));
    }
    match (tool(a), tool(b)) {
        (None, None) => {}
        (Some(ta), Some(tb)) => {
            if ta.name.name != tb.name.name {
                out.push(change(
                    "tool",
                    Some(ta.name.name.clone()),
                    Some(tb.name.name.clone()),
                ));
            }
            if !vector_quantity_eq(&ta.offset, &tb.offset) {
                out.push(change(
                    "tool offset",
                    Some(show_vector_quantity(&ta.offset, Some(&tb.offset))),
                    Some(show_vector_quantity(&tb.offset, Some(&ta.offset))),
                ));
            }
        }
        (ta, tb) => {
            let text =
                |t: &Tool| format!("{} at {}", t.name.name, printer::vector_quantity(&t.offset));
            out.push(change("tool", ta.map(text), tb.map(text)));
        }
    }
    for (signal, what) in [
        (Signal::Force, "supervise force"),
        (Signal::Velocity, "supervise speed"),
    ] {
        let (la, lb) = (limit(supervise(a), signal), limit(supervise(b), signal));
        let same = match (la, lb) {
            (Some((ca, qa)), Some((cb, qb))) => ca == cb && quantity_eq(qa, qb),
            (None, None) => true,
            _ => false,
        };
        if !same {
            let show = |l: Option<(Comparison, &Quantity)>, o: Option<(Comparison, &Quantity)>| {
                l.map(|(c, q)| {
                    format!(
                        "{} {}",
                        printer::comparison(c),
                        show_quantity(q, o.map(|o| o.1))
                    )
                })
            };
            out.push(change(what, show(la, lb), show(lb, la)));
        }
    }
    let (wa, wb) = (workspace(supervise(a)), workspace(supervise(b)));
    if wa != wb {
        out.push(change("supervise workspace", wa, wb));
    }
    grips(&mut out, a, b, subs_a, subs_b, pairing);
    let recovery = |t: &'_ Task| {
        t.body.items.iter().find_map(|i| match &i.kind {
            TaskItem::Recovery(r) => Some(r.clone()),
            _ => None,
        })
    };
    let mut recovery_changes = Vec::new();
    super::recovery::compare(
        &mut recovery_changes,
        recovery(a).as_ref(),
        recovery(b).as_ref(),
    );
    out.extend(recovery_changes.into_iter().map(|c| Change {
        part: Part::Task,
        ..c
    }));
    out
}

/// The `workspace` box as printed, in millimetres (`[..] to [..] mm`).
fn workspace(block: Option<&Block<Limit>>) -> Option<String> {
    block?.items.iter().find_map(|i| match &i.kind {
        Limit::Workspace { min, max, unit } => {
            let mm = |v: &Vector| {
                let factor = unit
                    .as_ref()
                    .and_then(|u| crate::units::Unit::parse(&u.text))
                    .map_or(1.0, |u| u.to_base(1.0));
                let c: Vec<String> = v
                    .components
                    .iter()
                    .map(|x| printer::number(x * factor))
                    .collect();
                format!("[{}]", c.join(", "))
            };
            Some(format!("{} to {} mm", mm(min), mm(max)))
        }
        _ => None,
    })
}

/// Each grip, described by the next subtask both scripts have (in the
/// second script's names): `grip close before `carry``.
fn grip_places(
    task: &Task,
    subs: &[Sub<'_>],
    name_in_b: impl Fn(usize) -> Option<String>,
) -> Vec<String> {
    let mut out = Vec::new();
    for (i, item) in task.body.items.iter().enumerate() {
        let TaskItem::Grip(g) = &item.kind else {
            continue;
        };
        let action = match g.action {
            GripAction::Open => "open",
            GripAction::Close => "close",
        };
        let next = subs
            .iter()
            .enumerate()
            .filter(|(_, s)| s.item > i)
            .find_map(|(k, _)| name_in_b(k));
        out.push(match next {
            Some(name) => format!("grip {action} before `{name}`"),
            None => format!("grip {action} at the end"),
        });
    }
    out
}

fn grips(
    out: &mut Vec<Change>,
    a: &Task,
    b: &Task,
    subs_a: &[Sub<'_>],
    subs_b: &[Sub<'_>],
    pairing: &Pairing,
) {
    let places_a = grip_places(a, subs_a, |k| {
        pairing.a_to_b[k].map(|j| subs_b[j].name().to_string())
    });
    let places_b = grip_places(b, subs_b, |k| {
        pairing.b_to_a[k].map(|_| subs_b[k].name().to_string())
    });
    for edit in align::align(places_a.len(), places_b.len(), |i, j| {
        places_a[i] == places_b[j]
    }) {
        match edit {
            align::Edit::Same(..) => {}
            align::Edit::Changed(i, j) => out.push(change(
                "grip",
                Some(places_a[i].clone()),
                Some(places_b[j].clone()),
            )),
            align::Edit::Removed(i) => out.push(change("grip", Some(places_a[i].clone()), None)),
            align::Edit::Added(j) => out.push(change("grip", None, Some(places_b[j].clone()))),
        }
    }
}
