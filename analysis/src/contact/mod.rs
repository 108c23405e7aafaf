//! Analysis of contact (thesis Chapter 3, Appendix IV): for the samples of
//! one contact state in every demonstration, which constraint it is, how
//! misaligned the workpiece was in each demonstration, which motion and
//! forces are acceptable, and which compliance succeeds despite the
//! misalignment. [`comply_block`], [`evidence_entries`] and [`motion`] turn
//! a [`ContactAnalysis`] into the AST of its `guarded` subtask; the checker
//! re-derives the bounds with the same [`derive_bounds`] (the compiler's).

pub mod compliance;
pub mod configuration;
pub mod controller_model;
pub mod forces;
pub mod hand_edit;
pub mod misalignment;
pub mod state;
pub mod subtask;
pub mod views;

pub use compliance::{
    derive_bounds, Axis, AxisRange, Bound, ComplianceError, ComplianceEvidence, StiffnessBounds,
};
pub use configuration::{Configuration, ConfigurationError, ConfigurationOptions};
pub use forces::{ForceOptions, GravityLoad};
pub use hand_edit::{check_stated, StatedCompliance, StatedRange, Violation};
pub use misalignment::SurfaceFrame;
pub use state::{
    analyze_contact_state, ComplianceResult, ContactAnalysis, ContactError, ContactOptions,
    StateSamples,
};
pub use subtask::{comply_block, evidence_entries, motion, ComplyError};
pub use views::{ForceBand, OneSurfaceView, SurfacePath, TwoSurfaceView};
