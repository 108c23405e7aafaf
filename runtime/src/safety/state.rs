//! Validation of every robot state before the executor uses it: a state
//! that is not finite, lies outside the arm's reach or the workspace, or
//! jumps (in sequence, time or pose) further than the arm can move in the
//! time it claims, is a fault, not the new truth. The executor then holds
//! at the last valid state.

use std::fmt;

use nalgebra::Vector3;

use super::workspace::Workspace;
use crate::messages::RobotState;

/// What the arm can plausibly do between two states.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StateLimits {
    /// Fastest the tool point can move, mm/s (a real arm's is far below
    /// the default; a jump faster than it is a sensing or spoofing fault).
    pub max_tool_speed_mm_s: f64,
    /// Slack on every pose jump, mm (sensor noise, clock jitter).
    pub jump_tolerance_mm: f64,
    /// Largest step of the sequence number between two received states
    /// (lost packets skip a few; INT64_MAX is not a lost packet).
    pub max_sequence_step: i64,
    /// Longest robot-clock gap between two states, µs, over which a pose
    /// jump is allowed to spread.
    pub max_time_step_us: i64,
}

impl Default for StateLimits {
    fn default() -> Self {
        StateLimits {
            max_tool_speed_mm_s: 1000.0,
            jump_tolerance_mm: 1.0,
            max_sequence_step: 100,
            max_time_step_us: 100_000,
        }
    }
}

/// Why a robot state was refused.
#[derive(Debug, Clone, PartialEq)]
pub enum InvalidState {
    NotFinite {
        member: &'static str,
    },
    /// The orientation quaternion is not of unit length.
    Orientation {
        norm: f64,
    },
    /// Farther from the arm's reach centre (its shoulder) than it reaches.
    OutOfReach {
        distance_mm: f64,
        reach_mm: f64,
    },
    /// Outside the run's workspace envelope.
    OutsideWorkspace {
        position_mm: [f64; 3],
    },
    SequenceJump {
        from: i64,
        to: i64,
    },
    TimeBackwards {
        from_us: i64,
        to_us: i64,
    },
    PoseJump {
        jump_mm: f64,
        allowed_mm: f64,
    },
}

impl fmt::Display for InvalidState {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            InvalidState::NotFinite { member } => write!(f, "{member} is not finite"),
            InvalidState::Orientation { norm } => {
                write!(f, "orientation quaternion has norm {norm:.3}, not 1")
            }
            InvalidState::OutOfReach {
                distance_mm,
                reach_mm,
            } => write!(
                f,
                "position {distance_mm:.1} mm from the arm's shoulder, beyond its reach of {reach_mm:.1} mm"
            ),
            InvalidState::OutsideWorkspace { position_mm: p } => write!(
                f,
                "position [{:.1}, {:.1}, {:.1}] mm is outside the workspace",
                p[0], p[1], p[2]
            ),
            InvalidState::SequenceJump { from, to } => {
                write!(f, "sequence jumped from {from} to {to}")
            }
            InvalidState::TimeBackwards { from_us, to_us } => {
                write!(f, "robot clock went back from {from_us} to {to_us} µs")
            }
            InvalidState::PoseJump {
                jump_mm,
                allowed_mm,
            } => write!(
                f,
                "pose jumped {jump_mm:.1} mm, more than the {allowed_mm:.1} mm the arm can move in that time"
            ),
        }
    }
}

fn finite(member: &'static str, values: &[f64]) -> Result<(), InvalidState> {
    match values.iter().all(|v| v.is_finite()) {
        true => Ok(()),
        false => Err(InvalidState::NotFinite { member }),
    }
}

