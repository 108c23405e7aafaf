//! The LCM message types of package `phd` (runtime/lcm/*.lcm) and their codecs.
//!
//! lcm-gen has no Rust emitter, so each type's codec is written by hand next
//! to a [`Schema`] that mirrors its .lcm file; the fingerprint is computed
//! from the schema at compile time ([`fingerprint`]), and tests/lcm_peer.rs
//! checks fingerprints and bytes against the Python code lcm-gen generates.

pub mod codec;
pub mod compliance_command;
pub mod demo_sample;
pub mod fingerprint;
pub mod geometry;
pub mod robot_state;
pub mod task_status;
pub mod teacher;

#[cfg(test)]
mod tests;

pub use codec::{fingerprint_of, DecodeError, Message, Reader, Writer};
pub use compliance_command::{ComplianceCommand, ComplianceFrame};
pub use demo_sample::DemoSample;
pub use fingerprint::{base_hash, fingerprint, Dim, Field, FieldType, Schema};
pub use geometry::{Pose, Wrench};
pub use robot_state::RobotState;
pub use task_status::{TaskState, TaskStatus};
pub use teacher::{Hand, TeacherStatus};

/// Channel names the runtime uses (one type per channel, as LCM expects).
pub mod channels {
    pub const ROBOT_STATE: &str = "PHD_ROBOT_STATE";
    pub const COMPLIANCE_COMMAND: &str = "PHD_COMPLIANCE_COMMAND";
    pub const TASK_STATUS: &str = "PHD_TASK_STATUS";
    pub const DEMO_SAMPLE: &str = "PHD_DEMO_SAMPLE";
    /// The simulated teacher's hand (`phd.hand_t`) and its answer
    /// (`phd.teacher_status_t`), runtime/peers/drake_teacher.py.
    pub const HAND: &str = "PHD_HAND";
    pub const TEACHER_STATUS: &str = "PHD_TEACHER_STATUS";
}
