//! What runs next to a robot: the LCM message types, the bus, the executor
//! state machine, safety supervision, the real-time loops, and the robot
//! side of the protocol ([`robot::Robot`]) that a simulated robot and a
//! real arm's driver implement ([`arm`]: a KUKA iiwa and a Franka Panda
//! behind Drake's LCM drivers).
//!
//! Architecture invariants: it depends on the compiler's plan and the
//! URDF kinematics (phd-kinematics, for the arm drivers) and nothing else
//! of ours (no simulator, no analysis, no evaluation; a test in the
//! root package reads `cargo metadata` and enforces it), so it deploys on a
//! robot PC alone. All LCM transport stays behind one bus module
//! ([`bus`]); the only `unsafe` code of the workspace is its FFI to liblcm.
//! The executor does no I/O itself: it takes received bytes and returns
//! what to publish, so [`node`] can run it in real time, or phd-eval in
//! lock-step with a simulated robot.

pub mod arm;
pub mod bus;
pub mod eventlog;
pub mod executor;
pub mod messages;
pub mod node;
pub mod robot;
pub mod safety;
