//! Checks against a robot model (URDF chain) and a target profile: every
//! point and straight move reachable within joint limits (E0401), the
//! orientation a 5-axis arm drops (E0402, a warning), joint speeds (E0403),
//! the robot named by the script (E0405), what the target can sense (E0501).

use super::span_of;
use crate::diagnostics::{Code, Diagnostic, Severity};
use crate::plan::{
    Motion, Plan, PointFrame, Recovery, RecoveryAction, RetractPoint, Subtask, Termination,
};
use crate::syntax::ast::{File, SubtaskItem, TaskItem};
use crate::syntax::Span;
use nalgebra::{Point3, UnitQuaternion, Vector3};
use phd_kinematics::{Chain, IkOptions, IkOutcome, IkTarget, RobotModel};

/// What a target can sense. The targets crate builds it from a target
/// profile (`targets/profiles/*.toml`); the compiler knows no target.
#[derive(Debug, Clone, PartialEq)]
pub struct Capabilities {
    /// The profile's name, for messages.
    pub name: String,
    pub senses_force: bool,
    /// A binary contact input that a force predicate may stand for, and
    /// that tells the loss of a pressed contact.
    pub contact_input: bool,
    pub senses_velocity: bool,
}

/// Loads the chain from URDF text (`origin` names it in messages); a model
/// that gives no single chain is an E0404 report at the script's `robot`.
pub fn load_chain(
    urdf: &str,
    origin: &str,
    base: Option<&str>,
    tip: Option<&str>,
    file: &File,
) -> Result<(Chain, String), Diagnostic> {
    let model =
        RobotModel::parse(urdf).and_then(|m| Ok((m.chain(base, tip)?, m.name().to_string())));
    model.map_err(|e| {
        let items = file.task.iter().flat_map(|t| &t.body.items);
        let span = items
            .filter(|i| matches!(i.kind, TaskItem::Robot(_)))
            .map(|i| i.span)
            .next()
            .unwrap_or(Span::DETACHED);
        Diagnostic::error(Code::RobotModel, format!("{origin}: {e}"))
            .with_label(span, "checked against this model")
            .with_help("name the chain with --base and --tip (the message lists the candidates)")
    })
}

/// Sampling step along straight moves, mm.
const STEP_MM: f64 = 5.0;
/// An orientation error the arm may leave, rad (1°).
const ORIENTATION_SLACK_RAD: f64 = 0.017_453_3;

fn fmt_point(p: &Point3<f64>) -> String {
    format!("[{:.1}, {:.1}, {:.1}] mm", p.x, p.y, p.z)
}

/// Compares the script's `robot` with the model's name, ignoring case and
/// treating every other character than a letter or digit as `_` (a script
/// name is an identifier; URDF names may hold `-` or `.`).
pub fn same_robot(a: &str, b: &str) -> bool {
    let norm = |s: &str| -> String {
        s.chars()
            .map(|c| {
                if c.is_ascii_alphanumeric() {
                    c.to_ascii_lowercase()
                } else {
                    '_'
                }
            })
            .collect()
    };
    norm(a) == norm(b)
}

/// Runs the robot and target checks. `plan` is the lowering of `file`.
pub fn check_robot(file: &File, plan: &Plan, chain: &Chain, model_name: &str) -> Vec<Diagnostic> {
    let mut out = Vec::new();
    let Some(task) = &file.task else { return out };
    let chain = chain.clone().with_tool_offset_mm(plan.tool_offset_mm);
    for item in &task.body.items {
        if let TaskItem::Robot(r) = &item.kind {
            if !same_robot(&r.name, model_name) {
                out.push(
                    Diagnostic::error(Code::RobotMismatch, format!("the script is for `{}`, the model is `{model_name}`", r.name))
                        .with_label(r.span, format!("written for `{}`", r.name))
                        .with_help("check against the script's robot, or re-analyse the demonstrations for this one"),
                );
            }
        }
    }
    let mut cursor: Option<Point3<f64>> = None;
    let mut seed: Option<Vec<f64>> = None;
    for (g, s) in super::subtasks(file, plan) {
        let motion_span = span_of(g, |k| {
            matches!(k, SubtaskItem::Path(_) | SubtaskItem::Move(_))
        });
        let comply_span = span_of(g, |k| matches!(k, SubtaskItem::Comply(_)));
        let points = world_points(s, cursor);
        let column = BaseColumn::of(&chain);
        // The cursor (the previous subtask's end) was checked there.
        let own = &points[usize::from(cursor.is_some()).min(points.len())..];
        let mut inside = None;
        if let Some((i, p)) = own
            .iter()
            .enumerate()
            .find(|(_, p)| column.excludes(p).is_some())
        {
            let at = point_span(g, i).unwrap_or(motion_span);
            out.push(inside_robot(&s.name, p, &column, at));
            inside = Some(at);
        }
        let offset = usize::from(cursor.is_some());
        let mut sub = SubtaskCheck {
            chain: &chain,
            out: &mut out,
            seed: seed.clone(),
            name: &s.name,
            span: motion_span,
            inside,
            point_spans: (0..points.len())
                .map(|k| k.checked_sub(offset).and_then(|i| point_span(g, i)))
                .collect(),
        };
        sub.reach(&points, s.speed_mm_s);
        if let Some(r) = plan.recovery_for(s) {
            let mut from = points.clone();
            from.extend(end_of(s, cursor, &points));
            sub.recovery_reach(r, &from, cursor);
        }
        if let (Some(c), Some(first)) = (&s.compliance, points.first()) {
            sub.orientation(first, c.rotation * Vector3::y(), comply_span);
        }
        seed = sub.seed.take();
        cursor = end_of(s, cursor, &points);
    }
    out
}

