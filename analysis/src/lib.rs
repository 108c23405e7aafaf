//! Demonstrations to a task AST (thesis chapters 2–5).
//!
//! Architecture invariant: builds `phd_compiler` AST nodes and never writes
//! `.phd` text by hand; does no IO beyond what its caller hands it.

pub mod contact;
pub mod free_space;
pub mod rate;
pub mod segmentation;
pub mod task;
pub mod termination;
