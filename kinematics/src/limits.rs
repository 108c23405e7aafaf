//! Joint limits: which joint a configuration puts out of range and by how
//! much, and the 2π-equivalent angle that best fits a revolute joint's range.

use std::f64::consts::TAU;
use std::fmt;

use crate::chain::{Chain, JointKind};

/// A joint value outside the joint's range.
#[derive(Debug, Clone, PartialEq)]
pub struct LimitViolation {
    /// Index of the joint in the chain.
    pub joint_index: usize,
    /// The URDF joint name.
    pub joint: String,
    pub kind: JointKind,
    /// The value the pose needs (rad or mm).
    pub needed: f64,
    /// The joint's lower limit (rad or mm).
    pub lower: f64,
    /// The joint's upper limit (rad or mm).
    pub upper: f64,
}

impl LimitViolation {
    /// The limit that is crossed (rad or mm).
    pub fn limit(&self) -> f64 {
        if self.needed > self.upper {
            self.upper
        } else {
            self.lower
        }
    }

    /// How far beyond the crossed limit the needed value is (rad or mm, > 0).
    pub fn excess(&self) -> f64 {
        (self.needed - self.limit()).abs()
    }

    /// The excess as a fraction of the joint's range, to compare joints.
    fn relative_excess(&self) -> f64 {
        let range = self.upper - self.lower;
        if range > 0.0 {
            self.excess() / range
        } else {
            self.excess()
        }
    }
}

impl fmt::Display for LimitViolation {
    /// `joint `J2` would need 130.4°, limit 120.0°` (mm for a prismatic joint).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.kind.is_rotary() {
            write!(
                f,
                "joint `{}` would need {:.1}°, limit {:.1}°",
                self.joint,
                self.needed.to_degrees(),
                self.limit().to_degrees()
            )
        } else {
            write!(
                f,
                "joint `{}` would need {:.1} mm, limit {:.1} mm",
                self.joint,
                self.needed,
                self.limit()
            )
        }
    }
}

impl Chain {
    /// Every joint of `q` outside its limits, base to tip.
    pub fn limit_violations(&self, q: &[f64]) -> Vec<LimitViolation> {
        self.joints
            .iter()
            .zip(q)
            .enumerate()
            .filter(|(_, (j, &v))| v < j.lower || v > j.upper)
            .map(|(i, (j, &v))| LimitViolation {
                joint_index: i,
                joint: j.name.clone(),
                kind: j.kind,
                needed: v,
                lower: j.lower,
                upper: j.upper,
            })
            .collect()
    }

    /// True when every joint of `q` is within its limits.
    pub fn within_limits(&self, q: &[f64]) -> bool {
        self.joints
            .iter()
            .zip(q)
            .all(|(j, &v)| v >= j.lower && v <= j.upper)
    }

    /// Replaces each revolute angle by the 2π-equivalent angle (same pose)
    /// that is inside the range, or nearest to it.
    pub fn wrap_into_limits(&self, q: &mut [f64]) {
        for (j, v) in self.joints.iter().zip(q.iter_mut()) {
            if !j.kind.is_rotary() {
                continue;
            }
            if j.kind == JointKind::Continuous {
                *v -= TAU * (*v / TAU).round();
                continue;
            }
            let outside = |a: f64| (j.lower - a).max(a - j.upper).max(0.0);
            // Candidates: the turn that lands just above the lower limit, and
            // the turns either side of it.
            let base = *v - TAU * ((*v - j.lower) / TAU).floor();
            let best = [base - TAU, base, base + TAU]
                .into_iter()
                .min_by(|a, b| outside(*a).total_cmp(&outside(*b)));
            if let Some(best) = best {
                if outside(best) < outside(*v) {
                    *v = best;
                }
            }
        }
    }

    /// The single worst violation of `q` (largest excess relative to the
    /// joint's range) and the sum of relative excesses, after wrapping.
    pub(crate) fn worst_violation(&self, q: &[f64]) -> Option<(LimitViolation, f64)> {
        let violations = self.limit_violations(q);
        let total: f64 = violations.iter().map(LimitViolation::relative_excess).sum();
        violations
            .into_iter()
            .max_by(|a, b| a.relative_excess().total_cmp(&b.relative_excess()))
            .map(|w| (w, total))
    }

    /// Clamps every joint of `q` into its limits.
    pub(crate) fn clamp_to_limits(&self, q: &mut [f64]) {
        for (j, v) in self.joints.iter().zip(q.iter_mut()) {
            *v = v.clamp(j.lower, j.upper);
        }
    }
}
