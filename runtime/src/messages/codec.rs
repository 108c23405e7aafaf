//! LCM's wire encoding: big-endian primitives, fingerprint first.
//!
//! The layout is the one `lcm-gen` emits (see its generated `_encode_one`):
//! members in declaration order, integers and floats big-endian, `boolean`
//! as one signed byte, `string` as an `int32` length that counts a trailing
//! NUL, then the UTF-8 bytes and the NUL. A nested struct is its members
//! only; the 8-byte fingerprint comes once, before the outermost struct.

use std::fmt;

use super::fingerprint::{fingerprint, Schema};

/// Why received bytes are not a valid message of the expected type.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum DecodeError {
    /// The first 8 bytes name another type (or another version of this one).
    WrongFingerprint {
        type_name: &'static str,
        expected: u64,
        found: u64,
    },
    /// The message ended before a member was complete.
    Truncated {
        type_name: &'static str,
        offset: usize,
        needed: usize,
    },
    /// Bytes left over after the last member.
    TrailingBytes {
        type_name: &'static str,
        extra: usize,
    },
    /// A string whose length is not positive, lacks its NUL, or is not UTF-8.
    BadString {
        type_name: &'static str,
        offset: usize,
    },
    /// An array length member (`int32_t num_joints`) that is negative.
    BadCount {
        type_name: &'static str,
        member: &'static str,
        value: i64,
    },
    /// An enumeration-like `int8_t` member with a value outside its constants.
    BadEnum {
        type_name: &'static str,
        member: &'static str,
        value: i64,
    },
}

impl fmt::Display for DecodeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            DecodeError::WrongFingerprint {
                type_name,
                expected,
                found,
            } => write!(
                f,
                "{type_name}: wrong fingerprint {found:#018x} (expected {expected:#018x})"
            ),
            DecodeError::Truncated {
                type_name,
                offset,
                needed,
            } => write!(
                f,
                "{type_name}: message truncated at byte {offset} ({needed} more bytes needed)"
            ),
            DecodeError::TrailingBytes { type_name, extra } => {
                write!(f, "{type_name}: {extra} bytes after the last member")
            }
            DecodeError::BadString { type_name, offset } => {
                write!(f, "{type_name}: malformed string at byte {offset}")
            }
            DecodeError::BadCount {
                type_name,
                member,
                value,
            } => write!(f, "{type_name}: {member} = {value} is not a valid length"),
            DecodeError::BadEnum {
                type_name,
                member,
                value,
            } => write!(f, "{type_name}: {member} = {value} is not a known value"),
        }
    }
}

impl std::error::Error for DecodeError {}

/// What `encode` reserves: the per-cycle messages fit (a compliance
/// command, the largest, is 243 bytes), so they are written without growing.
const ENCODE_CAPACITY: usize = 512;

/// Appends LCM-encoded members to a buffer.
#[derive(Debug, Default)]
pub struct Writer {
    bytes: Vec<u8>,
}

impl Writer {
    pub fn into_bytes(self) -> Vec<u8> {
        self.bytes
    }
    pub fn i8(&mut self, v: i8) {
        self.bytes.extend_from_slice(&v.to_be_bytes());
    }
    pub fn i16(&mut self, v: i16) {
        self.bytes.extend_from_slice(&v.to_be_bytes());
    }
    pub fn i32(&mut self, v: i32) {
        self.bytes.extend_from_slice(&v.to_be_bytes());
    }
    pub fn i64(&mut self, v: i64) {
        self.bytes.extend_from_slice(&v.to_be_bytes());
    }
    pub fn u8(&mut self, v: u8) {
        self.bytes.push(v);
    }
    pub fn f32(&mut self, v: f32) {
        self.bytes.extend_from_slice(&v.to_be_bytes());
    }
    pub fn f64(&mut self, v: f64) {
        self.bytes.extend_from_slice(&v.to_be_bytes());
    }
    pub fn f64s(&mut self, vs: &[f64]) {
        for v in vs {
            self.f64(*v);
        }
    }
    pub fn bool(&mut self, v: bool) {
        self.i8(i8::from(v));
    }
    /// `string`: int32 length counting the NUL, the bytes, the NUL.
    ///
    /// # Panics
    /// If the string is longer than `i32::MAX - 1` bytes, which LCM cannot carry.
    pub fn string(&mut self, s: &str) {
        let len = i32::try_from(s.len() + 1).expect("LCM strings are shorter than 2 GiB");
        self.i32(len);
        self.bytes.extend_from_slice(s.as_bytes());
        self.bytes.push(0);
    }
}

