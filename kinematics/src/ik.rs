//! Inverse kinematics: joint values that put the tool at a target position
//! (and orientation), within joint limits, or the reason none exist.
//!
//! The answer is found in two phases. First, damped-least-squares descents
//! within the limits, from the seed and then from pseudo-random seeds. If
//! none converges, the descents are repeated without limits: a solution found
//! then is the pose's need, and the joint that it puts furthest out of range
//! is reported ("joint `J2` would need 130.4°, limit 120.0°"). If even that
//! fails, the point is outside the workspace. Both phases are deterministic.

use std::fmt;

use nalgebra::{Isometry3, Point3, Unit, UnitQuaternion, Vector3};

use crate::chain::Chain;
use crate::limits::LimitViolation;
use crate::solver::{Attempt, Mode, Problem};

/// Where the tool should be: a position in the base frame (mm) and, where
/// the task fixes it, an orientation of the tool frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkTarget {
    pub position_mm: Point3<f64>,
    pub orientation: Option<UnitQuaternion<f64>>,
}

impl IkTarget {
    /// A position-only target (mm, base frame).
    pub fn position_mm(position_mm: Point3<f64>) -> Self {
        IkTarget {
            position_mm,
            orientation: None,
        }
    }

    /// A full pose target (translation in mm, base frame).
    pub fn pose_mm(pose: &Isometry3<f64>) -> Self {
        IkTarget {
            position_mm: Point3::from(pose.translation.vector),
            orientation: Some(pose.rotation),
        }
    }
}

/// Tolerances and effort of the solver.
#[derive(Debug, Clone, PartialEq)]
pub struct IkOptions {
    pub position_tolerance_mm: f64,
    pub orientation_tolerance_rad: f64,
    /// Iterations of one descent.
    pub max_iterations: usize,
    /// Descents within limits before concluding the target is unreachable.
    pub attempts: usize,
    /// Descents without limits, to explain an unreachable target.
    pub relaxed_attempts: usize,
    /// First seed; `None` starts from the middle of every joint range.
    pub seed: Option<Vec<f64>>,
    /// Seed of the pseudo-random restarts.
    pub rng_seed: u64,
}

impl Default for IkOptions {
    fn default() -> Self {
        IkOptions {
            position_tolerance_mm: 1e-3,
            orientation_tolerance_rad: 1e-5,
            max_iterations: 100,
            attempts: 64,
            relaxed_attempts: 8,
            seed: None,
            rng_seed: 0x5eed_1234,
        }
    }
}

/// An orientation component that a chain with fewer than six joints cannot
/// honour at the solution.
#[derive(Debug, Clone, PartialEq)]
pub struct DroppedOrientation {
    /// Unit rotation axes (base frame) about which the requested orientation
    /// is not followed. For a 5-axis arm such as the RV-M1: the axis in the
    /// arm's vertical plane perpendicular to the tool axis (a tool pointing
    /// forward cannot yaw out of the arm plane).
    pub axes_base: Vec<Unit<Vector3<f64>>>,
    /// The same axes in the tool frame.
    pub axes_tool: Vec<Unit<Vector3<f64>>>,
    /// How far the reached orientation is from the requested one about those
    /// axes, rad (0 when the requested orientation was reachable after all).
    pub angle_rad: f64,
}

impl fmt::Display for DroppedOrientation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let axes: Vec<String> = self
            .axes_base
            .iter()
            .map(|a| format!("[{:.2}, {:.2}, {:.2}]", a.x, a.y, a.z))
            .collect();
        write!(
            f,
            "rotation about {} (base frame) cannot be honoured; off by {:.2}°",
            axes.join(" and "),
            self.angle_rad.to_degrees()
        )
    }
}

/// Joint values that reach the target.
#[derive(Debug, Clone, PartialEq)]
pub struct IkSolution {
    /// One value per joint (rad, or mm for prismatic), within limits.
    pub joints: Vec<f64>,
    pub position_error_mm: f64,
    /// Full orientation error, rad (0 for a position-only target).
    pub orientation_error_rad: f64,
    /// Set when an orientation was asked of a chain with under six joints.
    pub dropped: Option<DroppedOrientation>,
}

/// Why no joint values within limits reach the target.
#[derive(Debug, Clone, PartialEq)]
pub enum Unreachable {
    /// The pose is reached only with a joint out of range.
    JointLimit {
        /// The worst violation (largest excess relative to the joint range).
        violation: LimitViolation,
        /// Every violation of that solution, base to tip.
        all: Vec<LimitViolation>,
        /// The out-of-range solution.
        joints: Vec<f64>,
    },
    /// No joint values reach the target, limits or not.
    OutOfWorkspace {
        /// Remaining distance of the best attempt, mm.
        position_error_mm: f64,
        /// Remaining orientation error of the best attempt, rad.
        orientation_error_rad: f64,
        /// The best attempt, within limits.
        closest: Vec<f64>,
    },
}

impl fmt::Display for Unreachable {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Unreachable::JointLimit { violation, .. } => write!(f, "{violation}"),
            Unreachable::OutOfWorkspace {
                position_error_mm,
                orientation_error_rad,
                ..
            } => write!(
                f,
                "outside the workspace: the closest pose is {position_error_mm:.1} mm and {:.1}° away",
                orientation_error_rad.to_degrees()
            ),
        }
    }
}