/// The space the arm's own base occupies: the half-space below its
/// mounting plane (z < 0 in the base frame) and a column on the first
/// joint's axis from that plane up to the shoulder (the second joint).
struct BaseColumn {
    height_mm: f64,
    radius_mm: f64,
}

/// The narrowest base column assumed, mm: the RV-M1's base is 180 mm wide.
const MIN_BASE_RADIUS_MM: f64 = 60.0;

impl BaseColumn {
    fn of(chain: &Chain) -> BaseColumn {
        let joints = chain.joints();
        let shoulder = match joints {
            [first, second, ..] => (first.origin * second.origin).translation.vector,
            [first] => first.origin.translation.vector,
            [] => Vector3::zeros(),
        };
        BaseColumn {
            height_mm: shoulder.z.max(0.0),
            radius_mm: shoulder.xy().norm().max(MIN_BASE_RADIUS_MM),
        }
    }

    /// Whether `p` lies over the column's footprint.
    fn contains_xy(&self, p: &Point3<f64>) -> bool {
        p.xy().coords.norm() < self.radius_mm
    }

    /// Why `p` lies in the base's space, if it does.
    fn excludes(&self, p: &Point3<f64>) -> Option<&'static str> {
        if p.z < 0.0 {
            Some("below the mounting plane z = 0")
        } else if p.z < self.height_mm && p.xy().coords.norm() < self.radius_mm {
            Some("inside the base column")
        } else {
            None
        }
    }
}

fn inside_robot(name: &str, p: &Point3<f64>, column: &BaseColumn, span: Span) -> Diagnostic {
    let why = column.excludes(p).unwrap_or_default();
    let message = format!("subtask `{name}`: {} is {why} of the robot", fmt_point(p));
    // Below the mounting plane is only a warning: a workpiece beside a
    // pedestal or off a table edge is reachable there (the shipped worlds
    // place corner's floor 50 mm below the RV-M1's base). The base column
    // is always the arm itself.
    let diagnostic = if p.z < 0.0 && !column.contains_xy(p) {
        let mut d = Diagnostic::error(Code::InsideRobot, message).with_note(
            "reachable only if the arm stands higher than the workpiece (a pedestal, a table edge)",
        );
        d.severity = Severity::Warning;
        d
    } else {
        Diagnostic::error(Code::InsideRobot, message)
    };
    diagnostic
    .with_label(span, why)
    .with_note(format!(
        "the base column: {:.0} mm around the first joint's axis, up to the shoulder at z = {:.0} mm",
        column.radius_mm, column.height_mm
    ))
    .with_help("points are in the robot's base frame: move them above the mounting plane and away from the base")
}

/// Checks that the target can sense what every predicate needs.
pub fn check_target(file: &File, plan: &Plan, target: &Capabilities) -> Vec<Diagnostic> {
    let mut out = Vec::new();
    for (g, s) in super::subtasks(file, plan) {
        sensing(
            &mut out,
            s,
            target,
            span_of(g, |k| matches!(k, SubtaskItem::Until(_))),
        );
    }
    out
}

