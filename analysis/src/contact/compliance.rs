//! Compliance selection (thesis §3.5.2): the stiffness bounds and nominal
//! force of eq. 3.26/3.29 (one constraint), 3.32/3.33 (two) and 3.34–3.36
//! (ambiguous). The formulas live once, in the compiler
//! (`phd_compiler::check::evidence`), because the checker re-derives them
//! from a script's `evidence` after a hand edit (E0306); the analysis uses
//! the same functions, so what it writes and what the checker expects
//! cannot drift apart.

pub use phd_compiler::check::evidence::{
    derive_bounds, intersect, Axis, AxisRange, Bound, ComplianceError, ComplianceEvidence,
    StiffnessBounds, PRINT_RESOLUTION_N_PER_MM,
};
