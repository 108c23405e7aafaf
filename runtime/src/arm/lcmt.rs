//! Drake's arm messages (package `drake`, runtime/lcm/drake/*.lcm): the
//! status and command of drake-iiwa-driver and drake-franka-driver, whose
//! field lists are those of the pinned wheel `drake==1.51.1`. Like the
//! `phd` types, each codec is written by hand beside a [`Schema`] from which
//! the fingerprint is computed; tests/drake_types.rs checks both against
//! the wheel's Python modules.
//!
//! The joint arrays of one message share one length (`num_joints`):
//! encoding a message whose arrays differ in length is a programming error
//! and panics.

use crate::messages::{DecodeError, Dim, Field, FieldType, Message, Reader, Schema, Writer};

const fn scalar(name: &'static str, ty: &'static str) -> Field {
    Field {
        name,
        ty: FieldType::Primitive(ty),
        dims: &[],
    }
}

/// A `double` array sized by the earlier member `count`.
const fn array(name: &'static str, count: &'static [Dim]) -> Field {
    Field {
        name,
        ty: FieldType::Primitive("double"),
        dims: count,
    }
}

const NUM_JOINTS: &[Dim] = &[Dim::Var("num_joints")];

/// The shared length of a message's joint arrays.
fn count_of(type_name: &str, arrays: &[&[f64]]) -> i32 {
    let n = arrays.first().map_or(0, |a| a.len());
    assert!(
        arrays.iter().all(|a| a.len() == n),
        "{type_name}: joint arrays of different lengths"
    );
    i32::try_from(n).expect("fewer than 2^31 joints")
}

fn len_i32(values: &[f64]) -> i32 {
    i32::try_from(values.len()).expect("fewer than 2^31 joints")
}

/// `drake.lcmt_iiwa_status`, on `IIWA_STATUS`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct IiwaStatus {
    /// µs; the robot's clock (the driver syncs it to the host's; Drake's
    /// simulation sends its simulated time).
    pub utime: i64,
    pub joint_position_measured: Vec<f64>,
    pub joint_velocity_estimated: Vec<f64>,
    pub joint_position_commanded: Vec<f64>,
    pub joint_position_ipo: Vec<f64>,
    pub joint_torque_measured: Vec<f64>,
    pub joint_torque_commanded: Vec<f64>,
    pub joint_torque_external: Vec<f64>,
}

/// runtime/lcm/drake/lcmt_iiwa_status.lcm
pub static IIWA_STATUS_SCHEMA: Schema = Schema {
    type_name: "drake.lcmt_iiwa_status",
    fields: &[
        scalar("utime", "int64_t"),
        scalar("num_joints", "int32_t"),
        array("joint_position_measured", NUM_JOINTS),
        array("joint_velocity_estimated", NUM_JOINTS),
        array("joint_position_commanded", NUM_JOINTS),
        array("joint_position_ipo", NUM_JOINTS),
        array("joint_torque_measured", NUM_JOINTS),
        array("joint_torque_commanded", NUM_JOINTS),
        array("joint_torque_external", NUM_JOINTS),
    ],
};

impl IiwaStatus {
    fn arrays(&self) -> [&[f64]; 7] {
        [
            &self.joint_position_measured,
            &self.joint_velocity_estimated,
            &self.joint_position_commanded,
            &self.joint_position_ipo,
            &self.joint_torque_measured,
            &self.joint_torque_commanded,
            &self.joint_torque_external,
        ]
    }
}

impl Message for IiwaStatus {
    const SCHEMA: &'static Schema = &IIWA_STATUS_SCHEMA;

    fn encode_members(&self, w: &mut Writer) {
        let arrays = self.arrays();
        w.i64(self.utime);
        w.i32(count_of(Self::SCHEMA.type_name, &arrays));
        for a in arrays {
            w.f64s(a);
        }
    }

