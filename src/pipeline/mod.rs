//! The pipeline as library functions, one module per step: the commands in
//! `src/commands/` parse arguments, call one of these and print; `phd demo`
//! chains them directly. This is where files are read and written: the
//! stage crates below do no I/O.

pub mod analyze;
pub mod check;
pub mod coded;
pub mod demo;
pub mod demo_set;
pub mod demonstrate;
pub mod drake_peer;
pub mod drake_sim;
pub mod evaluate;
pub mod files;
pub mod folder;
pub mod record;
pub mod report;
pub mod run;
pub mod scene;
pub mod sets;
pub mod simulated_run;
pub mod taught;
pub mod teach;
pub mod world;
