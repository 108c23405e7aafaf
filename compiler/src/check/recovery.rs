//! `on failure { … }` without a robot model: units, dimensions, directions,
//! named points. Speed against `supervise` and reach are in envelope.rs and
//! robot.rs, beside the same checks of the subtasks' own motions.

use super::quantities::*;
use super::{Checker, FrameScope};
use crate::syntax::ast::*;
use std::collections::HashMap;

impl Checker {
    /// `scope` is the subtask's comply frame (empty at task level): named
    /// directions resolve in it as they do for the subtask's own motion.
    pub(super) fn recovery(&mut self, r: &Recovery, scope: &FrameScope) {
        let mut seen = HashMap::new();
        for item in &r.body.items {
            match &item.kind {
                RecoveryItem::Retract(t) => self.retract(t, scope),
                RecoveryItem::Grip(_) | RecoveryItem::Error => {}
                RecoveryItem::Wait(d) => {
                    self.positive(d, "the wait", TIME, false);
                }
                RecoveryItem::Stop => self.once(&mut seen, "`stop`", item.span, "`on failure`"),
            }
        }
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