/// Reads LCM-encoded members from a received message.
#[derive(Debug)]
pub struct Reader<'a> {
    type_name: &'static str,
    bytes: &'a [u8],
    offset: usize,
}

impl<'a> Reader<'a> {
    /// A reader over `bytes` (without fingerprint) for messages of `type_name`,
    /// which errors name.
    pub fn new(type_name: &'static str, bytes: &'a [u8]) -> Self {
        Reader {
            type_name,
            bytes,
            offset: 0,
        }
    }

    pub fn type_name(&self) -> &'static str {
        self.type_name
    }

    fn take<const N: usize>(&mut self) -> Result<[u8; N], DecodeError> {
        let rest = &self.bytes[self.offset..];
        let Some(chunk) = rest.get(..N) else {
            return Err(DecodeError::Truncated {
                type_name: self.type_name,
                offset: self.offset,
                needed: N - rest.len(),
            });
        };
        let mut out = [0u8; N];
        out.copy_from_slice(chunk);
        self.offset += N;
        Ok(out)
    }

    pub fn i8(&mut self) -> Result<i8, DecodeError> {
        self.take::<1>().map(i8::from_be_bytes)
    }
    pub fn i16(&mut self) -> Result<i16, DecodeError> {
        self.take::<2>().map(i16::from_be_bytes)
    }
    pub fn i32(&mut self) -> Result<i32, DecodeError> {
        self.take::<4>().map(i32::from_be_bytes)
    }
    pub fn i64(&mut self) -> Result<i64, DecodeError> {
        self.take::<8>().map(i64::from_be_bytes)
    }
    pub fn u8(&mut self) -> Result<u8, DecodeError> {
        self.take::<1>().map(|b| b[0])
    }
    pub fn f32(&mut self) -> Result<f32, DecodeError> {
        self.take::<4>().map(f32::from_be_bytes)
    }
    pub fn f64(&mut self) -> Result<f64, DecodeError> {
        self.take::<8>().map(f64::from_be_bytes)
    }
    pub fn f64s<const N: usize>(&mut self) -> Result<[f64; N], DecodeError> {
        let mut out = [0.0; N];
        for v in &mut out {
            *v = self.f64()?;
        }
        Ok(out)
    }
    /// A variable-length `double` array of `count` entries, `count` read
    /// earlier from the member `member` (negative is malformed).
    pub fn f64_array(&mut self, member: &'static str, count: i32) -> Result<Vec<f64>, DecodeError> {
        let n = usize::try_from(count).map_err(|_| DecodeError::BadCount {
            type_name: self.type_name,
            member,
            value: count.into(),
        })?;
        // No allocation from the count alone: a hostile count fails as truncated.
        let mut out = Vec::with_capacity(n.min(64));
        for _ in 0..n {
            out.push(self.f64()?);
        }
        Ok(out)
    }
    /// `boolean`: any non-zero byte is true, as in LCM's C decoder.
    pub fn bool(&mut self) -> Result<bool, DecodeError> {
        self.i8().map(|v| v != 0)
    }
    pub fn string(&mut self) -> Result<String, DecodeError> {
        let at = self.offset;
        let bad = DecodeError::BadString {
            type_name: self.type_name,
            offset: at,
        };
        let len = usize::try_from(self.i32()?).map_err(|_| bad.clone())?;
        if len == 0 {
            return Err(bad);
        }
        let rest = &self.bytes[self.offset..];
        let Some(body) = rest.get(..len) else {
            return Err(DecodeError::Truncated {
                type_name: self.type_name,
                offset: self.offset,
                needed: len - rest.len(),
            });
        };
        let (text, nul) = body.split_at(len - 1);
        if nul != [0] {
            return Err(bad);
        }
        let text = std::str::from_utf8(text).map_err(|_| bad)?.to_owned();
        self.offset += len;
        Ok(text)
    }

    /// Fails unless every byte was consumed.
    pub fn finish(&self) -> Result<(), DecodeError> {
        match self.bytes.len() - self.offset {
            0 => Ok(()),
            extra => Err(DecodeError::TrailingBytes {
                type_name: self.type_name,
                extra,
            }),
        }
    }
}

