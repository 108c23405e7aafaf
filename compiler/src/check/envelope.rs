//! Checks of a lowered script against its own `supervise` envelope and its
//! own targets: a task without the envelope (E0308), a nominal force or an
//! `until` force threshold the supervisor stops first (E0309), a speed it
//! stops first (E0310), an `until within` region the motion never enters
//! (E0312), a subtask that cannot end (E0311), and a recovery's retract at
//! or above the speed limit (E0315). These are the edits that check clean but end in a safety stop.

use super::subtasks;
use crate::diagnostics::{Code, Diagnostic};
use crate::plan::{Motion, Plan, PointFrame, Termination};
use crate::printer::number;
use crate::syntax::ast::*;
use crate::syntax::Span;
use crate::units::Unit;
use nalgebra::Vector3;

/// The supervise limits as written: value in base units and where.
#[derive(Default)]
struct Limits {
    force: Option<(f64, Span)>,
    speed: Option<(f64, Span)>,
}

fn base(q: &Quantity) -> f64 {
    q.unit
        .as_ref()
        .and_then(|u| Unit::parse(&u.text))
        .map_or(q.value, |u| u.to_base(q.value))
}

fn limits(task: &Task) -> Option<Limits> {
    let mut found = None;
    for item in &task.body.items {
        let TaskItem::Supervise(block) = &item.kind else {
            continue;
        };
        let limits = found.get_or_insert_with(Limits::default);
        for l in &block.items {
            if let Limit::Bound {
                signal, threshold, ..
            } = &l.kind
            {
                let entry = Some((base(threshold), l.span));
                match signal {
                    Signal::Force => limits.force = entry,
                    Signal::Velocity => limits.speed = entry,
                }
            }
        }
    }
    found
}

/// Runs the envelope and target checks over a lowered plan.
pub fn check(file: &File, plan: &Plan) -> Vec<Diagnostic> {
    let mut out = Vec::new();
    let Some(task) = &file.task else { return out };
    let Some(limits) = limits(task) else {
        for (g, s) in subtasks(file, plan) {
            can_end(&mut out, g);
            limit_before_end(&mut out, g, s);
        }
        out.push(
            Diagnostic::error(Code::MissingSupervise, format!("task `{}` has no `supervise` block", task.name.name))
                .with_label(task.name.span, "nothing stops this task on over-force or over-speed")
                .with_help("add `supervise { force < F N  speed < V mm/s }` with the largest force and speed of the demonstrations"),
        );
        return out;
    };
    for (g, s) in subtasks(file, plan) {
        can_end(&mut out, g);
        limit_before_end(&mut out, g, s);
        for item in &g.body.items {
            match &item.kind {
                SubtaskItem::Comply(c) => nominal_force(&mut out, &g.name.name, c, &limits),
                SubtaskItem::Until(u) => until_forces(&mut out, &g.name.name, u, &limits),
                SubtaskItem::Speed(q) => speed(&mut out, &g.name.name, q, &limits),
                SubtaskItem::Recovery(r) => {
                    recovery_speeds(&mut out, &format!("subtask `{}`", g.name.name), r, &limits)
                }
                _ => {}
            }
        }
        target_reached(&mut out, g, s);
        if let Some(b) = plan.supervision.workspace {
            inside_workspace(&mut out, g, s, &b);
        }
    }
    for item in &task.body.items {
        if let TaskItem::Recovery(r) = &item.kind {
            recovery_speeds(&mut out, "the task", r, &limits);
        }
    }
    out
}

