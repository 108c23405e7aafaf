//! The checks that need no robot model: names, duplicates, units, vector
//! dimensions, unit directions, stiffness ranges, value ranges.
//! The robot-model and target checks build on these.

mod comply;
mod envelope;
pub mod evidence;
mod quantities;
mod recovery;
pub mod robot;

pub use quantities::UNIT_VECTOR_TOLERANCE;

use crate::diagnostics::{Code, Diagnostic};
use crate::syntax::ast::*;
use crate::syntax::Span;
use quantities::*;
use std::collections::HashMap;

/// Evidence keys and what each measures (grammar/LANGUAGE.md lists them).
pub const EVIDENCE_KEYS: &[(&str, Expect)] = &[
    ("demos", Expect::Dimensionless),
    ("detectability", Expect::Dimensionless),
    ("steady_max", FORCE_OR_VELOCITY),
    ("transition_min", FORCE_OR_VELOCITY),
    ("misalignment", ANGLE),
    ("theta_b", ANGLE),
    ("buffer", LENGTH),
    ("d", LENGTH),
    ("d_start", LENGTH),
    ("end_spread", LENGTH),
    ("path_length", LENGTH),
    ("shortest_demo", LENGTH),
    ("mean_demo", LENGTH),
    ("min_clearance", LENGTH),
    ("f_max", FORCE),
    ("mu", Expect::Dimensionless),
    ("duration", TIME),
];

/// What a script is checked against besides itself.
#[derive(Debug, Default)]
pub struct Against<'a> {
    /// URDF text, its name for messages, and the chain's base and tip links.
    pub urdf: Option<(&'a str, &'a str, Option<&'a str>, Option<&'a str>)>,
    pub target: Option<&'a robot::Capabilities>,
}

/// What [`check_program`] found, and what the backends build on.
#[derive(Debug)]
pub struct Checked {
    pub diagnostics: Vec<Diagnostic>,
    /// The lowered script, when it passed the robot-free checks.
    pub plan: Option<crate::plan::Plan>,
    /// The robot model's chain (without the tool), when one was loaded.
    pub chain: Option<phd_kinematics::Chain>,
}

/// Every check, in order: syntax, the robot-free checks, and (when those
/// pass, so the script lowers) the evidence, robot-model and target checks.
pub fn check_all(source: &str, against: &Against<'_>) -> Vec<Diagnostic> {
    check_program(source, against).diagnostics
}

/// [`check_all`], keeping the plan and the chain for a backend.
pub fn check_program(source: &str, against: &Against<'_>) -> Checked {
    let parsed = crate::parse(source);
    let mut checked = Checked {
        diagnostics: parsed.diagnostics,
        plan: None,
        chain: None,
    };
    checked.diagnostics.extend(check(&parsed.file));
    if crate::diagnostics::has_errors(&checked.diagnostics) {
        return checked;
    }
    let Ok(plan) = crate::plan::lower(&parsed.file, source) else {
        return checked;
    };
    let diagnostics = &mut checked.diagnostics;
    diagnostics.extend(envelope::check(&parsed.file, &plan));
    diagnostics.extend(evidence::check(&parsed.file, &plan));
    if let Some((urdf, origin, base, tip)) = against.urdf {
        match robot::load_chain(urdf, origin, base, tip, &parsed.file) {
            Ok((chain, name)) => {
                diagnostics.extend(robot::check_robot(&parsed.file, &plan, &chain, &name));
                checked.chain = Some(chain);
            }
            Err(d) => diagnostics.push(d),
        }
    }
    if let Some(t) = against.target {
        diagnostics.extend(robot::check_target(&parsed.file, &plan, t));
    }
    checked.plan = Some(plan);
    checked
}

/// Runs the robot-free checks on a parsed file.
pub fn check(file: &File) -> Vec<Diagnostic> {
    let mut checker = Checker::default();
    if let Some(task) = &file.task {
        checker.task(task);
    }
    checker.diagnostics
}

#[derive(Default)]
pub(crate) struct Checker {
    diagnostics: Vec<Diagnostic>,
}

/// The comply frame of the subtask being checked: what names it defines.
#[derive(Default, Clone)]
pub(crate) struct FrameScope {
    kind: Option<String>,
    has_normal: bool,
    has_direction: bool,
}

