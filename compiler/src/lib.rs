//! The `.phd` language: syntax (lexer, parser, AST with spans), diagnostics
//! with stable codes, the canonical printer and the robot-free checks.
//!
//! Architecture invariant: this crate does no IO and knows nothing of
//! analysis, targets, LCM or the simulator.

pub mod check;
pub mod diagnostics;
pub mod diff;
pub mod plan;
pub mod printer;
pub mod syntax;
pub mod units;

pub use diagnostics::{Code, Diagnostic};
pub use syntax::{parse, Parsed, Span};