/// The world points a subtask names, each with the span it is written at:
/// path points and a `move to` target (in the world frame), `within` centres.
fn placed_points(g: &Guarded, s: &crate::plan::Subtask) -> Vec<(Vector3<f64>, Span)> {
    let mut spans: Vec<Span> = Vec::new();
    for item in &g.body.items {
        match &item.kind {
            SubtaskItem::Path(p) => spans.extend(p.points.iter().map(|v| v.span)),
            SubtaskItem::Move(Move {
                target: MoveTarget::To { point, .. },
                ..
            }) => spans.push(point.vector.span),
            _ => {}
        }
    }
    let mut out: Vec<(Vector3<f64>, Span)> = world_points(&s.motion)
        .map(|(points, _)| points.into_iter().zip(spans).collect())
        .unwrap_or_default();
    let centres = g.body.items.iter().filter_map(|i| match &i.kind {
        SubtaskItem::Until(u) => Some(u),
        _ => None,
    });
    let centre_spans = centres
        .flat_map(|u| &u.predicates)
        .filter_map(|p| match &p.kind {
            PredicateKind::Within { center, .. } => Some(center.span),
            _ => None,
        });
    let within = s.until.iter().filter_map(|t| match t {
        Termination::Within { center_mm, .. } => Some(*center_mm),
        _ => None,
    });
    out.extend(within.zip(centre_spans));
    out
}

/// Every placed point inside the `supervise` workspace (E0321).
fn inside_workspace(
    out: &mut Vec<Diagnostic>,
    g: &Guarded,
    s: &crate::plan::Subtask,
    b: &crate::plan::WorkspaceBox,
) {
    let show = |v: &Vector3<f64>| format!("[{}, {}, {}]", number(v.x), number(v.y), number(v.z));
    for (p, at) in placed_points(g, s) {
        if b.contains(&p) {
            continue;
        }
        out.push(
            Diagnostic::error(
                Code::OutsideWorkspace,
                format!(
                    "subtask `{}`: the point {} mm lies outside the supervise workspace",
                    g.name.name,
                    show(&p)
                ),
            )
            .with_label(at, "outside the workspace box")
            .with_note(format!(
                "the workspace is {} to {} mm",
                show(&b.min_mm),
                show(&b.max_mm)
            ))
            .with_help("move the point into the box, or widen the workspace if the cell allows it"),
        );
    }
}

/// A retract runs under the same supervision: at or above the speed limit
/// the supervisor stops it as it starts (E0315).
fn recovery_speeds(out: &mut Vec<Diagnostic>, owner: &str, r: &Recovery, limits: &Limits) {
    let Some((limit, at)) = limits.speed else {
        return;
    };
    for item in &r.body.items {
        let RecoveryItem::Retract(t) = &item.kind else {
            continue;
        };
        let value = base(&t.speed);
        if value >= limit {
            out.push(
                Diagnostic::error(
                    Code::RecoverySpeedOverLimit,
                    format!(
                        "{owner}: the retract at {} mm/s is not below the supervise limit {} mm/s",
                        number(value),
                        number(limit)
                    ),
                )
                .with_label(
                    t.speed.span,
                    "the supervisor stops the recovery as it starts",
                )
                .with_label(at, "the speed limit")
                .with_help(
                    "retract slowly: well below the limit, as a recovery moves near a contact",
                ),
            );
        }
    }
}

/// A subtask must move (a motion and a speed) and stop (an `until`,
/// or a `move to` that ends at its point), or hold until a predicate.
pub(super) fn can_end(out: &mut Vec<Diagnostic>, g: &Guarded) {
    let has = |want: fn(&SubtaskItem) -> bool| g.body.items.iter().any(|i| want(&i.kind));
    if has(|k| matches!(k, SubtaskItem::Error)) {
        return; // its diagnostic was reported; no cascade
    }
    let motion = g
        .body
        .items
        .iter()
        .find(|i| matches!(i.kind, SubtaskItem::Path(_) | SubtaskItem::Move(_)));
    let until = has(|k| matches!(k, SubtaskItem::Until(_)));
    let speed = has(|k| matches!(k, SubtaskItem::Speed(_)));
    let ends_at_point = motion.is_some_and(|m| {
        matches!(
            &m.kind,
            SubtaskItem::Move(Move {
                target: MoveTarget::To { .. },
                ..
            })
        )
    });
    let (span, why, help) = match motion {
        None if !until => (
            g.name.span,
            "has no motion and no `until`: it would hold forever",
            "give it a motion with a speed and an `until`, or delete it",
        ),
        Some(m) if !speed => (
            m.span,
            "has a motion but no `speed`: it would never move",
            "add `speed V mm/s` below the supervise speed limit",
        ),
        Some(m) if !until && !ends_at_point => (
            m.span,
            "has no `until`: this motion goes on until something stops it",
            "add an `until` (a force, a distance or a target region it moves into)",
        ),
        _ => return,
    };
    out.push(
        Diagnostic::error(
            Code::MotionCannotEnd,
            format!("subtask `{}` {why}", g.name.name),
        )
        .with_label(span, "cannot end")
        .with_help(help),
    );
}

