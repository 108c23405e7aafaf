//! `on failure { … }` without a robot model: units, dimensions, directions,
//! named points. Speed against `supervise` and reach are in envelope.rs and
//! robot.rs, beside the same checks of the subtasks' own motions.

use super::quantities::*;
use super::{Checker, FrameScope};
use crate::diagnostics::{Code, Diagnostic, Severity};
use crate::syntax::ast::*;
use crate::syntax::Span;
use std::collections::HashMap;

impl Checker {
    /// `scope` is the subtask's comply frame (empty at task level): named
    /// directions resolve in it as they do for the subtask's own motion.
    pub(super) fn recovery(&mut self, r: &Recovery, scope: &FrameScope) {
        let mut seen = HashMap::new();
        let mut stopped = None;
        for item in &r.body.items {
            if let Some(stop) = stopped {
                self.after_stop(item.span, stop);
                stopped = None;
            }
            match &item.kind {
                RecoveryItem::Retract(t) => self.retract(t, scope),
                RecoveryItem::Grip(_) | RecoveryItem::Error => {}
                RecoveryItem::Wait(d) => {
                    self.positive(d, "the wait", TIME, false);
                }
                RecoveryItem::Stop => {
                    self.once(&mut seen, "`stop`", item.span, "`on failure`");
                    stopped = Some(item.span);
                }
            }
        }
    }

    fn after_stop(&mut self, at: Span, stop: Span) {
        let mut d = Diagnostic::error(
            Code::RecoveryAfterStop,
            "this recovery action comes after `stop` and never runs",
        )
        .with_label(at, "never runs")
        .with_label(stop, "the recovery ends here")
        .with_help("move it before `stop`, or delete it");
        d.severity = Severity::Warning;
        self.report(d);
    }

    fn retract(&mut self, t: &Retract, scope: &FrameScope) {
        self.positive(&t.speed, "the retract speed", VELOCITY, false);
        match &t.target {
            RetractTarget::Along {
                distance,
                direction,
                ..
            } => {
                self.positive(distance, "the retract distance", LENGTH, false);
                self.direction(direction, "the retract direction", scope);
            }
            RetractTarget::To(point) => {
                self.dimension(&point.vector, "the retract point", &[3]);
                self.unit(
                    f64::NAN,
                    &point.unit,
                    point.span,
                    "the retract point",
                    LENGTH,
                );
            }
            RetractTarget::Named(name) => {
                if !RETRACT_POINTS.contains(&name.name.as_str()) {
                    self.unknown(name, "point", RETRACT_POINTS);
                }
            }
        }
    }
}