/// An LCM struct with its declaration and hand-written codec.
///
/// `SCHEMA` must list the members exactly as the matching `.lcm` file
/// declares them; the peer test (tests/lcm_peer.rs) checks it against the
/// Python code that `lcm-gen` generates from those files.
pub trait Message: Sized {
    const SCHEMA: &'static Schema;
    /// Computed at compile time from `SCHEMA`.
    const FINGERPRINT: u64 = fingerprint(Self::SCHEMA);

    /// The members, without fingerprint (this is how a nested struct is sent).
    fn encode_members(&self, w: &mut Writer);
    /// Reads the members, without fingerprint.
    fn decode_members(r: &mut Reader<'_>) -> Result<Self, DecodeError>;

    /// A complete message: fingerprint, then members.
    fn encode(&self) -> Vec<u8> {
        let mut bytes = Vec::with_capacity(ENCODE_CAPACITY);
        self.encode_into(&mut bytes);
        bytes
    }

    /// `encode` into `bytes` (cleared first), so that a loop that sends a
    /// message every cycle reuses one buffer instead of allocating.
    fn encode_into(&self, bytes: &mut Vec<u8>) {
        bytes.clear();
        let mut w = Writer {
            bytes: std::mem::take(bytes),
        };
        w.bytes.extend_from_slice(&Self::FINGERPRINT.to_be_bytes());
        self.encode_members(&mut w);
        *bytes = w.into_bytes();
    }

    /// Decodes a complete message, checking fingerprint and length.
    fn decode(bytes: &[u8]) -> Result<Self, DecodeError> {
        let type_name = Self::SCHEMA.type_name;
        let found = fingerprint_of(bytes).ok_or_else(|| DecodeError::Truncated {
            type_name,
            offset: 0,
            needed: 8usize.saturating_sub(bytes.len()),
        })?;
        if found != Self::FINGERPRINT {
            return Err(DecodeError::WrongFingerprint {
                type_name,
                expected: Self::FINGERPRINT,
                found,
            });
        }
        let mut r = Reader::new(type_name, &bytes[8..]);
        let message = Self::decode_members(&mut r)?;
        r.finish()?;
        Ok(message)
    }
}

/// The fingerprint a received message starts with, if it is long enough.
pub fn fingerprint_of(bytes: &[u8]) -> Option<u64> {
    let head: [u8; 8] = bytes.get(..8)?.try_into().ok()?;
    Some(u64::from_be_bytes(head))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::messages::{ComplianceCommand, RobotState};

    #[test]
    fn per_cycle_messages_fit_what_encode_reserves() {
        // Encoded sizes by the LCM rules: 8 fingerprint + members.
        let state = RobotState::default().encode();
        assert_eq!(state.len(), 8 + 8 + 8 + 7 * 8 + 6 * 8 + 8 + 1 + 8);
        let command = ComplianceCommand::default().encode();
        assert_eq!(
            command.len(),
            8 + 8 + 8 + 7 * 8 + 1 + 7 * 8 + 4 * 3 * 8 + 1 + 8 + 1
        );
        assert!(state.len().max(command.len()) <= ENCODE_CAPACITY);
    }

    #[test]
    fn encode_into_replaces_what_the_buffer_held() {
        let state = RobotState {
            sequence: 7,
            ..RobotState::default()
        };
        let mut wire = vec![0xAB; 1000];
        state.encode_into(&mut wire);
        assert_eq!(wire, state.encode());
        assert_eq!(RobotState::decode(&wire), Ok(state));
    }
}