/// A `limit distance` the subtask reaches before its `until distance` can
/// hold, or before a point of a path relative to its start (E0317): such a
/// subtask can only fail.
fn limit_before_end(out: &mut Vec<Diagnostic>, g: &Guarded, s: &crate::plan::Subtask) {
    let Some(limit_mm) = s.distance_limit_mm else {
        return;
    };
    let ends = s.until.iter().filter_map(|t| match t {
        Termination::Distance { threshold_mm, .. } => Some(*threshold_mm),
        _ => None,
    });
    let relative = match &s.motion {
        Motion::Path {
            frame: PointFrame::Constraint,
            points_mm,
            ..
        } => points_mm.iter().map(|p| p.norm()).collect(),
        Motion::To {
            frame: PointFrame::Constraint,
            point_mm,
        } => vec![point_mm.norm()],
        _ => Vec::new(),
    };
    let gates = s.until.iter().filter_map(|t| match t {
        Termination::Force {
            after_mm: Some(a), ..
        }
        | Termination::Velocity {
            after_mm: Some(a), ..
        } => Some(*a),
        _ => None,
    });
    let candidates = [
        ("its `until distance`", ends.fold(f64::NAN, f64::max)),
        ("the `after` of its `until`", gates.fold(f64::NAN, f64::max)),
        (
            "a point of its relative motion",
            relative.into_iter().fold(f64::NAN, f64::max),
        ),
    ];
    let Some((what, at_mm)) = candidates.into_iter().find(|(_, d)| *d >= limit_mm) else {
        return;
    };
    let span = g.body.items.iter().find_map(|i| match &i.kind {
        SubtaskItem::Limit(l) => Some(l.span),
        _ => None,
    });
    out.push(
        Diagnostic::error(
            Code::LimitBeforeEnd,
            format!(
                "subtask `{}` fails at its `limit distance` {} mm before {what} at {} mm",
                g.name.name,
                number(limit_mm),
                number(at_mm)
            ),
        )
        .with_label(span.unwrap_or(g.name.span), "reached first")
        .with_help("raise the limit past where the subtask ends, or end it sooner"),
    );
}

fn over_force(name: &str, what: &str, value: f64, at: Span, limit: (f64, Span)) -> Diagnostic {
    Diagnostic::error(
        Code::ForceOverLimit,
        format!(
            "subtask `{name}`: {what} {} N is not below the supervise limit {} N",
            number(value),
            number(limit.0)
        ),
    )
    .with_label(at, "the supervisor stops the task before this")
    .with_label(limit.1, "the force limit")
    .with_help(
        "lower it below the limit, or raise the limit if the demonstrations pressed that hard",
    )
}

fn nominal_force(out: &mut Vec<Diagnostic>, name: &str, c: &Comply, limits: &Limits) {
    let Some(limit) = limits.force else { return };
    for item in &c.body.items {
        if let ComplyItem::Force(f) = &item.kind {
            let value = base(&f.magnitude).abs();
            if value >= limit.0 {
                out.push(over_force(
                    name,
                    "the nominal force",
                    value,
                    f.magnitude.span,
                    limit,
                ));
            }
        }
    }
}

