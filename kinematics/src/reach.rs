//! How far the tool point gets from the arm's fixed centre: the radius of
//! the runtime's workspace sphere and the inverse kinematics' quick "out of
//! reach" answer. The centre ([`Chain::reach_centre_mm`]) is the point of
//! the first joint's axis nearest the second joint: it never moves (for the
//! RV-M1, the iiwa and the Panda it is the shoulder). The sum of the link
//! lengths from the first joint's origin ([`Chain::link_sum_mm`]) is an
//! upper bound that also counts the column below the shoulder and ignores
//! the joint limits: 887 mm for the RV-M1 with its 105 mm gripper, against
//! 587 mm (482 mm to the flange) from the shoulder. [`Chain::reach_mm`] is
//! the largest distance from the centre the forward kinematics attains
//! within the joint limits, found by projected gradient ascent from many
//! starts.

use crate::chain::{Chain, JointKind};
use nalgebra::Translation3;
use std::sync::OnceLock;

/// Starts of the ascent: this many plus this many per joint (Halton points
/// over the joint ranges). Enough that a brute-force sample of a million
/// configurations of every shipped arm finds no farther tool point
/// (kinematics/tests/reach.rs).
const STARTS: usize = 16;
const STARTS_PER_JOINT: usize = 16;
const ITERATIONS: usize = 200;

/// The computed reach, kept with the chain: equal chains are equal whether
/// or not either has computed it.
#[derive(Debug, Clone, Default)]
pub(crate) struct ReachCache(OnceLock<f64>);

impl PartialEq for ReachCache {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl Chain {
    /// The largest distance of the tool point from [`Chain::reach_centre_mm`]
    /// within the joint limits, mm (a continuous joint turns all the way;
    /// an unlimited prismatic joint makes it the link sum). Computed once
    /// per chain and tool offset.
    pub fn reach_mm(&self) -> f64 {
        *self.reach_cache.0.get_or_init(|| self.farthest_mm())
    }

    /// An upper bound on that distance: the sum of every link offset,
    /// prismatic strokes and the tool offset, as if every link could point
    /// straight out.
    pub fn link_sum_mm(&self) -> f64 {
        let links: f64 = self
            .joints
            .iter()
            .skip(1)
            .map(|j| j.origin.translation.vector.norm())
            .sum();
        let strokes: f64 = self
            .joints
            .iter()
            .filter(|j| j.kind == JointKind::Prismatic)
            .map(|j| j.lower.abs().max(j.upper.abs()))
            .sum();
        links + strokes + self.tool_from_last_mm()
    }

    /// The point the reach is measured from, base frame, mm: on the first
    /// joint's axis (a rotary first joint turns every point of it into
    /// itself), the point nearest the second joint's origin; the first
    /// joint's origin for a prismatic first joint or a one-joint chain.
    pub fn reach_centre_mm(&self) -> nalgebra::Vector3<f64> {
        let Some(first) = self.joints.first() else {
            return nalgebra::Vector3::zeros();
        };
        let origin = first.origin.translation.vector;
        let (Some(second), true) = (self.joints.get(1), first.kind.is_rotary()) else {
            return origin;
        };
        let axis = first.origin.rotation * first.axis.into_inner();
        let second_mm = (first.origin * second.origin).translation.vector;
        origin + axis * axis.dot(&(second_mm - origin))
    }

    fn tool_from_last_mm(&self) -> f64 {
        (self.tip_offset * Translation3::from(self.tool_offset_mm))
            .translation
            .vector
            .norm()
    }

    /// The joint interval the ascent searches: the limits, a full turn for
    /// a continuous joint; None for a prismatic joint without limits.
    fn interval(&self, i: usize) -> Option<(f64, f64)> {
        let j = &self.joints[i];
        match j.kind {
            JointKind::Continuous => Some((-std::f64::consts::PI, std::f64::consts::PI)),
            _ if j.lower.is_finite() && j.upper.is_finite() => Some((j.lower, j.upper)),
            _ => None,
        }
    }

    fn farthest_mm(&self) -> f64 {
        if self.joints.is_empty() {
            return self.tool_from_last_mm();
        }
        let Some(box_) = (0..self.dof())
            .map(|i| self.interval(i))
            .collect::<Option<Vec<_>>>()
        else {
            return self.link_sum_mm();
        };
        let centre = self.reach_centre_mm();
        let distance = |q: &[f64]| (self.tool_position_mm(q).coords - centre).norm();
        let starts = STARTS + STARTS_PER_JOINT * self.dof();
        (0..starts)
            .map(|k| {
                let q: Vec<f64> = box_
                    .iter()
                    .enumerate()
                    .map(|(i, (lo, hi))| lo + (hi - lo) * halton(k + 1, PRIMES[i % PRIMES.len()]))
                    .collect();
                self.ascend(q, &box_, &distance)
            })
            .fold(0.0, f64::max)
    }

    /// Projected gradient ascent of the distance from the centre, each step
    /// halved until it gains; the distance it ends at.
    fn ascend(
        &self,
        mut q: Vec<f64>,
        box_: &[(f64, f64)],
        distance: &dyn Fn(&[f64]) -> f64,
    ) -> f64 {
        let centre = self.reach_centre_mm();
        let mut best = distance(&q);
        let mut step = 0.5;
        for _ in 0..ITERATIONS {
            let (pose, columns) = self.jacobian(&q);
            let r = pose.translation.vector - centre;
            // d|r|/dq_i = r̂ · J_i (the linear rows).
            let gradient: Vec<f64> = columns
                .iter()
                .map(|c| r.dot(&c.fixed_rows::<3>(0).into_owned()) / r.norm().max(1e-12))
                .collect();
            let scale = gradient.iter().fold(0.0_f64, |m, g| m.max(g.abs()));
            if scale < 1e-12 {
                break;
            }
            let mut gained = false;
            while step > 1e-9 {
                let trial: Vec<f64> = q
                    .iter()
                    .zip(&gradient)
                    .zip(box_)
                    .map(|((qi, g), (lo, hi))| (qi + step * g / scale).clamp(*lo, *hi))
                    .collect();
                let d = distance(&trial);
                if d > best {
                    (q, best, gained) = (trial, d, true);
                    step = (step * 2.0).min(0.5);
                    break;
                }
                step *= 0.5;
            }
            if !gained {
                break;
            }
        }
        best
    }
}

const PRIMES: [usize; 12] = [2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37];

/// The `k`-th element of the van der Corput sequence in base `b`, in [0, 1).
fn halton(mut k: usize, b: usize) -> f64 {
    let (mut f, mut x) = (1.0, 0.0);
    while k > 0 {
        f /= b as f64;
        x += f * (k % b) as f64;
        k /= b;
    }
    x
}
