//! LCM type fingerprints, computed at compile time exactly as `lcm-gen` does.
//!
//! Every encoded LCM message starts with an 8-byte big-endian fingerprint of
//! its type. `lcm-gen` computes it in two steps (lcmgen.c `lcm_struct_hash`,
//! and the `_get_hash_recursive` it emits into every generated type):
//!
//! 1. a *base hash* over the member list: for each member its name, its type
//!    name when the type is primitive (a struct's name is left out so that
//!    renaming a type keeps its hash), the number of dimensions, and for
//!    each dimension its mode (0 constant, 1 variable) and its size text;
//! 2. the *fingerprint*: the base hash plus the fingerprint of every member
//!    whose type is a struct (once per such member), rotated left by one bit.
//!    A type already on the path from the root contributes 0, which is what
//!    stops the recursion for self-referencing types.
//!
//! The byte arithmetic follows the C code: `int64_t` with arithmetic shift
//! right, and the added byte is a (signed) `char`.

/// How long one array dimension is.
#[derive(Debug, Clone, Copy)]
pub enum Dim {
    /// A fixed size, as written in the .lcm file (`double position_mm[3]`),
    /// or the value text of the named constant it refers to.
    Const(&'static str),
    /// A size given by an earlier integer member (`pose_t poses[count]`).
    Var(&'static str),
}

/// The type of one member.
#[derive(Debug, Clone, Copy)]
pub enum FieldType {
    /// One of lcm-gen's primitive types, spelled as in .lcm files:
    /// `int8_t`, `int16_t`, `int32_t`, `int64_t`, `byte`, `float`, `double`,
    /// `string`, `boolean`.
    Primitive(&'static str),
    /// Another LCM struct.
    Struct(&'static Schema),
}

/// One member of an LCM struct (constants do not enter the hash).
#[derive(Debug, Clone, Copy)]
pub struct Field {
    pub name: &'static str,
    pub ty: FieldType,
    pub dims: &'static [Dim],
}

/// The declaration of an LCM struct, in member order.
#[derive(Debug)]
pub struct Schema {
    /// Fully qualified name (`phd.pose_t`); used only as the recursion guard.
    pub type_name: &'static str,
    pub fields: &'static [Field],
}

/// Deepest nesting of struct members that [`fingerprint`] follows.
const MAX_DEPTH: usize = 32;

/// lcmgen.c `hash_update`: `v = ((v << 8) ^ (v >> 55)) + c` on `int64_t`.
const fn hash_update(v: i64, c: i8) -> i64 {
    ((v.wrapping_shl(8)) ^ (v >> 55)).wrapping_add(c as i64)
}

/// lcmgen.c `hash_string_update`: the length (as a `char`), then each byte.
const fn hash_string_update(mut v: i64, s: &str) -> i64 {
    let bytes = s.as_bytes();
    v = hash_update(v, bytes.len() as i8);
    let mut i = 0;
    while i < bytes.len() {
        v = hash_update(v, bytes[i] as i8);
        i += 1;
    }
    v
}

/// lcmgen.c `lcm_struct_hash`: the hash of the member list alone.
pub const fn base_hash(schema: &Schema) -> u64 {
    let mut v: i64 = 0x1234_5678;
    let mut i = 0;
    while i < schema.fields.len() {
        let field = &schema.fields[i];
        v = hash_string_update(v, field.name);
        if let FieldType::Primitive(type_name) = field.ty {
            v = hash_string_update(v, type_name);
        }
        v = hash_update(v, field.dims.len() as i8);
        let mut j = 0;
        while j < field.dims.len() {
            let (mode, size) = match field.dims[j] {
                Dim::Const(size) => (0, size),
                Dim::Var(size) => (1, size),
            };
            v = hash_update(v, mode);
            v = hash_string_update(v, size);
            j += 1;
        }
        i += 1;
    }
    v as u64
}

const fn str_eq(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}

/// The emitted `_get_hash_recursive(parents)`, with `parents[..depth]` the
/// types on the path from the root.
const fn hash_recursive(schema: &Schema, parents: &[&str; MAX_DEPTH], depth: usize) -> u64 {
    let mut k = 0;
    while k < depth {
        if str_eq(parents[k], schema.type_name) {
            return 0;
        }
        k += 1;
    }
    assert!(
        depth < MAX_DEPTH,
        "LCM struct nesting deeper than MAX_DEPTH"
    );
    let mut path = *parents;
    path[depth] = schema.type_name;
    let mut hash = base_hash(schema);
    let mut i = 0;
    while i < schema.fields.len() {
        if let FieldType::Struct(inner) = schema.fields[i].ty {
            hash = hash.wrapping_add(hash_recursive(inner, &path, depth + 1));
        }
        i += 1;
    }
    hash.rotate_left(1)
}

/// The fingerprint that starts every encoded message of this type.
pub const fn fingerprint(schema: &Schema) -> u64 {
    hash_recursive(schema, &[""; MAX_DEPTH], 0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn primitive_only_struct_hashes_are_rotated_base_hashes() {
        static ONE: Schema = Schema {
            type_name: "t.one_t",
            fields: &[Field {
                name: "a",
                ty: FieldType::Primitive("int8_t"),
                dims: &[],
            }],
        };
        assert_eq!(fingerprint(&ONE), base_hash(&ONE).rotate_left(1));
    }

    #[test]
    fn self_reference_contributes_zero() {
        static NODE: Schema = Schema {
            type_name: "t.node_t",
            fields: &[
                Field {
                    name: "n",
                    ty: FieldType::Primitive("int32_t"),
                    dims: &[],
                },
                Field {
                    name: "children",
                    ty: FieldType::Struct(&NODE),
                    dims: &[Dim::Var("n")],
                },
            ],
        };
        assert_eq!(fingerprint(&NODE), base_hash(&NODE).rotate_left(1));
    }
}