/// Checks one state on its own (finite, unit orientation, inside the
/// workspace and the reach) and against the last valid one (`previous`,
/// whose sequence is below this one's: the watchdog has sorted out
/// repeats).
pub fn check_state(
    state: &RobotState,
    previous: Option<&RobotState>,
    workspace: &Workspace,
    limits: &StateLimits,
) -> Result<(), InvalidState> {
    finite("pose.position_mm", &state.pose.position_mm)?;
    finite("pose.orientation_wxyz", &state.pose.orientation_wxyz)?;
    finite("wrench.force_n", &state.wrench.force_n)?;
    finite("wrench.torque_n_mm", &state.wrench.torque_n_mm)?;
    finite("gripper_opening_mm", &[state.gripper_opening_mm])?;
    let norm = Vector3::from_row_slice(&state.pose.orientation_wxyz[1..]).norm_squared()
        + state.pose.orientation_wxyz[0].powi(2);
    if (norm.sqrt() - 1.0).abs() > 1e-3 {
        return Err(InvalidState::Orientation { norm: norm.sqrt() });
    }
    let position = Vector3::from(state.pose.position_mm);
    workspace.admits_state(&position)?;
    let Some(previous) = previous else {
        return Ok(());
    };
    let step = state.sequence.saturating_sub(previous.sequence);
    if step > limits.max_sequence_step {
        return Err(InvalidState::SequenceJump {
            from: previous.sequence,
            to: state.sequence,
        });
    }
    if state.time_us < previous.time_us {
        return Err(InvalidState::TimeBackwards {
            from_us: previous.time_us,
            to_us: state.time_us,
        });
    }
    let dt_us = (state.time_us - previous.time_us).min(limits.max_time_step_us);
    let allowed_mm = limits.max_tool_speed_mm_s * dt_us as f64 * 1e-6 + limits.jump_tolerance_mm;
    let jump_mm = (position - Vector3::from(previous.pose.position_mm)).norm();
    if jump_mm > allowed_mm {
        return Err(InvalidState::PoseJump {
            jump_mm,
            allowed_mm,
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::messages::Pose;

    fn at(sequence: i64, time_us: i64, p: [f64; 3]) -> RobotState {
        RobotState {
            time_us,
            sequence,
            pose: Pose::at(p),
            ..RobotState::default()
        }
    }

    #[test]
    fn each_fault_is_named_and_a_plausible_state_passes() {
        let w = Workspace::unbounded();
        let l = StateLimits::default();
        let prev = at(10, 1_000, [100.0, 0.0, 200.0]);
        // 1 ms at 1000 mm/s is 1 mm, plus 1 mm tolerance: 1.9 mm passes.
        let ok = at(11, 2_000, [101.9, 0.0, 200.0]);
        assert_eq!(check_state(&ok, Some(&prev), &w, &l), Ok(()));
        let far = at(11, 2_000, [102.1, 0.0, 200.0]);
        assert!(matches!(
            check_state(&far, Some(&prev), &w, &l),
            Err(InvalidState::PoseJump { .. })
        ));
        let mut nan = ok;
        nan.pose.position_mm[1] = f64::NAN;
        assert_eq!(
            check_state(&nan, Some(&prev), &w, &l),
            Err(InvalidState::NotFinite {
                member: "pose.position_mm"
            })
        );
        let mut spoof = ok;
        spoof.sequence = i64::MAX;
        assert!(matches!(
            check_state(&spoof, Some(&prev), &w, &l),
            Err(InvalidState::SequenceJump { .. })
        ));
        let back = at(11, 999, [100.0, 0.0, 200.0]);
        assert!(matches!(
            check_state(&back, Some(&prev), &w, &l),
            Err(InvalidState::TimeBackwards { .. })
        ));
        // A claimed hour between states spreads no jump over more than 0.1 s.
        let late = at(11, 3_600_000_000, [300.0, 0.0, 200.0]);
        assert!(matches!(
            check_state(&late, Some(&prev), &w, &l),
            Err(InvalidState::PoseJump { .. })
        ));
        let mut skew = ok;
        skew.pose.orientation_wxyz = [0.5, 0.0, 0.0, 0.0];
        assert!(matches!(
            check_state(&skew, Some(&prev), &w, &l),
            Err(InvalidState::Orientation { .. })
        ));
    }
}
