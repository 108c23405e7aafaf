//! LCM message types, the executor state machine and safety supervision.
//!
//! Architecture invariant: all LCM transport stays behind one bus module
//! ([`bus`]); the only `unsafe` code of the workspace is its FFI to liblcm.

pub mod bus;
pub mod messages;