    fn decode_members(r: &mut Reader<'_>) -> Result<Self, DecodeError> {
        let utime = r.i64()?;
        let n = r.i32()?;
        Ok(IiwaStatus {
            utime,
            joint_position_measured: r.f64_array("num_joints", n)?,
            joint_velocity_estimated: r.f64_array("num_joints", n)?,
            joint_position_commanded: r.f64_array("num_joints", n)?,
            joint_position_ipo: r.f64_array("num_joints", n)?,
            joint_torque_measured: r.f64_array("num_joints", n)?,
            joint_torque_commanded: r.f64_array("num_joints", n)?,
            joint_torque_external: r.f64_array("num_joints", n)?,
        })
    }
}

/// `drake.lcmt_iiwa_command`, on `IIWA_COMMAND`. Torque-only: no positions
/// (`num_joints` 0), one torque per joint.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct IiwaCommand {
    pub utime: i64,
    pub joint_position: Vec<f64>,
    /// N·m, added to the robot's own gravity compensation.
    pub joint_torque: Vec<f64>,
}

/// runtime/lcm/drake/lcmt_iiwa_command.lcm
pub static IIWA_COMMAND_SCHEMA: Schema = Schema {
    type_name: "drake.lcmt_iiwa_command",
    fields: &[
        scalar("utime", "int64_t"),
        scalar("num_joints", "int32_t"),
        array("joint_position", NUM_JOINTS),
        scalar("num_torques", "int32_t"),
        array("joint_torque", &[Dim::Var("num_torques")]),
    ],
};

impl IiwaCommand {
    /// A torque-only command, as Drake's `torque_only` control mode expects.
    pub fn torque_only(utime: i64, joint_torque: Vec<f64>) -> Self {
        IiwaCommand {
            utime,
            joint_position: Vec::new(),
            joint_torque,
        }
    }
}

impl Message for IiwaCommand {
    const SCHEMA: &'static Schema = &IIWA_COMMAND_SCHEMA;

    fn encode_members(&self, w: &mut Writer) {
        w.i64(self.utime);
        w.i32(len_i32(&self.joint_position));
        w.f64s(&self.joint_position);
        w.i32(len_i32(&self.joint_torque));
        w.f64s(&self.joint_torque);
    }

    fn decode_members(r: &mut Reader<'_>) -> Result<Self, DecodeError> {
        let utime = r.i64()?;
        let n = r.i32()?;
        let joint_position = r.f64_array("num_joints", n)?;
        let m = r.i32()?;
        Ok(IiwaCommand {
            utime,
            joint_position,
            joint_torque: r.f64_array("num_torques", m)?,
        })
    }
}

/// `lcmt_panda_status.control_mode` bit of torque control.
pub const PANDA_CONTROL_MODE_TORQUE: i8 = 4;

/// `drake.lcmt_panda_status`, on `PANDA_STATUS` (libfranka's RobotState).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PandaStatus {
    pub utime: i64,
    pub joint_position: Vec<f64>,
    pub joint_position_desired: Vec<f64>,
    pub joint_velocity: Vec<f64>,
    pub joint_velocity_desired: Vec<f64>,
    pub joint_acceleration_desired: Vec<f64>,
    pub joint_torque: Vec<f64>,
    pub joint_torque_desired: Vec<f64>,
    /// libfranka's `tau_ext_hat_filtered`: negated w.r.t. Drake's convention.
    pub joint_torque_external: Vec<f64>,
    pub control_command_success_rate: f64,
    pub robot_mode: i8,
    pub robot_utime: i64,
    /// Mask of the enabled control modes (`PANDA_CONTROL_MODE_*`).
    pub control_mode: i8,
}

/// runtime/lcm/drake/lcmt_panda_status.lcm
pub static PANDA_STATUS_SCHEMA: Schema = Schema {
    type_name: "drake.lcmt_panda_status",
    fields: &[
        scalar("utime", "int64_t"),
        scalar("num_joints", "int32_t"),
        array("joint_position", NUM_JOINTS),
        array("joint_position_desired", NUM_JOINTS),
        array("joint_velocity", NUM_JOINTS),
        array("joint_velocity_desired", NUM_JOINTS),
        array("joint_acceleration_desired", NUM_JOINTS),
        array("joint_torque", NUM_JOINTS),
        array("joint_torque_desired", NUM_JOINTS),
        array("joint_torque_external", NUM_JOINTS),
        scalar("control_command_success_rate", "double"),
        scalar("robot_mode", "int8_t"),
        scalar("robot_utime", "int64_t"),
        scalar("control_mode", "int8_t"),
    ],
};

