//! `phd.compliance_command_t`: the impedance set-point the executor sends.

use super::codec::{DecodeError, Message, Reader, Writer};
use super::fingerprint::{Dim, Field, FieldType, Schema};
use super::geometry::{Pose, POSE_SCHEMA};

/// Which frame the compliance frame is (the `FRAME_*` constants of the .lcm).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ComplianceFrame {
    /// The robot base frame.
    #[default]
    Base,
    /// The tool frame.
    Tool,
    /// The contact frame of the subtask (edge or surface frame).
    Contact,
}

impl ComplianceFrame {
    pub fn code(self) -> i8 {
        match self {
            ComplianceFrame::Base => 0,
            ComplianceFrame::Tool => 1,
            ComplianceFrame::Contact => 2,
        }
    }

    pub fn from_code(code: i8) -> Option<Self> {
        match code {
            0 => Some(ComplianceFrame::Base),
            1 => Some(ComplianceFrame::Tool),
            2 => Some(ComplianceFrame::Contact),
            _ => None,
        }
    }
}

/// Reference pose, and stiffness, damping and nominal force along the axes
/// of the compliance frame (`frame_pose`, in the base frame).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ComplianceCommand {
    pub time_us: i64,
    pub sequence: i64,
    pub reference: Pose,
    pub frame: ComplianceFrame,
    pub frame_pose: Pose,
    pub stiffness_n_per_mm: [f64; 3],
    pub rotational_stiffness_n_mm_per_rad: [f64; 3],
    pub damping_n_s_per_mm: [f64; 3],
    /// The force to hold against the contact (thesis eq. 3.32).
    pub nominal_force_n: [f64; 3],
    pub gripper_closed: bool,
    /// Who sends it (the control handshake): the robot obeys one id until
    /// it releases or falls silent for the robot's timeout.
    pub executor_id: i64,
    /// The sender's last command: hold here, then obey whoever comes next.
    pub release: bool,
}

const fn scalar(name: &'static str, ty: &'static str) -> Field {
    Field {
        name,
        ty: FieldType::Primitive(ty),
        dims: &[],
    }
}

const fn vec3(name: &'static str) -> Field {
    Field {
        name,
        ty: FieldType::Primitive("double"),
        dims: &[Dim::Const("3")],
    }
}

/// runtime/lcm/compliance_command_t.lcm
pub static COMPLIANCE_COMMAND_SCHEMA: Schema = Schema {
    type_name: "phd.compliance_command_t",
    fields: &[
        scalar("time_us", "int64_t"),
        scalar("sequence", "int64_t"),
        Field {
            name: "reference",
            ty: FieldType::Struct(&POSE_SCHEMA),
            dims: &[],
        },
        scalar("frame", "int8_t"),
        Field {
            name: "frame_pose",
            ty: FieldType::Struct(&POSE_SCHEMA),
            dims: &[],
        },
        vec3("stiffness_n_per_mm"),
        vec3("rotational_stiffness_n_mm_per_rad"),
        vec3("damping_n_s_per_mm"),
        vec3("nominal_force_n"),
        scalar("gripper_closed", "boolean"),
        scalar("executor_id", "int64_t"),
        scalar("release", "boolean"),
    ],
};

impl Message for ComplianceCommand {
    const SCHEMA: &'static Schema = &COMPLIANCE_COMMAND_SCHEMA;

    fn encode_members(&self, w: &mut Writer) {
        w.i64(self.time_us);
        w.i64(self.sequence);
        self.reference.encode_members(w);
        w.i8(self.frame.code());
        self.frame_pose.encode_members(w);
        w.f64s(&self.stiffness_n_per_mm);
        w.f64s(&self.rotational_stiffness_n_mm_per_rad);
        w.f64s(&self.damping_n_s_per_mm);
        w.f64s(&self.nominal_force_n);
        w.bool(self.gripper_closed);
        w.i64(self.executor_id);
        w.bool(self.release);
    }

    fn decode_members(r: &mut Reader<'_>) -> Result<Self, DecodeError> {
        let time_us = r.i64()?;
        let sequence = r.i64()?;
        let reference = Pose::decode_members(r)?;
        let code = r.i8()?;
        let frame = ComplianceFrame::from_code(code).ok_or(DecodeError::BadEnum {
            type_name: r.type_name(),
            member: "frame",
            value: code.into(),
        })?;
        Ok(ComplianceCommand {
            time_us,
            sequence,
            reference,
            frame,
            frame_pose: Pose::decode_members(r)?,
            stiffness_n_per_mm: r.f64s()?,
            rotational_stiffness_n_mm_per_rad: r.f64s()?,
            damping_n_s_per_mm: r.f64s()?,
            nominal_force_n: r.f64s()?,
            gripper_closed: r.bool()?,
            executor_id: r.i64()?,
            release: r.bool()?,
        })
    }
}
