//! Lowering a checked tree to the plan: units to base units, frames to
//! rotations, named directions to world vectors.

use super::*;
use crate::check;
use crate::diagnostics::Diagnostic;
use crate::syntax::ast::{self, Direction, Ident, Quantity, UnitName};
use crate::units::Unit;

#[derive(Debug)]
pub enum LowerError {
    /// The script has errors; lowering needs a clean check.
    NotChecked(Vec<Diagnostic>),
    /// The file holds no task.
    NoTask,
}

impl std::fmt::Display for LowerError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LowerError::NotChecked(d) => {
                write!(f, "the script has {} error(s); run `phd check`", d.len())
            }
            LowerError::NoTask => f.write_str("the file holds no task"),
        }
    }
}

fn base(value: f64, unit: &Option<UnitName>) -> f64 {
    unit.as_ref()
        .and_then(|u| Unit::parse(&u.text))
        .map_or(value, |u| u.to_base(value))
}

fn q(q: &Quantity) -> f64 {
    base(q.value, &q.unit)
}

fn vec3(v: &[f64]) -> Vector3<f64> {
    Vector3::new(
        v.first().copied().unwrap_or(0.0),
        v.get(1).copied().unwrap_or(0.0),
        v.get(2).copied().unwrap_or(0.0),
    )
}

fn supervise(s: &mut Supervision, limit: &ast::Limit) {
    match limit {
        ast::Limit::Bound {
            signal: ast::Signal::Force,
            threshold,
            ..
        } => s.max_force_n = Some(q(threshold)),
        ast::Limit::Bound { threshold, .. } => s.max_speed_mm_s = Some(q(threshold)),
        ast::Limit::Workspace { min, max, unit } => {
            let corner = |v: &ast::Vector| vec3(&v.components).map(|c| base(c, unit));
            s.workspace = Some(WorkspaceBox {
                min_mm: corner(min),
                max_mm: corner(max),
            });
        }
        ast::Limit::Error => {}
    }
}

fn comparison(c: ast::Comparison) -> Comparison {
    match c {
        ast::Comparison::Lt => Comparison::Below,
        ast::Comparison::Le | ast::Comparison::Eq => Comparison::AtMost,
        ast::Comparison::Gt => Comparison::Above,
        ast::Comparison::Ge => Comparison::AtLeast,
    }
}

/// The comply frame of one subtask, resolved.
struct Scope {
    kind: FrameKind,
    rotation: Rotation3<f64>,
    normal: Option<Vector3<f64>>,
    direction: Option<Vector3<f64>>,
}

impl Scope {
    fn world() -> Scope {
        Scope {
            kind: FrameKind::World,
            rotation: Rotation3::identity(),
            normal: None,
            direction: None,
        }
    }

    fn of(frame: &ast::Frame) -> Scope {
        let kind = match frame.kind.name.as_str() {
            "surface" => FrameKind::Surface,
            "edge" => FrameKind::Edge,
            "tool" => FrameKind::Tool,
            _ => FrameKind::World,
        };
        let arg = |name: &str| {
            frame
                .args
                .iter()
                .find(|a| a.name.name == name)
                .map(|a| vec3(&a.vector.components).normalize())
        };
        let (normal, direction) = (arg("normal"), arg("direction"));
        Scope {
            kind,
            rotation: constraint_frame(kind, normal, direction),
            normal,
            direction,
        }
    }

    fn axis(&self, i: usize) -> Vector3<f64> {
        self.rotation.matrix().column(i).into_owned()
    }

    fn named(&self, n: &Ident) -> Vector3<f64> {
        match n.name.as_str() {
            "x" => self.axis(0),
            "z" => self.axis(2),
            "normal" => self.normal.unwrap_or_else(|| self.axis(1)),
            "direction" => self.direction.unwrap_or_else(|| self.axis(0)),
            _ => self.axis(1),
        }
    }

    fn direction(&self, d: &Direction) -> Vector3<f64> {
        match d {
            Direction::Vector(v) => vec3(&v.components).normalize(),
            Direction::Named(n) => self.named(n),
        }
    }

    /// A point as written: 2D points in a constraint frame lie in its x–z plane.
    fn point(&self, v: &[f64], unit: &Option<UnitName>) -> Vector3<f64> {
        let p = match v {
            [a, b] => Vector3::new(*a, 0.0, *b),
            _ => vec3(v),
        };
        p.map(|c| base(c, unit))
    }

    fn point_frame(&self, frame: &Option<Ident>) -> PointFrame {
        match frame {
            Some(f) if f.name != "world" => PointFrame::Constraint,
            _ => PointFrame::World,
        }
    }
}

