//! Shared by the sim crate's tests.

pub mod reference;
