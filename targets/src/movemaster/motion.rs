//! Lowering one subtask's motion: absolute straight moves through defined
//! positions for free motion, relative steps each followed by the contact
//! tests for guarded motion, relative steps in the constraint frame for
//! paths given relative to the subtask's start.

use super::command::Command;
use super::lower::{span, Lowering, Op, Origin};
use super::termination::tests_for;
use nalgebra::Vector3;
use phd_compiler::plan::{Motion, PointFrame, Subtask};
use phd_compiler::{Code, Diagnostic};

impl Lowering<'_> {
    pub(super) fn subtask(&mut self, s: &Subtask, at: &mut Option<Vector3<f64>>) {
        let file_line = s.source.line;
        let name = self.script_name;
        self.ops.push(Op::Comment(format!(
            "subtask {} ({name}:{file_line})",
            s.name
        )));
        self.mark_start(s.source);
        self.set_speed(s.speed_mm_s);
        let Some(tests) = tests_for(self, s) else {
            return;
        };
        let exit = self.label();
        let bound = tests.bound.unwrap_or(Origin::Subtask { subtask: s.source });
        let point = |index| Origin::Point {
            subtask: s.source,
            index,
        };
        let guarded = !tests.bits.is_empty();
        if guarded {
            self.need("TB", s.source);
        }
        let step = self.profile.guarded.step_mm;
        let travel = self.profile.guarded.max_travel_mm;
        let free_step = self.profile.coordinates.max_step_mm;
        let in_contact = s.compliance.is_some();
        match &s.motion {
            Motion::Hold => {
                if let Some(t) = tests.time_s {
                    self.need("TI", s.source);
                    self.cmd(Command::Timer((t * 10.0).round() as u32));
                }
            }
            Motion::To {
                frame: PointFrame::World,
                ..
            }
            | Motion::Path {
                frame: PointFrame::World,
                ..
            } if !guarded => {
                for (i, p) in motion_points(&s.motion).iter().enumerate() {
                    self.move_to(*at, p, point(i));
                    *at = Some(*p);
                }
            }
            Motion::Path {
                frame: PointFrame::World,
                points_mm,
                ..
            } => {
                // Guarded: straight moves to all but the last point, then
                // steps along the last segment and past its end.
                let Some((last, head)) = points_mm.split_last() else {
                    return self.unknown_direction(s);
                };
                // From where the subtask starts, when that is known.
                let run_mm = path_length(points_mm) + at.map_or(0.0, |a| (points_mm[0] - a).norm());
                for (i, p) in head.iter().enumerate() {
                    self.move_to(*at, p, point(i));
                    *at = Some(*p);
                }
                let from = head.last().copied().or(*at);
                match from {
                    Some(f) if (last - f).norm() > 1e-9 => {
                        let seg = last - f;
                        let extra = seg.normalize() * self.past_end_mm(s, run_mm);
                        self.steps(seg + extra, step, &tests.bits, exit, bound);
                        *at = None;
                        if !tests.ends_by_distance() {
                            self.jump_fail(s.source);
                        }
                    }
                    _ => self.unknown_direction(s),
                }
            }
            Motion::To {
                frame: PointFrame::World,
                ..
            } => self.unknown_direction(s),
            Motion::Along { direction } => {
                let length = tests
                    .distance_mm
                    .or(s.distance_limit_mm)
                    .unwrap_or_else(|| s.evidence.get("d").copied().unwrap_or(0.0) + travel);
                let st = if guarded || in_contact {
                    step
                } else {
                    free_step
                };
                self.steps(direction * length, st, &tests.bits, exit, bound);
                *at = None;
                if guarded && tests.distance_mm.is_none() {
                    self.jump_fail(s.source);
                }
            }
            Motion::Path {
                frame: PointFrame::Constraint,
                ..
            }
            | Motion::To {
                frame: PointFrame::Constraint,
                ..
            } => {
                let rot = s
                    .compliance
                    .as_ref()
                    .map(|c| c.rotation.into_inner())
                    .unwrap_or_else(nalgebra::Matrix3::identity);
                let pts = motion_points(&s.motion);
                let mut prev = Vector3::zeros();
                let past_end = self.past_end_mm(s, path_length(&[&[prev], &pts[..]].concat()));
                let st = if guarded || in_contact {
                    step
                } else {
                    free_step
                };
                let beyond = phd_compiler::plan::extension_direction(
                    &[&[Vector3::zeros()], &pts[..]].concat(),
                )
                .map(|d| rot * d);
                for (i, p) in pts.iter().enumerate() {
                    let mut seg = rot * (p - prev);
                    if let (true, true, Some(d)) = (i + 1 == pts.len(), guarded, beyond) {
                        seg += d * past_end;
                    }
                    if seg.norm() > 1e-9 {
                        self.steps(seg, st, &tests.bits, exit, bound);
                    }
                    prev = *p;
                }
                *at = None;
                if guarded && !tests.ends_by_distance() {
                    self.jump_fail(s.source);
                }
            }
        }
        self.ops.push(Op::Mark(exit));
        if let Some(d) = tests.follow_through_mm.filter(|d| d.norm() > 0.0) {
            self.ops.push(Op::Comment(
                "the pressed contact gave way: follow through".into(),
            ));
            self.steps(d, step, &[], exit, bound);
        }
    }

    /// How far a guarded path goes on past its last point: the profile's
    /// travel, cut so the whole run stays within the subtask's `limit
    /// distance` (a path's length bounds its distance from the start, so
    /// the steps run out no later than the limit).
    fn past_end_mm(&self, s: &Subtask, path_mm: f64) -> f64 {
        let travel = self.profile.guarded.max_travel_mm;
        s.distance_limit_mm
            .map_or(travel, |limit| travel.min((limit - path_mm).max(0.0)))
    }

    fn unknown_direction(&mut self, s: &Subtask) {
        self.diagnostics.push(
            Diagnostic::error(
                Code::TargetCannotSense,
                "a guarded move needs a known direction: a path of at least two points, or `move along`",
            )
            .with_label(span(s.source), "the direction of this move is only known at run time")
            .with_help("give the path its start point, or `move along` the direction of the contact"),
        );
    }
}

/// The points of a `to` or `path` motion (none for the others).
fn motion_points(m: &Motion) -> Vec<Vector3<f64>> {
    match m {
        Motion::To { point_mm, .. } => vec![*point_mm],
        Motion::Path { points_mm, .. } => points_mm.clone(),
        Motion::Hold | Motion::Along { .. } => Vec::new(),
    }
}

/// The length of a polyline, mm.
fn path_length(points_mm: &[Vector3<f64>]) -> f64 {
    points_mm.windows(2).map(|w| (w[1] - w[0]).norm()).sum()
}
