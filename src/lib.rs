//! The `phd` pipeline as a library: [`pipeline`] has one module per step
//! (read a folder of demonstrations, analyse, check, build, run, evaluate,
//! report, and `phd demo` chaining them), [`report`] draws the HTML report.
//! The `phd` command (`src/main.rs`, `src/commands/`) parses arguments,
//! calls one of these and prints. This package is the only one that reads
//! files and arguments; every stage crate is a library without I/O.

pub mod fuzz;
pub mod lsp;
pub mod pipeline;
pub mod report;
