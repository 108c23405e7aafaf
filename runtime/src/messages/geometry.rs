//! `phd.pose_t` and `phd.wrench_t`: the geometric parts of other messages.

use super::codec::{DecodeError, Message, Reader, Writer};
use super::fingerprint::{Dim, Field, FieldType, Schema};

/// A pose: position in mm and orientation as a unit quaternion (w, x, y, z).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    pub position_mm: [f64; 3],
    pub orientation_wxyz: [f64; 4],
}

impl Pose {
    /// At `position_mm` with the identity orientation.
    pub fn at(position_mm: [f64; 3]) -> Self {
        Pose {
            position_mm,
            orientation_wxyz: [1.0, 0.0, 0.0, 0.0],
        }
    }
}

impl Default for Pose {
    fn default() -> Self {
        Pose::at([0.0; 3])
    }
}

/// runtime/lcm/pose_t.lcm
pub static POSE_SCHEMA: Schema = Schema {
    type_name: "phd.pose_t",
    fields: &[
        Field {
            name: "position_mm",
            ty: FieldType::Primitive("double"),
            dims: &[Dim::Const("3")],
        },
        Field {
            name: "orientation_wxyz",
            ty: FieldType::Primitive("double"),
            dims: &[Dim::Const("4")],
        },
    ],
};

impl Message for Pose {
    const SCHEMA: &'static Schema = &POSE_SCHEMA;

    fn encode_members(&self, w: &mut Writer) {
        w.f64s(&self.position_mm);
        w.f64s(&self.orientation_wxyz);
    }

    fn decode_members(r: &mut Reader<'_>) -> Result<Self, DecodeError> {
        Ok(Pose {
            position_mm: r.f64s()?,
            orientation_wxyz: r.f64s()?,
        })
    }
}

/// A force (N) and torque (N·mm) at the tool point.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Wrench {
    pub force_n: [f64; 3],
    pub torque_n_mm: [f64; 3],
}

/// runtime/lcm/wrench_t.lcm
pub static WRENCH_SCHEMA: Schema = Schema {
    type_name: "phd.wrench_t",
    fields: &[
        Field {
            name: "force_n",
            ty: FieldType::Primitive("double"),
            dims: &[Dim::Const("3")],
        },
        Field {
            name: "torque_n_mm",
            ty: FieldType::Primitive("double"),
            dims: &[Dim::Const("3")],
        },
    ],
};

impl Message for Wrench {
    const SCHEMA: &'static Schema = &WRENCH_SCHEMA;

    fn encode_members(&self, w: &mut Writer) {
        w.f64s(&self.force_n);
        w.f64s(&self.torque_n_mm);
    }

    fn decode_members(r: &mut Reader<'_>) -> Result<Self, DecodeError> {
        Ok(Wrench {
            force_n: r.f64s()?,
            torque_n_mm: r.f64s()?,
        })
    }
}
