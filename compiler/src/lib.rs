//! The `.phd` language: syntax (lexer, parser, AST with spans), diagnostics
//! with stable codes, the canonical printer and the robot-free checks.
//!
//! Architecture invariant: this crate does no IO and knows nothing of
//! analysis, targets, LCM or the simulator.