/// The script's subtasks beside their lowering: lowering keeps their order.
pub(crate) fn subtasks<'a>(
    file: &'a File,
    plan: &'a crate::plan::Plan,
) -> impl Iterator<Item = (&'a Guarded, &'a crate::plan::Subtask)> {
    let guarded = file
        .task
        .iter()
        .flat_map(|t| &t.body.items)
        .filter_map(|i| match &i.kind {
            TaskItem::Guarded(g) => Some(g),
            _ => None,
        });
    let lowered = plan.steps.iter().filter_map(|s| match s {
        crate::plan::Step::Subtask(s) => Some(s),
        _ => None,
    });
    guarded.zip(lowered)
}

/// The span of a subtask's first statement of a kind, or its name's.
pub(crate) fn span_of(g: &Guarded, want: fn(&SubtaskItem) -> bool) -> Span {
    g.body
        .items
        .iter()
        .find(|i| want(&i.kind))
        .map_or(g.name.span, |i| i.span)
}

fn known_list(names: &[&str]) -> String {
    names
        .iter()
        .map(|n| format!("`{n}`"))
        .collect::<Vec<_>>()
        .join(", ")
}

impl Checker {
    fn report(&mut self, d: Diagnostic) {
        self.diagnostics.push(d);
    }

    fn unknown(&mut self, ident: &Ident, what: &str, known: &[&str]) {
        self.report(
            Diagnostic::error(
                Code::UnknownIdentifier,
                format!("unknown {what} `{}`", ident.name),
            )
            .with_label(ident.span, format!("not a known {what}"))
            .with_help(
                match crate::diagnostics::suggest::closest(&ident.name, known.iter().copied()) {
                    Some(k) => format!("did you mean `{k}`? known here: {}", known_list(known)),
                    None => format!("known here: {}", known_list(known)),
                },
            ),
        );
    }

    /// Reports the second and later of several clauses that may appear once.
    fn once(
        &mut self,
        seen: &mut HashMap<&'static str, Span>,
        clause: &'static str,
        span: Span,
        scope: &str,
    ) {
        if let Some(first) = seen.get(clause) {
            self.report(
                Diagnostic::error(
                    Code::DuplicateClause,
                    format!("{scope} has more than one {clause}"),
                )
                .with_label(span, format!("second {clause}"))
                .with_label(*first, "first one here")
                .with_help(format!(
                    "keep one {clause}; combine predicates with `or`, bounds with `,`"
                )),
            );
        } else {
            seen.insert(clause, span);
        }
    }

    fn task(&mut self, task: &Task) {
        let mut seen = HashMap::new();
        let mut subtasks: HashMap<&str, Span> = HashMap::new();
        for item in &task.body.items {
            match &item.kind {
                TaskItem::Robot(_) => self.once(&mut seen, "`robot`", item.span, "the task"),
                TaskItem::Tool(tool) => {
                    self.once(&mut seen, "`tool`", item.span, "the task");
                    let o = &tool.offset;
                    self.dimension(&o.vector, "the tool offset", &[3]);
                    self.unit(f64::NAN, &o.unit, o.span, "the tool offset", LENGTH);
                }
                TaskItem::Supervise(block) => {
                    self.once(&mut seen, "`supervise`", item.span, "the task");
                    self.supervise(block);
                }
                TaskItem::Guarded(g) => {
                    if let Some(first) = subtasks.get(g.name.name.as_str()) {
                        self.report(
                            Diagnostic::error(Code::DuplicateSubtask, format!("subtask `{}` is defined twice", g.name.name))
                                .with_label(g.name.span, "second definition")
                                .with_label(*first, "first defined here")
                                .with_help("give each subtask its own name: names identify contact states in reports and diffs"),
                        );
                    } else {
                        subtasks.insert(&g.name.name, g.name.span);
                    }
                    self.guarded(g);
                }
                TaskItem::Recovery(r) => {
                    self.once(&mut seen, "`on failure`", item.span, "the task");
                    self.recovery(r, &FrameScope::default());
                }
                TaskItem::Grip(_) | TaskItem::Error => {}
            }
        }
    }

