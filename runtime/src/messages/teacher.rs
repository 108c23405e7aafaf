//! `phd.hand_t` and `phd.teacher_status_t`: the simulated teacher's hand on
//! a Drake arm and what it feels back (runtime/peers/drake_teacher.py), one
//! pair per human sample in lock-step. Robot base frame, mm.

use super::codec::{DecodeError, Message, Reader, Writer};
use super::fingerprint::{Dim, Field, FieldType, Schema};

/// runtime/lcm/hand_t.lcm
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Hand {
    pub sequence: i64,
    pub demonstration: i32,
    /// The phd-scene file of this demonstration.
    pub scene: String,
    /// 1 ms steps to advance; 0 begins the demonstration, < 0 ends.
    pub steps: i32,
    pub from_mm: [f64; 3],
    pub to_mm: [f64; 3],
    pub stiffness_n_per_mm: f64,
    pub damping_n_s_per_mm: f64,
    pub grip_closed: bool,
    /// False once the hand has let go: no force.
    pub holding: bool,
}

const fn primitive(name: &'static str, ty: &'static str, dims: &'static [Dim]) -> Field {
    Field {
        name,
        ty: FieldType::Primitive(ty),
        dims,
    }
}

const THREE: &[Dim] = &[Dim::Const("3")];

pub static HAND_SCHEMA: Schema = Schema {
    type_name: "phd.hand_t",
    fields: &[
        primitive("sequence", "int64_t", &[]),
        primitive("demonstration", "int32_t", &[]),
        primitive("scene", "string", &[]),
        primitive("steps", "int32_t", &[]),
        primitive("from_mm", "double", THREE),
        primitive("to_mm", "double", THREE),
        primitive("stiffness_n_per_mm", "double", &[]),
        primitive("damping_n_s_per_mm", "double", &[]),
        primitive("grip_closed", "boolean", &[]),
        primitive("holding", "boolean", &[]),
    ],
};

impl Message for Hand {
    const SCHEMA: &'static Schema = &HAND_SCHEMA;

    fn encode_members(&self, w: &mut Writer) {
        w.i64(self.sequence);
        w.i32(self.demonstration);
        w.string(&self.scene);
        w.i32(self.steps);
        w.f64s(&self.from_mm);
        w.f64s(&self.to_mm);
        w.f64(self.stiffness_n_per_mm);
        w.f64(self.damping_n_s_per_mm);
        w.bool(self.grip_closed);
        w.bool(self.holding);
    }

    fn decode_members(r: &mut Reader<'_>) -> Result<Self, DecodeError> {
        Ok(Hand {
            sequence: r.i64()?,
            demonstration: r.i32()?,
            scene: r.string()?,
            steps: r.i32()?,
            from_mm: r.f64s()?,
            to_mm: r.f64s()?,
            stiffness_n_per_mm: r.f64()?,
            damping_n_s_per_mm: r.f64()?,
            grip_closed: r.bool()?,
            holding: r.bool()?,
        })
    }
}

/// runtime/lcm/teacher_status_t.lcm
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TeacherStatus {
    /// The [`Hand`] answered.
    pub sequence: i64,
    /// The arm's clock, µs.
    pub utime: i64,
    pub demonstration: i32,
    pub tool_mm: [f64; 3],
    pub tool_velocity_mm_s: [f64; 3],
    pub hand_force_n: [f64; 3],
    /// Per piece of the scene, in its order: its force on the tool, N.
    pub piece_force_n: Vec<[f64; 3]>,
}

pub static TEACHER_STATUS_SCHEMA: Schema = Schema {
    type_name: "phd.teacher_status_t",
    fields: &[
        primitive("sequence", "int64_t", &[]),
        primitive("utime", "int64_t", &[]),
        primitive("demonstration", "int32_t", &[]),
        primitive("tool_mm", "double", THREE),
        primitive("tool_velocity_mm_s", "double", THREE),
        primitive("hand_force_n", "double", THREE),
        primitive("num_pieces", "int32_t", &[]),
        primitive(
            "piece_force_n",
            "double",
            &[Dim::Var("num_pieces"), Dim::Const("3")],
        ),
    ],
};

impl Message for TeacherStatus {
    const SCHEMA: &'static Schema = &TEACHER_STATUS_SCHEMA;

    fn encode_members(&self, w: &mut Writer) {
        w.i64(self.sequence);
        w.i64(self.utime);
        w.i32(self.demonstration);
        w.f64s(&self.tool_mm);
        w.f64s(&self.tool_velocity_mm_s);
        w.f64s(&self.hand_force_n);
        w.i32(self.piece_force_n.len() as i32);
        for f in &self.piece_force_n {
            w.f64s(f);
        }
    }

    fn decode_members(r: &mut Reader<'_>) -> Result<Self, DecodeError> {
        let sequence = r.i64()?;
        let utime = r.i64()?;
        let demonstration = r.i32()?;
        let tool_mm = r.f64s()?;
        let tool_velocity_mm_s = r.f64s()?;
        let hand_force_n = r.f64s()?;
        let n = r.i32()?;
        let flat = r.f64_array("piece_force_n", n.saturating_mul(3))?;
        Ok(TeacherStatus {
            sequence,
            utime,
            demonstration,
            tool_mm,
            tool_velocity_mm_s,
            hand_force_n,
            piece_force_n: flat.chunks(3).map(|c| [c[0], c[1], c[2]]).collect(),
        })
    }
}
