//! Demonstrations as data: the samples a teaching gripper records (time,
//! position, force, gripper state), and their file format.
//!
//! Shared by the simulator (which writes demonstrations) and the analysis
//! (which reads them). Units are the thesis's: millimetres, newtons, seconds.
//!
//! Architecture invariant: depends on nothing of ours; parses from strings
//! and readers, so the caller decides where files come from.

pub mod csv;
pub mod error;
pub mod metadata;
pub mod placement;
pub mod truth;

pub use csv::{read_csv, read_csv_from, write_csv, DemoFile};
pub use error::{DemoError, ErrorCode};
pub use metadata::Metadata;
pub use placement::{Placement, PlacementOverride};
pub use truth::{GroundTruth, Misalignment};

use serde::{Deserialize, Serialize};

/// One recorded sample of a demonstration.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    /// Time since the start of the demonstration, seconds.
    pub t_s: f64,
    /// Gripper (held part) position in the world frame, millimetres.
    pub position_mm: [f64; 3],
    /// Force measured at the gripper, world frame, newtons.
    pub force_n: [f64; 3],
    /// Gripper closed (holding the part).
    pub grip_closed: bool,
}

/// One demonstration of a task: samples in increasing time.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Demonstration {
    /// A name for diagnostics, usually the file stem (`demo_03`).
    pub name: String,
    pub samples: Vec<Sample>,
}
