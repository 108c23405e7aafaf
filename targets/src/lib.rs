//! Target profiles, robot models and backends (Movemaster command files).
//!
//! Architecture invariant: consumes only the compiler's checked plan and
//! the robot model; knows nothing of the simulator (the emulator runs
//! against a [`movemaster::execute::Workcell`] that tests back with phd-sim).

pub mod movemaster;
pub mod profile;

pub use profile::{Profile, ProfileError};
