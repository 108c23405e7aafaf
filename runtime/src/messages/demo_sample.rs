//! `phd.demo_sample_t`: one sample of a human demonstration, as logged.
//!
//! Mirrors phd-demo's `Sample { t_s, position_mm, force_n, grip_closed }`,
//! plus the demonstration's name and a sequence number so that a log of
//! several demonstrations on one channel can be split again.

use super::codec::{DecodeError, Message, Reader, Writer};
use super::fingerprint::{Dim, Field, FieldType, Schema};

#[derive(Debug, Clone, PartialEq, Default)]
pub struct DemoSample {
    pub demonstration: String,
    pub sequence: i64,
    pub t_s: f64,
    pub position_mm: [f64; 3],
    pub force_n: [f64; 3],
    pub grip_closed: bool,
}

/// runtime/lcm/demo_sample_t.lcm
pub static DEMO_SAMPLE_SCHEMA: Schema = Schema {
    type_name: "phd.demo_sample_t",
    fields: &[
        Field {
            name: "demonstration",
            ty: FieldType::Primitive("string"),
            dims: &[],
        },
        Field {
            name: "sequence",
            ty: FieldType::Primitive("int64_t"),
            dims: &[],
        },
        Field {
            name: "t_s",
            ty: FieldType::Primitive("double"),
            dims: &[],
        },
        Field {
            name: "position_mm",
            ty: FieldType::Primitive("double"),
            dims: &[Dim::Const("3")],
        },
        Field {
            name: "force_n",
            ty: FieldType::Primitive("double"),
            dims: &[Dim::Const("3")],
        },
        Field {
            name: "grip_closed",
            ty: FieldType::Primitive("boolean"),
            dims: &[],
        },
    ],
};

impl Message for DemoSample {
    const SCHEMA: &'static Schema = &DEMO_SAMPLE_SCHEMA;

    fn encode_members(&self, w: &mut Writer) {
        w.string(&self.demonstration);
        w.i64(self.sequence);
        w.f64(self.t_s);
        w.f64s(&self.position_mm);
        w.f64s(&self.force_n);
        w.bool(self.grip_closed);
    }

    fn decode_members(r: &mut Reader<'_>) -> Result<Self, DecodeError> {
        Ok(DemoSample {
            demonstration: r.string()?,
            sequence: r.i64()?,
            t_s: r.f64()?,
            position_mm: r.f64s()?,
            force_n: r.f64s()?,
            grip_closed: r.bool()?,
        })
    }
}
