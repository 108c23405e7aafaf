//! Rust codecs for runtime/tests/peer/lcm/phdtest.lcm, written the same way
//! as the real ones, to check against lcm-gen what phd's own types do not
//! use: every primitive, variable and 2-D arrays, a constant, struct arrays,
//! and a self-referencing struct.

use phd_runtime::messages::{
    DecodeError, Dim, Field, FieldType, Message, Pose, Reader, Schema, Writer,
};
use serde_json::{json, Value};

#[derive(Debug, Clone, PartialEq, Default)]
pub struct Node {
    pub children: Vec<Node>,
    pub label: String,
}

pub static NODE_SCHEMA: Schema = Schema {
    type_name: "phdtest.node_t",
    fields: &[
        Field {
            name: "n",
            ty: FieldType::Primitive("int32_t"),
            dims: &[],
        },
        Field {
            name: "children",
            ty: FieldType::Struct(&NODE_SCHEMA),
            dims: &[Dim::Var("n")],
        },
        Field {
            name: "label",
            ty: FieldType::Primitive("string"),
            dims: &[],
        },
    ],
};

fn count(r: &mut Reader<'_>) -> Result<usize, DecodeError> {
    let n = r.i32()?;
    usize::try_from(n).map_err(|_| DecodeError::BadEnum {
        type_name: r.type_name(),
        member: "array length",
        value: n.into(),
    })
}

impl Message for Node {
    const SCHEMA: &'static Schema = &NODE_SCHEMA;

    fn encode_members(&self, w: &mut Writer) {
        w.i32(self.children.len() as i32);
        for child in &self.children {
            child.encode_members(w);
        }
        w.string(&self.label);
    }

    fn decode_members(r: &mut Reader<'_>) -> Result<Self, DecodeError> {
        let n = count(r)?;
        let children = (0..n)
            .map(|_| Node::decode_members(r))
            .collect::<Result<_, _>>()?;
        Ok(Node {
            children,
            label: r.string()?,
        })
    }
}

impl Node {
    pub fn json(&self) -> Value {
        json!({
            "n": self.children.len(),
            "children": self.children.iter().map(Node::json).collect::<Vec<_>>(),
            "label": self.label,
        })
    }
}

#[derive(Debug, Clone, PartialEq, Default)]
pub struct Sink {
    pub a: i8,
    pub b: i16,
    pub c: i32,
    pub d: i64,
    pub e: u8,
    pub f: f32,
    pub g: f64,
    pub h: String,
    pub i: bool,
    pub matrix: Vec<[f64; 2]>,
    pub blob: [u8; 3],
    pub words: [String; 2],
    pub poses: Vec<Pose>,
    pub tree: Node,
    pub pair: [Node; 2],
}

const fn one(name: &'static str, ty: &'static str) -> Field {
    Field {
        name,
        ty: FieldType::Primitive(ty),
        dims: &[],
    }
}

pub static SINK_SCHEMA: Schema = Schema {
    type_name: "phdtest.sink_t",
    fields: &[
        one("a", "int8_t"),
        one("b", "int16_t"),
        one("c", "int32_t"),
        one("d", "int64_t"),
        one("e", "byte"),
        one("f", "float"),
        one("g", "double"),
        one("h", "string"),
        one("i", "boolean"),
        one("rows", "int32_t"),
        Field {
            name: "matrix",
            ty: FieldType::Primitive("double"),
            dims: &[Dim::Var("rows"), Dim::Const("2")],
        },
        Field {
            name: "blob",
            ty: FieldType::Primitive("byte"),
            dims: &[Dim::Const("3")],
        },
        Field {
            name: "words",
            ty: FieldType::Primitive("string"),
            dims: &[Dim::Const("2")],
        },
        Field {
            name: "poses",
            ty: FieldType::Struct(<Pose as Message>::SCHEMA),
            dims: &[Dim::Var("rows")],
        },
        Field {
            name: "tree",
            ty: FieldType::Struct(&NODE_SCHEMA),
            dims: &[],
        },
        Field {
            name: "pair",
            ty: FieldType::Struct(&NODE_SCHEMA),
            dims: &[Dim::Const("2")],
        },
    ],
};

impl Message for Sink {
    const SCHEMA: &'static Schema = &SINK_SCHEMA;

    /// # Panics
    /// If `matrix` and `poses` differ in length (both are `[rows]`).
    fn encode_members(&self, w: &mut Writer) {
        assert_eq!(self.matrix.len(), self.poses.len(), "rows");
        w.i8(self.a);
        w.i16(self.b);
        w.i32(self.c);
        w.i64(self.d);
        w.u8(self.e);
        w.f32(self.f);
        w.f64(self.g);
        w.string(&self.h);
        w.bool(self.i);
        w.i32(self.matrix.len() as i32);
        for row in &self.matrix {
            w.f64s(row);
        }
        for byte in self.blob {
            w.u8(byte);
        }
        for word in &self.words {
            w.string(word);
        }
        for pose in &self.poses {
            pose.encode_members(w);
        }
        self.tree.encode_members(w);
        for node in &self.pair {
            node.encode_members(w);
        }
    }

    fn decode_members(r: &mut Reader<'_>) -> Result<Self, DecodeError> {
        let (a, b, c, d, e, f, g) = (
            r.i8()?,
            r.i16()?,
            r.i32()?,
            r.i64()?,
            r.u8()?,
            r.f32()?,
            r.f64()?,
        );
        let (h, i) = (r.string()?, r.bool()?);
        let rows = count(r)?;
        let matrix = (0..rows).map(|_| r.f64s::<2>()).collect::<Result<_, _>>()?;
        let blob = [r.u8()?, r.u8()?, r.u8()?];
        let words = [r.string()?, r.string()?];
        let poses = (0..rows)
            .map(|_| Pose::decode_members(r))
            .collect::<Result<_, _>>()?;
        let tree = Node::decode_members(r)?;
        let pair = [Node::decode_members(r)?, Node::decode_members(r)?];
        Ok(Sink {
            a,
            b,
            c,
            d,
            e,
            f,
            g,
            h,
            i,
            matrix,
            blob,
            words,
            poses,
            tree,
            pair,
        })
    }
}
