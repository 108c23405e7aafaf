//! `phd.robot_state_t`: what the robot publishes every control cycle.

use super::codec::{DecodeError, Message, Reader, Writer};
use super::fingerprint::{Field, FieldType, Schema};
use super::geometry::{Pose, Wrench, POSE_SCHEMA, WRENCH_SCHEMA};

/// Tool pose and wrench in the robot base frame, gripper, and a sequence
/// number that increases by one per state (the executor's watchdog checks it).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RobotState {
    pub time_us: i64,
    pub sequence: i64,
    pub pose: Pose,
    pub wrench: Wrench,
    pub gripper_opening_mm: f64,
    pub gripper_closed: bool,
    /// The executor id whose commands the robot obeys (0: none).
    pub controller_id: i64,
}

/// runtime/lcm/robot_state_t.lcm
pub static ROBOT_STATE_SCHEMA: Schema = Schema {
    type_name: "phd.robot_state_t",
    fields: &[
        Field {
            name: "time_us",
            ty: FieldType::Primitive("int64_t"),
            dims: &[],
        },
        Field {
            name: "sequence",
            ty: FieldType::Primitive("int64_t"),
            dims: &[],
        },
        Field {
            name: "pose",
            ty: FieldType::Struct(&POSE_SCHEMA),
            dims: &[],
        },
        Field {
            name: "wrench",
            ty: FieldType::Struct(&WRENCH_SCHEMA),
            dims: &[],
        },
        Field {
            name: "gripper_opening_mm",
            ty: FieldType::Primitive("double"),
            dims: &[],
        },
        Field {
            name: "gripper_closed",
            ty: FieldType::Primitive("boolean"),
            dims: &[],
        },
        Field {
            name: "controller_id",
            ty: FieldType::Primitive("int64_t"),
            dims: &[],
        },
    ],
};

impl Message for RobotState {
    const SCHEMA: &'static Schema = &ROBOT_STATE_SCHEMA;

    fn encode_members(&self, w: &mut Writer) {
        w.i64(self.time_us);
        w.i64(self.sequence);
        self.pose.encode_members(w);
        self.wrench.encode_members(w);
        w.f64(self.gripper_opening_mm);
        w.bool(self.gripper_closed);
        w.i64(self.controller_id);
    }

    fn decode_members(r: &mut Reader<'_>) -> Result<Self, DecodeError> {
        Ok(RobotState {
            time_us: r.i64()?,
            sequence: r.i64()?,
            pose: Pose::decode_members(r)?,
            wrench: Wrench::decode_members(r)?,
            gripper_opening_mm: r.f64()?,
            gripper_closed: r.bool()?,
            controller_id: r.i64()?,
        })
    }
}
