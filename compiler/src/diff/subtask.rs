//! What changed inside one subtask: its motion (path points, buffer, frame,
//! `move`), speed and evidence, values normalised; the `comply` block is
//! compared in `comply.rs`, the `until` predicates in `termination.rs`.

use super::normalise::*;
use super::{align, comply, termination, Change, Part};
use crate::printer;
use crate::syntax::ast::*;

/// The clauses of a subtask, each at most once (the checker reports E0103
/// otherwise; the first one counts here).
#[derive(Default, Clone, Copy)]
pub(super) struct Slots<'a> {
    pub motion: Option<&'a SubtaskItem>,
    pub speed: Option<&'a Quantity>,
    pub comply: Option<&'a Comply>,
    pub until: Option<&'a Until>,
    pub evidence: Option<&'a Evidence>,
    pub recovery: Option<&'a Recovery>,
    pub limit: Option<&'a SubtaskLimit>,
}

impl<'a> Slots<'a> {
    pub fn of(g: &'a Guarded) -> Slots<'a> {
        let mut s = Slots::default();
        for item in &g.body.items {
            match &item.kind {
                SubtaskItem::Path(_) | SubtaskItem::Move(_) => {
                    s.motion = s.motion.or(Some(&item.kind))
                }
                SubtaskItem::Speed(q) => s.speed = s.speed.or(Some(q)),
                SubtaskItem::Comply(c) => s.comply = s.comply.or(Some(c)),
                SubtaskItem::Until(u) => s.until = s.until.or(Some(u)),
                SubtaskItem::Evidence(e) => s.evidence = s.evidence.or(Some(e)),
                SubtaskItem::Recovery(r) => s.recovery = s.recovery.or(Some(r)),
                SubtaskItem::Limit(l) => s.limit = s.limit.or(Some(l)),
                SubtaskItem::Error => {}
            }
        }
        s
    }

    /// How many clauses either side has: the measure of "close" content.
    pub fn present(&self, other: &Slots<'_>) -> usize {
        [
            self.motion.is_some() || other.motion.is_some(),
            self.speed.is_some() || other.speed.is_some(),
            self.comply.is_some() || other.comply.is_some(),
            self.until.is_some() || other.until.is_some(),
            self.evidence.is_some() || other.evidence.is_some(),
            self.recovery.is_some() || other.recovery.is_some(),
            self.limit.is_some() || other.limit.is_some(),
        ]
        .iter()
        .filter(|&&p| p)
        .count()
    }
}

/// Every change from `a` to `b`, clause by clause.
pub(super) fn compare(a: &Slots<'_>, b: &Slots<'_>) -> Vec<Change> {
    let mut out = Vec::new();
    motion(&mut out, a.motion, b.motion);
    match (a.speed, b.speed) {
        (Some(x), Some(y)) if quantity_eq(x, y) => {}
        (None, None) => {}
        (x, y) => out.push(Change {
            part: Part::Speed,
            what: "speed".into(),
            before: x.map(|q| show_quantity(q, y)),
            after: y.map(|q| show_quantity(q, x)),
        }),
    }
    comply::compare(&mut out, a.comply, b.comply);
    termination::until(&mut out, a.until, b.until);
    match (a.limit.map(|l| &l.distance), b.limit.map(|l| &l.distance)) {
        (Some(x), Some(y)) if quantity_eq(x, y) => {}
        (None, None) => {}
        (x, y) => out.push(change(
            Part::Limit,
            "limit distance",
            x.map(|q| show_quantity(q, y)),
            y.map(|q| show_quantity(q, x)),
        )),
    }
    evidence(&mut out, a.evidence, b.evidence);
    super::recovery::compare(&mut out, a.recovery, b.recovery);
    out
}

pub(super) fn change(
    part: Part,
    what: &str,
    before: Option<String>,
    after: Option<String>,
) -> Change {
    Change {
        part,
        what: what.into(),
        before,
        after,
    }
}

fn frame_name(frame: &Option<Ident>) -> &str {
    frame.as_ref().map_or("world", |f| f.name.as_str())
}

/// A motion clause as written, on one line.
pub(super) fn motion_text(item: &SubtaskItem) -> String {
    match item {
        SubtaskItem::Path(p) => {
            let points: Vec<String> = p.points.iter().map(printer::vector).collect();
            let unit = p
                .unit
                .as_ref()
                .map_or(String::new(), |u| format!(" {}", u.text));
            let frame = p
                .frame
                .as_ref()
                .map_or(String::new(), |f| format!(" in {}", f.name));
            format!(
                "path [{}]{unit}{frame} buffer {}",
                points.join(", "),
                printer::quantity(&p.buffer)
            )
        }
        SubtaskItem::Move(m) => match &m.target {
            MoveTarget::Along(d) => format!("move along {}", printer::direction(d)),
            MoveTarget::To { point, frame } => {
                let frame = frame
                    .as_ref()
                    .map_or(String::new(), |f| format!(" in {}", f.name));
                format!("move to {}{frame}", printer::vector_quantity(point))
            }
        },
        _ => String::new(),
    }
}

fn motion(out: &mut Vec<Change>, a: Option<&SubtaskItem>, b: Option<&SubtaskItem>) {
    match (a, b) {
        (None, None) => {}
        (Some(SubtaskItem::Path(pa)), Some(SubtaskItem::Path(pb))) => path(out, pa, pb),
        (Some(SubtaskItem::Move(ma)), Some(SubtaskItem::Move(mb))) => {
            match (&ma.target, &mb.target) {
                (MoveTarget::Along(da), MoveTarget::Along(db)) => {
                    if !direction_eq(da, db) {
                        out.push(change(
                            Part::Motion,
                            "move along",
                            Some(printer::direction(da)),
                            Some(printer::direction(db)),
                        ));
                    }
                }
                (
                    MoveTarget::To {
                        point: pa,
                        frame: fa,
                    },
                    MoveTarget::To {
                        point: pb,
                        frame: fb,
                    },
                ) => {
                    if !vector_quantity_eq(pa, pb) {
                        out.push(change(
                            Part::Motion,
                            "move to",
                            Some(show_vector_quantity(pa, Some(pb))),
                            Some(show_vector_quantity(pb, Some(pa))),
                        ));
                    }
                    if frame_name(fa) != frame_name(fb) {
                        out.push(frame_change("move to frame", fa, fb));
                    }
                }
                _ => out.push(whole_motion(a, b)),
            }
        }
        _ => out.push(whole_motion(a, b)),
    }
}

fn whole_motion(a: Option<&SubtaskItem>, b: Option<&SubtaskItem>) -> Change {
    change(
        Part::Motion,
        "motion",
        a.map(motion_text),
        b.map(motion_text),
    )
}

fn frame_change(what: &str, a: &Option<Ident>, b: &Option<Ident>) -> Change {
    change(
        Part::Motion,
        what,
        Some(frame_name(a).into()),
        Some(frame_name(b).into()),
    )
}

fn path(out: &mut Vec<Change>, a: &Path, b: &Path) {
    if frame_name(&a.frame) != frame_name(&b.frame) {
        out.push(frame_change("path frame", &a.frame, &b.frame));
    }
    let point_eq = |i: usize, j: usize| {
        values_eq(
            &a.points[i].components,
            &a.unit,
            &b.points[j].components,
            &b.unit,
        )
    };
    let show_a = |i: usize| show_point(&a.points[i], &a.unit, Some(&b.unit));
    let show_b = |j: usize| show_point(&b.points[j], &b.unit, Some(&a.unit));
    for edit in align::align(a.points.len(), b.points.len(), point_eq) {
        match edit {
            align::Edit::Same(..) => {}
            align::Edit::Changed(i, j) => out.push(change(
                Part::Motion,
                &format!("path point {}", j + 1),
                Some(show_a(i)),
                Some(show_b(j)),
            )),
            align::Edit::Removed(i) => out.push(change(
                Part::Motion,
                &format!("path point {}", i + 1),
                Some(show_a(i)),
                None,
            )),
            align::Edit::Added(j) => out.push(change(
                Part::Motion,
                &format!("path point {}", j + 1),
                None,
                Some(show_b(j)),
            )),
        }
    }
    if !quantity_eq(&a.buffer, &b.buffer) {
        out.push(change(
            Part::Motion,
            "path buffer",
            Some(show_quantity(&a.buffer, Some(&b.buffer))),
            Some(show_quantity(&b.buffer, Some(&a.buffer))),
        ));
    }
}

fn evidence_value_eq(a: &EvidenceValue, b: &EvidenceValue) -> bool {
    match (a, b) {
        (EvidenceValue::Scalar(a), EvidenceValue::Scalar(b)) => quantity_eq(a, b),
        (EvidenceValue::Vector(a), EvidenceValue::Vector(b)) => vector_quantity_eq(a, b),
        _ => false,
    }
}

fn show_evidence(v: &EvidenceValue, other: Option<&EvidenceValue>) -> String {
    match (v, other) {
        (EvidenceValue::Scalar(q), Some(EvidenceValue::Scalar(o))) => show_quantity(q, Some(o)),
        (EvidenceValue::Vector(q), Some(EvidenceValue::Vector(o))) => {
            show_vector_quantity(q, Some(o))
        }
        (EvidenceValue::Scalar(q), _) => show_quantity(q, None),
        (EvidenceValue::Vector(q), _) => show_vector_quantity(q, None),
    }
}

/// Evidence entries by key; their order carries no meaning.
fn evidence(out: &mut Vec<Change>, a: Option<&Evidence>, b: Option<&Evidence>) {
    let ea: &[EvidenceEntry] = a.map_or(&[], |e| &e.entries);
    let eb: &[EvidenceEntry] = b.map_or(&[], |e| &e.entries);
    let find = |entries: &'_ [EvidenceEntry], key: &str| {
        entries
            .iter()
            .find(|e| e.key.name == key)
            .map(|e| e.value.clone())
    };
    for entry in ea {
        let what = format!("evidence {}", entry.key.name);
        match find(eb, &entry.key.name) {
            Some(v) if evidence_value_eq(&entry.value, &v) => {}
            Some(v) => out.push(change(
                Part::Evidence,
                &what,
                Some(show_evidence(&entry.value, Some(&v))),
                Some(show_evidence(&v, Some(&entry.value))),
            )),
            None => out.push(change(
                Part::Evidence,
                &what,
                Some(show_evidence(&entry.value, None)),
                None,
            )),
        }
    }
    for entry in eb {
        if find(ea, &entry.key.name).is_none() {
            out.push(change(
                Part::Evidence,
                &format!("evidence {}", entry.key.name),
                None,
                Some(show_evidence(&entry.value, None)),
            ));
        }
    }
}