/// Lowers a file that parsed and checked without errors.
pub fn lower(file: &ast::File, source: &str) -> Result<Plan, LowerError> {
    let problems = check::check(file);
    // Warnings (an action after `stop`, E0316) leave a plan to lower.
    if crate::diagnostics::has_errors(&problems) {
        return Err(LowerError::NotChecked(problems));
    }
    let task = file.task.as_ref().ok_or(LowerError::NoTask)?;
    let line_starts: Vec<u32> = std::iter::once(0)
        .chain(source.match_indices('\n').map(|(i, _)| i as u32 + 1))
        .collect();
    let line_of = |offset: u32| line_starts.partition_point(|&s| s <= offset) as u32;
    let src = |span: crate::Span| Source {
        line: line_of(span.start),
        start: span.start,
        end: span.end,
    };
    let mut plan = Plan {
        task: task.name.name.clone(),
        robot: None,
        tool_offset_mm: Vector3::zeros(),
        supervision: Supervision::default(),
        steps: Vec::new(),
        recovery: None,
    };
    for item in &task.body.items {
        match &item.kind {
            ast::TaskItem::Robot(r) => plan.robot = Some(r.name.clone()),
            ast::TaskItem::Tool(t) => {
                plan.tool_offset_mm =
                    vec3(&t.offset.vector.components).map(|c| base(c, &t.offset.unit))
            }
            ast::TaskItem::Supervise(block) => {
                for limit in &block.items {
                    supervise(&mut plan.supervision, &limit.kind);
                }
            }
            ast::TaskItem::Grip(g) => plan.steps.push(Step::Grip {
                close: g.action == ast::GripAction::Close,
                source: src(item.span),
            }),
            ast::TaskItem::Guarded(g) => {
                plan.steps
                    .push(Step::Subtask(subtask(g, src(item.span), &src)))
            }
            ast::TaskItem::Recovery(r) => {
                plan.recovery = Some(recovery(r, &Scope::world(), &src, src(item.span)))
            }
            ast::TaskItem::Error => {}
        }
    }
    Ok(plan)
}

fn subtask(g: &ast::Guarded, source: Source, src: &dyn Fn(crate::Span) -> Source) -> Subtask {
    let comply = g.body.items.iter().find_map(|i| match &i.kind {
        ast::SubtaskItem::Comply(c) => Some(c),
        _ => None,
    });
    let scope = comply.map_or_else(Scope::world, |c| Scope::of(&c.frame));
    let mut s = Subtask {
        name: g.name.name.clone(),
        source,
        motion: Motion::Hold,
        speed_mm_s: None,
        compliance: comply.map(|c| compliance(c, &scope)),
        until: Vec::new(),
        evidence: BTreeMap::new(),
        recovery: None,
        distance_limit_mm: None,
    };
    for item in &g.body.items {
        match &item.kind {
            ast::SubtaskItem::Path(p) => {
                s.motion = Motion::Path {
                    frame: scope.point_frame(&p.frame),
                    points_mm: p
                        .points
                        .iter()
                        .map(|v| scope.point(&v.components, &p.unit))
                        .collect(),
                    buffer_mm: q(&p.buffer),
                }
            }
            ast::SubtaskItem::Move(m) => {
                s.motion = match &m.target {
                    ast::MoveTarget::Along(d) => Motion::Along {
                        direction: scope.direction(d),
                    },
                    ast::MoveTarget::To { point, frame } => Motion::To {
                        frame: scope.point_frame(frame),
                        point_mm: scope.point(&point.vector.components, &point.unit),
                    },
                }
            }
            ast::SubtaskItem::Speed(v) => s.speed_mm_s = Some(q(v)),
            ast::SubtaskItem::Until(u) => {
                s.until = u
                    .predicates
                    .iter()
                    .map(|p| termination(p, &scope))
                    .collect()
            }
            ast::SubtaskItem::Evidence(e) => {
                for entry in &e.entries {
                    if let ast::EvidenceValue::Scalar(v) = &entry.value {
                        s.evidence.insert(entry.key.name.clone(), q(v));
                    }
                }
            }
            ast::SubtaskItem::Recovery(r) => {
                s.recovery = Some(recovery(r, &scope, src, src(item.span)))
            }
            ast::SubtaskItem::Limit(l) => s.distance_limit_mm = Some(q(&l.distance)),
            ast::SubtaskItem::Comply(_) | ast::SubtaskItem::Error => {}
        }
    }
    s
}