fn until_forces(out: &mut Vec<Diagnostic>, name: &str, u: &Until, limits: &Limits) {
    let Some(limit) = limits.force else { return };
    for p in &u.predicates {
        if let PredicateKind::Component {
            signal: Signal::Force,
            comparison: Comparison::Gt | Comparison::Ge,
            threshold,
            ..
        } = &p.kind
        {
            let value = base(threshold);
            if value >= limit.0 {
                out.push(over_force(
                    name,
                    "the `until` threshold",
                    value,
                    threshold.span,
                    limit,
                ));
            }
        }
    }
}

fn speed(out: &mut Vec<Diagnostic>, name: &str, q: &Quantity, limits: &Limits) {
    let Some((limit, at)) = limits.speed else {
        return;
    };
    let value = base(q);
    if value >= limit {
        out.push(
            Diagnostic::error(
                Code::SpeedOverLimit,
                format!(
                    "subtask `{name}`: speed {} mm/s is not below the supervise limit {} mm/s",
                    number(value),
                    number(limit)
                ),
            )
            .with_label(q.span, "the supervisor stops the task as this starts")
            .with_label(at, "the speed limit")
            .with_help("lower the speed below the limit, or raise the limit"),
        );
    }
}

/// The distance from `c` to the segment `a`–`b`; with `ray`, to the
/// half-line from `a` through `b` (a path goes on past its last point).
fn distance_to(c: &Vector3<f64>, a: &Vector3<f64>, b: &Vector3<f64>, ray: bool) -> f64 {
    let ab = b - a;
    let len2 = ab.norm_squared();
    if len2 == 0.0 {
        return (c - a).norm();
    }
    let t = ((c - a).dot(&ab) / len2).max(0.0);
    let t = if ray { t } else { t.min(1.0) };
    (c - (a + ab * t)).norm()
}

/// The world points of a motion the script fixes, when it fixes them.
fn world_points(motion: &Motion) -> Option<(Vec<Vector3<f64>>, bool)> {
    match motion {
        Motion::Path {
            frame: PointFrame::World,
            points_mm,
            ..
        } => Some((points_mm.clone(), true)),
        Motion::To {
            frame: PointFrame::World,
            point_mm,
        } => Some((vec![*point_mm], false)),
        _ => None,
    }
}

fn target_reached(out: &mut Vec<Diagnostic>, g: &Guarded, s: &crate::plan::Subtask) {
    let Some((points, goes_on)) = world_points(&s.motion) else {
        return;
    };
    let within = g.body.items.iter().find_map(|i| match &i.kind {
        SubtaskItem::Until(u) => u.predicates.iter().find_map(|p| match &p.kind {
            PredicateKind::Within { center, .. } => Some(center.span),
            _ => None,
        }),
        _ => None,
    });
    for t in &s.until {
        let Termination::Within {
            center_mm,
            radius_mm,
        } = t
        else {
            continue;
        };
        let last = points.len() - 1;
        let closest = match points.as_slice() {
            [only] => (center_mm - only).norm(),
            _ => points
                .windows(2)
                .enumerate()
                .map(|(i, w)| distance_to(center_mm, &w[0], &w[1], goes_on && i + 1 == last))
                .fold(f64::INFINITY, f64::min),
        };
        if closest > *radius_mm {
            let end = points[last];
            out.push(
                Diagnostic::error(
                    Code::TargetOffMotion,
                    format!(
                        "subtask `{}`: the motion passes {} mm from the `until within` centre, outside its {} mm",
                        g.name.name,
                        number((closest * 10.0).round() / 10.0),
                        number(*radius_mm)
                    ),
                )
                .with_label(within.unwrap_or(g.name.span), "the motion never enters this region")
                .with_note(format!(
                    "the motion ends at [{}, {}, {}] mm",
                    number(end.x),
                    number(end.y),
                    number(end.z)
                ))
                .with_help("move the target with the path's last point, or the point back to the target"),
            );
        }
    }
}