impl PandaStatus {
    fn arrays(&self) -> [&[f64]; 8] {
        [
            &self.joint_position,
            &self.joint_position_desired,
            &self.joint_velocity,
            &self.joint_velocity_desired,
            &self.joint_acceleration_desired,
            &self.joint_torque,
            &self.joint_torque_desired,
            &self.joint_torque_external,
        ]
    }
}

impl Message for PandaStatus {
    const SCHEMA: &'static Schema = &PANDA_STATUS_SCHEMA;

    fn encode_members(&self, w: &mut Writer) {
        let arrays = self.arrays();
        w.i64(self.utime);
        w.i32(count_of(Self::SCHEMA.type_name, &arrays));
        for a in arrays {
            w.f64s(a);
        }
        w.f64(self.control_command_success_rate);
        w.i8(self.robot_mode);
        w.i64(self.robot_utime);
        w.i8(self.control_mode);
    }

    fn decode_members(r: &mut Reader<'_>) -> Result<Self, DecodeError> {
        let utime = r.i64()?;
        let n = r.i32()?;
        Ok(PandaStatus {
            utime,
            joint_position: r.f64_array("num_joints", n)?,
            joint_position_desired: r.f64_array("num_joints", n)?,
            joint_velocity: r.f64_array("num_joints", n)?,
            joint_velocity_desired: r.f64_array("num_joints", n)?,
            joint_acceleration_desired: r.f64_array("num_joints", n)?,
            joint_torque: r.f64_array("num_joints", n)?,
            joint_torque_desired: r.f64_array("num_joints", n)?,
            joint_torque_external: r.f64_array("num_joints", n)?,
            control_command_success_rate: r.f64()?,
            robot_mode: r.i8()?,
            robot_utime: r.i64()?,
            control_mode: r.i8()?,
        })
    }
}

/// `drake.lcmt_panda_command`, on `PANDA_COMMAND`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PandaCommand {
    /// µs since the Unix epoch: drake-franka-driver rejects a command more
    /// than 0.1 s from its wall clock.
    pub utime: i64,
    pub joint_position: Vec<f64>,
    pub joint_velocity: Vec<f64>,
    /// N·m, without gravity (libfranka adds it).
    pub joint_torque: Vec<f64>,
    pub control_mode_expected: i8,
}

/// runtime/lcm/drake/lcmt_panda_command.lcm
pub static PANDA_COMMAND_SCHEMA: Schema = Schema {
    type_name: "drake.lcmt_panda_command",
    fields: &[
        scalar("utime", "int64_t"),
        scalar("num_joint_position", "int32_t"),
        array("joint_position", &[Dim::Var("num_joint_position")]),
        scalar("num_joint_velocity", "int32_t"),
        array("joint_velocity", &[Dim::Var("num_joint_velocity")]),
        scalar("num_joint_torque", "int32_t"),
        array("joint_torque", &[Dim::Var("num_joint_torque")]),
        scalar("control_mode_expected", "int8_t"),
    ],
};

impl PandaCommand {
    /// A torque command (`CONTROL_MODE_TORQUE` alone).
    pub fn torque(utime: i64, joint_torque: Vec<f64>) -> Self {
        PandaCommand {
            utime,
            joint_position: Vec::new(),
            joint_velocity: Vec::new(),
            joint_torque,
            control_mode_expected: PANDA_CONTROL_MODE_TORQUE,
        }
    }
}

impl Message for PandaCommand {
    const SCHEMA: &'static Schema = &PANDA_COMMAND_SCHEMA;