    fn supervise(&mut self, block: &Block<Limit>) {
        let mut seen = HashMap::new();
        for item in &block.items {
            match &item.kind {
                Limit::Bound {
                    signal, threshold, ..
                } => {
                    let (clause, what, expect) = match signal {
                        Signal::Force => ("force limit", "the force limit", FORCE),
                        Signal::Velocity => ("speed limit", "the speed limit", VELOCITY),
                    };
                    self.once(&mut seen, clause, item.span, "`supervise`");
                    self.positive(threshold, what, expect, false);
                }
                Limit::Workspace { min, max, unit } => {
                    self.once(&mut seen, "workspace", item.span, "`supervise`");
                    self.workspace(min, max, unit, item.span);
                }
                Limit::Error => {}
            }
        }
    }

    /// Two corners of three lengths each, the first below the second on
    /// every axis (E0303, E0203, E0320).
    fn workspace(&mut self, min: &Vector, max: &Vector, unit: &Option<UnitName>, span: Span) {
        let corners = self.dimension(min, "a workspace corner", &[3])
            & self.dimension(max, "a workspace corner", &[3]);
        let at = unit.as_ref().map_or(span, |u| u.span);
        self.unit(f64::NAN, unit, at, "the workspace", LENGTH);
        let empty: Vec<&str> = ["x", "y", "z"]
            .iter()
            .zip(min.components.iter().zip(&max.components))
            .filter(|(_, (a, b))| a >= b)
            .map(|(axis, _)| *axis)
            .collect();
        if corners && !empty.is_empty() {
            self.report(
                Diagnostic::error(
                    Code::EmptyWorkspace,
                    format!("the workspace box is empty along {}", empty.join(", ")),
                )
                .with_label(min.span, "the least corner")
                .with_label(max.span, "must be above this one on every axis")
                .with_help("write the box as `workspace [x_min, y_min, z_min] to [x_max, y_max, z_max] mm`"),
            );
        }
    }

    fn guarded(&mut self, g: &Guarded) {
        let mut seen = HashMap::new();
        let scope_name = format!("subtask `{}`", g.name.name);
        // The frame is known before the motion is checked, wherever it is written.
        let mut scope = FrameScope::default();
        for item in &g.body.items {
            if let SubtaskItem::Comply(c) = &item.kind {
                scope = self.frame(&c.frame);
            }
        }
        for item in &g.body.items {
            match &item.kind {
                SubtaskItem::Comply(c) => {
                    self.once(&mut seen, "`comply`", item.span, &scope_name);
                    self.comply_body(c, &scope);
                }
                SubtaskItem::Path(path) => {
                    self.once(
                        &mut seen,
                        "motion (`path` or `move`)",
                        item.span,
                        &scope_name,
                    );
                    self.path(path, &scope);
                }
                SubtaskItem::Move(m) => {
                    self.once(
                        &mut seen,
                        "motion (`path` or `move`)",
                        item.span,
                        &scope_name,
                    );
                    match &m.target {
                        MoveTarget::Along(d) => self.direction(d, "the move direction", &scope),
                        MoveTarget::To { point, frame } => {
                            let dims: &[usize] = if self.motion_frame(frame, &scope) {
                                &[2, 3]
                            } else {
                                &[3]
                            };
                            self.dimension(&point.vector, "the target point", dims);
                            self.unit(
                                f64::NAN,
                                &point.unit,
                                point.span,
                                "the target point",
                                LENGTH,
                            );
                        }
                    }
                }
                SubtaskItem::Speed(q) => {
                    self.once(&mut seen, "`speed`", item.span, &scope_name);
                    self.positive(q, "the speed", VELOCITY, false);
                }
                SubtaskItem::Until(u) => {
                    self.once(&mut seen, "`until`", item.span, &scope_name);
                    for p in &u.predicates {
                        self.predicate(p, &scope);
                    }
                }
                SubtaskItem::Evidence(e) => {
                    self.once(&mut seen, "`evidence`", item.span, &scope_name);
                    self.evidence(e);
                }
                SubtaskItem::Recovery(r) => {
                    self.once(&mut seen, "`on failure`", item.span, &scope_name);
                    self.recovery(r, &scope);
                }
                SubtaskItem::Limit(l) => {
                    self.once(&mut seen, "`limit`", item.span, &scope_name);
                    self.positive(&l.distance, "the distance limit", LENGTH, false);
                }
                SubtaskItem::Error => {}
            }
        }
    }

