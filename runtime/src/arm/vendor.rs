//! What differs between the two arms: channels, status fields, the sign of
//! the external torque, and the command's form. Both speak Drake's sign
//! convention for commanded torque (positive toward positive acceleration)
//! and compensate gravity themselves.

use std::fmt;

use super::lcmt::{IiwaCommand, IiwaStatus, PandaCommand, PandaStatus};
use crate::messages::{DecodeError, Message};

/// Which arm, behind which Drake driver.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ArmKind {
    /// KUKA LBR iiwa: drake-iiwa-driver (FRI) or Drake's simulated iiwa,
    /// torque-only.
    Iiwa,
    /// Franka Panda: drake-franka-driver (libfranka), torque mode.
    Panda,
}

impl ArmKind {
    /// From `phd run --arm NAME`.
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "drake-iiwa" => Some(ArmKind::Iiwa),
            "drake-panda" => Some(ArmKind::Panda),
            _ => None,
        }
    }

    /// The names `from_name` accepts.
    pub const NAMES: [&'static str; 2] = ["drake-iiwa", "drake-panda"];

    pub fn status_channel(self) -> &'static str {
        match self {
            ArmKind::Iiwa => "IIWA_STATUS",
            ArmKind::Panda => "PANDA_STATUS",
        }
    }

    pub fn command_channel(self) -> &'static str {
        match self {
            ArmKind::Iiwa => "IIWA_COMMAND",
            ArmKind::Panda => "PANDA_COMMAND",
        }
    }

    /// The tool's wrench on its surroundings is `sign · (Jᵀ)⁺ τ_ext`.
    /// Drake's convention (manipulation/README.md) has τ_ext = Jᵀ F for a
    /// wrench F applied *to* the arm, so the tool exerts −F: −1 for the
    /// iiwa, whose FRI external torque is in that convention, +1 for the
    /// Panda, whose `tau_ext_hat_filtered` is negated.
    pub fn tool_wrench_sign(self) -> f64 {
        match self {
            ArmKind::Iiwa => -1.0,
            ArmKind::Panda => 1.0,
        }
    }

    /// Decodes a status message of this arm.
    pub fn decode_status(self, bytes: &[u8]) -> Result<JointStatus, DecodeError> {
        Ok(match self {
            ArmKind::Iiwa => {
                let s = IiwaStatus::decode(bytes)?;
                JointStatus {
                    utime: s.utime,
                    position_rad: s.joint_position_measured,
                    velocity_rad_s: s.joint_velocity_estimated,
                    external_torque_nm: s.joint_torque_external,
                }
            }
            ArmKind::Panda => {
                let s = PandaStatus::decode(bytes)?;
                JointStatus {
                    utime: s.utime,
                    position_rad: s.joint_position,
                    velocity_rad_s: s.joint_velocity,
                    external_torque_nm: s.joint_torque_external,
                }
            }
        })
    }

    /// The torque command answering the status stamped `status_utime`, at
    /// wall-clock `now_us`: the iiwa's carries the status time (its drivers
    /// do not check it; a lock-step peer matches on it), the Panda's the
    /// wall clock, which drake-franka-driver checks to within 0.1 s.
    pub fn command_bytes(self, status_utime: i64, now_us: i64, torque_nm: Vec<f64>) -> Vec<u8> {
        match self {
            ArmKind::Iiwa => IiwaCommand::torque_only(status_utime, torque_nm).encode(),
            ArmKind::Panda => PandaCommand::torque(now_us, torque_nm).encode(),
        }
    }
}

impl fmt::Display for ArmKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            ArmKind::Iiwa => "drake-iiwa",
            ArmKind::Panda => "drake-panda",
        })
    }
}

/// What the driver reads from either arm's status, in the vendor's units
/// (rad, rad/s, N·m) and the vendor's sign for `external_torque_nm`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct JointStatus {
    /// µs, the arm's clock: it must increase from status to status.
    pub utime: i64,
    pub position_rad: Vec<f64>,
    pub velocity_rad_s: Vec<f64>,
    pub external_torque_nm: Vec<f64>,
}