    fn encode_members(&self, w: &mut Writer) {
        w.i64(self.utime);
        for a in [
            &self.joint_position,
            &self.joint_velocity,
            &self.joint_torque,
        ] {
            w.i32(len_i32(a));
            w.f64s(a);
        }
        w.i8(self.control_mode_expected);
    }

    fn decode_members(r: &mut Reader<'_>) -> Result<Self, DecodeError> {
        let utime = r.i64()?;
        let n = r.i32()?;
        let joint_position = r.f64_array("num_joint_position", n)?;
        let n = r.i32()?;
        let joint_velocity = r.f64_array("num_joint_velocity", n)?;
        let n = r.i32()?;
        let joint_torque = r.f64_array("num_joint_torque", n)?;
        Ok(PandaCommand {
            utime,
            joint_position,
            joint_velocity,
            joint_torque,
            control_mode_expected: r.i8()?,
        })
    }
}

/// `drake.lcmt_schunk_wsg_status`, on `SCHUNK_WSG_STATUS`: the gripper's
/// opening and grip force (Drake's WSG driver and its simulated gripper).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SchunkWsgStatus {
    pub utime: i64,
    /// Distance between the fingers, mm.
    pub actual_position_mm: f64,
    /// Combined force of both fingers, N (read as its absolute value).
    pub actual_force: f64,
    pub actual_speed_mm_per_s: f64,
}

/// runtime/lcm/drake/lcmt_schunk_wsg_status.lcm
pub static SCHUNK_WSG_STATUS_SCHEMA: Schema = Schema {
    type_name: "drake.lcmt_schunk_wsg_status",
    fields: &[
        scalar("utime", "int64_t"),
        scalar("actual_position_mm", "double"),
        scalar("actual_force", "double"),
        scalar("actual_speed_mm_per_s", "double"),
    ],
};

impl Message for SchunkWsgStatus {
    const SCHEMA: &'static Schema = &SCHUNK_WSG_STATUS_SCHEMA;

    fn encode_members(&self, w: &mut Writer) {
        w.i64(self.utime);
        w.f64(self.actual_position_mm);
        w.f64(self.actual_force);
        w.f64(self.actual_speed_mm_per_s);
    }

    fn decode_members(r: &mut Reader<'_>) -> Result<Self, DecodeError> {
        Ok(SchunkWsgStatus {
            utime: r.i64()?,
            actual_position_mm: r.f64()?,
            actual_force: r.f64()?,
            actual_speed_mm_per_s: r.f64()?,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::messages::base_hash;

    /// The constants in the pinned wheel's `_get_hash_recursive`
    /// (drake==1.51.1, drake/lcmt_*.py); lcm-gen 1.5.3 prints the same for
    /// runtime/lcm/drake/*.lcm.
    #[test]
    fn base_hashes_are_the_wheels() {
        for (schema, base) in [
            (&IIWA_STATUS_SCHEMA, 0xf8b7_dc02_1425_5e51_u64),
            (&IIWA_COMMAND_SCHEMA, 0x6ee3_e3b9_c640_a99a),
            (&PANDA_STATUS_SCHEMA, 0x0cab_8e6f_a6c1_7d73),
            (&PANDA_COMMAND_SCHEMA, 0x7346_fbbb_8026_ace8),
            (&SCHUNK_WSG_STATUS_SCHEMA, 0x7635_771f_e2d7_2309),
        ] {
            assert_eq!(base_hash(schema), base, "{}", schema.type_name);
        }
    }

    #[test]
    fn a_negative_count_is_malformed_not_an_allocation() {
        let mut bytes = IiwaCommand::torque_only(5, vec![1.0; 7]).encode();
        bytes[16..20].copy_from_slice(&(-1_i32).to_be_bytes());
        assert!(matches!(
            IiwaCommand::decode(&bytes),
            Err(DecodeError::BadCount { value: -1, .. })
        ));
        bytes[16..20].copy_from_slice(&i32::MAX.to_be_bytes());
        assert!(matches!(
            IiwaCommand::decode(&bytes),
            Err(DecodeError::Truncated { .. })
        ));
    }
}
