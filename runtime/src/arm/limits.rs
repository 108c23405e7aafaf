//! The URDF's joint limits on the law's torques: efforts clamped to
//! `<limit effort>`, no torque that drives a joint faster once it is near
//! its `<limit velocity>`, and over the velocity limit the run stops.

use std::fmt;

use nalgebra::DVector;
use phd_kinematics::Chain;

/// Above this fraction of a joint's velocity limit, torque that would
/// speed the joint up further is dropped.
pub const SPEED_MARGIN: f64 = 0.9;

/// Why the driver stopped commanding the arm.
#[derive(Debug, Clone, PartialEq)]
pub enum ArmFault {
    /// A joint moved faster than its URDF velocity limit.
    OverJointSpeed {
        joint: String,
        speed_rad_s: f64,
        limit_rad_s: f64,
    },
    /// No new status for `cycles` cycles: commands would come from a stale state.
    StaleStatus {
        cycles: u64,
        last_utime: Option<i64>,
    },
    /// A status whose joint count is not the URDF chain's.
    WrongJointCount { expected: usize, found: usize },
}

impl fmt::Display for ArmFault {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ArmFault::OverJointSpeed {
                joint,
                speed_rad_s,
                limit_rad_s,
            } => write!(
                f,
                "over joint speed: {joint} at {speed_rad_s:.3} rad/s exceeds its limit {limit_rad_s} rad/s"
            ),
            ArmFault::StaleStatus {
                cycles,
                last_utime: Some(t),
            } => write!(f, "arm status stale for {cycles} cycles (last utime {t})"),
            ArmFault::StaleStatus {
                cycles,
                last_utime: None,
            } => write!(f, "no arm status in {cycles} cycles"),
            ArmFault::WrongJointCount { expected, found } => write!(
                f,
                "arm status has {found} joints, the URDF chain {expected}"
            ),
        }
    }
}

/// The first joint over its velocity limit (strictly), if any.
pub fn check_speed(chain: &Chain, qd_rad_s: &[f64]) -> Option<ArmFault> {
    chain.joints().iter().zip(qd_rad_s).find_map(|(j, &v)| {
        let limit = j.velocity_limit?;
        (v.abs() > limit || v.is_nan()).then(|| ArmFault::OverJointSpeed {
            joint: j.name.clone(),
            speed_rad_s: v,
            limit_rad_s: limit,
        })
    })
}

/// Clamps `torque` (N·m) to the efforts and drops the part that would
/// push a joint already above [`SPEED_MARGIN`] of its limit faster.
pub fn clamp(chain: &Chain, qd_rad_s: &[f64], torque: &DVector<f64>) -> Vec<f64> {
    chain
        .joints()
        .iter()
        .zip(qd_rad_s)
        .zip(torque.iter())
        .map(|((j, &v), &t)| {
            let speeding = j
                .velocity_limit
                .is_some_and(|limit| v.abs() >= SPEED_MARGIN * limit && t * v > 0.0);
            let t = if speeding || !t.is_finite() { 0.0 } else { t };
            match j.effort_limit {
                Some(e) => t.clamp(-e, e),
                None => t,
            }
        })
        .collect()
}