/// The answer of inverse kinematics.
#[derive(Debug, Clone, PartialEq)]
pub enum IkOutcome {
    Reachable(IkSolution),
    Unreachable(Unreachable),
}

impl IkOutcome {
    pub fn is_reachable(&self) -> bool {
        matches!(self, IkOutcome::Reachable(_))
    }
}

/// Converged descents compared, under six joints, for the branch that drops
/// the least orientation.
const PROJECTED_BRANCHES: usize = 8;

/// Random configurations drawn per restart seed (see `sampled_seed`).
const SEED_SAMPLES: usize = 8;

/// SplitMix64: a tiny deterministic generator for restart seeds.
struct SplitMix(u64);

impl SplitMix {
    fn unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
}

impl Chain {
    /// A pseudo-random configuration within limits (±π for unlimited joints).
    fn random_configuration(&self, rng: &mut SplitMix) -> Vec<f64> {
        self.joints
            .iter()
            .map(|j| {
                let (lo, hi) = if j.lower.is_finite() && j.upper.is_finite() {
                    (j.lower, j.upper)
                } else {
                    (-std::f64::consts::PI, std::f64::consts::PI)
                };
                lo + (hi - lo) * rng.unit()
            })
            .collect()
    }

    /// The best of a few random configurations by distance to the target:
    /// a descent from near the target is likelier to stay within limits.
    fn sampled_seed(&self, problem: &Problem<'_>, rng: &mut SplitMix) -> Vec<f64> {
        let mut best = self.random_configuration(rng);
        let mut best_cost = problem.cost_at(&best);
        for _ in 1..SEED_SAMPLES {
            let q = self.random_configuration(rng);
            let cost = problem.cost_at(&q);
            if cost < best_cost {
                best = q;
                best_cost = cost;
            }
        }
        best
    }

    /// Inverse kinematics of the tool point (see the module doc).
    pub fn inverse_kinematics(&self, target: &IkTarget, options: &IkOptions) -> IkOutcome {
        let mode = match target.orientation {
            None => Mode::Position,
            Some(_) if self.dof() >= 6 => Mode::Pose,
            Some(_) => Mode::ProjectedPose,
        };
        let mut problem = Problem {
            chain: self,
            position_mm: target.position_mm.coords,
            rotation: target.orientation.unwrap_or_else(UnitQuaternion::identity),
            mode,
            limited: true,
            position_tolerance_mm: options.position_tolerance_mm,
            orientation_tolerance_rad: options.orientation_tolerance_rad,
            max_iterations: options.max_iterations,
            orientation_scale_mm: (self.link_sum_mm() / 4.0).max(10.0),
        };
        let mut rng = SplitMix(options.rng_seed);
        let first = match &options.seed {
            Some(s) if s.len() == self.dof() => s.clone(),
            _ => self.home(),
        };

        // Farther from the reach centre than the tool gets within the joint
        // limits: no restart can help; one descent gives the closest pose.
        let from_centre = (target.position_mm.coords - self.reach_centre_mm()).norm();
        // (1 mm of slack: the reach is the farthest the ascent found.)
        if from_centre > self.reach_mm() + 1.0 + options.position_tolerance_mm {
            let closest = descend(&mut problem, &first);
            return IkOutcome::Unreachable(Unreachable::OutOfWorkspace {
                position_error_mm: closest.position_error_mm,
                orientation_error_rad: closest.orientation_error_rad,
                closest: closest.q,
            });
        }

        // Phase 1: within limits.
        let mut best: Option<Attempt> = None;
        let mut converged_count = 0;
        for k in 0..options.attempts.max(1) {
            let seed = if k == 0 {
                first.clone()
            } else {
                self.sampled_seed(&problem, &mut rng)
            };
            let attempt = descend(&mut problem, &seed);
            if attempt.converged {
                // Under six joints a converged descent may still sit on a
                // branch that drops more orientation than another would.
                converged_count += 1;
                let done = mode != Mode::ProjectedPose
                    || attempt.orientation_error_rad <= options.orientation_tolerance_rad
                    || converged_count >= PROJECTED_BRANCHES;
                let better = best.as_ref().is_none_or(|b| {
                    !b.converged || attempt.orientation_error_rad < b.orientation_error_rad
                });
                if better {
                    best = Some(attempt);
                }
                if done {
                    break;
                }
            } else if best
                .as_ref()
                .is_none_or(|b| !b.converged && score(&attempt) < score(b))
            {
                best = Some(attempt);
            }
        }
        let best = match best {
            Some(b) if b.converged => b,
            Some(b) => {
                // Phase 2: without limits, to say which joint is in the way.
                return self
                    .explain(&mut problem, &b.q, &mut rng, options)
                    .unwrap_or(IkOutcome::Unreachable(Unreachable::OutOfWorkspace {
                        position_error_mm: b.position_error_mm,
                        orientation_error_rad: b.orientation_error_rad,
                        closest: b.q,
                    }));
            }
            None => {
                return IkOutcome::Unreachable(Unreachable::OutOfWorkspace {
                    position_error_mm: f64::INFINITY,
                    orientation_error_rad: f64::INFINITY,
                    closest: first,
                })
            }
        };
        if mode == Mode::ProjectedPose
            && best.orientation_error_rad > options.orientation_tolerance_rad
        {
            // Some orientation is dropped within the limits. If the full pose
            // is reachable beyond them, the orientation was honourable and a
            // joint limit is the real reason.
            problem.mode = Mode::Pose;
            if let Some(outcome) = self.explain(&mut problem, &best.q, &mut rng, options) {
                return outcome;
            }
            problem.mode = Mode::ProjectedPose;
        }
        IkOutcome::Reachable(self.solution(&problem, best))
    }

