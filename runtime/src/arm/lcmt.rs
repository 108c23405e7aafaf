//! Drake's arm messages (package `drake`, runtime/lcm/drake/*.lcm): the
//! status and command of drake-iiwa-driver and drake-franka-driver, whose
//! field lists are those of the pinned wheel `drake==1.51.1`. Each type is
//! its [`Schema`] (from which the fingerprint is computed) and one
//! schema-driven codec writes and reads every one of them ([`encode`],
//! [`Members`]): a message only lists its members in the schema's order.
//! tests/drake_types.rs checks the bytes both ways against the wheel's
//! Python modules.
//!
//! A count member (`num_joints`) is not held in the message: it is the
//! length of the arrays it sizes, which must agree: encoding a message
//! whose arrays sized by one count differ in length is a programming error
//! and panics.

use std::borrow::Cow;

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

/// One member's value, as the codec writes and reads it.
#[derive(Debug, Clone, PartialEq)]
enum Value<'a> {
    I8(i8),
    I64(i64),
    F64(f64),
    F64s(Cow<'a, [f64]>),
}

fn doubles(values: &[f64]) -> Value<'_> {
    Value::F64s(Cow::Borrowed(values))
}

/// The count an array of `field` is sized by, if it is one.
fn sized_by(field: &Field) -> Option<&'static str> {
    match field.dims {
        [Dim::Var(count)] => Some(count),
        _ => None,
    }
}

/// A member that only counts a later array's elements.
fn is_count(schema: &Schema, field: &Field) -> bool {
    schema
        .fields
        .iter()
        .any(|f| sized_by(f) == Some(field.name))
}