/// Named directions resolve in the subtask's comply frame (world at task
/// level); a `-` reverses them.
fn recovery(
    r: &ast::Recovery,
    scope: &Scope,
    src: &dyn Fn(crate::Span) -> Source,
    source: Source,
) -> Recovery {
    let actions = r
        .body
        .items
        .iter()
        .filter_map(|item| {
            let source = src(item.span);
            Some(match &item.kind {
                ast::RecoveryItem::Retract(t) => retract(t, scope, source),
                ast::RecoveryItem::Grip(g) => RecoveryAction::Grip {
                    close: g.action == ast::GripAction::Close,
                    source,
                },
                ast::RecoveryItem::Wait(d) => RecoveryAction::Wait {
                    duration_s: q(d),
                    source,
                },
                ast::RecoveryItem::Stop => RecoveryAction::Stop { source },
                ast::RecoveryItem::Error => return None,
            })
        })
        .collect();
    Recovery { source, actions }
}

fn retract(t: &ast::Retract, scope: &Scope, source: Source) -> RecoveryAction {
    let speed_mm_s = q(&t.speed);
    match &t.target {
        ast::RetractTarget::Along {
            distance,
            reversed,
            direction,
        } => {
            let sign = if *reversed { -1.0 } else { 1.0 };
            RecoveryAction::RetractAlong {
                direction: scope.direction(direction) * sign,
                distance_mm: q(distance),
                speed_mm_s,
                source,
            }
        }
        ast::RetractTarget::To(point) => RecoveryAction::RetractTo {
            target: RetractPoint::World {
                point_mm: vec3(&point.vector.components).map(|c| base(c, &point.unit)),
            },
            speed_mm_s,
            source,
        },
        ast::RetractTarget::Named(_) => RecoveryAction::RetractTo {
            target: RetractPoint::SubtaskStart,
            speed_mm_s,
            source,
        },
    }
}

fn compliance(c: &ast::Comply, scope: &Scope) -> Compliance {
    let mut stiffness = [StiffnessRange::default(); 3];
    let mut nominal = None;
    for item in &c.body.items {
        match &item.kind {
            ast::ComplyItem::Stiffness(bounds) => {
                for b in bounds {
                    let axes: &[usize] = match b.axis.name.as_str() {
                        "x" | "along" => &[0],
                        "y" | "normal" => &[1],
                        "z" => &[2],
                        _ => &[1, 2], // across: both constrained directions
                    };
                    let k = q(&b.value);
                    for &a in axes {
                        let r = &mut stiffness[a];
                        if matches!(
                            b.comparison,
                            ast::Comparison::Ge | ast::Comparison::Gt | ast::Comparison::Eq
                        ) {
                            r.min_n_per_mm = Some(r.min_n_per_mm.map_or(k, |m| m.max(k)));
                        }
                        if matches!(
                            b.comparison,
                            ast::Comparison::Le | ast::Comparison::Lt | ast::Comparison::Eq
                        ) {
                            r.max_n_per_mm = Some(r.max_n_per_mm.map_or(k, |m| m.min(k)));
                        }
                    }
                }
            }
            ast::ComplyItem::Force(f) => {
                let direction = match (&f.mode, &f.direction) {
                    // Into the frame's own constraint: along its y axis.
                    (ast::ForceMode::Into, Direction::Named(_)) => scope.axis(1),
                    (_, d) => scope.direction(d),
                };
                nominal = Some(direction * q(&f.magnitude));
            }
            ast::ComplyItem::Error => {}
        }
    }
    Compliance {
        frame: scope.kind,
        rotation: scope.rotation,
        stiffness,
        nominal_force_n: nominal,
    }
}

fn termination(p: &ast::Predicate, scope: &Scope) -> Termination {
    match &p.kind {
        ast::PredicateKind::Component {
            signal,
            direction,
            comparison: c,
            threshold,
            after,
        } => {
            let direction = direction.as_ref().map(|d| scope.direction(d));
            let after_mm = after.as_ref().map(q);
            match signal {
                ast::Signal::Force => Termination::Force {
                    direction,
                    comparison: comparison(*c),
                    threshold_n: q(threshold),
                    after_mm,
                },
                ast::Signal::Velocity => Termination::Velocity {
                    direction,
                    comparison: comparison(*c),
                    threshold_mm_s: q(threshold),
                    after_mm,
                },
            }
        }
        ast::PredicateKind::Distance {
            comparison: c,
            threshold,
        } => Termination::Distance {
            comparison: comparison(*c),
            threshold_mm: q(threshold),
        },
        ast::PredicateKind::Time {
            comparison: c,
            threshold,
        } => Termination::Time {
            comparison: comparison(*c),
            threshold_s: q(threshold),
        },
        ast::PredicateKind::Within { radius, center } => Termination::Within {
            center_mm: vec3(&center.vector.components).map(|c| base(c, &center.unit)),
            radius_mm: q(radius),
        },
    }
}