    /// Descents without limits. `Some(Reachable)` when one lands inside the
    /// limits after all, `Some(Unreachable::JointLimit)` naming the worst
    /// joint of the least-violating solution, `None` when none converges.
    fn explain(
        &self,
        problem: &mut Problem<'_>,
        start: &[f64],
        rng: &mut SplitMix,
        options: &IkOptions,
    ) -> Option<IkOutcome> {
        problem.limited = false;
        let mut explained: Option<(f64, Vec<f64>)> = None;
        for k in 0..options.relaxed_attempts {
            let seed = if k == 0 {
                start.to_vec()
            } else {
                self.random_configuration(rng)
            };
            let attempt = descend(problem, &seed);
            if !attempt.converged {
                continue;
            }
            let mut q = attempt.q.clone();
            self.wrap_into_limits(&mut q);
            let Some((_, total)) = self.worst_violation(&q) else {
                problem.limited = true;
                let within = Attempt { q, ..attempt };
                return Some(IkOutcome::Reachable(self.solution(problem, within)));
            };
            // A solution just outside the limits may have a neighbour inside
            // them: descend again within limits from its clamp.
            let mut clamped = q.clone();
            self.clamp_to_limits(&mut clamped);
            problem.limited = true;
            let polished = descend(problem, &clamped);
            problem.limited = false;
            if polished.converged {
                problem.limited = true;
                return Some(IkOutcome::Reachable(self.solution(problem, polished)));
            }
            if explained.as_ref().is_none_or(|(t, _)| total < *t) {
                explained = Some((total, q));
            }
        }
        problem.limited = true;
        let (_, q) = explained?;
        let (violation, _) = self.worst_violation(&q)?;
        Some(IkOutcome::Unreachable(Unreachable::JointLimit {
            violation,
            all: self.limit_violations(&q),
            joints: q,
        }))
    }

    fn solution(&self, problem: &Problem<'_>, attempt: Attempt) -> IkSolution {
        let pose = self.tool_pose_mm(&attempt.q);
        let axes = if attempt.dropped_axes.is_empty() {
            problem.dropped_axes_at(&attempt.q)
        } else {
            attempt.dropped_axes.clone()
        };
        let dropped = (!axes.is_empty()).then(|| DroppedOrientation {
            axes_tool: axes
                .iter()
                .map(|a| Unit::new_normalize(pose.rotation.inverse() * a.into_inner()))
                .collect(),
            axes_base: axes,
            angle_rad: attempt.orientation_error_rad,
        });
        IkSolution {
            joints: attempt.q,
            position_error_mm: attempt.position_error_mm,
            orientation_error_rad: attempt.orientation_error_rad,
            dropped,
        }
    }
}

/// One descent. Under six joints with an orientation asked for, first the
/// full pose (which converges when the orientation is reachable), then, if
/// that fails, the honourable part of the orientation from where it stopped.
fn descend(problem: &mut Problem<'_>, seed: &[f64]) -> Attempt {
    if problem.mode != Mode::ProjectedPose {
        return problem.descend(seed);
    }
    problem.mode = Mode::Pose;
    let full = problem.descend(seed);
    problem.mode = Mode::ProjectedPose;
    // From a converged full pose this returns at once, with the dropped axes.
    // Otherwise the full-pose descent ended at a compromise that gives up
    // position; start the projected descent from the seed instead.
    let projected = problem.descend(if full.converged { &full.q } else { seed });
    if projected.converged || projected.position_error_mm > POLISH_WITHIN_MM {
        return projected;
    }
    // Stalled just short of the position (a joint on its limit): put the
    // tool point back with a position-only descent, then settle again.
    problem.mode = Mode::Position;
    let placed = problem.descend(&projected.q);
    problem.mode = Mode::ProjectedPose;
    // Evaluate there without descending (which could trade back a little
    // position for orientation).
    let iterations = problem.max_iterations;
    problem.max_iterations = 0;
    let settled = problem.descend(&placed.q);
    problem.max_iterations = iterations;
    settled
}

/// A projected descent that stalls this close to the position is polished.
const POLISH_WITHIN_MM: f64 = 1.0;

/// Ranks unconverged attempts: position first, orientation as 1° ≈ 1 mm.
fn score(a: &Attempt) -> f64 {
    a.position_error_mm + a.task_orientation_error_rad.to_degrees()
}