/// The shared length of the arrays `count` sizes, among `values` (the
/// schema's members less its counts, in order).
fn count_of(schema: &Schema, count: &str, values: &[Value<'_>]) -> i32 {
    let members = schema.fields.iter().filter(|f| !is_count(schema, f));
    let lengths: Vec<usize> = members
        .zip(values)
        .filter(|(f, _)| sized_by(f) == Some(count))
        .map(|(_, v)| match v {
            Value::F64s(a) => a.len(),
            other => panic!("{}: {count} sizes {other:?}", schema.type_name),
        })
        .collect();
    let n = lengths.first().copied().unwrap_or(0);
    assert!(
        lengths.iter().all(|&l| l == n),
        "{}: arrays sized by {count} of different lengths",
        schema.type_name
    );
    i32::try_from(n).expect("fewer than 2^31 elements")
}

/// Writes `values` (the schema's members less its counts, in the schema's
/// order) as `schema` lays them out, each count from its arrays.
fn encode(schema: &Schema, values: &[Value<'_>], w: &mut Writer) {
    let mut next = values.iter();
    for field in schema.fields {
        if is_count(schema, field) {
            w.i32(count_of(schema, field.name, values));
            continue;
        }
        match (field.ty, next.next()) {
            (FieldType::Primitive("int8_t"), Some(Value::I8(v))) => w.i8(*v),
            (FieldType::Primitive("int64_t"), Some(Value::I64(v))) => w.i64(*v),
            (FieldType::Primitive("double"), Some(Value::F64(v))) => w.f64(*v),
            (FieldType::Primitive("double"), Some(Value::F64s(a))) => w.f64s(a),
            (ty, v) => panic!("{}.{}: {ty:?} given {v:?}", schema.type_name, field.name),
        }
    }
}

/// A decoded message's members (less its counts) in the schema's order,
/// taken one by one into the message's fields.
struct Members {
    type_name: &'static str,
    values: std::vec::IntoIter<Value<'static>>,
}

impl Members {
    /// Reads every member `schema` lays out.
    fn decode(schema: &'static Schema, r: &mut Reader<'_>) -> Result<Members, DecodeError> {
        let mut counts: Vec<(&str, i32)> = Vec::new();
        let mut values = Vec::new();
        for field in schema.fields {
            if is_count(schema, field) {
                counts.push((field.name, r.i32()?));
                continue;
            }
            values.push(match (field.ty, sized_by(field)) {
                (FieldType::Primitive("int8_t"), None) => Value::I8(r.i8()?),
                (FieldType::Primitive("int64_t"), None) => Value::I64(r.i64()?),
                (FieldType::Primitive("double"), None) => Value::F64(r.f64()?),
                (FieldType::Primitive("double"), Some(count)) => {
                    let n = counts.iter().find(|(c, _)| *c == count).map_or(0, |c| c.1);
                    Value::F64s(Cow::Owned(r.f64_array(count, n)?))
                }
                (ty, _) => panic!("{}.{}: no codec for {ty:?}", schema.type_name, field.name),
            });
        }
        Ok(Members {
            type_name: schema.type_name,
            values: values.into_iter(),
        })
    }

    fn next(&mut self) -> Value<'static> {
        let type_name = self.type_name;
        self.values
            .next()
            .unwrap_or_else(|| panic!("{type_name}: fewer members than fields"))
    }

    fn i8(&mut self) -> i8 {
        match self.next() {
            Value::I8(v) => v,
            other => panic!("{}: expected an int8_t, not {other:?}", self.type_name),
        }
    }

    fn i64(&mut self) -> i64 {
        match self.next() {
            Value::I64(v) => v,
            other => panic!("{}: expected an int64_t, not {other:?}", self.type_name),
        }
    }

    fn f64(&mut self) -> f64 {
        match self.next() {
            Value::F64(v) => v,
            other => panic!("{}: expected a double, not {other:?}", self.type_name),
        }
    }

    fn f64s(&mut self) -> Vec<f64> {
        match self.next() {
            Value::F64s(v) => v.into_owned(),
            other => panic!("{}: expected a double array, not {other:?}", self.type_name),
        }
    }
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
        let mut values = vec![Value::I64(self.utime)];
        values.extend(self.arrays().map(doubles));
        encode(Self::SCHEMA, &values, w);
    }

    fn decode_members(r: &mut Reader<'_>) -> Result<Self, DecodeError> {
        let mut m = Members::decode(Self::SCHEMA, r)?;
        Ok(IiwaStatus {
            utime: m.i64(),
            joint_position_measured: m.f64s(),
            joint_velocity_estimated: m.f64s(),
            joint_position_commanded: m.f64s(),
            joint_position_ipo: m.f64s(),
            joint_torque_measured: m.f64s(),
            joint_torque_commanded: m.f64s(),
            joint_torque_external: m.f64s(),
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
        let values = [
            Value::I64(self.utime),
            doubles(&self.joint_position),
            doubles(&self.joint_torque),
        ];
        encode(Self::SCHEMA, &values, w);
    }

    fn decode_members(r: &mut Reader<'_>) -> Result<Self, DecodeError> {
        let mut m = Members::decode(Self::SCHEMA, r)?;
        Ok(IiwaCommand {
            utime: m.i64(),
            joint_position: m.f64s(),
            joint_torque: m.f64s(),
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
        let mut values = vec![Value::I64(self.utime)];
        values.extend(self.arrays().map(doubles));
        values.extend([
            Value::F64(self.control_command_success_rate),
            Value::I8(self.robot_mode),
            Value::I64(self.robot_utime),
            Value::I8(self.control_mode),
        ]);
        encode(Self::SCHEMA, &values, w);
    }

    fn decode_members(r: &mut Reader<'_>) -> Result<Self, DecodeError> {
        let mut m = Members::decode(Self::SCHEMA, r)?;
        Ok(PandaStatus {
            utime: m.i64(),
            joint_position: m.f64s(),
            joint_position_desired: m.f64s(),
            joint_velocity: m.f64s(),
            joint_velocity_desired: m.f64s(),
            joint_acceleration_desired: m.f64s(),
            joint_torque: m.f64s(),
            joint_torque_desired: m.f64s(),
            joint_torque_external: m.f64s(),
            control_command_success_rate: m.f64(),
            robot_mode: m.i8(),
            robot_utime: m.i64(),
            control_mode: m.i8(),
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
        let values = [
            Value::I64(self.utime),
            doubles(&self.joint_position),
            doubles(&self.joint_velocity),
            doubles(&self.joint_torque),
            Value::I8(self.control_mode_expected),
        ];
        encode(Self::SCHEMA, &values, w);
    }

    fn decode_members(r: &mut Reader<'_>) -> Result<Self, DecodeError> {
        let mut m = Members::decode(Self::SCHEMA, r)?;
        Ok(PandaCommand {
            utime: m.i64(),
            joint_position: m.f64s(),
            joint_velocity: m.f64s(),
            joint_torque: m.f64s(),
            control_mode_expected: m.i8(),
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
        let values = [
            Value::I64(self.utime),
            Value::F64(self.actual_position_mm),
            Value::F64(self.actual_force),
            Value::F64(self.actual_speed_mm_per_s),
        ];
        encode(Self::SCHEMA, &values, w);
    }

    fn decode_members(r: &mut Reader<'_>) -> Result<Self, DecodeError> {
        let mut m = Members::decode(Self::SCHEMA, r)?;
        Ok(SchunkWsgStatus {
            utime: m.i64(),
            actual_position_mm: m.f64(),
            actual_force: m.f64(),
            actual_speed_mm_per_s: m.f64(),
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
    #[should_panic(expected = "arrays sized by num_joints of different lengths")]
    fn joint_arrays_of_different_lengths_are_a_programming_error() {
        let status = IiwaStatus {
            joint_position_measured: vec![0.0; 7],
            ..IiwaStatus::default()
        };
        status.encode();
    }

    /// Every count is written from the arrays it sizes, in its place.
    #[test]
    fn counts_come_from_the_arrays_they_size() {
        let command = PandaCommand {
            utime: 1,
            joint_position: vec![0.5; 2],
            joint_velocity: Vec::new(),
            joint_torque: vec![0.25; 3],
            control_mode_expected: 4,
        };
        let bytes = command.encode();
        let at = |offset: usize| i32::from_be_bytes(bytes[offset..offset + 4].try_into().unwrap());
        // fingerprint 8, utime 8, then num_joint_position, 2 doubles,
        // num_joint_velocity, num_joint_torque, 3 doubles, the mode.
        assert_eq!((at(16), at(36), at(40)), (2, 0, 3));
        assert_eq!(bytes.len(), 16 + 4 + 16 + 4 + 4 + 24 + 1);
        assert_eq!(PandaCommand::decode(&bytes).unwrap(), command);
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
