//! LCM message types, the executor state machine and safety supervision,
//! the simulated robot node, and the loops that run them on a bus.
//!
//! Architecture invariant: all LCM transport stays behind one bus module
//! ([`bus`]); the only `unsafe` code of the workspace is its FFI to liblcm.
//! The executor and the simulated robot do no I/O themselves: they take
//! received bytes and return what to publish, so [`node`] can run them in
//! real time on one bus each, or in lock-step on one shared bus.

pub mod bus;
pub mod evaluation;
pub mod executor;
pub mod messages;
pub mod node;
pub mod safety;
pub mod sim_robot;
