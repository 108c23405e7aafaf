//! The lowered plans of both scripts, when they lower: a change of notation
//! that lowers to the same plan (a named direction and the same vector
//! written out, `>` and `>=` on a stiffness, `across` and `y`, `z`) is no
//! change to the robot, so it is dropped from the diff.

use super::normalise::close;
use super::{Change, Part};
use crate::plan::{self, Compliance, Motion, Plan, StiffnessRange, Termination};
use crate::syntax::ast::File;
use nalgebra::{Matrix3, Vector3};

/// Each script's lowered subtasks in order, when the script lowers.
pub(super) struct Plans {
    a: Option<Vec<plan::Subtask>>,
    b: Option<Vec<plan::Subtask>>,
}

fn subtasks(plan: Plan) -> Vec<plan::Subtask> {
    plan.steps
        .into_iter()
        .filter_map(|s| match s {
            plan::Step::Subtask(s) => Some(s),
            plan::Step::Grip { .. } => None,
        })
        .collect()
}

impl Plans {
    pub fn of(a: &File, source_a: &str, b: &File, source_b: &str) -> Plans {
        Plans {
            a: plan::lower(a, source_a).ok().map(subtasks),
            b: plan::lower(b, source_b).ok().map(subtasks),
        }
    }

    /// Whether the second script lowers: only then do its checks run far
    /// enough (evidence, E0306/E0307) for a missing diagnostic to mean "fixed".
    pub fn b_lowers(&self) -> bool {
        self.b.is_some()
    }

    /// Drops the changes of subtask `i` (first script) to `j` (second) whose
    /// clause lowers to the same plan on both sides.
    pub fn drop_notation(&self, i: usize, j: usize, changes: Vec<Change>) -> Vec<Change> {
        let (Some(sa), Some(sb)) = (
            self.a.as_ref().and_then(|s| s.get(i)),
            self.b.as_ref().and_then(|s| s.get(j)),
        ) else {
            return changes;
        };
        let same = |part: Part| match part {
            Part::Motion => motion_eq(&sa.motion, &sb.motion),
            Part::Speed => option_eq(sa.speed_mm_s, sb.speed_mm_s),
            Part::Comply => match (&sa.compliance, &sb.compliance) {
                (Some(x), Some(y)) => compliance_eq(x, y),
                (None, None) => true,
                _ => false,
            },
            Part::Until => {
                sa.until.len() == sb.until.len()
                    && sa
                        .until
                        .iter()
                        .zip(&sb.until)
                        .all(|(x, y)| termination_eq(x, y))
            }
            Part::Limit => option_eq(sa.distance_limit_mm, sb.distance_limit_mm),
            // The plan keeps only scalar evidence; the tree's comparison stands.
            Part::Evidence | Part::Task | Part::Recovery => false,
        };
        changes.into_iter().filter(|c| !same(c.part)).collect()
    }
}

fn option_eq(a: Option<f64>, b: Option<f64>) -> bool {
    match (a, b) {
        (Some(x), Some(y)) => close(x, y),
        (None, None) => true,
        _ => false,
    }
}

fn vec_eq(a: &Vector3<f64>, b: &Vector3<f64>) -> bool {
    a.iter().zip(b.iter()).all(|(x, y)| close(*x, *y))
}

fn option_vec_eq(a: &Option<Vector3<f64>>, b: &Option<Vector3<f64>>) -> bool {
    match (a, b) {
        (Some(x), Some(y)) => vec_eq(x, y),
        (None, None) => true,
        _ => false,
    }
}

fn motion_eq(a: &Motion, b: &Motion) -> bool {
    match (a, b) {
        (Motion::Hold, Motion::Hold) => true,
        (
            Motion::Path {
                frame: fa,
                points_mm: pa,
                buffer_mm: ba,
            },
            Motion::Path {
                frame: fb,
                points_mm: pb,
                buffer_mm: bb,
            },
        ) => {
            fa == fb
                && close(*ba, *bb)
                && pa.len() == pb.len()
                && pa.iter().zip(pb).all(|(x, y)| vec_eq(x, y))
        }
        (Motion::Along { direction: da }, Motion::Along { direction: db }) => vec_eq(da, db),
        (
            Motion::To {
                frame: fa,
                point_mm: pa,
            },
            Motion::To {
                frame: fb,
                point_mm: pb,
            },
        ) => fa == fb && vec_eq(pa, pb),
        _ => false,
    }
}

fn range_eq(a: &StiffnessRange, b: &StiffnessRange) -> bool {
    option_eq(a.min_n_per_mm, b.min_n_per_mm) && option_eq(a.max_n_per_mm, b.max_n_per_mm)
}

fn compliance_eq(a: &Compliance, b: &Compliance) -> bool {
    let (ra, rb): (&Matrix3<f64>, &Matrix3<f64>) = (a.rotation.matrix(), b.rotation.matrix());
    a.frame == b.frame
        && ra.iter().zip(rb.iter()).all(|(x, y)| close(*x, *y))
        && a.stiffness
            .iter()
            .zip(&b.stiffness)
            .all(|(x, y)| range_eq(x, y))
        && option_vec_eq(&a.nominal_force_n, &b.nominal_force_n)
}

fn termination_eq(a: &Termination, b: &Termination) -> bool {
    use Termination::*;
    match (a, b) {
        (
            Force {
                direction: da,
                comparison: ca,
                threshold_n: ta,
                after_mm: aa,
            },
            Force {
                direction: db,
                comparison: cb,
                threshold_n: tb,
                after_mm: ab,
            },
        )
        | (
            Velocity {
                direction: da,
                comparison: ca,
                threshold_mm_s: ta,
                after_mm: aa,
            },
            Velocity {
                direction: db,
                comparison: cb,
                threshold_mm_s: tb,
                after_mm: ab,
            },
        ) => {
            option_vec_eq(da, db)
                && ca == cb
                && close(*ta, *tb)
                && match (aa, ab) {
                    (Some(x), Some(y)) => close(*x, *y),
                    (None, None) => true,
                    _ => false,
                }
        }
        (
            Distance {
                comparison: ca,
                threshold_mm: ta,
            },
            Distance {
                comparison: cb,
                threshold_mm: tb,
            },
        ) => ca == cb && close(*ta, *tb),
        (
            Time {
                comparison: ca,
                threshold_s: ta,
            },
            Time {
                comparison: cb,
                threshold_s: tb,
            },
        ) => ca == cb && close(*ta, *tb),
        (
            Within {
                center_mm: ca,
                radius_mm: ra,
            },
            Within {
                center_mm: cb,
                radius_mm: rb,
            },
        ) => vec_eq(ca, cb) && close(*ra, *rb),
        _ => false,
    }
}
