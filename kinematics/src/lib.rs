//! Robot models from URDF: kinematic chains, forward and inverse kinematics,
//! joint and velocity limits.
//!
//! Architecture invariant: depends on nothing of ours; parses URDF text that
//! its caller reads.
