//! LCM message types, the executor state machine and safety supervision.
//!
//! Architecture invariant: all LCM transport stays behind one bus module.