/// The subtask's motion as world points (with the start when known).
fn world_points(s: &Subtask, cursor: Option<Point3<f64>>) -> Vec<Point3<f64>> {
    let rotation = s.compliance.as_ref().map(|c| c.rotation);
    let place = |frame: PointFrame, p: &Vector3<f64>| match (frame, cursor, rotation) {
        (PointFrame::World, _, _) => Some(Point3::from(*p)),
        (PointFrame::Constraint, Some(c), Some(r)) => Some(c + r * p),
        // `in start` without `comply`: world axes from the start.
        (PointFrame::Constraint, Some(c), None) => Some(c + p),
        // Relative to a start we cannot know before run time.
        _ => None,
    };
    let mut points: Vec<Point3<f64>> = cursor.into_iter().collect();
    match &s.motion {
        Motion::Path {
            frame, points_mm, ..
        } => points.extend(points_mm.iter().filter_map(|p| place(*frame, p))),
        Motion::To { frame, point_mm } => points.extend(place(*frame, point_mm)),
        Motion::Along { .. } | Motion::Hold => {}
    }
    points
}

/// Where the subtask leaves the tool, when it can be known before running.
fn end_of(s: &Subtask, cursor: Option<Point3<f64>>, points: &[Point3<f64>]) -> Option<Point3<f64>> {
    match &s.motion {
        Motion::Along { direction } => {
            let d = s.until.iter().find_map(|t| match t {
                Termination::Distance { threshold_mm, .. } => Some(*threshold_mm),
                _ => None,
            })?;
            cursor.map(|c| c + direction * d)
        }
        Motion::Hold => cursor,
        _ => points.last().copied().or(cursor),
    }
}

struct SubtaskCheck<'a> {
    chain: &'a Chain,
    out: &'a mut Vec<Diagnostic>,
    seed: Option<Vec<f64>>,
    name: &'a str,
    span: Span,
    /// A point already reported inside the robot (E0406): not again as E0401.
    inside: Option<Span>,
    /// The span of each point of the motion as written (None for the start).
    point_spans: Vec<Option<Span>>,
}

/// The span of the `i`-th point a subtask's motion writes.
fn point_span(g: &crate::syntax::ast::Guarded, i: usize) -> Option<Span> {
    use crate::syntax::ast::{Move, MoveTarget};
    g.body.items.iter().find_map(|item| match &item.kind {
        SubtaskItem::Path(p) => p.points.get(i).map(|v| v.span),
        SubtaskItem::Move(Move {
            target: MoveTarget::To { point, .. },
            ..
        }) if i == 0 => Some(point.span),
        _ => None,
    })
}

