//! Straight moves: inverse kinematics sampled along a segment, each sample
//! seeded from the one before, so the whole move (not only its ends) is
//! checked to be reachable within joint limits, and the joint path is known
//! for speed checks.

use nalgebra::{Point3, UnitQuaternion};

use crate::chain::Chain;
use crate::ik::{IkOptions, IkOutcome, IkTarget, Unreachable};

/// One sample of a straight move.
#[derive(Debug, Clone, PartialEq)]
pub struct MoveSample {
    /// Position along the move, 0 at the start and 1 at the end.
    pub fraction: f64,
    pub position_mm: Point3<f64>,
    /// The joint values there (within limits).
    pub joints: Vec<f64>,
}

/// The first sample of a straight move that cannot be reached.
#[derive(Debug, Clone, PartialEq)]
pub struct MoveFailure {
    /// Position along the move, 0 at the start and 1 at the end.
    pub fraction: f64,
    pub position_mm: Point3<f64>,
    pub reason: Unreachable,
}

/// At most this many samples along one move.
const MAX_SAMPLES: f64 = 1e7;
/// Samples reserved up front (the vector grows past it if the move does).
const RESERVED_SAMPLES: usize = 1024;

/// A reachable straight move, sampled.
#[derive(Debug, Clone, PartialEq)]
pub struct SampledMove {
    pub samples: Vec<MoveSample>,
    /// The largest change of any joint between two neighbouring samples
    /// (rad, or mm for prismatic) and that joint's index: a large value means
    /// the arm changes configuration mid-move (it passes a singularity or
    /// flips elbow), which a straight-line controller cannot follow.
    pub largest_joint_step: (usize, f64),
}

impl Chain {
    /// Samples the straight move of the tool point from `from_mm` to `to_mm`
    /// (base frame) at most `max_step_mm` apart, keeping `orientation` if
    /// given, and solves each sample within limits. `options.seed` seeds the
    /// first sample; every later one starts from its neighbour's solution.
    pub fn straight_move(
        &self,
        from_mm: Point3<f64>,
        to_mm: Point3<f64>,
        orientation: Option<UnitQuaternion<f64>>,
        max_step_mm: f64,
        options: &IkOptions,
    ) -> Result<SampledMove, Box<MoveFailure>> {
        let length = (to_mm - from_mm).norm();
        // A move longer than any arm's reach fails at a sample within twice
        // the reach of its start: capped, a script's `1e308 mm` can neither
        // overflow the count nor reserve memory for it.
        let steps = if max_step_mm > 0.0 && length.is_finite() {
            (length / max_step_mm).ceil().clamp(1.0, MAX_SAMPLES) as usize
        } else {
            1
        };
        let mut options = options.clone();
        let mut samples: Vec<MoveSample> = Vec::with_capacity(steps.min(RESERVED_SAMPLES) + 1);
        let mut largest = (0, 0.0);
        for k in 0..=steps {
            let fraction = k as f64 / steps as f64;
            let position_mm = from_mm + (to_mm - from_mm) * fraction;
            let target = IkTarget {
                position_mm,
                orientation,
            };
            match self.inverse_kinematics(&target, &options) {
                IkOutcome::Reachable(s) => {
                    if let Some(prev) = samples.last() {
                        for (i, (a, b)) in prev.joints.iter().zip(&s.joints).enumerate() {
                            let step = (a - b).abs();
                            if step > largest.1 {
                                largest = (i, step);
                            }
                        }
                    }
                    options.seed = Some(s.joints.clone());
                    samples.push(MoveSample {
                        fraction,
                        position_mm,
                        joints: s.joints,
                    });
                }
                IkOutcome::Unreachable(reason) => {
                    return Err(Box::new(MoveFailure {
                        fraction,
                        position_mm,
                        reason,
                    }))
                }
            }
        }
        Ok(SampledMove {
            samples,
            largest_joint_step: largest,
        })
    }
}