    /// `in F` after a path or target: `world`, the comply frame's kind, or
    /// (without `comply`) `start`: world axes from where the subtask
    /// starts, so free motion after a contact follows the workpiece.
    /// Returns whether the points are in a constraint frame (may be 2D).
    fn motion_frame(&mut self, frame: &Option<Ident>, scope: &FrameScope) -> bool {
        let Some(f) = frame else { return false };
        if f.name == "world" || (f.name == "start" && scope.kind.is_none()) {
            return false;
        }
        if scope.kind.as_deref() == Some(f.name.as_str()) {
            return true;
        }
        let mut known = vec!["world"];
        known.push(scope.kind.as_deref().unwrap_or("start"));
        self.unknown(f, "frame", &known);
        false
    }

    fn path(&mut self, path: &Path, scope: &FrameScope) {
        let in_frame = self.motion_frame(&path.frame, scope);
        if path.points.len() < 2 {
            self.report(
                Diagnostic::error(
                    Code::PathTooShort,
                    format!(
                        "a path needs two points or more, this one has {}",
                        path.points.len()
                    ),
                )
                .with_label(path.span, "too few points")
                .with_help("give the start and the target, or use `move to [..] mm`"),
            );
        }
        let dims: &[usize] = if in_frame { &[2, 3] } else { &[3] };
        if let Some(first) = path.points.first() {
            if self.dimension(first, "a path point", dims) {
                let n = first.components.len();
                for p in &path.points[1..] {
                    self.dimension(p, "every point of this path", &[n]);
                }
            }
        }
        let span = path.unit.as_ref().map_or(path.span, |u| u.span);
        self.unit(f64::NAN, &path.unit, span, "the path", LENGTH);
        self.positive(&path.buffer, "the buffer", LENGTH, true);
    }

    fn predicate(&mut self, p: &Predicate, scope: &FrameScope) {
        match &p.kind {
            PredicateKind::Component {
                signal,
                direction,
                threshold,
                after,
                ..
            } => {
                if let Some(d) = direction {
                    self.direction(d, "the predicate's direction", scope);
                }
                let (what, expect) = match signal {
                    Signal::Force => ("a force threshold", FORCE),
                    Signal::Velocity => ("a velocity threshold", VELOCITY),
                };
                self.quantity(threshold, what, expect);
                if let Some(after) = after {
                    self.positive(after, "the distance after which it counts", LENGTH, true);
                }
            }
            PredicateKind::Distance { threshold, .. } => {
                self.positive(threshold, "the distance", LENGTH, true);
            }
            PredicateKind::Time { threshold, .. } => {
                self.positive(threshold, "the time", TIME, true);
            }
            PredicateKind::Within { radius, center } => {
                self.positive(radius, "the target radius", LENGTH, false);
                self.dimension(&center.vector, "the target centre", &[3]);
                self.unit(
                    f64::NAN,
                    &center.unit,
                    center.span,
                    "the target centre",
                    LENGTH,
                );
            }
        }
    }

    fn evidence(&mut self, e: &Evidence) {
        let mut seen = HashMap::new();
        for entry in &e.entries {
            let Some(&(key, expect)) = EVIDENCE_KEYS.iter().find(|k| k.0 == entry.key.name) else {
                let keys: Vec<&str> = EVIDENCE_KEYS.iter().map(|k| k.0).collect();
                self.unknown(&entry.key, "evidence key", &keys);
                continue;
            };
            self.once(&mut seen, key, entry.span, "`evidence`");
            match &entry.value {
                EvidenceValue::Scalar(q) => {
                    self.quantity(q, &format!("evidence `{key}`"), expect);
                }
                EvidenceValue::Vector(v) => {
                    self.unit(
                        f64::NAN,
                        &v.unit,
                        v.span,
                        &format!("evidence `{key}`"),
                        expect,
                    );
                }
            }
        }
    }
}
