//! Target profiles, robot models and backends (Movemaster command files),
//! and the one path from a script to a target ([`check`], [`build`]).
//!
//! Architecture invariant: consumes only the compiler's checked plan and
//! the robot model; knows nothing of the simulator (the emulator runs
//! against a [`movemaster::execute::Workcell`] that tests back with phd-sim).
//! Its diagnostics are the compiler's `Diagnostic`s, with codes from the
//! compiler's one table.

pub mod movemaster;
mod pipeline;
pub mod profile;
pub mod target;

pub use pipeline::{build, check, Built, Robot, Script};
pub use profile::{Profile, ProfileError};
pub use target::{LcmProfile, Target};
