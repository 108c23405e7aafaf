//! Workpiece worlds, contact physics, the simulated human demonstrator and
//! the simulated compliant robot.
//!
//! Architecture invariant: depends on nothing of ours.
