//! Target profiles, robot models and backends (Movemaster command files).
//!
//! Architecture invariant: consumes only the compiler's checked plan.