impl SubtaskCheck<'_> {
    fn options(&self) -> IkOptions {
        IkOptions {
            seed: self.seed.clone(),
            ..IkOptions::default()
        }
    }

    fn reach(&mut self, points: &[Point3<f64>], speed_mm_s: Option<f64>) {
        if let [only] = points {
            match self
                .chain
                .inverse_kinematics(&IkTarget::position_mm(*only), &self.options())
            {
                IkOutcome::Reachable(sol) => self.seed = Some(sol.joints),
                IkOutcome::Unreachable(why) => self.unreachable(only, &why.to_string(), None, 0),
            }
            return;
        }
        for (k, pair) in points.windows(2).enumerate() {
            match self
                .chain
                .straight_move(pair[0], pair[1], None, STEP_MM, &self.options())
            {
                Ok(mv) => {
                    if let Some(v) = speed_mm_s {
                        let direction = (pair[1] - pair[0])
                            .try_normalize(1e-9)
                            .unwrap_or_else(Vector3::zeros);
                        for sample in &mv.samples {
                            let speeds =
                                self.chain
                                    .joint_speeds_for(&sample.joints, direction * v, None);
                            if let Some(w) = speeds.worst {
                                self.too_fast(&sample.position_mm, v, &w.to_string());
                                return;
                            }
                        }
                    }
                    self.seed = mv.samples.last().map(|s| s.joints.clone());
                }
                Err(failure) => {
                    let along =
                        (failure.fraction > 0.0).then_some((pair[0], pair[1], failure.fraction));
                    self.unreachable(
                        &failure.position_mm,
                        &failure.reason.to_string(),
                        along,
                        k + 1,
                    );
                    return;
                }
            }
        }
    }

    /// A failure may leave the tool at any point of the subtask: from each
    /// one known before the run, every retract must be a reachable straight
    /// move (E0401), like the subtask's own motion.
    fn recovery_reach(
        &mut self,
        recovery: &Recovery,
        from: &[Point3<f64>],
        start: Option<Point3<f64>>,
    ) {
        for &origin in from {
            let mut at = origin;
            for action in &recovery.actions {
                let (to, source) = match action {
                    RecoveryAction::RetractAlong {
                        direction,
                        distance_mm,
                        source,
                        ..
                    } => (at + direction * *distance_mm, source),
                    RecoveryAction::RetractTo {
                        target: RetractPoint::World { point_mm },
                        source,
                        ..
                    } => (Point3::from(*point_mm), source),
                    RecoveryAction::RetractTo { source, .. } => match start {
                        Some(s) => (s, source),
                        None => return, // where the subtask began is known only at run time
                    },
                    RecoveryAction::Stop { .. } => break,
                    _ => continue,
                };
                if let Err(failure) =
                    self.chain
                        .straight_move(at, to, None, STEP_MM, &self.options())
                {
                    let span = Span::new(source.start as usize..source.end as usize);
                    self.out.push(
                        Diagnostic::error(
                            Code::Unreachable,
                            format!(
                                "subtask `{}`: its recovery's retract from {} to {} is unreachable",
                                self.name,
                                fmt_point(&at),
                                fmt_point(&to)
                            ),
                        )
                        .with_label(span, failure.reason.to_string())
                        .with_note(format!("it fails at {}", fmt_point(&failure.position_mm)))
                        .with_help("retract less far, or towards the arm"),
                    );
                    return;
                }
                at = to;
            }
        }
    }

    fn unreachable(
        &mut self,
        p: &Point3<f64>,
        why: &str,
        along: Option<(Point3<f64>, Point3<f64>, f64)>,
        point: usize,
    ) {
        // The point that cannot be reached, or the segment's end it fails on.
        let at = self
            .point_spans
            .get(point)
            .copied()
            .flatten()
            .unwrap_or(self.span);
        if self.inside.is_some_and(|i| i.same_location(at)) {
            return;
        }
        let mut d = Diagnostic::error(
            Code::Unreachable,
            format!("subtask `{}`: {} is unreachable", self.name, fmt_point(p)),
        )
        .with_label(at, why.to_string());
        if let Some((a, b, f)) = along {
            d = d.with_note(format!(
                "{:.0} % of the way from {} to {}",
                f * 100.0,
                fmt_point(&a),
                fmt_point(&b)
            ));
        }
        self.out.push(d.with_help(
            "move the points inside the arm's workspace, or check the tool offset and the URDF",
        ));
    }

    fn too_fast(&mut self, p: &Point3<f64>, v: f64, why: &str) {
        self.out.push(
            Diagnostic::error(
                Code::JointSpeed,
                format!(
                    "subtask `{}`: {v} mm/s needs a joint beyond its limit",
                    self.name
                ),
            )
            .with_label(self.span, format!("at {}: {why}", fmt_point(p)))
            .with_help("lower the subtask's `speed`"),
        );
    }

    /// The tool should press along the constraint's normal; a 5-axis arm
    /// may not manage that at this point.
    fn orientation(&mut self, p: &Point3<f64>, approach: Vector3<f64>, span: Span) {
        let Some(rotation) = UnitQuaternion::rotation_between(&Vector3::z(), &approach) else {
            return;
        };
        let target = IkTarget {
            position_mm: *p,
            orientation: Some(rotation),
        };
        if let IkOutcome::Reachable(sol) = self.chain.inverse_kinematics(&target, &self.options()) {
            if let Some(dropped) = sol.dropped.filter(|d| d.angle_rad > ORIENTATION_SLACK_RAD) {
                let mut d = Diagnostic::error(
                    Code::DroppedOrientation,
                    format!("subtask `{}`: the arm cannot point the tool along the constraint normal", self.name),
                )
                .with_label(span, dropped.to_string())
                .with_note(format!("the chain has {} joints; six are needed for an arbitrary orientation", self.chain.dof()))
                .with_help("the compliance must absorb the tilt, or the workpiece be turned towards the arm");
                d.severity = Severity::Warning;
                self.out.push(d);
            }
        }
    }
}

fn sensing(out: &mut Vec<Diagnostic>, s: &Subtask, t: &Capabilities, span: Span) {
    for term in &s.until {
        let missing = match term {
            Termination::Force { .. } if !t.senses_force && !t.contact_input => Some("force"),
            Termination::Velocity { .. }
                if !(t.senses_velocity || t.contact_input && s.is_contact_loss(term)) =>
            {
                Some("velocity")
            }
            _ => None,
        };
        if let Some(what) = missing {
            out.push(
                Diagnostic::error(Code::TargetCannotSense, format!("target `{}` cannot sense {what}", t.name))
                    .with_label(span, format!("subtask `{}` ends on a {what} predicate", s.name))
                    .with_help(format!("use a distance, time or target-region predicate, or a target that senses {what}")),
            );
        }
    }
}
