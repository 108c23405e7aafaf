//! One module per subcommand.

pub mod analyze;
pub mod build;
pub mod check;
pub mod demo;
mod demo_dir;
pub mod demonstrate;
pub mod diff;
pub mod explain;
pub mod fmt;
pub mod plot;
pub mod report;
pub mod run;
pub mod send;
pub mod sim;
pub mod sim_robot;
